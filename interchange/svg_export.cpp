#include "interchange/svg_export.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace surf2d {
namespace {

void num(std::string& out, double v) {
  if (v == 0) v = 0;  // no "-0"
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void pt(std::string& out, Vec2 p) {
  num(out, p.x);
  out += ',';
  num(out, p.y);
}

void hex_color(std::string& out, const float* rgb) {
  static const char* digits = "0123456789abcdef";
  out += '#';
  for (int k = 0; k < 3; ++k) {
    const int v = static_cast<int>(std::lround(std::clamp(static_cast<double>(rgb[k]), 0.0, 1.0) * 255));
    out += digits[v >> 4];
    out += digits[v & 15];
  }
}

void base64(std::string& out, const std::vector<unsigned char>& b) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  size_t i = 0;
  for (; i + 2 < b.size(); i += 3) {
    const unsigned v = (b[i] << 16) | (b[i + 1] << 8) | b[i + 2];
    out += t[v >> 18];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += t[v & 63];
  }
  if (i + 1 == b.size()) {
    const unsigned v = b[i] << 16;
    out += t[v >> 18];
    out += t[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == b.size()) {
    const unsigned v = (b[i] << 16) | (b[i + 1] << 8);
    out += t[v >> 18];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += '=';
  }
}

/// One <meshgradient> of `cols` x `rows` patches: patch(i, j) gives the
/// index of the patch in column i, row j of `set`. Then a rectangle around
/// its points filled with it, appended to `shapes`.
template <class PatchAt>
void write_mesh(std::string& defs, std::string& shapes, const TensorPatches& set, const std::string& id, int cols,
                int rows, PatchAt patch, double margin) {
  const Vec2 origin = set.point(patch(0, 0), 0, 0);
  defs += "<meshgradient id=\"";
  defs += id;
  defs += "\" gradientUnits=\"userSpaceOnUse\" x=\"";
  num(defs, origin.x);
  defs += "\" y=\"";
  num(defs, origin.y);
  defs += "\">\n";
  Box2 box;
  for (int j = 0; j < rows; ++j) {
    defs += "<meshrow>\n";
    for (int i = 0; i < cols; ++i) {
      const long long p = patch(i, j);
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) box.add(set.point(p, r, c));
      // Interior points relative to the corners (Inkscape's tensor: T_k next to corner k).
      static constexpr int cr[4] = {0, 0, 3, 3}, cc[4] = {0, 3, 3, 0}, tr[4] = {1, 1, 2, 2}, tc[4] = {1, 2, 2, 1};
      defs += "<meshpatch tensor=\"";
      for (int k = 0; k < 4; ++k) {
        if (k) defs += ' ';
        pt(defs, set.point(p, tr[k], tc[k]) - set.point(p, cr[k], cc[k]));
      }
      defs += "\">\n";
      // Side s: its three points after the start (absolute C), from corner s to s + 1.
      static constexpr int side[4][3][2] = {{{0, 1}, {0, 2}, {0, 3}},
                                            {{1, 3}, {2, 3}, {3, 3}},
                                            {{3, 2}, {3, 1}, {3, 0}},
                                            {{2, 0}, {1, 0}, {0, 0}}};
      for (int s = 0; s < 4; ++s) {
        if ((s == 0 && j > 0) || (s == 3 && i > 0)) continue;  // shared with the patch above / to the left
        defs += "<stop path=\"C ";
        for (int k = 0; k < 3; ++k) {
          if (k) defs += ' ';
          pt(defs, set.point(p, side[s][k][0], side[s][k][1]));
        }
        defs += '"';
        // Corner s's colour, unless a neighbour already gave it (Inkscape's rule).
        const bool owned = !((s == 0 && j == 0 && i > 0) || (s == 1 && j > 0));
        if (owned) {
          defs += " style=\"stop-color:";
          hex_color(defs, set.rgb.data() + 12 * p + 3 * s);
          defs += ";stop-opacity:1\"";
        }
        defs += "/>\n";
      }
      defs += "</meshpatch>\n";
    }
    defs += "</meshrow>\n";
  }
  defs += "</meshgradient>\n";
  shapes += "<rect x=\"";
  num(shapes, box.x0 - margin);
  shapes += "\" y=\"";
  num(shapes, box.y0 - margin);
  shapes += "\" width=\"";
  num(shapes, box.x1 - box.x0 + 2 * margin);
  shapes += "\" height=\"";
  num(shapes, box.y1 - box.y0 + 2 * margin);
  shapes += "\" style=\"fill:url(#";
  shapes += id;
  shapes += ")\"/>\n";
}

}  // namespace

