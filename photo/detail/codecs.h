#pragma once
// Private: the per-format codecs behind photo/io.h. Each decoder fills a
// Photo (pixels, channels, depth, ICC, premultiplied flag) and calls
// check_limits() with the header before allocating the pixels; each encoder
// returns the encoded bytes with the ICC profile (the rest of the metadata is
// added by write_metadata()).
#include <cstdint>
#include <string>
#include <vector>

#include "core/errors.h"
#include "photo/io.h"
#include "photo/photo.h"

namespace surf2d::photo::detail {

/// Throws InputError when info is larger than options allow (with the size
/// and a memory estimate), ParseError for a 0 x 0 image.
void check_limits(const PhotoInfo& info, const ReadOptions& options, const std::string& source);

PhotoInfo png_probe(const std::uint8_t* data, std::size_t size, const std::string& source);
PhotoInfo jpeg_probe(const std::uint8_t* data, std::size_t size, const std::string& source);
PhotoInfo tiff_probe(const std::uint8_t* data, std::size_t size, const std::string& source);

Photo png_decode(const std::uint8_t* data, std::size_t size, const std::string& source, const ReadOptions& options,
                 Warnings* warnings);
Photo jpeg_decode(const std::uint8_t* data, std::size_t size, const std::string& source, const ReadOptions& options,
                  Warnings* warnings);
Photo tiff_decode(const std::uint8_t* data, std::size_t size, const std::string& source, const ReadOptions& options,
                  Warnings* warnings);

/// `bit_depth` is 8 or 16 (JPEG: 8).
std::vector<std::uint8_t> png_encode(const Photo& photo, int bit_depth);
std::vector<std::uint8_t> jpeg_encode(const Photo& photo, int quality);
std::vector<std::uint8_t> tiff_encode(const Photo& photo, int bit_depth);

/// EXIF / XMP / IPTC and the EXIF orientation of an encoded file (Exiv2).
/// Failures are warnings (the metadata is then left out).
void read_metadata(const std::uint8_t* data, std::size_t size, const std::string& source, Metadata& meta,
                   Warnings* warnings);
/// Adds meta's EXIF / XMP / IPTC to encoded bytes (orientation set to
/// meta.orientation, pixel dimensions updated, the stale EXIF thumbnail
/// dropped). On failure returns the bytes unchanged with a warning.
std::vector<std::uint8_t> write_metadata(std::vector<std::uint8_t> encoded, const Photo& photo,
                                         Warnings* warnings);

/// Samples of one row as codes: float [0,1] -> 8/16-bit.
void encode_row(const float* src, std::size_t count, int bit_depth, void* dst);

}  // namespace surf2d::photo::detail
