#pragma once
// A raster image: RGBA, one float per channel, straight (not premultiplied)
// alpha, colour channels sRGB-encoded in [0,1]. Row 0 is the top row.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "core/fill_vector.h"

namespace surf2d {

/// An image's samples: a vector of floats whose resize() does not zero-fill
/// (core/fill_vector.h's allocator, which also gives a large buffer the
/// huge-page hint; Image(w, h) fills, explicitly). Converts to and compares
/// with a std::vector<float> (a copy / element by element).
struct PixelBuffer : std::vector<float, FillAllocator<float>> {
  using Base = std::vector<float, FillAllocator<float>>;
  using Base::Base;
  PixelBuffer() = default;
  PixelBuffer(const std::vector<float>& v) : Base(v.begin(), v.end()) {}
  operator std::vector<float>() const { return std::vector<float>(begin(), end()); }
  friend bool operator==(const PixelBuffer& a, const PixelBuffer& b) {
    return static_cast<const Base&>(a) == static_cast<const Base&>(b);
  }
  friend bool operator==(const PixelBuffer& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
  }
};

struct Image {
  int width = 0, height = 0;
  /// width * height * 4 floats, row-major from the top row: R, G, B, A.
  PixelBuffer pixels;

  Image() = default;
  /// A transparent-black image (all channels 0). Throws ArgumentError for
  /// negative sizes.
  Image(int width, int height);
  /// The same; a large image's pages are first made present by `threads`
  /// threads (0: all cores, 1: serial; core/huge_pages.h prefault_pages()),
  /// so the zero fill does not wait on the kernel alone.
  Image(int width, int height, int threads);
  /// An image of this size whose samples are NOT initialised: for a producer
  /// that writes every sample (rasterize(): each tile all of its pixels).
  /// A large image's pages are made present by `threads` threads as above.
  /// Throws ArgumentError for negative sizes or a bad thread count.
  static Image uninitialized(int width, int height, int threads);

  bool empty() const { return width == 0 || height == 0; }
  float* pixel(int col, int row) { return pixels.data() + (static_cast<std::size_t>(row) * width + col) * 4; }
  const float* pixel(int col, int row) const {
    return pixels.data() + (static_cast<std::size_t>(row) * width + col) * 4;
  }
  /// RGBA of pixel (col, row); no bounds check.
  std::array<float, 4> at(int col, int row) const {
    const float* p = pixel(col, row);
    return {p[0], p[1], p[2], p[3]};
  }
};

/// Channel value in [0,1] -> 8 / 16 bit (clamped, round to nearest; NaN -> 0).
std::uint8_t to_u8(float v);
std::uint16_t to_u16(float v);

/// Interleaved RGBA samples, width * height * 4 values, rows from the top.
std::vector<std::uint8_t> to_rgba8(const Image& image);
std::vector<std::uint16_t> to_rgba16(const Image& image);
/// Inverse of the above (v / 255, v / 65535). Throws ArgumentError when the
/// sample count is not width * height * 4.
Image from_rgba8(int width, int height, const std::vector<std::uint8_t>& samples);
Image from_rgba16(int width, int height, const std::vector<std::uint16_t>& samples);

}  // namespace surf2d
