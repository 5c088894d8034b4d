// PNG through libpng. libpng reports errors with longjmp: every function
// below that calls libpng sets its own setjmp frame and holds only trivially
// destructible locals; buffers live in the callers' frames.
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>

#include "photo/detail/codecs.h"
#include "png_glue/png_glue.h"

namespace surf2d::photo::detail {
namespace {

using PngError = png_glue::ErrorState;
using png_glue::MemoryReader;

/// Read state: structs destroyed by the destructor (never across a longjmp).
struct ReadState {
  png_structp png = nullptr;
  png_infop info = nullptr;
  PngError err;
  MemoryReader reader;
  ReadState(const std::uint8_t* d, std::size_t n) : reader{d, n, 0} {
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, png_glue::on_error, png_glue::on_warning);
    if (png) info = png_create_info_struct(png);
  }
  ~ReadState() { png_destroy_read_struct(&png, &info, nullptr); }
};

struct Header {
  png_uint_32 width = 0, height = 0;
  int channels = 0, depth = 8;
  bool has_icc = false;
};

/// png_read_info + transformations + png_read_update_info. false on error.
bool read_header(ReadState& s, Header* h) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_set_read_fn(s.png, &s.reader, png_glue::on_read);
  png_set_user_limits(s.png, 0x7fffffff, 0x7fffffff);
  png_read_info(s.png, s.info);
  png_set_expand(s.png);  // palette -> RGB, grey < 8 bits -> 8, tRNS -> alpha
  if (png_get_bit_depth(s.png, s.info) == 16) png_set_swap(s.png);  // native little-endian uint16
  png_set_interlace_handling(s.png);
  png_read_update_info(s.png, s.info);
  h->width = png_get_image_width(s.png, s.info);
  h->height = png_get_image_height(s.png, s.info);
  h->channels = png_get_channels(s.png, s.info);
  h->depth = png_get_bit_depth(s.png, s.info);
  h->has_icc = png_get_valid(s.png, s.info, PNG_INFO_iCCP) != 0;
  return true;
}

bool read_icc(ReadState& s, png_bytep* profile, png_uint_32* length) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_charp name = nullptr;
  int compression = 0;
  return png_get_iCCP(s.png, s.info, &name, &compression, profile, length) != 0;
}

bool read_rows(ReadState& s, png_bytep* rows) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_read_image(s.png, rows);
  png_read_end(s.png, nullptr);
  return true;
}

[[noreturn]] void fail(const std::string& source, const ReadState& s) {
  throw ParseError(source, 0, std::string("corrupt or unreadable PNG: ") + (s.err.message[0] ? s.err.message : "libpng error"));
}

/// What the header says (libpng's user limits keep the sizes below 2^31).
PhotoInfo info_of(const Header& h) {
  PhotoInfo info;
  info.format = Format::Png;
  info.width = static_cast<int>(std::min<png_uint_32>(h.width, 0x7fffffff));
  info.height = static_cast<int>(std::min<png_uint_32>(h.height, 0x7fffffff));
  info.channels = h.channels;
  info.bit_depth = h.depth;
  return info;
}

}  // namespace

PhotoInfo png_probe(const std::uint8_t* data, std::size_t size, const std::string& source) {
  ReadState s(data, size);
  if (!s.info) throw Error("photo: out of memory creating the PNG reader");
  Header h;
  if (!read_header(s, &h)) fail(source, s);
  return info_of(h);
}

Photo png_decode(const std::uint8_t* data, std::size_t size, const std::string& source, const ReadOptions& options,
                 Warnings*) {
  ReadState s(data, size);
  if (!s.info) throw Error("photo: out of memory creating the PNG reader");
  Header h;
  if (!read_header(s, &h)) fail(source, s);
  const PhotoInfo info = info_of(h);
  check_limits(info, options, source);
  if (h.channels < 1 || h.channels > 4 || (h.depth != 8 && h.depth != 16))
    throw ParseError(source, 0, "unsupported PNG layout (" + std::to_string(h.channels) + " channels, " +
                                    std::to_string(h.depth) + " bits)");
  Photo p = make_photo(info.width, info.height, h.channels, h.depth);
  p.format = Format::Png;
  if (h.has_icc) {
    png_bytep profile = nullptr;
    png_uint_32 length = 0;
    if (!read_icc(s, &profile, &length)) fail(source, s);
    if (profile && length > 0) p.meta.icc.assign(profile, profile + length);
  }
  const std::size_t row_bytes = std::size_t(h.width) * h.channels * (h.depth / 8);
  std::vector<std::uint8_t> buffer(row_bytes * h.height);
  std::vector<png_bytep> rows(h.height);
  for (png_uint_32 r = 0; r < h.height; ++r) rows[r] = buffer.data() + r * row_bytes;
  if (!read_rows(s, rows.data())) fail(source, s);
  const std::size_t n = p.samples.size();
  if (h.depth == 16) {
    const auto* v = reinterpret_cast<const std::uint16_t*>(buffer.data());
    for (std::size_t i = 0; i < n; ++i) p.samples[i] = v[i] / 65535.0f;
  } else {
    for (std::size_t i = 0; i < n; ++i) p.samples[i] = buffer[i] / 255.0f;
  }
  return p;
}

namespace {

void png_on_write(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}
void png_on_flush(png_structp) {}

bool write_png_rows(png_structp png, png_infop info, const Photo& p, int depth, png_bytep* rows,
                    std::vector<std::uint8_t>* out) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, out, png_on_write, png_on_flush);
  static const int types[5] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                               PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_IHDR(png, info, static_cast<png_uint_32>(p.width), static_cast<png_uint_32>(p.height), depth,
               types[p.channels], PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (!p.meta.icc.empty())
    png_set_iCCP(png, info, "ICC profile", PNG_COMPRESSION_TYPE_BASE, p.meta.icc.data(),
                 static_cast<png_uint_32>(p.meta.icc.size()));
  // the UP filter at zlib level 3: 5x faster than libpng's defaults (adaptive
  // filters, level 6) on photographs for files about 10 % larger
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  if (depth == 16) png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

}  // namespace

std::vector<std::uint8_t> png_encode(const Photo& p, int depth) {
  PngError err;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, png_glue::on_error, png_glue::on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw Error("photo: out of memory creating the PNG writer");
  }
  // libpng rejects some ICC profiles it considers broken (benign errors become warnings)
  png_set_benign_errors(png, 1);
  const std::size_t row_values = std::size_t(p.width) * p.channels;
  std::vector<std::uint8_t> buffer(row_values * p.height * (depth / 8));
  std::vector<png_bytep> rows(p.height);
  for (int r = 0; r < p.height; ++r) {
    rows[r] = buffer.data() + r * row_values * (depth / 8);
    encode_row(p.samples.data() + r * row_values, row_values, depth, rows[r]);
  }
  std::vector<std::uint8_t> out;
  const bool ok = write_png_rows(png, info, p, depth, rows.data(), &out);
  png_destroy_write_struct(&png, &info);
  if (!ok) throw Error(std::string("photo: PNG encoding failed: ") + err.message);
  return out;
}

}  // namespace surf2d::photo::detail
