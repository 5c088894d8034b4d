// PNG encoding on libdeflate; decoding with libpng's classic API. libpng reports errors by
// longjmp; the setjmp frames below hold only trivially destructible locals,
// and the C++ wrappers turn the recorded message into an exception.
#include "gradmesh/png.h"

#include <libdeflate.h>
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string_view>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/huge_pages.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "png_glue/png_glue.h"

namespace surf2d {
namespace {

using png_glue::ErrorState;
using png_glue::MemoryReader;
using png_glue::on_error;
using png_glue::on_read;
using png_glue::on_warning;

// ---- writing ---------------------------------------------------------------

void put_u32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<unsigned char>(v >> shift));
}

// One chunk: length, type, data, CRC-32 of type + data.
void put_chunk(std::vector<unsigned char>& out, const char* type, const unsigned char* data, size_t n) {
  put_u32(out, static_cast<std::uint32_t>(n));
  const size_t at = out.size();
  out.insert(out.end(), type, type + 4);
  if (n) out.insert(out.end(), data, data + n);
  put_u32(out, static_cast<std::uint32_t>(libdeflate_crc32(0, out.data() + at, n + 4)));
}

// Sample conversion of rows [r0, r1) of `image` into `rows`.
void convert_rows(const Image& image, int r0, int r1, PngScanlines& rows) {
  const size_t n = static_cast<size_t>(image.width) * 4;
  for (int r = r0; r < r1; ++r) {
    const float* px = image.pixels.data() + static_cast<size_t>(r) * n;
    unsigned char* dst = rows.row(r);
    if (rows.bit_depth == 8) {
      for (size_t i = 0; i < n; ++i) dst[i] = png_sample8(px[i]);
    } else {
      for (size_t i = 0; i < n; ++i) {
        const std::uint16_t u = png_sample16(px[i]);
        dst[2 * i] = static_cast<unsigned char>(u >> 8);  // PNG is big-endian
        dst[2 * i + 1] = static_cast<unsigned char>(u & 0xff);
      }
    }
  }
}

// The Up filter in place: row 0 None, every other row minus the row above.
// Blocks of rows run in parallel, each from its last row up, so that a row's
// upper neighbour is still unfiltered when it is read; the row above a
// block's first row belongs to another block and is copied first.
// cur[i] -= prev[i] (mod 256) for i < n; 16 bytes a step. (A plain byte
// loop is not vectorised: the stores through unsigned char may alias n and
// the pointers, which the loop reloaded every byte.)
void up_filter_row(unsigned char* cur, const unsigned char* prev, size_t n) {
  size_t i = 0;
#if defined(__SSE2__)
  for (; i + 16 <= n; i += 16) {
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(cur + i));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(prev + i));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cur + i), _mm_sub_epi8(a, b));
  }
#endif
  for (; i < n; ++i) cur[i] = static_cast<unsigned char>(cur[i] - prev[i]);
}

void filter_up_in_place(PngScanlines& rows) {
  const size_t stride = rows.row_bytes();
  const int rows_per_task = std::max(1, static_cast<int>((1 << 18) / (stride + 1)));
  const int blocks = (rows.height + rows_per_task - 1) / rows_per_task;
  std::vector<unsigned char> above(static_cast<size_t>(blocks) * stride);
  for (int b = 1; b < blocks; ++b)
    std::memcpy(above.data() + static_cast<size_t>(b) * stride, rows.row(b * rows_per_task - 1), stride);
  for_range(0, blocks, 1, [&](int b0, int b1) {  // (core/parallel.h: the caller's arena)
    for (int b = b0; b < b1; ++b) {
      const int r0 = b * rows_per_task, r1 = std::min(rows.height, r0 + rows_per_task);
      for (int r = r1 - 1; r >= r0; --r) {
        unsigned char* cur = rows.row(r);
        cur[-1] = r == 0 ? 0 : 2;  // None, Up
        if (r == 0) continue;
        const unsigned char* prev = r > r0 ? rows.row(r - 1) : above.data() + static_cast<size_t>(b) * stride;
        up_filter_row(cur, prev, stride);
      }
    }
    progress_add(std::min(rows.height, b1 * rows_per_task) - b0 * rows_per_task);
  });
}

void check_compression(int compression) {
  if (compression < 0 || compression > kMaxPngCompression)
    throw ArgumentError("encode_png: compression must be in 0.." + std::to_string(kMaxPngCompression) + ", not " +
                        std::to_string(compression));
}

// ---- reading ---------------------------------------------------------------

struct DecodeResult {
  png_uint_32 width = 0, height = 0;
  int depth = 0;
  double stored_row_bytes = 0;  ///< one row as stored in the file (before expansion), filter byte included
};

