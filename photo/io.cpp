#include "photo/io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/atomic_file.h"
#include "photo/detail/codecs.h"

namespace surf2d::photo {

namespace detail {

namespace {
/// 3 significant digits, never in exponent form.
std::string num(double v) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(v >= 100 ? 0 : v >= 10 ? 1 : 2);
  os << v;
  return os.str();
}
}  // namespace

void check_limits(const PhotoInfo& info, const ReadOptions& options, const std::string& source) {
  if (info.width < 1 || info.height < 1)
    throw ParseError(source, 0,
                     "the image is " + std::to_string(info.width) + " x " + std::to_string(info.height) +
                         " pixels (empty); nothing to process");
  const double pixels = double(info.width) * double(info.height);
  if (options.max_pixels > 0 && pixels > options.max_pixels) {
    const double gib = pixels * std::max(options.bytes_per_pixel, 1.0) / (1024.0 * 1024.0 * 1024.0);
    throw InputError(source + ": " + std::to_string(info.width) + " x " + std::to_string(info.height) + " = " +
                     num(pixels / 1e6) + " megapixels, which would need about " + num(gib) +
                     " GiB of memory; the limit is " + num(options.max_pixels / 1e6) +
                     " megapixels (raise it with --max-megapixels, or downscale the image)");
  }
}

void encode_row(const float* src, std::size_t count, int bit_depth, void* dst) {
  if (bit_depth == 16) {
    auto* d = static_cast<std::uint16_t*>(dst);
    for (std::size_t i = 0; i < count; ++i) d[i] = to_code(src[i], 16);
  } else {
    auto* d = static_cast<std::uint8_t*>(dst);
    for (std::size_t i = 0; i < count; ++i) d[i] = static_cast<std::uint8_t>(to_code(src[i], 8));
  }
}

}  // namespace detail

namespace {

std::vector<std::uint8_t> read_all(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path.string() + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw IoError(path.string() + ": is a directory, expected an image");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot be opened for reading (" + std::strerror(errno) + ")");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(path.string() + ": read error");
  return bytes;
}

Format need_format(const std::uint8_t* data, std::size_t size, const std::string& source) {
  if (size == 0) throw ParseError(source, 0, "the file is empty (0 bytes); expected a PNG, JPEG or TIFF image");
  const auto f = format_from_signature(data, size);
  if (!f) throw ParseError(source, 0, "not a PNG, JPEG or TIFF image (unrecognised signature)");
  return *f;
}

}  // namespace

std::optional<Format> format_from_extension(const std::filesystem::path& path) {
  std::string e = path.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  if (e == ".png") return Format::Png;
  if (e == ".jpg" || e == ".jpeg" || e == ".jpe") return Format::Jpeg;
  if (e == ".tif" || e == ".tiff") return Format::Tiff;
  return std::nullopt;
}

std::optional<Format> format_from_signature(const std::uint8_t* d, std::size_t n) {
  static const std::uint8_t png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (n >= 8 && std::memcmp(d, png, 8) == 0) return Format::Png;
  if (n >= 3 && d[0] == 0xFF && d[1] == 0xD8 && d[2] == 0xFF) return Format::Jpeg;
  if (n >= 4 && ((d[0] == 'I' && d[1] == 'I' && (d[2] == 42 || d[2] == 43) && d[3] == 0) ||
                 (d[0] == 'M' && d[1] == 'M' && d[2] == 0 && (d[3] == 42 || d[3] == 43))))
    return Format::Tiff;
  return std::nullopt;
}

PhotoInfo probe_photo(const std::uint8_t* data, std::size_t size, const std::string& source) {
  PhotoInfo info;
  switch (need_format(data, size, source)) {
    case Format::Png: info = detail::png_probe(data, size, source); break;
    case Format::Jpeg: info = detail::jpeg_probe(data, size, source); break;
    case Format::Tiff: info = detail::tiff_probe(data, size, source); break;
  }
  Metadata meta;
  Warnings ignored;
  if (info.format != Format::Tiff) {
    detail::read_metadata(data, size, source, meta, &ignored);
    info.orientation = meta.orientation;
  }
  return info;
}

PhotoInfo probe_photo(const std::filesystem::path& path) {
  const auto bytes = read_all(path);
  return probe_photo(bytes.data(), bytes.size(), path.string());
}

Photo decode_photo(const std::uint8_t* data, std::size_t size, const std::string& source, const ReadOptions& options,
                   Warnings* warnings) {
  Photo p;
  switch (need_format(data, size, source)) {
    case Format::Png: p = detail::png_decode(data, size, source, options, warnings); break;
    case Format::Jpeg: p = detail::jpeg_decode(data, size, source, options, warnings); break;
    case Format::Tiff: p = detail::tiff_decode(data, size, source, options, warnings); break;
  }
  p.source = source;
  const int tiff_orientation = p.meta.orientation;
  detail::read_metadata(data, size, source, p.meta, warnings);
  if (p.format == Format::Tiff) p.meta.orientation = tiff_orientation;  // the TIFF tag itself
  return p;
}

