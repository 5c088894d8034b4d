// JPEG through libjpeg(-turbo). Errors longjmp back to the frame that called
// the library; as in png_codec.cpp, those frames hold only plain locals.
#include <cstdio>  // jpeglib.h needs FILE
#include <jerror.h>
#include <jpeglib.h>

#include <csetjmp>
#include <cstdlib>
#include <cstring>

#include "photo/detail/codecs.h"

namespace surf2d::photo::detail {
namespace {

struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = {0};
  bool truncated = false;
  int warnings = 0;
  char first_warning[JMSG_LENGTH_MAX] = {0};
};

void jpeg_on_error(j_common_ptr c) {
  auto* e = reinterpret_cast<JpegError*>(c->err);
  (*c->err->format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}
void jpeg_on_message(j_common_ptr c, int level) {
  if (level >= 0) return;  // trace messages
  auto* e = reinterpret_cast<JpegError*>(c->err);
  if (c->err->msg_code == JWRN_JPEG_EOF) e->truncated = true;
  if (e->warnings++ == 0) (*c->err->format_message)(c, e->first_warning);
}

struct Decompress {
  jpeg_decompress_struct cinfo;
  JpegError err;
  bool created = false;
  ~Decompress() {
    if (created) jpeg_destroy_decompress(&cinfo);
  }
};

bool start(Decompress& d, const std::uint8_t* data, std::size_t size) {
  d.cinfo.err = jpeg_std_error(&d.err.mgr);
  d.err.mgr.error_exit = jpeg_on_error;
  d.err.mgr.emit_message = jpeg_on_message;
  if (setjmp(d.err.jump)) return false;
  jpeg_create_decompress(&d.cinfo);
  d.created = true;
  jpeg_mem_src(&d.cinfo, data, static_cast<unsigned long>(size));
  jpeg_save_markers(&d.cinfo, JPEG_APP0 + 2, 0xFFFF);  // ICC profile chunks
  jpeg_read_header(&d.cinfo, TRUE);
  return true;
}

bool decode_pixels(Decompress& d, std::uint8_t* buffer, std::size_t row_bytes, JOCTET** icc, unsigned* icc_len) {
  if (setjmp(d.err.jump)) return false;
  *icc = nullptr;
  *icc_len = 0;
  jpeg_read_icc_profile(&d.cinfo, icc, icc_len);
  jpeg_start_decompress(&d.cinfo);
  while (d.cinfo.output_scanline < d.cinfo.output_height) {
    JSAMPROW row = buffer + std::size_t(d.cinfo.output_scanline) * row_bytes;
    jpeg_read_scanlines(&d.cinfo, &row, 1);
  }
  jpeg_finish_decompress(&d.cinfo);
  return true;
}

[[noreturn]] void fail(const std::string& source, const Decompress& d) {
  throw ParseError(source, 0, std::string("corrupt or unreadable JPEG: ") + (d.err.message[0] ? d.err.message : "libjpeg error"));
}

int channels_of(const Decompress& d, const std::string& source) {
  switch (d.cinfo.jpeg_color_space) {
    case JCS_GRAYSCALE: return 1;
    case JCS_YCbCr:
    case JCS_RGB: return 3;
    case JCS_CMYK:
    case JCS_YCCK:
      throw ParseError(source, 0, "CMYK JPEG images are not supported; convert it to RGB first");
    default:
      throw ParseError(source, 0, "JPEG colour space " + std::to_string(int(d.cinfo.jpeg_color_space)) + " is not supported");
  }
}

/// What the header of a started decompression says.
PhotoInfo info_of(Decompress& d, const std::string& source) {
  PhotoInfo info;
  info.format = Format::Jpeg;
  info.width = static_cast<int>(d.cinfo.image_width);
  info.height = static_cast<int>(d.cinfo.image_height);
  info.channels = channels_of(d, source);
  info.bit_depth = 8;
  return info;
}

}  // namespace

PhotoInfo jpeg_probe(const std::uint8_t* data, std::size_t size, const std::string& source) {
  Decompress d;
  if (!start(d, data, size)) fail(source, d);
  return info_of(d, source);
}

Photo jpeg_decode(const std::uint8_t* data, std::size_t size, const std::string& source, const ReadOptions& options,
                  Warnings* warnings) {
  Decompress d;
  if (!start(d, data, size)) fail(source, d);
  const PhotoInfo info = info_of(d, source);
  check_limits(info, options, source);
  d.cinfo.out_color_space = info.channels == 1 ? JCS_GRAYSCALE : JCS_RGB;
  d.cinfo.dct_method = JDCT_ISLOW;
  Photo p = make_photo(info.width, info.height, info.channels, 8);
  p.format = Format::Jpeg;
  const std::size_t row_bytes = std::size_t(info.width) * info.channels;
  std::vector<std::uint8_t> buffer(row_bytes * info.height);
  JOCTET* icc = nullptr;
  unsigned icc_len = 0;
  const bool ok = decode_pixels(d, buffer.data(), row_bytes, &icc, &icc_len);
  if (icc) {
    p.meta.icc.assign(icc, icc + icc_len);
    std::free(icc);
  }
  if (!ok) fail(source, d);
  if (d.err.truncated)
    throw ParseError(source, 0, "truncated JPEG: the data ends before the last row (the missing rows would be grey)");
  if (d.err.warnings > 0 && warnings)
    warnings->push_back(source + ": the JPEG decoder reported " + std::to_string(d.err.warnings) +
                        " problem(s), the first: " + d.err.first_warning);
  for (std::size_t i = 0; i < p.samples.size(); ++i) p.samples[i] = buffer[i] / 255.0f;
  return p;
}

namespace {

struct Compress {
  jpeg_compress_struct cinfo;
  JpegError err;
  bool created = false;
  unsigned char* out = nullptr;
  unsigned long out_size = 0;
  ~Compress() {
    if (created) jpeg_destroy_compress(&cinfo);
    std::free(out);
  }
};

bool encode(Compress& c, const Photo& p, int quality, const std::uint8_t* rows, int colors) {
  c.cinfo.err = jpeg_std_error(&c.err.mgr);
  c.err.mgr.error_exit = jpeg_on_error;
  c.err.mgr.emit_message = jpeg_on_message;
  if (setjmp(c.err.jump)) return false;
  jpeg_create_compress(&c.cinfo);
  c.created = true;
  jpeg_mem_dest(&c.cinfo, &c.out, &c.out_size);
  c.cinfo.image_width = static_cast<JDIMENSION>(p.width);
  c.cinfo.image_height = static_cast<JDIMENSION>(p.height);
  c.cinfo.input_components = colors;
  c.cinfo.in_color_space = colors == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&c.cinfo);
  jpeg_set_quality(&c.cinfo, quality, TRUE);
  c.cinfo.optimize_coding = TRUE;
  c.cinfo.dct_method = JDCT_ISLOW;
  if (colors == 3 && quality >= 90)
    for (int k = 0; k < 3; ++k) c.cinfo.comp_info[k].h_samp_factor = c.cinfo.comp_info[k].v_samp_factor = 1;
  jpeg_start_compress(&c.cinfo, TRUE);
  if (!p.meta.icc.empty())
    jpeg_write_icc_profile(&c.cinfo, p.meta.icc.data(), static_cast<unsigned>(p.meta.icc.size()));
  const std::size_t row_bytes = std::size_t(p.width) * colors;
  while (c.cinfo.next_scanline < c.cinfo.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(rows + std::size_t(c.cinfo.next_scanline) * row_bytes);
    jpeg_write_scanlines(&c.cinfo, &row, 1);
  }
  jpeg_finish_compress(&c.cinfo);
  return true;
}

}  // namespace

std::vector<std::uint8_t> jpeg_encode(const Photo& p, int quality) {
  const int colors = p.color_channels();
  std::vector<std::uint8_t> rows(p.pixel_count() * colors);
  for (std::size_t i = 0; i < p.pixel_count(); ++i)
    for (int k = 0; k < colors; ++k)
      rows[i * colors + k] = static_cast<std::uint8_t>(to_code(p.samples[i * p.channels + k], 8));
  Compress c;
  if (!encode(c, p, quality, rows.data(), colors))
    throw Error(std::string("photo: JPEG encoding failed: ") + c.err.message);
  return std::vector<std::uint8_t>(c.out, c.out + c.out_size);
}

}  // namespace surf2d::photo::detail