// Two phases so that the pixel buffer is allocated by C++ between them:
// read_header() leaves png/info ready for read_pixels().
bool read_header(png_structp png, png_infop info, DecodeResult* result) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_user_limits(png, 0x7fffffff, 0x7fffffff);
  png_read_info(png, info);
  png_uint_32 w = 0, h = 0;
  int depth = 0, color = 0, interlace = 0;
  png_get_IHDR(png, info, &w, &h, &depth, &color, &interlace, nullptr, nullptr);
  result->stored_row_bytes = 1 + std::ceil(static_cast<double>(w) * png_get_channels(png, info) * depth / 8.0);
  png_set_expand(png);  // palette -> RGB, gray < 8 bit -> 8 bit, tRNS -> alpha
  if (color == PNG_COLOR_TYPE_GRAY || color == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
  if (!(color & PNG_COLOR_MASK_ALPHA) && !png_get_valid(png, info, PNG_INFO_tRNS))
    png_set_filler(png, depth == 16 ? 0xffff : 0xff, PNG_FILLER_AFTER);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  result->width = png_get_image_width(png, info);
  result->height = png_get_image_height(png, info);
  result->depth = png_get_bit_depth(png, info);
  if (png_get_channels(png, info) != 4 || (result->depth != 8 && result->depth != 16))
    png_error(png, "unsupported PNG sample layout");
  return true;
}

bool read_pixels(png_structp png, png_infop info, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

}  // namespace

PngScanlines::PngScanlines(int w, int h, int depth) : width(w), height(h), bit_depth(depth) {
  if (depth != 8 && depth != 16)
    throw ArgumentError("PngScanlines: bit depth must be 8 or 16, not " + std::to_string(depth));
  if (w < 1 || h < 1 || static_cast<unsigned>(w) > kMaxPngSide || static_cast<unsigned>(h) > kMaxPngSide ||
      static_cast<unsigned long long>(w) * static_cast<unsigned long long>(h) > kMaxPngPixels)
    throw ArgumentError("PngScanlines: size " + std::to_string(w) + " x " + std::to_string(h) +
                        " is outside 1..2^20 a side and 2^28 pixels");
  const size_t n = (row_bytes() + 1) * static_cast<size_t>(h);
  bytes.reset(new unsigned char[n]);  // (uninitialised: no page is touched yet)
  advise_huge_pages(bytes.get(), n);
}

namespace {

// Filters, compresses and wraps filled scanlines (inside the caller's progress stage).
std::vector<unsigned char> encode_filled(PngScanlines& rows, int compression) {
  const int bit_depth = rows.bit_depth;
  const size_t total = (rows.row_bytes() + 1) * static_cast<size_t>(rows.height);
  filter_up_in_place(rows);
  libdeflate_compressor* c = libdeflate_alloc_compressor(compression);
  if (!c) throw Error("encode_png: out of memory (libdeflate compressor)");
  // Uninitialised: only the pages the compressed stream reaches are touched.
  const size_t bound = libdeflate_zlib_compress_bound(c, total);
  std::unique_ptr<unsigned char[]> zdata(new unsigned char[bound]);
  const size_t zn = libdeflate_zlib_compress(c, rows.bytes.get(), total, zdata.get(), bound);
  libdeflate_free_compressor(c);
  if (zn == 0) throw Error("encode_png: compression failed");
  progress_add(rows.height);
  rows.bytes.reset();
  std::vector<unsigned char> out{137, 80, 78, 71, 13, 10, 26, 10};  // the signature
  out.reserve(zn + 1024);
  std::vector<unsigned char> ihdr;
  put_u32(ihdr, static_cast<std::uint32_t>(rows.width));
  put_u32(ihdr, static_cast<std::uint32_t>(rows.height));
  const unsigned char rest[5] = {static_cast<unsigned char>(bit_depth), 6 /* RGBA */, 0, 0, 0};
  ihdr.insert(ihdr.end(), rest, rest + 5);
  put_chunk(out, "IHDR", ihdr.data(), ihdr.size());
  // Colour channels are sRGB-encoded: say so (perceptual intent), with the
  // gAMA and cHRM values the PNG specification gives for sRGB.
  const unsigned char srgb = 0;
  put_chunk(out, "sRGB", &srgb, 1);
  std::vector<unsigned char> gama;
  put_u32(gama, 45455);
  put_chunk(out, "gAMA", gama.data(), gama.size());
  std::vector<unsigned char> chrm;
  for (std::uint32_t v : {31270u, 32900u, 64000u, 33000u, 30000u, 60000u, 15000u, 6000u}) put_u32(chrm, v);
  put_chunk(out, "cHRM", chrm.data(), chrm.size());
  constexpr size_t kIdat = 1 << 20;
  for (size_t at = 0; at < zn; at += kIdat) put_chunk(out, "IDAT", zdata.get() + at, std::min(kIdat, zn - at));
  put_chunk(out, "IEND", nullptr, 0);
  return out;
}

}  // namespace

