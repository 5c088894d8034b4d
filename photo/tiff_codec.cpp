// TIFF through libtiff, in memory (TIFFClientOpenExt) with per-handle error
// handlers, so decoding several files at once on different threads is safe.
#include <tiffio.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <memory>

#include "photo/detail/codecs.h"

namespace surf2d::photo::detail {
namespace {

struct Memory {
  const std::uint8_t* data = nullptr;  // reading
  std::vector<std::uint8_t>* out = nullptr;  // writing
  std::size_t size = 0;
  toff_t pos = 0;
  char error[512] = {0};
};

tsize_t mem_read(thandle_t h, tdata_t buf, tsize_t n) {
  auto* m = static_cast<Memory*>(h);
  const std::size_t size = m->out ? m->out->size() : m->size;
  const std::uint8_t* data = m->out ? m->out->data() : m->data;
  if (m->pos >= size) return 0;
  const std::size_t k = std::min<std::size_t>(std::size_t(n), size - m->pos);
  std::memcpy(buf, data + m->pos, k);
  m->pos += k;
  return static_cast<tsize_t>(k);
}
tsize_t mem_write(thandle_t h, tdata_t buf, tsize_t n) {
  auto* m = static_cast<Memory*>(h);
  if (!m->out) return 0;
  if (m->pos + n > m->out->size()) m->out->resize(m->pos + n);
  std::memcpy(m->out->data() + m->pos, buf, n);
  m->pos += n;
  return n;
}
toff_t mem_seek(thandle_t h, toff_t off, int whence) {
  auto* m = static_cast<Memory*>(h);
  const std::size_t size = m->out ? m->out->size() : m->size;
  toff_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? m->pos : size;
  m->pos = base + off;
  return m->pos;
}
int mem_close(thandle_t) { return 0; }
toff_t mem_size(thandle_t h) {
  auto* m = static_cast<Memory*>(h);
  return m->out ? m->out->size() : m->size;
}
int mem_map(thandle_t, tdata_t*, toff_t*) { return 0; }
void mem_unmap(thandle_t, tdata_t, toff_t) {}

int on_error(TIFF*, void* user, const char* module, const char* fmt, va_list ap) {
  auto* m = static_cast<Memory*>(user);
  if (m->error[0] == 0) {
    char text[400];
    std::vsnprintf(text, sizeof text, fmt, ap);
    std::snprintf(m->error, sizeof m->error, "%s%s%s", module ? module : "", module ? ": " : "", text);
  }
  return 1;
}
int on_warning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

struct TiffCloser {
  void operator()(TIFF* t) const { TIFFClose(t); }
};
using TiffPtr = std::unique_ptr<TIFF, TiffCloser>;

TiffPtr open(Memory& m, const char* mode, const std::string& name) {
  TIFFOpenOptions* opts = TIFFOpenOptionsAlloc();
  TIFFOpenOptionsSetErrorHandlerExtR(opts, on_error, &m);
  TIFFOpenOptionsSetWarningHandlerExtR(opts, on_warning, &m);
  TIFF* t = TIFFClientOpenExt(name.c_str(), mode, &m, mem_read, mem_write, mem_seek, mem_close, mem_size, mem_map,
                              mem_unmap, opts);
  TIFFOpenOptionsFree(opts);
  return TiffPtr(t);
}

[[noreturn]] void fail(const std::string& source, const Memory& m, const std::string& what) {
  throw ParseError(source, 0, what + (m.error[0] ? std::string(": ") + m.error : std::string()));
}

struct Layout {
  std::uint32_t width = 0, height = 0;
  std::uint16_t spp = 1, bps = 8, photometric = PHOTOMETRIC_MINISBLACK, planar = PLANARCONFIG_CONTIG,
                format = SAMPLEFORMAT_UINT, orientation = ORIENTATION_TOPLEFT;
  int colors = 1;      // 1 grey or 3 RGB (palette expands to 3)
  int alpha = -1;       // sample index of the alpha channel, or -1
  bool associated = false;
  int extra_ignored = 0;
};

Layout layout(TIFF* t, const std::string& source) {
  Layout L;
  TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &L.width);
  TIFFGetField(t, TIFFTAG_IMAGELENGTH, &L.height);
  TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLESPERPIXEL, &L.spp);
  TIFFGetFieldDefaulted(t, TIFFTAG_BITSPERSAMPLE, &L.bps);
  TIFFGetFieldDefaulted(t, TIFFTAG_PLANARCONFIG, &L.planar);
  TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLEFORMAT, &L.format);
  TIFFGetFieldDefaulted(t, TIFFTAG_ORIENTATION, &L.orientation);
  if (!TIFFGetField(t, TIFFTAG_PHOTOMETRIC, &L.photometric))
    L.photometric = L.spp >= 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK;
  if (L.format != SAMPLEFORMAT_UINT)
    throw ParseError(source, 0, "TIFF with " + std::string(L.format == SAMPLEFORMAT_IEEEFP ? "floating-point" : "signed") +
                                    " samples is not supported; save it with 8- or 16-bit unsigned samples");
  if (L.bps != 1 && L.bps != 8 && L.bps != 16)
    throw ParseError(source, 0, "TIFF with " + std::to_string(L.bps) + " bits per sample is not supported (1, 8 or 16)");
  switch (L.photometric) {
    case PHOTOMETRIC_MINISBLACK:
    case PHOTOMETRIC_MINISWHITE: L.colors = 1; break;
    case PHOTOMETRIC_RGB: L.colors = 3; break;
    case PHOTOMETRIC_PALETTE: L.colors = 1; break;  // index, expanded below
    case PHOTOMETRIC_YCBCR: {
      std::uint16_t compression = 0;
      TIFFGetFieldDefaulted(t, TIFFTAG_COMPRESSION, &compression);
      if (compression != COMPRESSION_JPEG)
        throw ParseError(source, 0, "YCbCr TIFF without JPEG compression is not supported; save it as RGB");
      TIFFSetField(t, TIFFTAG_JPEGCOLORMODE, JPEGCOLORMODE_RGB);  // libtiff converts to RGB
      L.photometric = PHOTOMETRIC_RGB;
      L.colors = 3;
      break;
    }
    case PHOTOMETRIC_SEPARATED:
      throw ParseError(source, 0, "CMYK TIFF images are not supported; convert it to RGB first");
    default:
      throw ParseError(source, 0, "TIFF photometric interpretation " + std::to_string(L.photometric) +
                                      " is not supported (grey, RGB or palette)");
  }
  if (L.spp < L.colors)
    throw ParseError(source, 0, "TIFF has " + std::to_string(L.spp) + " samples per pixel, fewer than its colour model needs");
  if (L.bps == 1 && (L.spp != 1 || L.photometric == PHOTOMETRIC_PALETTE))
    throw ParseError(source, 0, "1-bit TIFF is supported for bilevel grey images only");
  std::uint16_t nextra = 0;
  std::uint16_t* extra = nullptr;
  TIFFGetFieldDefaulted(t, TIFFTAG_EXTRASAMPLES, &nextra, &extra);
  if (L.spp > L.colors) {
    // the first extra sample is alpha when marked so, or when it is the only one and unspecified
    const std::uint16_t kind = (extra && nextra > 0) ? extra[0] : EXTRASAMPLE_UNSPECIFIED;
    if (kind == EXTRASAMPLE_ASSOCALPHA || kind == EXTRASAMPLE_UNASSALPHA ||
        (kind == EXTRASAMPLE_UNSPECIFIED && L.spp == L.colors + 1)) {
      L.alpha = L.colors;
      L.associated = kind == EXTRASAMPLE_ASSOCALPHA;
    }
    L.extra_ignored = L.spp - L.colors - (L.alpha >= 0 ? 1 : 0);
  }
  return L;
}