Photo read_photo(const std::filesystem::path& path, const ReadOptions& options, Warnings* warnings) {
  const auto bytes = read_all(path);
  return decode_photo(bytes.data(), bytes.size(), path.string(), options, warnings);
}

std::vector<std::uint8_t> encode_photo(const Photo& photo, Format format, const WriteOptions& options,
                                       Warnings* warnings) {
  if (photo.width < 1 || photo.height < 1 || photo.channels < 1 || photo.channels > 4 ||
      photo.samples.size() != photo.pixel_count() * photo.channels)
    throw ArgumentError("photo: encode: malformed photo (" + std::to_string(photo.width) + " x " +
                        std::to_string(photo.height) + " x " + std::to_string(photo.channels) + ", " +
                        std::to_string(photo.samples.size()) + " samples)");
  int depth = options.bit_depth == 0 ? photo.bit_depth : options.bit_depth;
  if (depth != 8 && depth != 16) throw ArgumentError("photo: bit depth must be 8 or 16, got " + std::to_string(depth));
  if (options.jpeg_quality < 1 || options.jpeg_quality > 100)
    throw ArgumentError("photo: JPEG quality must be 1..100, got " + std::to_string(options.jpeg_quality));
  Photo stripped;
  const Photo* src = &photo;
  if (!options.keep_metadata) {
    stripped = photo;
    stripped.meta = Metadata{};
    stripped.meta.orientation = 1;
    src = &stripped;
  }
  std::vector<std::uint8_t> bytes;
  switch (format) {
    case Format::Png: bytes = detail::png_encode(*src, depth); break;
    case Format::Tiff: bytes = detail::tiff_encode(*src, depth); break;
    case Format::Jpeg:
      if (warnings && depth == 16)
        warnings->push_back("JPEG stores 8 bits per sample: the 16-bit samples are written with 8 bits (use .png or .tif to keep 16)");
      if (warnings && photo.has_alpha())
        warnings->push_back("JPEG has no alpha channel: the alpha channel is not written (use .png or .tif to keep it)");
      bytes = detail::jpeg_encode(*src, options.jpeg_quality);
      break;
  }
  if (options.keep_metadata && (src->meta.carried || src->meta.orientation != 1))
    bytes = detail::write_metadata(std::move(bytes), *src, warnings);
  return bytes;
}

void write_photo(const Photo& photo, const std::filesystem::path& path, const WriteOptions& options,
                 Warnings* warnings) {
  const auto format = format_from_extension(path);
  if (!format)
    throw ArgumentError(path.string() + ": unknown image extension '" + path.extension().string() +
                        "'; use .png, .jpg / .jpeg or .tif / .tiff");
  const auto bytes = encode_photo(photo, *format, options, warnings);
  write_bytes_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

void apply_orientation(Photo& p) {
  const int o = p.meta.orientation;
  if (o < 2 || o > 8) {
    p.meta.orientation = 1;
    return;
  }
  // EXIF orientation: where the stored row 0 / column 0 belong. Orientations
  // 5..8 swap width and height.
  const bool swap = o >= 5;
  const int W = p.width, H = p.height, C = p.channels;
  const int nw = swap ? H : W, nh = swap ? W : H;
  std::vector<float> out(p.samples.size());
  for (int y = 0; y < nh; ++y)
    for (int x = 0; x < nw; ++x) {
      int sx = 0, sy = 0;  // source pixel of upright (x, y)
      switch (o) {
        case 2: sx = W - 1 - x; sy = y; break;          // mirrored horizontally
        case 3: sx = W - 1 - x; sy = H - 1 - y; break;  // rotated 180
        case 4: sx = x; sy = H - 1 - y; break;          // mirrored vertically
        case 5: sx = y; sy = x; break;                  // transposed
        case 6: sx = y; sy = H - 1 - x; break;          // rotated 90 CW to view
        case 7: sx = W - 1 - y; sy = H - 1 - x; break;  // transversed
        case 8: sx = W - 1 - y; sy = x; break;          // rotated 90 CCW to view
      }
      const float* s = p.samples.data() + (std::size_t(sy) * W + sx) * C;
      std::copy(s, s + C, out.data() + (std::size_t(y) * nw + x) * C);
    }
  p.samples = std::move(out);
  p.width = nw;
  p.height = nh;
  p.meta.orientation = 1;
}

}  // namespace surf2d::photo