std::vector<unsigned char> encode_png(PngScanlines&& rows, int compression) {
  check_compression(compression);
  if (!rows.bytes || rows.width < 1 || rows.height < 1)
    throw ArgumentError("encode_png: empty scanlines (" + std::to_string(rows.width) + " x " +
                        std::to_string(rows.height) + ")");
  const ProgressStage progress("encoding the PNG", 2LL * rows.height);  // (core/progress.h; rows filtered, then compressed)
  return encode_filled(rows, compression);
}

std::vector<unsigned char> encode_png(const Image& image, int bit_depth, int compression) {
  if (bit_depth != 8 && bit_depth != 16)
    throw ArgumentError("encode_png: bit depth must be 8 or 16, not " + std::to_string(bit_depth));
  check_compression(compression);
  if (image.empty())
    throw ArgumentError("encode_png: empty image (" + std::to_string(image.width) + " x " +
                        std::to_string(image.height) + ")");
  if (image.pixels.size() != static_cast<size_t>(image.width) * image.height * 4)
    throw ArgumentError("encode_png: image has " + std::to_string(image.pixels.size()) +
                        " samples, expected width * height * 4");
  // (core/progress.h; rows converted, filtered, then compressed)
  const ProgressStage progress("encoding the PNG", 3LL * image.height);
  PngScanlines rows(image.width, image.height, bit_depth);
  const size_t stride = rows.row_bytes();
  const int rows_per_task = std::max(1, static_cast<int>((1 << 18) / (stride + 1)));
  for_range(0, image.height, rows_per_task, [&](int r0, int r1) {  // (core/parallel.h: the caller's arena)
    convert_rows(image, r0, r1, rows);
    progress_add(r1 - r0);
  });
  return encode_filled(rows, compression);
}

void write_png(const Image& image, const std::filesystem::path& path, int bit_depth, int compression) {
  const std::vector<unsigned char> bytes = encode_png(image, bit_depth, compression);
  write_bytes_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

Image decode_png(const unsigned char* data, size_t size, const std::string& source, int* bit_depth) {
  if (size < 8 || png_sig_cmp(data, 0, 8) != 0)
    throw ParseError(source, 0, "not a PNG file (bad signature)");
  ErrorState state;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, on_error, on_warning);
  if (!png) throw Error("decode_png: out of memory");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw Error("decode_png: out of memory");
  }
  MemoryReader reader{data, size, 0};
  png_set_read_fn(png, &reader, on_read);
  DecodeResult header;
  if (!read_header(png, info, &header)) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw ParseError(source, 0, std::string("corrupt PNG: ") + state.message);
  }
  const unsigned long long pixels = static_cast<unsigned long long>(header.width) * header.height;
  const std::string size_text = std::to_string(header.width) + " x " + std::to_string(header.height);
  if (header.width == 0 || header.height == 0 || header.width > kMaxPngSide || header.height > kMaxPngSide ||
      pixels > kMaxPngPixels) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw ParseError(source, 0, "the PNG is " + size_text + " pixels; surf2d reads images of at most " +
                                    std::to_string(kMaxPngPixels) + " pixels (2^28) and " + std::to_string(kMaxPngSide) +
                                    " pixels a side: scale it down first");
  }
  const size_t bytes_per_sample = header.depth / 8;
  const size_t stride = static_cast<size_t>(header.width) * 4 * bytes_per_sample;
  // Deflate packs at most ~1032 bytes into one: a header that claims more
  // stored samples than the data could hold is a truncated or corrupt file
  // (checked before anything is allocated).
  if (header.stored_row_bytes * header.height > 1032.0 * static_cast<double>(size) + 65536.0) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw ParseError(source, 0, "the PNG header claims " + size_text + " pixels, more than its " +
                                    std::to_string(size) + " bytes could hold even fully compressed; the file is "
                                    "truncated or corrupt");
  }
  std::vector<unsigned char> raw;
  std::vector<png_bytep> rows;
  try {
    raw.resize(stride * header.height);
    rows.resize(header.height);
  } catch (...) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw;
  }
  for (png_uint_32 r = 0; r < header.height; ++r) rows[r] = raw.data() + stride * r;
  if (!read_pixels(png, info, rows.data())) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw ParseError(source, 0, std::string("corrupt PNG: ") + state.message);
  }
  png_destroy_read_struct(&png, &info, nullptr);

  Image img(static_cast<int>(header.width), static_cast<int>(header.height));
  if (header.depth == 8) {
    for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = raw[i] / 255.0f;
  } else {
    for (size_t i = 0; i < img.pixels.size(); ++i)
      img.pixels[i] = static_cast<float>(((raw[2 * i] << 8) | raw[2 * i + 1]) / 65535.0);
  }
  if (bit_depth) *bit_depth = header.depth;
  return img;
}

Image read_png(const std::filesystem::path& path, int* bit_depth) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading: " + std::strerror(errno));
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(path.string() + ": read error");
  return decode_png(bytes.data(), bytes.size(), path.string(), bit_depth);
}

}  // namespace surf2d