int out_channels(const Layout& L) {
  const int colors = L.photometric == PHOTOMETRIC_PALETTE ? 3 : L.colors;
  return colors + (L.alpha >= 0 ? 1 : 0);
}

/// Reads every sample as a code value (uint16; 1-bit expanded to 0 / 255 at 8
/// bits) into `codes`, width * height * spp, interleaved.
void read_codes(TIFF* t, const Layout& L, Memory& m, const std::string& source, std::vector<std::uint16_t>& codes) {
  const std::size_t W = L.width, H = L.height, S = L.spp;
  codes.assign(W * H * S, 0);
  const bool separate = L.planar == PLANARCONFIG_SEPARATE && S > 1;
  const int planes = separate ? int(S) : 1;
  const int per = separate ? 1 : int(S);  // samples per pixel in one plane
  auto put = [&](const std::uint8_t* buf, std::size_t x0, std::size_t y0, std::size_t w, std::size_t h,
                 std::size_t stride_pixels, int plane) {
    for (std::size_t y = 0; y < h && y0 + y < H; ++y)
      for (std::size_t x = 0; x < w && x0 + x < W; ++x)
        for (int k = 0; k < per; ++k) {
          const std::size_t idx = (y * stride_pixels + x) * per + k;
          std::uint16_t v;
          if (L.bps == 16) {
            v = reinterpret_cast<const std::uint16_t*>(buf)[idx];
          } else if (L.bps == 8) {
            v = buf[idx];
          } else {  // 1 bit, rows padded to bytes
            const std::size_t bit = y * ((stride_pixels + 7) / 8) * 8 + x;
            v = (buf[bit / 8] >> (7 - bit % 8)) & 1 ? 255 : 0;
          }
          codes[((y0 + y) * W + (x0 + x)) * S + (separate ? plane : k)] = v;
        }
  };
  if (TIFFIsTiled(t)) {
    std::uint32_t tw = 0, th = 0;
    TIFFGetField(t, TIFFTAG_TILEWIDTH, &tw);
    TIFFGetField(t, TIFFTAG_TILELENGTH, &th);
    std::vector<std::uint8_t> buf(TIFFTileSize(t));
    for (int plane = 0; plane < planes; ++plane)
      for (std::uint32_t y = 0; y < L.height; y += th)
        for (std::uint32_t x = 0; x < L.width; x += tw) {
          if (TIFFReadTile(t, buf.data(), x, y, 0, static_cast<std::uint16_t>(plane)) < 0)
            fail(source, m, "corrupt TIFF tile at (" + std::to_string(x) + ", " + std::to_string(y) + ")");
          put(buf.data(), x, y, tw, th, tw, plane);
        }
  } else {
    std::vector<std::uint8_t> buf(TIFFScanlineSize(t));
    for (int plane = 0; plane < planes; ++plane)
      for (std::uint32_t y = 0; y < L.height; ++y) {
        if (TIFFReadScanline(t, buf.data(), y, static_cast<std::uint16_t>(plane)) < 0)
          fail(source, m, "corrupt or truncated TIFF at row " + std::to_string(y));
        put(buf.data(), 0, y, L.width, 1, L.width, plane);
      }
  }
}

