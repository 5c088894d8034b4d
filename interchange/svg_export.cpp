#include "interchange/svg_export.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <deque>
#include <optional>
#include <utility>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace surf2d {
namespace {

/// Shortest form that reads back to the same double (decimals < 0), or
/// `decimals` decimals without trailing zeros. Either way a function of the
/// double alone: equal points give equal text.
void num(std::string& out, double v, int decimals = -1) {
  if (v == 0) v = 0;  // no "-0"
  char buf[400];
  const auto r = decimals < 0 ? std::to_chars(buf, buf + sizeof buf, v)
                              : std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  char* end = r.ptr;
  if (decimals > 0) {
    while (end[-1] == '0') --end;
    if (end[-1] == '.') --end;
  }
  if (end - buf == 2 && buf[0] == '-' && buf[1] == '0') {  // "-0.0001" rounded
    out += '0';
    return;
  }
  out.append(buf, end);
}

// The view's x0, y0, width and height, each after its prefix.
void view_numbers(std::string& out, const View& v, const std::array<const char*, 4>& prefix) {
  const double n[4] = {v.x0, v.y0, v.x1 - v.x0, v.y1 - v.y0};
  for (int k = 0; k < 4; ++k) {
    out += prefix[k];
    num(out, n[k]);
  }
}

void pt(std::string& out, Vec2 p, int decimals) {
  num(out, p.x, decimals);
  out += ',';
  num(out, p.y, decimals);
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

/// Point (R, C) of a patch turned by `turn` quarter turns (R down from the
/// cell's corner 0 towards its corner 3, C along its top side).
Vec2 turned_point(const TensorPatches& set, long long p, int turn, int R, int C) {
  switch (turn) {
    case 1: return set.point(p, C, 3 - R);
    case 2: return set.point(p, 3 - R, 3 - C);
    case 3: return set.point(p, 3 - C, R);
    default: return set.point(p, R, C);
  }
}

/// One <meshgradient> of `cols` x `rows` patches: patch(i, j) gives the
/// patch in column i, row j of `set` and its turn. Then a rectangle around
/// its points filled with it, appended to `shapes`.
template <class PatchAt>
void write_mesh(std::string& defs, std::string& shapes, const TensorPatches& set, const std::string& id, int cols,
                int rows, PatchAt patch, double margin, int dec) {
  const auto [p00, t00] = patch(0, 0);
  const Vec2 origin = turned_point(set, p00, t00, 0, 0);
  defs += "<meshgradient id=\"";
  defs += id;
  defs += "\" gradientUnits=\"userSpaceOnUse\" x=\"";
  num(defs, origin.x, dec);
  defs += "\" y=\"";
  num(defs, origin.y, dec);
  defs += "\">\n";
  Box2 box;
  for (int j = 0; j < rows; ++j) {
    defs += "<meshrow>\n";
    for (int i = 0; i < cols; ++i) {
      const auto [p, turn] = patch(i, j);
      auto at = [&, p = p, turn = turn](int R, int C) { return turned_point(set, p, turn, R, C); };
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) box.add(at(r, c));
      // Interior points relative to the corners (Inkscape's tensor: T_k next to corner k).
      static constexpr int cr[4] = {0, 0, 3, 3}, cc[4] = {0, 3, 3, 0}, tr[4] = {1, 1, 2, 2}, tc[4] = {1, 2, 2, 1};
      defs += "<meshpatch tensor=\"";
      for (int k = 0; k < 4; ++k) {
        if (k) defs += ' ';
        pt(defs, at(tr[k], tc[k]) - at(cr[k], cc[k]), dec);
      }
      defs += "\">\n";
      // Side s: its three points after the start (absolute C), from corner s to s + 1.
      static constexpr int side[4][3][2] = {{{0, 1}, {0, 2}, {0, 3}},
                                            {{1, 3}, {2, 3}, {3, 3}},
                                            {{3, 2}, {3, 1}, {3, 0}},
                                            {{2, 0}, {1, 0}, {0, 0}}};
      for (int sd = 0; sd < 4; ++sd) {
        if ((sd == 0 && j > 0) || (sd == 3 && i > 0)) continue;  // shared with the patch above / to the left
        defs += "<stop path=\"C ";
        for (int k = 0; k < 3; ++k) {
          if (k) defs += ' ';
          pt(defs, at(side[sd][k][0], side[sd][k][1]), dec);
        }
        defs += '"';
        // Corner sd's colour, unless a neighbour already gave it (Inkscape's rule).
        const bool owned = !((sd == 0 && j == 0 && i > 0) || (sd == 1 && j > 0));
        if (owned) {
          defs += " style=\"stop-color:";
          hex_color(defs, set.rgb.data() + 12 * p + 3 * ((sd + turn) % 4));
          defs += "\"";
        }
        defs += "/>\n";
      }
      defs += "</meshpatch>\n";
    }
    defs += "</meshrow>\n";
  }
  defs += "</meshgradient>\n";
  shapes += "<rect x=\"";
  num(shapes, box.x0 - margin, dec);
  shapes += "\" y=\"";
  num(shapes, box.y0 - margin, dec);
  shapes += "\" width=\"";
  num(shapes, box.x1 - box.x0 + 2 * margin, dec);
  shapes += "\" height=\"";
  num(shapes, box.y1 - box.y0 + 2 * margin, dec);
  shapes += "\" style=\"fill:url(#";
  shapes += id;
  shapes += ")\"/>\n";
}

/// True when patch q's left side (column 0) is patch p's right side (column
/// 3), bit for bit: consecutive skirt patches along an outline loop.
bool continues_row(const TensorPatches& set, long long p, long long q) {
  for (int r = 0; r < 4; ++r) {
    const Vec2 a = set.point(p, r, 3), b = set.point(q, r, 0);
    if (!(a.x == b.x && a.y == b.y)) return false;
  }
  return true;
}

/// A face of the patch level placed in a block: `top` is the face side that
/// is the block cell's top side (the cell's corner 0 is the face's corner top).
struct Cell {
  int face = -1, top = 0;
  bool operator==(const Cell&) const = default;
};

struct BlockGrower {
  const VectorSurface& s;
  std::vector<std::uint8_t>& taken;
  std::deque<std::deque<Cell>> block;  // rows of cells

