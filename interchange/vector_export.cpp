#include "interchange/vector_export.h"

#include <libdeflate.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <vector>

#include "core/progress.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "interchange/patch_stream.h"

namespace surf2d {
namespace {

std::string deflate_bytes(const std::string& in, int level) {
  // libdeflate: whole-buffer zlib-format compression, several times faster
  // than zlib at the same ratio (patch data is nearly incompressible, so
  // speed is what matters).
  struct Compressor {
    libdeflate_compressor* c;
    explicit Compressor(int level) : c(libdeflate_alloc_compressor(level)) {}
    ~Compressor() { libdeflate_free_compressor(c); }
  };
  thread_local std::unique_ptr<Compressor> cache[13];
  if (!cache[level]) cache[level] = std::make_unique<Compressor>(level);
  libdeflate_compressor* c = cache[level]->c;
  if (!c) throw IoError("vector export: could not allocate a compressor (out of memory)");
  std::string out(libdeflate_zlib_compress_bound(c, in.size()), '\0');
  const size_t n = libdeflate_zlib_compress(c, in.data(), in.size(), out.data(), out.size());
  if (n == 0) throw IoError("vector export: compression failed");
  out.resize(n);
  return out;
}

std::string ascii85(const std::string& in) {
  std::string out;
  out.reserve(in.size() * 5 / 4 + in.size() / 60 + 16);
  int column = 0;
  auto emit = [&](char c) {
    if (column == 0 && c == '%') {  // never start a line with '%' (DSC comments)
      out.push_back(' ');
      ++column;
    }
    out.push_back(c);
    if (++column >= 78) {
      out.push_back('\n');
      column = 0;
    }
  };
  const size_t n = in.size();
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    std::uint32_t v = (static_cast<std::uint32_t>(static_cast<unsigned char>(in[i])) << 24) |
                      (static_cast<std::uint32_t>(static_cast<unsigned char>(in[i + 1])) << 16) |
                      (static_cast<std::uint32_t>(static_cast<unsigned char>(in[i + 2])) << 8) |
                      static_cast<std::uint32_t>(static_cast<unsigned char>(in[i + 3]));
    if (v == 0) {
      emit('z');
      continue;
    }
    char d[5];
    for (int k = 4; k >= 0; --k) {
      d[k] = static_cast<char>('!' + v % 85);
      v /= 85;
    }
    for (char c : d) emit(c);
  }
  if (i < n) {
    const size_t rem = n - i;
    std::uint32_t v = 0;
    for (size_t k = 0; k < 4; ++k) v = (v << 8) | (k < rem ? static_cast<unsigned char>(in[i + k]) : 0u);
    char d[5];
    for (int k = 4; k >= 0; --k) {
      d[k] = static_cast<char>('!' + v % 85);
      v /= 85;
    }
    for (size_t k = 0; k < rem + 1; ++k) emit(d[k]);
  }
  out += "~>";
  return out;
}

struct Encoded {
  std::vector<std::string> data;  // per chunk, compressed (or raw when level 0)
  std::vector<std::array<double, 4>> decode;
  CoordinateGrid grid;
  int coord_bits = 16;
};

Encoded encode_chunks(const VectorSurface& s, const VectorPage& page, const PdfOptions& o) {
  if (o.compression < 0 || o.compression > 9) throw ArgumentError("vector export: compression must be 0..9");
  if (!(o.grid_px > 0) || !(o.grid_px <= 1)) throw ArgumentError("vector export: grid_px must be in (0, 1]");
  Encoded e;
  // Skirts (painted first, under the surface) sized in page pixels.
  const double units_per_px = (page.view.x1 - page.view.x0) / (page.width_pt / kPointsPerUnit);
  const TensorPatches skirts = o.clip_to_outline ? skirt_patches(s, o.skirt_px * units_per_px) : TensorPatches{};
  Box2 box = s.bounds;
  for (size_t i = 0; i + 1 < skirts.xy.size(); i += 2) box.add({skirts.xy[i], skirts.xy[i + 1]});
  // The grid: precision_bits across the drawing. With 16-bit codes every
  // patch must span fewer than 2^16 steps: when a patch is larger, the grid
  // is coarsened by up to 8 x, and beyond that the codes get 24 bits.
  int bits = o.coord_bits;
  const double extent = std::max({box.x1 - box.x0, box.y1 - box.y0, 1e-300});
  const int precision =
      std::clamp(static_cast<int>(std::ceil(std::log2(extent / (o.grid_px * units_per_px)))), 8, 30);
  e.grid = make_grid(box, precision);
  double span = 0;
  for (const TensorPatches* set : {&skirts, &s.underlay, &s.patches})
    for (long long p = 0; p < set->size(); ++p) {
      const double* q = set->xy.data() + 32 * p;
      double x0 = q[0], x1 = q[0], y0 = q[1], y1 = q[1];
      for (int k = 1; k < 16; ++k) {
        x0 = q[2 * k] < x0 ? q[2 * k] : x0;
        x1 = q[2 * k] > x1 ? q[2 * k] : x1;
        y0 = q[2 * k + 1] < y0 ? q[2 * k + 1] : y0;
        y1 = q[2 * k + 1] > y1 ? q[2 * k + 1] : y1;
      }
      span = std::max(span, std::max(x1 - x0, y1 - y0));
    }
  // With 16-bit codes every patch must span fewer than 2^16 steps: when a
  // patch is larger, the grid is coarsened by up to 8 x, and beyond that the
  // codes get 24 bits.
  const double fine_step = e.grid.step;
  auto limit = [&] { return std::ldexp(1.0, bits) - 2; };
  while (span / e.grid.step > limit()) {
    if (e.grid.step >= 8 * fine_step && bits < 32) {
      bits = bits == 16 ? 24 : 32;
      e.grid = make_grid(box, precision);
    } else {
      e.grid.step *= 2;
      e.grid.x0 = std::floor(box.x0 / e.grid.step) * e.grid.step;
      e.grid.y0 = std::floor(box.y0 / e.grid.step) * e.grid.step;
    }
    if (bits == 32 && span / e.grid.step > limit()) break;
  }
  struct Job {
    const TensorPatches* set;
    PatchChunk chunk;
  };
  std::vector<Job> jobs;
  auto plan = [&] {
    jobs.clear();
    for (const TensorPatches* set : {&skirts, &s.underlay, &s.patches})
      for (const PatchChunk& c : make_chunks(*set, e.grid, bits, o.color_bits, o.patches_per_shading))
        jobs.push_back({set, c});
  };
  plan();
  // Small windows of a coarse mesh would make many tiny shadings: then one
  // wide window with 24-bit codes is smaller.
  const long long total = skirts.size() + s.underlay.size() + s.patches.size();
  if (bits == 16 && static_cast<long long>(jobs.size()) * 256 > total) {
    bits = 24;
    e.grid = make_grid(box, precision);
    plan();
  }
  e.coord_bits = bits;
  e.data.resize(jobs.size());
  e.decode.resize(jobs.size());
  ProgressStage progress("encoding " + std::to_string(total) + " patches", static_cast<long long>(jobs.size()));
  auto one = [&](size_t i) {
    progress.add(1);
    std::string raw = encode_patch_stream(*jobs[i].set, e.grid, jobs[i].chunk, o.share_edges);
    e.decode[i] = jobs[i].chunk.decode(e.grid);
    e.data[i] = o.compression > 0 ? deflate_bytes(raw, o.compression) : std::move(raw);
  };
  for_each_index(o.threads, jobs.size(), size_t{1}, one, Chunks::Grain);
  return e;
}

/// The page transform (mesh -> PDF user space, y up) as six numbers.
std::string page_matrix(const VectorPage& page) {
  const View& v = page.view;
  const double kx = page.width_pt / (v.x1 - v.x0), ky = page.height_pt / (v.y1 - v.y0);
  return pdf_number(kx, 9) + " 0 0 " + pdf_number(-ky, 9) + " " + pdf_number(-v.x0 * kx, 6) + " " +
         pdf_number(page.height_pt + v.y0 * ky, 6);
}

/// The outline as a path; `pdf` selects PDF operators (m c h) or PostScript ones.
std::string outline_path(const VectorSurface& s, const CoordinateGrid& g, bool pdf) {
  std::string out;
  const int dec = grid_decimals(g);
  auto X = [&](double x) { return pdf_number(g.at_x(g.code_x(x)), dec); };
  auto Y = [&](double y) { return pdf_number(g.at_y(g.code_y(y)), dec); };
  for (const auto& loop : s.outline) {
    if (loop.size() < 4) continue;
    out += X(loop[0].x) + " " + Y(loop[0].y) + (pdf ? " m\n" : " moveto\n");
    for (size_t k = 1; k + 2 < loop.size(); k += 3) {
      out += X(loop[k].x) + " " + Y(loop[k].y) + " " + X(loop[k + 1].x) + " " + Y(loop[k + 1].y) + " " +
             X(loop[k + 2].x) + " " + Y(loop[k + 2].y) + (pdf ? " c\n" : " curveto\n");
    }
    out += pdf ? "h\n" : "closepath\n";
  }
  return out;
}

std::string shading_keys(const std::array<double, 4>& d, const CoordinateGrid& g, int coord_bits, const PdfOptions& o) {
  // The Decode bounds are grid points (a power-of-two step from the grid
  // origin); printed with enough decimals to be exact.
  const int dec = grid_decimals(g);
  return "/ShadingType 7 /ColorSpace /DeviceRGB /BitsPerCoordinate " + std::to_string(coord_bits) +
         " /BitsPerComponent " + std::to_string(o.color_bits) + " /BitsPerFlag 8 /Decode [" + pdf_number(d[0], dec) +
         " " + pdf_number(d[1], dec) + " " + pdf_number(d[2], dec) + " " + pdf_number(d[3], dec) +
         " 0 1 0 1 0 1] /AntiAlias true";
}

void check_page(const VectorPage& page) {
  validate_view(page.view);
  if (!(page.width_pt > 0) || !(page.height_pt > 0) || page.width_pt > 14400 || page.height_pt > 14400)
    throw ArgumentError("vector export: page size " + pdf_number(page.width_pt, 2) + " x " +
                        pdf_number(page.height_pt, 2) + " pt is outside 0..14400 pt (PDF's limit); use a smaller -W/-H");
}

}  // namespace

