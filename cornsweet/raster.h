#pragma once
// The raster types the Cornsweet pipeline passes between its stages: a float
// plane and a byte mask, row-major from the top row. Pixel (x, y) covers
// [x, x+1) x [y, y+1) in image coordinates (y down, as in SVG); its centre is
// (x + 0.5, y + 0.5). Curves, meshes and surfaces use the same coordinates.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace surf2d::cornsweet {

struct Plane {
  int width = 0, height = 0;
  std::vector<float> v;

  Plane() = default;
  Plane(int w, int h, float fill = 0) : width(w), height(h), v(std::size_t(w) * h, fill) {}
  float& at(int x, int y) { return v[std::size_t(y) * width + x]; }
  float at(int x, int y) const { return v[std::size_t(y) * width + x]; }
  bool empty() const { return width == 0 || height == 0; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
};

struct Mask {
  int width = 0, height = 0;
  std::vector<std::uint8_t> v;  ///< 0 or 1

  Mask() = default;
  Mask(int w, int h, std::uint8_t fill = 0) : width(w), height(h), v(std::size_t(w) * h, fill) {}
  std::uint8_t& at(int x, int y) { return v[std::size_t(y) * width + x]; }
  std::uint8_t at(int x, int y) const { return v[std::size_t(y) * width + x]; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  std::size_t count() const {
    std::size_t n = 0;
    for (auto b : v) n += b != 0;
    return n;
  }
};

struct Pixel {
  int x = 0, y = 0;
  friend bool operator==(Pixel a, Pixel b) = default;
};

}  // namespace surf2d::cornsweet
