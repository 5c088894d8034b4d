#pragma once
// A photograph as it was stored: 8- or 16-bit samples, grey or RGB, with or
// without alpha, plus the metadata a photographer expects to survive an edit
// (ICC profile, EXIF with its orientation, XMP, IPTC).
//
// Samples are kept as floats in [0, 1]: the encoded code values divided by
// 255 or 65535 (for colour: the file's transfer function, normally sRGB; the
// ICC profile, when there is one, says what they mean). Alpha, when present,
// is straight (not premultiplied): TIFF's associated alpha is divided out on
// reading and multiplied back on writing.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace surf2d::photo {

enum class Format { Png, Jpeg, Tiff };
/// "png", "jpeg", "tiff".
const char* format_name(Format f);

/// Metadata carried from an input file to the outputs made from it. The ICC
/// profile and the orientation are plain values; the rest of EXIF, XMP and
/// IPTC is an opaque, immutable, shared container (Exiv2 inside io.cpp).
struct Metadata {
  std::vector<std::uint8_t> icc;   ///< ICC profile bytes; empty: none (sRGB assumed)
  /// EXIF orientation 1..8 (1: as stored). read_photo() reports the file's;
  /// apply_orientation() turns the pixels upright and sets it to 1. Writers
  /// store this value (so 1 after apply_orientation()).
  int orientation = 1;
  struct Carried;                  ///< EXIF / XMP / IPTC (defined in io.cpp)
  std::shared_ptr<const Carried> carried;
  bool has_exif = false, has_xmp = false, has_iptc = false;
  /// The input was a TIFF with associated (premultiplied) alpha.
  bool premultiplied_alpha = false;
};

struct Photo {
  int width = 0, height = 0;
  /// 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA.
  int channels = 0;
  /// Bits per sample in the file: 8 or 16.
  int bit_depth = 8;
  /// width * height * channels values, interleaved, rows from the top.
  std::vector<float> samples;
  Metadata meta;
  Format format = Format::Png;
  /// Where it came from (a path or "memory"), for messages.
  std::string source;

  bool has_alpha() const { return channels == 2 || channels == 4; }
  int colour_channels() const { return channels >= 3 ? 3 : 1; }
  std::size_t pixel_count() const { return std::size_t(width) * std::size_t(height); }
  float* pixel(int col, int row) { return samples.data() + (std::size_t(row) * width + col) * channels; }
  const float* pixel(int col, int row) const {
    return samples.data() + (std::size_t(row) * width + col) * channels;
  }
};

/// A photo of the given layout with all samples 0. Throws ArgumentError for
/// sizes < 1, channels outside 1..4 or a depth other than 8 / 16.
Photo make_photo(int width, int height, int channels, int bit_depth = 8);

/// The profile description of an ICC profile (its 'desc' tag, ICC v2 text or
/// v4 multi-localised Unicode, first record), or "" when there is none or
/// the profile is malformed. O(profile size).
std::string icc_description(const std::vector<std::uint8_t>& icc);
/// True when the description names an sRGB profile ("sRGB IEC61966-2.1", ...).
bool icc_is_srgb(const std::vector<std::uint8_t>& icc);

/// The code value v / (2^bit_depth - 1) rounded back to the nearest code
/// (clamped to [0, 1]; NaN -> 0). Writers use it.
std::uint16_t to_code(float v, int bit_depth);

}  // namespace surf2d::photo