VectorPage make_page(const View& view, std::optional<int> width_px, std::optional<int> height_px) {
  validate_view(view);
  const double w = view.x1 - view.x0, h = view.y1 - view.y0;
  double wpx, hpx;
  if (width_px || height_px) {
    const ImageSize size = resolve_size(view, width_px, height_px);
    wpx = size.width;
    hpx = size.height;
  } else if (std::max(w, h) >= 16 && std::max(w, h) <= 16384) {
    wpx = w;
    hpx = h;
  } else {
    wpx = 800;
    hpx = 800 * h / w;
  }
  return {view, wpx * kPointsPerUnit, hpx * kPointsPerUnit};
}

std::string format_pdf(const VectorSurface& s, const VectorPage& page, const PdfOptions& o) {
  check_page(page);
  const Encoded enc = encode_chunks(s, page, o);
  // The outline: a soft mask (a luminosity group with the outline filled
  // white), which viewers draw anti-aliased even where they do not
  // anti-alias shadings or clip paths (poppler, Ghostscript); or a clip.
  const bool mask = o.clip_to_outline && o.soft_mask && !s.outline.empty();
  const std::string path = s.outline.empty() ? "" : outline_path(s, enc.grid, true);
  std::string content = "q\n";
  if (mask) content += "/GS0 gs\n";
  content += page_matrix(page) + " cm\n";
  if (o.clip_to_outline && !mask && !s.outline.empty()) content += path + "W n\n";
  for (size_t i = 0; i < enc.data.size(); ++i) content += "/Sh" + std::to_string(i) + " sh\n";
  content += "Q\n";
  const std::string mask_content = "q\n" + page_matrix(page) + " cm\n1 g\n" + path + "f\nQ\n";
  const std::string filter = o.compression > 0 ? " /Filter /FlateDecode" : "";
  const std::string content_data = o.compression > 0 ? deflate_bytes(content, o.compression) : content;

  std::string pdf;
  {  // (one allocation: the shading streams are most of the file)
    size_t bytes = content_data.size() + mask_content.size() + 4096;
    for (const std::string& d : enc.data) bytes += d.size() + 256;
    pdf.reserve(bytes);
  }
  pdf += "%PDF-1.5\n%\xE2\xE3\xCF\xD3\n";
  std::vector<size_t> offsets;
  auto begin_obj = [&]() {
    offsets.push_back(pdf.size());
    pdf += std::to_string(offsets.size()) + " 0 obj\n";
  };
  const int first_shading = mask ? 7 : 6;
  begin_obj();  // 1
  pdf += "<< /Type /Catalog /Pages 2 0 R >>\nendobj\n";
  begin_obj();  // 2
  pdf += "<< /Type /Pages /Kids [3 0 R] /Count 1 >>\nendobj\n";
  begin_obj();  // 3
  pdf += "<< /Type /Page /Parent 2 0 R /MediaBox [0 0 " + pdf_number(page.width_pt, 4) + " " +
         pdf_number(page.height_pt, 4) + "] /Resources << /Shading <<";
  for (size_t i = 0; i < enc.data.size(); ++i)
    pdf += " /Sh" + std::to_string(i) + " " + std::to_string(first_shading + i) + " 0 R";
  pdf += " >>";
  if (mask) pdf += " /ExtGState << /GS0 << /Type /ExtGState /SMask << /Type /Mask /S /Luminosity /G 6 0 R >> >> >>";
  pdf += " >> /Contents 4 0 R >>\nendobj\n";
  begin_obj();  // 4
  pdf += "<< /Length " + std::to_string(content_data.size()) + filter + " >>\nstream\n" + content_data +
         "\nendstream\nendobj\n";
  begin_obj();  // 5
  pdf += "<< /Producer (surf2d) /Title (gradient mesh, " + std::to_string(s.patches.size()) +
         " tensor-product patches) >>\nendobj\n";
  if (mask) {
    begin_obj();  // 6: the soft mask's group
    const std::string data = o.compression > 0 ? deflate_bytes(mask_content, o.compression) : mask_content;
    pdf += "<< /Type /XObject /Subtype /Form /BBox [0 0 " + pdf_number(page.width_pt, 4) + " " +
           pdf_number(page.height_pt, 4) + "] /Group << /Type /Group /S /Transparency /CS /DeviceGray >> /Length " +
           std::to_string(data.size()) + filter + " >>\nstream\n" + data + "\nendstream\nendobj\n";
  }
  for (size_t i = 0; i < enc.data.size(); ++i) {
    begin_obj();
    pdf += "<< " + shading_keys(enc.decode[i], enc.grid, enc.coord_bits, o) + " /Length " + std::to_string(enc.data[i].size()) + filter +
           " >>\nstream\n";
    pdf += enc.data[i];
    pdf += "\nendstream\nendobj\n";
  }
  const size_t xref = pdf.size();
  pdf += "xref\n0 " + std::to_string(offsets.size() + 1) + "\n0000000000 65535 f \n";
  char line[32];
  for (size_t off : offsets) {
    std::snprintf(line, sizeof line, "%010zu 00000 n \n", off);
    pdf += line;
  }
  pdf += "trailer\n<< /Size " + std::to_string(offsets.size() + 1) + " /Root 1 0 R /Info 5 0 R >>\nstartxref\n" +
         std::to_string(xref) + "\n%%EOF\n";
  return pdf;
}

