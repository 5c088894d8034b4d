// SVG 2 mesh gradients in (svg_import.h): each shape filled with a
// <meshgradient> becomes a gradient mesh, its patches' corners the mesh's
// vertices and their handles the sides' weights. Fitting the level-1 edits to
// the Bezier control points and measuring the side error are in
// svg_import_fit.cpp.
#include "interchange/svg_import.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "edits/evaluator.h"
#include "halfedge/detail/text_scan.h"
#include "interchange/detail/svg_mesh_fit.h"
#include "halfedge/validate.h"
#include "subdivide/level.h"
#include "subdivide/refiner.h"
#include "svg/color.h"
#include "svg/errors.h"
#include "svg/length.h"
#include "svg/transform.h"

namespace surf2d {
namespace {

using namespace detail::svg_import;

using svg::Element;

std::string fmt(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

/// The gradient elements of an href chain, starting with `mg`.
std::vector<const Element*> href_chain(const svg::Document& doc, const Element& mg) {
  std::vector<const Element*> chain{&mg};
  while (chain.size() < 64) {
    const Element& e = *chain.back();
    const std::string* ref = e.attribute("href");
    if (!ref) ref = e.attribute("xlink:href");
    if (!ref) return chain;
    const Element* t = doc.href_target(e);
    if (!t) throw doc.error(e, "href " + detail::quoted(*ref) + " names no element; fix or remove the reference");
    if (t->tag != "meshgradient")
      throw doc.error(e, "href " + detail::quoted(*ref) + " names a <" + t->tag + ">, not a <meshgradient>");
    if (std::find(chain.begin(), chain.end(), t) != chain.end())
      throw doc.error(e, "href chain loops back to " + t->label() + "; break the cycle");
    chain.push_back(t);
  }
  throw doc.error(mg, "href chain longer than 64 gradients");
}

const std::string* chain_attribute(const std::vector<const Element*>& chain, std::string_view name) {
  for (const Element* e : chain)
    if (const std::string* v = e->attribute(name)) return v;
  return nullptr;
}


}  // namespace

SvgMeshImport import_svg_meshes(const svg::Document& doc, const SvgMeshOptions& options) {
  SvgMeshImport out;
  out.page = doc.page;
  out.width = doc.width;
  out.height = doc.height;
  out.warnings = doc.warnings;
  const std::string& src = doc.source;
  std::vector<const Element*> used;
  for (const svg::Shape& shape : doc.shapes) {
    if (shape.style.fill.kind != svg::Paint::Kind::Url || shape.style.fill.server != "meshgradient") continue;
    const Element* mg = doc.find(shape.style.fill.url);
    if (!mg) continue;  // the reader has warned about dangling references
    used.push_back(mg);
    if (shape.style.fill_alpha() < 1)
      out.warnings.push_back(src + ":" + std::to_string(shape.line) + ": " + shape.label() +
                             ": fill-opacity / opacity below 1 is not kept (gradient meshes are opaque)");
    const std::vector<const Element*> chain = href_chain(doc, *mg);
    const Element* rows_el = nullptr;
    for (const Element* e : chain) {
      for (const Element& ch : e->children)
        if (ch.svg && ch.tag == "meshrow") rows_el = e;
      if (rows_el) break;
    }
    if (!rows_el) throw doc.error(*mg, "has no <meshrow> (nor does any gradient it references); add rows and patches");

    // --- Attributes. ----------------------------------------------------------
    const std::string* units = chain_attribute(chain, "gradientUnits");
    const bool obb = !units || *units == "objectBoundingBox";
    if (units && *units != "objectBoundingBox" && *units != "userSpaceOnUse")
      throw doc.error(*mg, "gradientUnits " + detail::quoted(*units) + ": expected userSpaceOnUse or objectBoundingBox");
    svg::Transform gt;
    if (const std::string* t = chain_attribute(chain, "gradientTransform")) {
      try {
        gt = svg::parse_transform(*t);
      } catch (const svg::SyntaxError& e) {
        throw doc.error(*mg, std::string("gradientTransform: ") + e.what());
      }
    }
    auto coordinate = [&](const char* name, double percent_of) {
      const std::string* v = chain_attribute(chain, name);
      if (!v) return 0.0;
      const auto len = svg::parse_length(*v);
      if (!len) throw doc.error(*mg, std::string(name) + " " + detail::quoted(*v) + ": expected a number or length");
      if (obb) return len->is_percent() ? len->value / 100 : len->value;
      return len->to_user(percent_of);
    };
    const Vec2 origin{coordinate("x", doc.page.x1 - doc.page.x0), coordinate("y", doc.page.y1 - doc.page.y0)};
    const std::string* type_attr = chain_attribute(chain, "type");
    const bool bicubic = type_attr && *type_attr == "bicubic";
    if (const std::string* type = type_attr; type && *type != "coons" && *type != "bicubic")
      out.warnings.push_back(src + ":" + std::to_string(mg->line) + ": " + mg->label() + ": type " + detail::quoted(*type) +
                             " is not an SVG 2 mesh type (coons, bicubic); read as coons");
    // Gradient space -> document units.
    svg::Transform to_doc = shape.transform * gt;
    if (obb) {
      const svg::Path local = svg::transformed(shape.path, shape.transform.inverse());
      const Box2 bb = svg::bounds(local);
      if (bb.empty() || !(bb.x1 > bb.x0) || !(bb.y1 > bb.y0)) {
        out.warnings.push_back(src + ":" + std::to_string(shape.line) + ": " + shape.label() +
                               ": its bounding box has no area, so its objectBoundingBox mesh gradient " +
                               mg->label() + " is not drawn (SVG rules); skipped");
        continue;
      }
      to_doc = shape.transform * svg::Transform{bb.x1 - bb.x0, 0, 0, bb.y1 - bb.y0, bb.x0, bb.y0} * gt;
    }

    // --- The node array. -------------------------------------------------------
    std::vector<const Element*> rows;
    for (const Element& ch : rows_el->children)
      if (ch.svg && ch.tag == "meshrow") rows.push_back(&ch);
      else if (ch.svg) out.warnings.push_back(src + ":" + std::to_string(ch.line) + ": " + ch.label() +
                                             ": unexpected inside <meshgradient>; ignored");
    const int R = static_cast<int>(rows.size());
    int C = -1;
    std::vector<std::vector<const Element*>> patches(R);
    for (int r = 0; r < R; ++r) {
      for (const Element& ch : rows[r]->children)
        if (ch.svg && ch.tag == "meshpatch") patches[r].push_back(&ch);
        else if (ch.svg) out.warnings.push_back(src + ":" + std::to_string(ch.line) + ": " + ch.label() +
                                               ": unexpected inside <meshrow>; ignored");
      const int n = static_cast<int>(patches[r].size());
      if (n == 0) throw doc.error(*rows[r], "has no <meshpatch>; every row needs at least one patch");
      if (C >= 0 && n != C)
        throw doc.error(*rows[r], "has " + std::to_string(n) + " patches but the first row has " + std::to_string(C) +
                                      "; every row of a mesh gradient has the same number of patches");
      C = n;
    }
    if (static_cast<long long>(R) * C > 4'000'000)
      throw doc.error(*mg, "has " + std::to_string(static_cast<long long>(R) * C) + " patches (more than 4 million)");
    const int NR = 3 * R + 1, NC = 3 * C + 1;
    std::vector<Vec2> node(static_cast<size_t>(NR) * NC);
    std::vector<std::uint8_t> known(node.size(), 0), line_side(node.size(), 0);
    auto N = [&](int i, int j) -> Vec2& { return node[static_cast<size_t>(i) * NC + j]; };
    auto K = [&](int i, int j) -> std::uint8_t& { return known[static_cast<size_t>(i) * NC + j]; };
    std::vector<svg::Rgba> color(static_cast<size_t>(R + 1) * (C + 1));
    std::vector<std::uint8_t> has_color(color.size(), 0);
    N(0, 0) = origin;
    K(0, 0) = 1;
    std::vector<std::array<bool, 4>> tensor_set(static_cast<size_t>(R) * C, {false, false, false, false});
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) {
        const Element& patch = *patches[r][c];
        std::vector<const Element*> stops;
        for (const Element& ch : patch.children)
          if (ch.svg && ch.tag == "stop") stops.push_back(&ch);
          else if (ch.svg) out.warnings.push_back(src + ":" + std::to_string(ch.line) + ": " + ch.label() +
                                                 ": unexpected inside <meshpatch>; ignored");
        std::vector<int> sides;
        if (r == 0) sides.push_back(0);
        sides.push_back(1);
        sides.push_back(2);
        if (c == 0) sides.push_back(3);
        if (stops.size() != sides.size())
          throw doc.error(patch, "has " + std::to_string(stops.size()) + " <stop>s; the patch in row " +
                                     std::to_string(r + 1) + ", column " + std::to_string(c + 1) + " needs " +
                                     std::to_string(sides.size()) +
                                     " (sides shared with the patch above or to the left are not repeated)");
        const int r0 = 3 * r, c0 = 3 * c;
        auto side_node = [&](int s, int k) -> std::pair<int, int> {
          switch (s) {
            case 0: return {r0, c0 + k};
            case 1: return {r0 + k, c0 + 3};
            case 2: return {r0 + 3, c0 + 3 - k};
            default: return {r0 + 3 - k, c0};
          }
        };
        for (size_t si = 0; si < sides.size(); ++si) {
          const int s = sides[si];
          const Element& stop = *stops[si];
          const auto [sr, sc] = side_node(s, 0);
          if (!K(sr, sc)) throw doc.error(stop, "starts at a corner that is not defined yet (internal order)");
          const Vec2 start = N(sr, sc);
          const bool closed = (c == 0 && s == 3) || (c > 0 && s == 2);
          const std::string* path = stop.attribute("path");
          if (!path) throw doc.error(stop, "has no path; a mesh patch side needs path=\"l dx,dy\" or \"c ...\"");
          const size_t first = path->find_first_not_of(" \t\r\n");
          const char type = first == std::string::npos ? ' ' : (*path)[first];
          if (type != 'l' && type != 'L' && type != 'c' && type != 'C')
            throw doc.error(stop, "path " + detail::quoted(*path) + ": a mesh patch side is one l, L, c or C segment");
          svg::Path p;
          try {
            svg::PathOptions po;
            po.start = start;
            po.implicit_start = true;
            p = svg::parse_path_data(*path, po);
          } catch (const svg::SyntaxError& e) {
            throw doc.error(stop, std::string("path: ") + e.what());
          }
          if (p.segment_count() != 1)
            throw doc.error(stop, "path " + detail::quoted(*path) + " has " + std::to_string(p.segment_count()) +
                                      " segments; a mesh patch side is exactly one l, L, c or C segment");
          const svg::Cubic seg = p.subpaths.back().segments.front();
          const auto [er, ec] = side_node(s, 3);
          if (!closed) {
            N(er, ec) = seg.p3;
            K(er, ec) = 1;
          }
          const Vec2 end = N(er, ec);
          const auto [h1r, h1c] = side_node(s, 1);
          const auto [h2r, h2c] = side_node(s, 2);
          if (type == 'l' || type == 'L') {
            N(h1r, h1c) = start + (1.0 / 3) * (end - start);
            N(h2r, h2c) = start + (2.0 / 3) * (end - start);
            line_side[static_cast<size_t>(h1r) * NC + h1c] = line_side[static_cast<size_t>(h2r) * NC + h2c] = 1;
          } else {
            N(h1r, h1c) = seg.p1;
            N(h2r, h2c) = seg.p2;
          }
          K(h1r, h1c) = K(h2r, h2c) = 1;
          // Colour of corner s, unless it belongs to the neighbour (Inkscape's rule).
          const bool skip = (s == 0 && r == 0 && c > 0) || (s == 1 && r > 0);
          static constexpr int cr[4] = {0, 0, 1, 1}, cc[4] = {0, 1, 1, 0};
          const size_t ci = static_cast<size_t>(r + cr[s]) * (C + 1) + (c + cc[s]);
          const auto sc_text = doc.declared(stop, "stop-color");
          const auto so_text = doc.declared(stop, "stop-opacity");
          if (skip) {
            if (sc_text && has_color[ci]) {
              const auto col = svg::parse_color(*sc_text);
              if (col && col->rgb != color[ci].rgb)
                out.warnings.push_back(src + ":" + std::to_string(stop.line) + ": " + stop.label() + ": stop-color " +
                                       *sc_text + " of a corner the previous patch already coloured; ignored "
                                       "(as Inkscape does)");
            }
            continue;
          }
          svg::Rgba col{{0, 0, 0}, 1};
          if (!sc_text) {
            out.warnings.push_back(src + ":" + std::to_string(stop.line) + ": " + stop.label() +
                                   ": no stop-color; black (the SVG default)");
          } else {
            const auto parsed = svg::parse_color(*sc_text);
            if (!parsed)
              throw doc.error(stop, "stop-color " + detail::quoted(*sc_text) + ": expected a CSS colour (#rrggbb, rgb(), a name)");
            col = *parsed;
          }
          double opacity = col.alpha;
          if (so_text) {
            const auto len = svg::parse_length(*so_text);
            if (!len || !(len->unit == svg::Length::Unit::None || len->is_percent()))
              throw doc.error(stop, "stop-opacity " + detail::quoted(*so_text) + ": expected a number in [0, 1] or a percentage");
            opacity *= std::clamp(len->is_percent() ? len->value / 100 : len->value, 0.0, 1.0);
          }
          if (opacity < 1)
            out.warnings.push_back(src + ":" + std::to_string(stop.line) + ": " + stop.label() + ": stop-opacity " +
                                   fmt(opacity) + " is not kept (gradient meshes are opaque); the colour is used as is");
          color[ci] = col;
          has_color[ci] = 1;
        }
        // Tensor points (Inkscape), relative to the corners.
        if (const std::string* t = patch.attribute("tensor")) {
          std::vector<double> v;
          try {
            v = svg::parse_number_list(*t);
          } catch (const svg::SyntaxError& e) {
            throw doc.error(patch, std::string("tensor: ") + e.what());
          }
          if (v.size() != 8)
            throw doc.error(patch, "tensor " + detail::quoted(*t) + " has " + std::to_string(v.size()) +
                                       " numbers; expected four dx,dy pairs, one per corner");
          static constexpr int tr[4] = {1, 1, 2, 2}, tc[4] = {1, 2, 2, 1};
          for (int k = 0; k < 4; ++k) {
            const auto [kr, kc] = side_node(k, 0);
            N(r0 + tr[k], c0 + tc[k]) = N(kr, kc) + Vec2{v[2 * k], v[2 * k + 1]};
            tensor_set[static_cast<size_t>(r) * C + c][k] = true;
          }
        }
      }
    // Coons interior points where no tensor was given (the PDF formula Inkscape uses).
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) {
        const int r0 = 3 * r, c0 = 3 * c;
        auto P = [&](int i, int j) { return N(r0 + i, c0 + j); };
        static constexpr int tr[4] = {1, 1, 2, 2}, tc[4] = {1, 2, 2, 1};
        // p[i][j] with corner k at (ci, cj); the formula of corner (0,0), mirrored.
        for (int k = 0; k < 4; ++k) {
          if (tensor_set[static_cast<size_t>(r) * C + c][k]) continue;
          const int i0 = tr[k] == 1 ? 0 : 3, j0 = tc[k] == 1 ? 0 : 3;
          const int di = i0 == 0 ? 1 : -1, dj = j0 == 0 ? 1 : -1;
          const Vec2 t = (1.0 / 9) * (-4.0 * P(i0, j0) + 6.0 * (P(i0, j0 + dj) + P(i0 + di, j0)) -
                                      2.0 * (P(i0, j0 + 3 * dj) + P(i0 + 3 * di, j0)) +
                                      3.0 * (P(i0 + 3 * di, j0 + dj) + P(i0 + di, j0 + 3 * dj)) -
                                      P(i0 + 3 * di, j0 + 3 * dj));
          N(r0 + tr[k], c0 + tc[k]) = t;
        }
      }
    for (Vec2& p : node) p = to_doc.apply(p);
    // Absurd sizes: every point must be a finite coordinate the mesh can hold.
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c)
        for (int i = 0; i <= 3; ++i)
          for (int j = 0; j <= 3; ++j) {
            const Vec2 p = N(3 * r + i, 3 * c + j);
            if (!(std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate))
              throw doc.error(*patches[r][c], "(row " + std::to_string(r + 1) + ", column " + std::to_string(c + 1) +
                                                  ") reaches a coordinate beyond " + fmt(kMaxCoordinate) +
                                                  " in document units (after x, y, the paths, the tensor and the "
                                                  "transforms); scale the drawing down");
          }

