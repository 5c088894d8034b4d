#include "photo/photo.h"

#include <cmath>

#include "core/errors.h"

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

namespace {
std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return (std::uint32_t(b[at]) << 24) | (std::uint32_t(b[at + 1]) << 16) | (std::uint32_t(b[at + 2]) << 8) | b[at + 3];
}
}  // namespace

std::string icc_description(const std::vector<std::uint8_t>& icc) {
  if (icc.size() < 132) return {};
  const std::uint32_t count = be32(icc, 128);
  if (count > (icc.size() - 132) / 12) return {};
  for (std::uint32_t k = 0; k < count; ++k) {
    const std::size_t e = 132 + 12 * std::size_t(k);
    if (be32(icc, e) != 0x64657363u) continue;  // 'desc'
    const std::size_t off = be32(icc, e + 4), size = be32(icc, e + 8);
    if (off > icc.size() || size > icc.size() - off || size < 12) return {};
    const std::uint32_t type = be32(icc, off);
    if (type == 0x64657363u) {  // v2 textDescriptionType: 'desc', reserved, ASCII count, text
      const std::size_t n = be32(icc, off + 8);
      if (n > size - 12) return {};
      std::string s(reinterpret_cast<const char*>(icc.data() + off + 12), n);
      while (!s.empty() && s.back() == '\0') s.pop_back();
      return s;
    }
    if (type == 0x6d6c7563u && size >= 28) {  // v4 'mluc': records of (lang, country, length, offset)
      const std::size_t len = be32(icc, off + 20), at = be32(icc, off + 24);
      if (at > size || len > size - at) return {};
      std::string s;
      for (std::size_t i = 0; i + 1 < len; i += 2) {
        const unsigned c = (unsigned(icc[off + at + i]) << 8) | icc[off + at + i + 1];
        s += c < 128 ? static_cast<char>(c) : '?';
      }
      return s;
    }
    return {};
  }
  return {};
}

bool icc_is_srgb(const std::vector<std::uint8_t>& icc) {
  const std::string d = icc_description(icc);
  return d.find("sRGB") != std::string::npos || d.find("IEC 61966-2-1") != std::string::npos ||
         d.find("IEC61966-2.1") != std::string::npos;
}

}  // namespace surf2d::photo