void write_pdf(const VectorSurface& s, const VectorPage& page, const std::filesystem::path& path,
               const PdfOptions& o) {
  write_bytes_atomic(path, format_pdf(s, page, o));
}

std::string format_ps(const VectorSurface& s, const VectorPage& page, bool eps, const PdfOptions& o) {
  check_page(page);
  PdfOptions po = o;
  if (po.compression == 0) po.compression = 1;  // the data is always Flate + ASCII85
  const Encoded enc = encode_chunks(s, page, po);
  const std::string W = pdf_number(page.width_pt, 4), H = pdf_number(page.height_pt, 4);
  std::string ps = eps ? "%!PS-Adobe-3.0 EPSF-3.0\n" : "%!PS-Adobe-3.0\n";
  ps += "%%Creator: surf2d\n%%Title: gradient mesh, " + std::to_string(s.patches.size()) +
        " tensor-product patches\n";
  ps += "%%BoundingBox: 0 0 " + std::to_string(static_cast<long long>(std::ceil(page.width_pt))) + " " +
        std::to_string(static_cast<long long>(std::ceil(page.height_pt))) + "\n";
  ps += "%%HiResBoundingBox: 0 0 " + W + " " + H + "\n%%LanguageLevel: 3\n";
  if (!eps) ps += "%%Pages: 1\n";
  ps += "%%DocumentData: Clean7Bit\n%%EndComments\n%%BeginProlog\n%%EndProlog\n";
  if (!eps) ps += "%%BeginSetup\n<< /PageSize [" + W + " " + H + "] >> setpagedevice\n%%EndSetup\n%%Page: 1 1\n";
  ps += "save\n[" + page_matrix(page) + "] concat\n";
  if (o.clip_to_outline && !s.outline.empty())
    ps += "newpath\n" + outline_path(s, enc.grid, false) + "clip newpath\n";
  for (size_t i = 0; i < enc.data.size(); ++i) {
    ps += "/surf2dPatches currentfile /ASCII85Decode filter /FlateDecode filter /ReusableStreamDecode filter\n";
    ps += ascii85(enc.data[i]);
    ps += "\ndef\n<< " + shading_keys(enc.decode[i], enc.grid, enc.coord_bits, po) + " /DataSource surf2dPatches >> shfill\n";
  }
  ps += "restore\nshowpage\n%%Trailer\n%%EOF\n";
  return ps;
}

void write_ps(const VectorSurface& s, const VectorPage& page, const std::filesystem::path& path, bool eps,
              const PdfOptions& o) {
  write_bytes_atomic(path, format_ps(s, page, eps, o));
}

}  // namespace surf2d
