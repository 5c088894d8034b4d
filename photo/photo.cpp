#include "photo/photo.h"

#include <cmath>

#include "halfedge/errors.h"

namespace surf2d::photo {

const char* format_name(Format f) {
  switch (f) {
    case Format::Png: return "png";
    case Format::Jpeg: return "jpeg";
    case Format::Tiff: return "tiff";
  }
  return "?";
}

Photo make_photo(int width, int height, int channels, int bit_depth) {
  if (width < 1 || height < 1)
    throw ArgumentError("photo: size must be at least 1 x 1, got " + std::to_string(width) + " x " +
                        std::to_string(height));
  if (channels < 1 || channels > 4)
    throw ArgumentError("photo: channels must be 1..4 (grey, grey+alpha, RGB, RGBA), got " +
                        std::to_string(channels));
  if (bit_depth != 8 && bit_depth != 16)
    throw ArgumentError("photo: bit depth must be 8 or 16, got " + std::to_string(bit_depth));
  Photo p;
  p.width = width;
  p.height = height;
  p.channels = channels;
  p.bit_depth = bit_depth;
  p.samples.assign(std::size_t(width) * height * channels, 0.0f);
  p.source = "memory";
  return p;
}

std::uint16_t to_code(float v, int bit_depth) {
  const float max = bit_depth == 16 ? 65535.0f : 255.0f;
  if (!(v > 0)) return 0;  // also NaN
  if (v >= 1) return static_cast<std::uint16_t>(max);
  return static_cast<std::uint16_t>(std::lrint(v * max));
}

}  // namespace surf2d::photo
