#pragma once
// PNG input/output. Reading goes through libpng. Writing is our own small
// encoder on libdeflate (whole-buffer DEFLATE, several times faster than
// zlib at the same ratio): the samples are converted and filtered with the
// PNG "Up" filter in parallel (deterministic), compressed in one zlib stream
// by libdeflate at the chosen level, and written with sRGB, gAMA and cHRM
// chunks; then the bytes are written atomically (core/atomic_file.h), so a
// failed save never leaves a partial file or a temporary behind.
//
// Measured on a 4096 x 4096 render of examples/flower (bench/README.md):
// level 1 + Up 3.7 MB in ~0.7 s; libpng's default (zlib 6, adaptive
// filters) 3.0 MB in ~5 s; level 12 is the smallest (and slowest).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gradmesh/image.h"

namespace surf2d {

/// Default compression level of encode_png(): fast, about 20% larger files
/// than zlib's default.
inline constexpr int kDefaultPngCompression = 1;
/// Highest compression level (smallest files, slowest).
inline constexpr int kMaxPngCompression = 12;

/// An RGBA image as the rows of a PNG (before filtering): per row one
/// filter-type byte, then width * 4 samples of bit_depth bits (16: big-endian),
/// as encode_png() stores the samples of an Image (to_u8 / to_u16). A renderer
/// fills it directly (rasterize_scanlines(), render_png()): no float image.
/// The buffer is not initialised: whoever fills it writes every sample.
/// Memory: height * (1 + width * 4 * bit_depth / 8) bytes.
struct PngScanlines {
  int width = 0, height = 0, bit_depth = 8;
  std::unique_ptr<unsigned char[]> bytes;

  PngScanlines() = default;
  /// Allocates (uninitialised). Throws ArgumentError for a depth other than
  /// 8 or 16 or a size outside 1..2^20 a side, 2^28 pixels.
  PngScanlines(int width, int height, int bit_depth);
  /// Bytes of one row's samples (without the filter byte).
  size_t row_bytes() const { return static_cast<size_t>(width) * 4 * (bit_depth / 8); }
  /// The samples of row r (after its filter byte).
  unsigned char* row(int r) { return bytes.get() + static_cast<size_t>(r) * (row_bytes() + 1) + 1; }
  const unsigned char* row(int r) const { return bytes.get() + static_cast<size_t>(r) * (row_bytes() + 1) + 1; }
};

/// Sample encodings of PngScanlines (as to_u8 / to_u16: clamped, rounded, NaN -> 0).
inline std::uint8_t png_sample8(float v) {
  const double x = static_cast<double>(v * 255.0f) + 0.5;  // (exact: the truncation rounds like lround)
  return !(v > 0.0f) ? 0 : v >= 1.0f ? 255 : static_cast<std::uint8_t>(static_cast<int>(x));
}
inline std::uint16_t png_sample16(float v) {
  const double x = static_cast<double>(v) * 65535.0 + 0.5;
  return !(v > 0.0f) ? 0 : v >= 1.0f ? 65535 : static_cast<std::uint16_t>(static_cast<int>(x));
}

/// Encodes filled scanlines (consumed: they are filtered in place) as a PNG
/// at `compression`, byte for byte what encode_png() of the same samples
/// gives. Throws ArgumentError for a bad level or empty scanlines.
std::vector<unsigned char> encode_png(PngScanlines&& rows, int compression = kDefaultPngCompression);

/// Encodes an RGBA PNG with 8 or 16 bits per channel (colour values clamped
/// and rounded, see to_u8 / to_u16) at `compression` 0 (stored) ..
/// kMaxPngCompression. Throws ArgumentError for another depth or level or an
/// empty image.
std::vector<unsigned char> encode_png(const Image& image, int bit_depth = 8,
                                      int compression = kDefaultPngCompression);

/// encode_png() then an atomic write. Throws IoError naming `path` when it
/// cannot be written.
void write_png(const Image& image, const std::filesystem::path& path, int bit_depth = 8,
               int compression = kDefaultPngCompression);

/// Largest PNG decode_png() reads: 2^28 pixels (4 GiB as floats) and 2^20
/// pixels a side.
inline constexpr unsigned long long kMaxPngPixels = 1ULL << 28;
inline constexpr unsigned kMaxPngSide = 1U << 20;

/// Decodes a PNG (8 or 16 bit; gray, gray+alpha, RGB, RGBA or palette; any
/// interlacing) into an Image (gray -> R = G = B; missing alpha -> 1; palette
/// transparency honoured). `bit_depth`, when given, receives the file's
/// sample depth after expansion (8 or 16). A corrupt or truncated stream, one
/// that is not a PNG, one larger than the limits above, or one whose header
/// claims more pixels than its bytes could hold, throws ParseError naming
/// `source` (before the pixels are allocated).
Image decode_png(const unsigned char* data, size_t size, const std::string& source = "png",
                 int* bit_depth = nullptr);

/// Reads a PNG file. IoError when it cannot be opened; ParseError (naming the
/// path) when it is not a valid PNG.
Image read_png(const std::filesystem::path& path, int* bit_depth = nullptr);

}  // namespace surf2d
