#pragma once
// The raster types the Cornsweet pipeline passes between its stages: a float
// plane and a byte mask, row-major from the top row. Pixel (x, y) covers
// [x, x+1) x [y, y+1) in image coordinates (y down, as in SVG); its centre is
// (x + 0.5, y + 0.5). Curves, meshes and surfaces use the same coordinates.
#include <algorithm>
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

/// Bilinear sample of a plane at image position (px, py) (pixel centres at
/// +0.5), clamped to the border. O(1).
inline float sample_bilinear(const Plane& pl, double px, double py) {
  const double x = std::clamp(px - 0.5, 0.0, pl.width - 1.0), y = std::clamp(py - 0.5, 0.0, pl.height - 1.0);
  const int x0 = std::min(static_cast<int>(x), pl.width - 1), y0 = std::min(static_cast<int>(y), pl.height - 1);
  const int x1 = std::min(x0 + 1, pl.width - 1), y1 = std::min(y0 + 1, pl.height - 1);
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  return (1 - ay) * ((1 - ax) * pl.at(x0, y0) + ax * pl.at(x1, y0)) + ay * ((1 - ax) * pl.at(x0, y1) + ax * pl.at(x1, y1));
}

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