  // The neighbour across the cell's right / bottom / left / top side, turned
  // so that the block's directions carry over (faces are consistently
  // oriented: the neighbour runs the shared side the other way).
  std::optional<Cell> across(const Cell& c, int dir) const {  // dir: 0 top, 1 right, 2 bottom, 3 left
    const int n = s.neighbors[c.face][(c.top + dir) % 4];
    if (n < 0) return std::nullopt;
    const int g = n / 4, t = n % 4;
    return Cell{g, (t + 6 - dir) % 4};
  }
  int cols(const Cell& c) const { return c.top % 2 == 0 ? s.faces[c.face].a : s.faces[c.face].b; }
  int rows(const Cell& c) const { return c.top % 2 == 0 ? s.faces[c.face].b : s.faces[c.face].a; }

  /// Adds a column (dir 1 right, 3 left) or a row (dir 0 top, 2 bottom) when
  /// every new cell exists, is free, matches its block neighbours' split
  /// counts and is the neighbour of the previous new cell along the line.
  bool grow(int dir) {
    const bool column = dir % 2 == 1;
    const size_t n = column ? block.size() : block.front().size();
    std::vector<Cell> line;
    line.reserve(n);
    bool ok = true;
    for (size_t k = 0; k < n && ok; ++k) {
      const Cell& edge = column ? (dir == 1 ? block[k].back() : block[k].front())
                                : (dir == 2 ? block.back()[k] : block.front()[k]);
      const std::optional<Cell> c = across(edge, dir);
      ok = c && !taken[c->face] && (column ? rows(*c) == rows(edge) : cols(*c) == cols(edge));
      if (ok && k > 0) {
        const std::optional<Cell> chain = across(line.back(), column ? 2 : 1);  // along the new line
        ok = chain && *chain == *c && (column ? cols(*c) == cols(line.back()) : rows(*c) == rows(line.back()));
      }
      if (ok) {
        taken[c->face] = 1;
        line.push_back(*c);
      }
    }
    if (!ok) {
      for (const Cell& c : line) taken[c.face] = 0;
      return false;
    }
    for (size_t k = 0; k < n; ++k) {
      if (dir == 1) block[k].push_back(line[k]);
      else if (dir == 3) block[k].push_front(line[k]);
    }
    if (dir == 2) block.emplace_back(line.begin(), line.end());
    if (dir == 0) block.emplace_front(line.begin(), line.end());
    return true;
  }
};

}  // namespace