/// What the layout of the first image says.
PhotoInfo info_of(const Layout& L) {
  PhotoInfo info;
  info.format = Format::Tiff;
  info.width = static_cast<int>(std::min<std::uint32_t>(L.width, 0x7fffffff));
  info.height = static_cast<int>(std::min<std::uint32_t>(L.height, 0x7fffffff));
  info.channels = out_channels(L);
  info.bit_depth = L.bps == 16 ? 16 : 8;
  info.orientation = L.orientation;
  return info;
}

/// The TIFF in memory, opened; `m` must outlive it.
TiffPtr open_memory(Memory& m, const std::uint8_t* data, std::size_t size, const std::string& source) {
  m.data = data;
  m.size = size;
  TiffPtr t = open(m, "rm", source);
  if (!t) fail(source, m, "corrupt or unreadable TIFF");
  return t;
}

}  // namespace

PhotoInfo tiff_probe(const std::uint8_t* data, std::size_t size, const std::string& source) {
  Memory m;
  TiffPtr t = open_memory(m, data, size, source);
  return info_of(layout(t.get(), source));
}

Photo tiff_decode(const std::uint8_t* data, std::size_t size, const std::string& source, const ReadOptions& options,
                  Warnings* warnings) {
  Memory m;
  TiffPtr t = open_memory(m, data, size, source);
  if (warnings && TIFFNumberOfDirectories(t.get()) > 1)
    warnings->push_back(source + ": the TIFF has " + std::to_string(TIFFNumberOfDirectories(t.get())) +
                        " images; only the first is read");
  const Layout L = layout(t.get(), source);
  const PhotoInfo info = info_of(L);
  check_limits(info, options, source);
  std::vector<std::uint16_t> codes;
  read_codes(t.get(), L, m, source, codes);
  Photo p = make_photo(info.width, info.height, info.channels, info.bit_depth);
  p.format = Format::Tiff;
  p.meta.orientation = L.orientation;
  p.meta.premultiplied_alpha = L.associated;
  std::uint32_t icc_len = 0;
  void* icc = nullptr;
  if (TIFFGetField(t.get(), TIFFTAG_ICCPROFILE, &icc_len, &icc) && icc && icc_len > 0)
    p.meta.icc.assign(static_cast<std::uint8_t*>(icc), static_cast<std::uint8_t*>(icc) + icc_len);
  const float scale = L.bps == 16 ? 1.0f / 65535.0f : 1.0f / 255.0f;
  std::uint16_t *red = nullptr, *green = nullptr, *blue = nullptr;
  if (L.photometric == PHOTOMETRIC_PALETTE && !TIFFGetField(t.get(), TIFFTAG_COLORMAP, &red, &green, &blue))
    fail(source, m, "palette TIFF without a colour map");
  const std::size_t n = p.pixel_count();
  const int C = p.channels;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint16_t* s = codes.data() + i * L.spp;
    float* d = p.samples.data() + i * C;
    if (L.photometric == PHOTOMETRIC_PALETTE) {
      const std::size_t k = std::min<std::size_t>(s[0], (std::size_t(1) << L.bps) - 1);
      d[0] = red[k] / 65535.0f;
      d[1] = green[k] / 65535.0f;
      d[2] = blue[k] / 65535.0f;
    } else {
      for (int c = 0; c < L.colors; ++c) d[c] = s[c] * scale;
      if (L.photometric == PHOTOMETRIC_MINISWHITE) d[0] = 1.0f - d[0];
    }
    if (L.alpha >= 0) {
      const float a = s[L.alpha] * scale;
      d[C - 1] = a;
      if (L.associated && a > 0)
        for (int c = 0; c < C - 1; ++c) d[c] = std::min(1.0f, d[c] / a);
    }
  }
  if (warnings && L.extra_ignored > 0)
    warnings->push_back(source + ": " + std::to_string(L.extra_ignored) +
                        " extra sample(s) per pixel besides colour and alpha are not carried to the output");
  return p;
}