std::string format_svg(const VectorSurface& s, const VectorPage& page, const SvgExportOptions& o) {
  const View& v = page.view;
  const double width_px = page.width_pt / kPointsPerUnit, height_px = page.height_pt / kPointsPerUnit;
  const double units_per_px = (v.x1 - v.x0) / width_px;
  std::string out;
  out.reserve(static_cast<size_t>(s.patches.size()) * 420 + o.raster_png.size() * 4 / 3 + 4096);
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<!-- surf2d: the limit surface of a gradient mesh as SVG 2 mesh gradients (tensor-product patches); ";
  out += s.report.summary();
  out += " -->\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" version=\"1.1\" width=\"";
  num(out, width_px);
  out += "\" height=\"";
  num(out, height_px);
  out += "\" viewBox=\"";
  num(out, v.x0);
  out += ' ';
  num(out, v.y0);
  out += ' ';
  num(out, v.x1 - v.x0);
  out += ' ';
  num(out, v.y1 - v.y0);
  out += "\">\n<defs>\n";
  std::string shapes;
  const bool clip = o.clip_to_outline && !s.outline.empty();
  if (clip) {
    out += "<clipPath id=\"surf2d-outline\" clipPathUnits=\"userSpaceOnUse\">\n<path clip-rule=\"nonzero\" d=\"";
    for (const auto& loop : s.outline) {
      if (loop.empty()) continue;
      out += 'M';
      pt(out, loop[0]);
      for (size_t k = 1; k + 2 < loop.size(); k += 3) {
        out += 'C';
        pt(out, loop[k]);
        out += ' ';
        pt(out, loop[k + 1]);
        out += ' ';
        pt(out, loop[k + 2]);
      }
      out += 'Z';
    }
    out += "\"/>\n</clipPath>\n";
  }
  const double margin = units_per_px;  // a pixel around each mesh's patches
  const TensorPatches skirts = clip && o.skirt_px > 0 ? skirt_patches(s, o.skirt_px * units_per_px) : TensorPatches{};
  auto name = [](char prefix, long long n) {
    std::string id(1, prefix);
    id += std::to_string(n);
    return id;
  };
  for (long long p = 0; p < skirts.size(); ++p)
    write_mesh(out, shapes, skirts, name('s', p), 1, 1, [p](int, int) { return p; }, margin);
  for (size_t f = 0; f < s.faces.size(); ++f) {
    const FacePatchLayout& L = s.faces[f];
    write_mesh(out, shapes, s.patches, name('f', static_cast<long long>(f)), L.a, L.b, [&L](int i, int j) { return L.index(i, j); },
               margin);
  }
  out += "</defs>\n";
  if (!o.raster_png.empty()) {
    out += "<image x=\"";
    num(out, v.x0);
    out += "\" y=\"";
    num(out, v.y0);
    out += "\" width=\"";
    num(out, v.x1 - v.x0);
    out += "\" height=\"";
    num(out, v.y1 - v.y0);
    out += "\" preserveAspectRatio=\"none\" xlink:href=\"data:image/png;base64,";
    base64(out, o.raster_png);
    out += "\"/>\n";
  }
  out += clip ? "<g clip-path=\"url(#surf2d-outline)\">\n" : "<g>\n";
  out += shapes;
  out += "</g>\n</svg>\n";
  return out;
}

void write_svg(const VectorSurface& s, const VectorPage& page, const std::filesystem::path& path,
               const SvgExportOptions& o) {
  write_bytes_atomic(path, format_svg(s, page, o));
}

}  // namespace surf2d