    // --- The mesh. -----------------------------------------------------------
    ImportedMesh im;
    im.gradient = mg->id();
    im.shape = shape.label();
    im.clip = shape.path;
    im.patches = R * C;
    Box2 extent_box;
    for (int i = 0; i < NR; i += 3)
      for (int j = 0; j < NC; j += 3) extent_box.add(N(i, j));
    const double extent = std::max({extent_box.x1 - extent_box.x0, extent_box.y1 - extent_box.y0, 1e-300});
    const double tol = 1e-9 * extent;
    // Merge coincident corners.
    std::map<std::pair<long long, long long>, int> cell;
    std::vector<int> corner_id(static_cast<size_t>(R + 1) * (C + 1), -1);
    std::vector<Vec2> vpos;
    std::vector<std::vector<size_t>> vcorners;
    for (int i = 0; i <= R; ++i)
      for (int j = 0; j <= C; ++j) {
        const Vec2 p = N(3 * i, 3 * j);
        const long long kx = std::llround(p.x / tol), ky = std::llround(p.y / tol);
        int found = -1;
        for (long long dx = -1; dx <= 1 && found < 0; ++dx)
          for (long long dy = -1; dy <= 1 && found < 0; ++dy) {
            auto it = cell.find({kx + dx, ky + dy});
            if (it != cell.end() && norm(vpos[it->second] - p) <= tol) found = it->second;
          }
        if (found < 0) {
          found = static_cast<int>(vpos.size());
          vpos.push_back(p);
          vcorners.emplace_back();
          cell[{kx, ky}] = found;
        }
        corner_id[static_cast<size_t>(i) * (C + 1) + j] = found;
        vcorners[found].push_back(static_cast<size_t>(i) * (C + 1) + j);
      }
    // Faces (dropping collapsed ones), then only the vertices they use.
    std::vector<std::vector<int>> faces;
    std::vector<std::pair<int, int>> face_patch;
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) {
        const int ids[4] = {corner_id[static_cast<size_t>(r) * (C + 1) + c],
                            corner_id[static_cast<size_t>(r) * (C + 1) + c + 1],
                            corner_id[static_cast<size_t>(r + 1) * (C + 1) + c + 1],
                            corner_id[static_cast<size_t>(r + 1) * (C + 1) + c]};
        std::vector<int> f;
        for (int k = 0; k < 4; ++k)
          if (f.empty() || f.back() != ids[k]) f.push_back(ids[k]);
        while (f.size() > 1 && f.front() == f.back()) f.pop_back();
        if (f.size() < 3) {
          out.warnings.push_back(src + ":" + std::to_string(patches[r][c]->line) + ": " + patches[r][c]->label() +
                                 " (row " + std::to_string(r + 1) + ", column " + std::to_string(c + 1) +
                                 "): its corners collapse to " + std::to_string(f.size()) + " point(s); dropped");
          continue;
        }
        faces.push_back(f);
        face_patch.emplace_back(r, c);
      }
    if (faces.empty()) throw doc.error(*mg, "every patch collapses to a point or a line; nothing to import");
    std::vector<int> remap(vpos.size(), -1);
    Mesh& m = im.mesh;
    m.space = options.space;
    for (auto& f : faces)
      for (int& v : f) {
        if (remap[v] < 0) {
          // The colour of a merged corner: the colours must agree, else their mean (with a warning).
          std::array<double, 3> sum{0, 0, 0};
          int n = 0;
          bool differ = false;
          const svg::Rgba* first = nullptr;
          for (size_t ci : vcorners[v])
            if (has_color[ci]) {
              if (!first) first = &color[ci];
              else differ = differ || color[ci].rgb != first->rgb;
              for (int k = 0; k < 3; ++k) sum[k] += color[ci].rgb[k];
              ++n;
            }
          Color3 col{0, 0, 0};
          if (n > 0)
            for (int k = 0; k < 3; ++k) col[k] = static_cast<float>(sum[k] / n);
          if (differ)
            out.warnings.push_back(src + ":" + std::to_string(mg->line) + ": " + mg->label() + ": " +
                                   std::to_string(vcorners[v].size()) + " patch corners meet at (" + fmt(vpos[v].x) +
                                   ", " + fmt(vpos[v].y) +
                                   ") with different colours (a colour discontinuity at a point); their mean is used");
          remap[v] = m.add_vertex(vpos[v], col);
        }
        v = remap[v];
      }
    for (const auto& f : faces) m.add_face(std::span<const int>(f.data(), f.size()));
    // Sides: weights from the handles' components along the side.
    std::vector<Side> sides;
    for (size_t fi = 0; fi < faces.size(); ++fi) {
      const auto [r, c] = face_patch[fi];
      const int r0 = 3 * r, c0 = 3 * c;
      for (int s = 0; s < 4; ++s) {
        std::pair<int, int> q[4];
        for (int k = 0; k < 4; ++k) {
          switch (s) {
            case 0: q[k] = {r0, c0 + k}; break;
            case 1: q[k] = {r0 + k, c0 + 3}; break;
            case 2: q[k] = {r0 + 3, c0 + 3 - k}; break;
            default: q[k] = {r0 + 3 - k, c0};
          }
        }
        static constexpr int cr[4] = {0, 0, 1, 1}, cc[4] = {0, 1, 1, 0};
        const int ca = corner_id[static_cast<size_t>(r + cr[s]) * (C + 1) + c + cc[s]];
        const int cb = corner_id[static_cast<size_t>(r + cr[(s + 1) % 4]) * (C + 1) + c + cc[(s + 1) % 4]];
        if (ca == cb) continue;
        Side sd;
        sd.a = remap[ca];
        sd.b = remap[cb];
        sd.h1 = N(q[1].first, q[1].second);
        sd.h2 = N(q[2].first, q[2].second);
        const Vec2 A = m.positions[sd.a], B = m.positions[sd.b];
        const Vec2 ab = B - A;
        const double len2 = dot(ab, ab);
        double dab = 2 * dot(sd.h1 - A, ab) / len2, dba = 2 * dot(sd.h2 - B, -1.0 * ab) / len2;
        if (dab < 0 || dab > 2 || dba < 0 || dba > 2)
          out.warnings.push_back(src + ":" + std::to_string(patches[r][c]->line) + ": " + patches[r][c]->label() +
                                 ": side " + std::to_string(s) + " has a handle beyond its corners; its weight is "
                                 "clamped to [0, 2]");
        dab = std::clamp(dab, 0.0, 2.0);
        dba = std::clamp(dba, 0.0, 2.0);
        m.set_weight(sd.a, sd.b, dab);
        m.set_weight(sd.b, sd.a, dba);
        sd.r = r;
        sd.c = c;
        sd.s = s;
        sides.push_back(sd);
      }
    }
    Warnings vw;
    try {
      validate(m, src + ": " + mg->label(), &vw);
    } catch (const Error& e) {
      throw InputError(std::string(e.what()) + " (the mesh of " + mg->label() + " used by " + shape.label() + ")");
    }
    for (const auto& w : vw) out.warnings.push_back(w);

    // --- Level-1 edits: the ternary points onto the Bezier control points, and
    // the side error (svg_import_fit.cpp). ------------------------------------
    if (options.fit_handles) {
      const PatchGrid grid{R, C, NC, &node, &corner_id, &remap, &face_patch, bicubic};
      fit_handles(im, sides, grid, options, tol);
      if (options.fit_colors && !im.edits.empty()) restore_corner_colors(im);
    }
    im.side_error = side_error(im, sides, extent, tol);
    out.meshes.push_back(std::move(im));
  }
  for (const Element* mg : doc.find_all("meshgradient"))
    if (std::find(used.begin(), used.end(), mg) == used.end()) {
      bool referenced = false;  // a gradient others inherit rows from is used through them
      for (const Element* u : used)
        for (const Element* e : href_chain(doc, *u)) referenced = referenced || e == mg;
      if (!referenced)
        out.warnings.push_back(src + ":" + std::to_string(mg->line) + ": " + mg->label() +
                               ": not used by any shape's fill; not imported");
    }
  if (out.meshes.empty())
    throw InputError(src + ": no shape is filled with a mesh gradient (fill=\"url(#id)\" naming a <meshgradient>)");
  return out;
}

SvgMeshImport read_svg_meshes(const std::filesystem::path& path, const SvgMeshOptions& options) {
  return import_svg_meshes(svg::read_svg(path), options);
}

}  // namespace surf2d
