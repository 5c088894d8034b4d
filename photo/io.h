#pragma once
// Reading and writing photographs: PNG (libpng), JPEG (libjpeg-turbo) and
// TIFF (libtiff) for the pixels and the ICC profile, Exiv2 for EXIF, XMP and
// IPTC. Why these and not OpenCV's imread/imwrite: OpenCV drops ICC profiles
// and all metadata, turns grey + alpha into four channels, and reports a
// corrupt file as an empty matrix; the codec libraries give exact messages,
// the header before the pixels (so huge images are refused before anything is
// allocated) and every layout (docs/cornsweet.md has the comparison).
//
// Layouts read: PNG 1..16-bit grey / grey+alpha / RGB / RGBA / palette
// (expanded; tRNS becomes alpha); JPEG 8-bit grey or RGB (YCbCr); TIFF 8- or
// 16-bit (1-bit expanded to 8) grey (min-is-black or min-is-white), RGB or
// palette, with an optional alpha sample (associated or not), strips or
// tiles, contiguous or separate planes, any compression libtiff decodes.
// Everything else (CMYK, float, 32-bit, multi-channel) is refused with a
// message saying so. Samples of fewer than 8 bits come back as 8-bit.
//
// Writing: the format follows the extension (.png, .jpg/.jpeg, .tif/.tiff);
// the bytes are encoded in memory and written atomically, so an existing file
// is never replaced by a partial one.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/errors.h"
#include "photo/photo.h"

namespace surf2d::photo {

/// The format an extension names (case-insensitive), or nullopt.
std::optional<Format> format_from_extension(const std::filesystem::path& path);
/// The format the first bytes say, or nullopt (not PNG, JPEG or TIFF).
std::optional<Format> format_from_signature(const std::uint8_t* data, std::size_t size);

/// What the header says, without decoding the pixels.
struct PhotoInfo {
  Format format = Format::Png;
  int width = 0, height = 0;
  int channels = 0;   ///< as read_photo() would return them
  int bit_depth = 8;  ///< as read_photo() would return them
  int orientation = 1;
};

struct ReadOptions {
  /// Images with more pixels are refused (InputError with the size and the
  /// memory estimate) before their pixels are decoded. 0: no limit.
  double max_pixels = 0;
  /// Bytes per pixel the caller's processing needs, for that estimate.
  double bytes_per_pixel = 16;
};

/// The header of an image in memory / on disk. ParseError (naming `source`)
/// for a file that is not a readable PNG, JPEG or TIFF; IoError when the file
/// cannot be read.
PhotoInfo probe_photo(const std::uint8_t* data, std::size_t size, const std::string& source);
PhotoInfo probe_photo(const std::filesystem::path& path);

/// Decodes a photo. Throws ParseError naming `source` for corrupt, truncated,
/// empty (0 x 0) or unsupported images, InputError when it is larger than
/// options.max_pixels, IoError when the file cannot be read. Problems with
/// the metadata (not the pixels) are warnings: the metadata is then dropped.
Photo decode_photo(const std::uint8_t* data, std::size_t size, const std::string& source,
                   const ReadOptions& options = {}, Warnings* warnings = nullptr);
Photo read_photo(const std::filesystem::path& path, const ReadOptions& options = {},
                 Warnings* warnings = nullptr);

struct WriteOptions {
  int bit_depth = 0;         ///< 8 or 16; 0: the photo's own (JPEG is always 8)
  int jpeg_quality = 95;     ///< 1..100; 4:4:4 chroma at 90 and above, 4:2:0 below
  bool keep_metadata = true; ///< write the ICC profile and EXIF / XMP / IPTC
};

/// Encodes `photo` as `format`. Appends a warning for everything the format
/// cannot hold (alpha or 16 bits in a JPEG, metadata Exiv2 could not write).
/// Throws ArgumentError for a malformed photo or bad options.
std::vector<std::uint8_t> encode_photo(const Photo& photo, Format format, const WriteOptions& options = {},
                                       Warnings* warnings = nullptr);
/// encode_photo() in the extension's format, then an atomic write. Throws
/// ArgumentError for an unknown extension, IoError when it cannot be written.
void write_photo(const Photo& photo, const std::filesystem::path& path, const WriteOptions& options = {},
                 Warnings* warnings = nullptr);

/// Rotates / mirrors the pixels so that they are upright (EXIF orientation
/// 1..8) and sets meta.orientation to 1. O(pixels).
void apply_orientation(Photo& photo);

}  // namespace surf2d::photo