std::vector<std::uint8_t> tiff_encode(const Photo& p, int depth) {
  std::vector<std::uint8_t> out;
  Memory m;
  m.out = &out;
  {
    TiffPtr t = open(m, "w", "memory");
    if (!t) throw Error(std::string("photo: TIFF encoding failed: ") + m.error);
    const int C = p.channels;
    const bool alpha = p.has_alpha();
    TIFFSetField(t.get(), TIFFTAG_IMAGEWIDTH, std::uint32_t(p.width));
    TIFFSetField(t.get(), TIFFTAG_IMAGELENGTH, std::uint32_t(p.height));
    TIFFSetField(t.get(), TIFFTAG_SAMPLESPERPIXEL, std::uint16_t(C));
    TIFFSetField(t.get(), TIFFTAG_BITSPERSAMPLE, std::uint16_t(depth));
    TIFFSetField(t.get(), TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT);
    TIFFSetField(t.get(), TIFFTAG_PHOTOMETRIC, C >= 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
    TIFFSetField(t.get(), TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(t.get(), TIFFTAG_ORIENTATION, std::uint16_t(p.meta.orientation >= 1 && p.meta.orientation <= 8 ? p.meta.orientation : 1));
    TIFFSetField(t.get(), TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE);
    TIFFSetField(t.get(), TIFFTAG_PREDICTOR, PREDICTOR_HORIZONTAL);
    TIFFSetField(t.get(), TIFFTAG_ZIPQUALITY, 3);  // as PNG: fast, files ~10 % larger than level 6
    if (alpha) {
      std::uint16_t kind = p.meta.premultiplied_alpha ? EXTRASAMPLE_ASSOCALPHA : EXTRASAMPLE_UNASSALPHA;
      TIFFSetField(t.get(), TIFFTAG_EXTRASAMPLES, 1, &kind);
    }
    if (!p.meta.icc.empty())
      TIFFSetField(t.get(), TIFFTAG_ICCPROFILE, std::uint32_t(p.meta.icc.size()), p.meta.icc.data());
    TIFFSetField(t.get(), TIFFTAG_ROWSPERSTRIP, TIFFDefaultStripSize(t.get(), 0));
    const std::size_t row_values = std::size_t(p.width) * C;
    std::vector<float> row(row_values);
    std::vector<std::uint8_t> buf(row_values * (depth / 8));
    for (int y = 0; y < p.height; ++y) {
      const float* s = p.samples.data() + y * row_values;
      std::copy(s, s + row_values, row.begin());
      if (alpha && p.meta.premultiplied_alpha)
        for (int x = 0; x < p.width; ++x)
          for (int c = 0; c < C - 1; ++c) row[x * C + c] *= row[x * C + C - 1];
      encode_row(row.data(), row_values, depth, buf.data());
      if (TIFFWriteScanline(t.get(), buf.data(), std::uint32_t(y), 0) < 0)
        throw Error(std::string("photo: TIFF encoding failed at row ") + std::to_string(y) + ": " + m.error);
    }
    if (!TIFFWriteDirectory(t.get())) throw Error(std::string("photo: TIFF encoding failed: ") + m.error);
  }
  return out;
}

}  // namespace surf2d::photo::detail