std::vector<SvgMeshGrid> svg_mesh_grids(const VectorSurface& s) {
  const int nf = static_cast<int>(s.faces.size());
  if (s.neighbors.size() != s.faces.size())
    throw ArgumentError("svg export: the surface has no face neighbours (build it with build_vector_surface)");
  std::vector<std::uint8_t> taken(nf, 0);
  std::vector<SvgMeshGrid> grids;
  for (int seed = 0; seed < nf; ++seed) {
    if (taken[seed] || s.faces[seed].a == 0) continue;  // (a = 0: inside a coarse face, adaptive levels)
    taken[seed] = 1;
    BlockGrower g{s, taken, {}};
    g.block.push_back({Cell{seed, 0}});
    for (bool grew = true; grew;) {
      grew = false;
      for (int dir : {1, 2, 3, 0}) grew = g.grow(dir) || grew;
    }
    // The block's cells as a grid of sub-patches.
    SvgMeshGrid grid;
    std::vector<int> col_start{0}, row_start{0};
    for (const Cell& c : g.block.front()) col_start.push_back(col_start.back() + g.cols(c));
    for (const auto& row : g.block) row_start.push_back(row_start.back() + g.rows(row.front()));
    grid.cols = col_start.back();
    grid.rows = row_start.back();
    grid.patch.resize(static_cast<size_t>(grid.cols) * grid.rows);
    grid.turn.resize(grid.patch.size());
    for (size_t bj = 0; bj < g.block.size(); ++bj)
      for (size_t bi = 0; bi < g.block[bj].size(); ++bi) {
        const Cell& c = g.block[bj][bi];
        const FacePatchLayout& L = s.faces[c.face];
        for (int J = 0; J < g.rows(c); ++J)
          for (int I = 0; I < g.cols(c); ++I) {
            // The face's sub-patch (i, j) at the cell's (I, J), for each turn.
            int i = I, j = J;
            if (c.top == 1) i = L.a - 1 - J, j = I;
            if (c.top == 2) i = L.a - 1 - I, j = L.b - 1 - J;
            if (c.top == 3) i = J, j = L.b - 1 - I;
            const size_t at = static_cast<size_t>(row_start[bj] + J) * grid.cols + col_start[bi] + I;
            grid.patch[at] = L.index(i, j);
            grid.turn[at] = static_cast<std::uint8_t>(c.top);
          }
      }
    grids.push_back(std::move(grid));
  }
  return grids;
}

TensorPatches svg_ordered_patches(const VectorSurface& s, const std::vector<SvgMeshGrid>& grids) {
  TensorPatches out;
  for (const SvgMeshGrid& G : grids)
    for (size_t cell = 0; cell < G.patch.size(); ++cell) {
      const long long p = G.patch[cell];
      const int turn = G.turn[cell];
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
          const Vec2 q = turned_point(s.patches, p, turn, r, c);
          out.xy.push_back(q.x);
          out.xy.push_back(q.y);
        }
      for (int m = 0; m < 4; ++m)
        for (int ch = 0; ch < 3; ++ch) out.rgb.push_back(s.patches.rgb[12 * p + 3 * ((m + turn) % 4) + ch]);
    }
  return out;
}

std::string format_svg(const VectorSurface& s, const VectorPage& page, const SvgExportOptions& o) {
  const View& v = page.view;
  const double width_px = page.width_pt / kPointsPerUnit, height_px = page.height_pt / kPointsPerUnit;
  const double units_per_px = (v.x1 - v.x0) / width_px;
  // Patch coordinates to 1/256 page pixel or finer (o.decimals).
  const int dec = o.decimals >= 0 ? std::min(o.decimals, 17)
                  : o.decimals == kSvgAutoDecimals
                      ? std::clamp(static_cast<int>(std::ceil(-std::log10(units_per_px / 256))), 0, 17)
                      : -1;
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
  view_numbers(out, v, {"\" viewBox=\"", " ", " ", " "});
  out += "\">\n<defs>\n";
  std::string shapes;
  const bool clip = o.clip_to_outline && !s.outline.empty();
  if (clip) {
    out += "<clipPath id=\"surf2d-outline\" clipPathUnits=\"userSpaceOnUse\">\n<path clip-rule=\"nonzero\" d=\"";
    for (const auto& loop : s.outline) {
      if (loop.empty()) continue;
      out += 'M';
      pt(out, loop[0], dec);
      for (size_t k = 1; k + 2 < loop.size(); k += 3) {
        out += 'C';
        pt(out, loop[k], dec);
        out += ' ';
        pt(out, loop[k + 1], dec);
        out += ' ';
        pt(out, loop[k + 2], dec);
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
  // Skirts: one row per run of patches that continue each other (an outline loop).
  long long skirt_rows = 0;
  for (long long p0 = 0; p0 < skirts.size();) {
    long long p1 = p0 + 1;
    while (p1 < skirts.size() && continues_row(skirts, p1 - 1, p1)) ++p1;
    write_mesh(out, shapes, skirts, name('s', skirt_rows++), static_cast<int>(p1 - p0), 1,
               [p0](int i, int) { return std::pair<long long, int>{p0 + i, 0}; }, margin, dec);
    p0 = p1;
  }
  const std::vector<SvgMeshGrid> grids = svg_mesh_grids(s);
  for (size_t k = 0; k < grids.size(); ++k) {
    const SvgMeshGrid& G = grids[k];
    write_mesh(out, shapes, s.patches, name('m', static_cast<long long>(k)), G.cols, G.rows,
               [&G](int i, int j) {
                 const size_t at = static_cast<size_t>(j) * G.cols + i;
                 return std::pair<long long, int>{G.patch[at], G.turn[at]};
               },
               margin, dec);
  }
  out += "</defs>\n";
  if (!o.raster_png.empty()) {
    view_numbers(out, v, {"<image x=\"", "\" y=\"", "\" width=\"", "\" height=\""});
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
