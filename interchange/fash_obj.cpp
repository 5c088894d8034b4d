#include "interchange/fash_obj.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "core/file_kind.h"
#include "edits/evaluator.h"
#include "halfedge/detail/text_scan.h"
#include "interchange/detail/numbers.h"
#include "halfedge/validate.h"
#include "subdivide/refiner.h"

namespace surf2d {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<std::string_view> tokens_of(std::string_view line) { return detail::split_tokens(line); }

using detail::to_double;
using detail::to_int;

/// The tool's halfedge mesh, topology only, in its own numbering.
struct ToolLevel {
  int V = 0, S = 0, F = 0;  // vertices, face halfedges (sum of face valences), faces
  std::vector<int> target, prev, next, twin, face;
  int H() const { return static_cast<int>(target.size()); }
  int origin(int h) const { return target[prev[h]]; }
  /// n halfedges, every field -1.
  void reset_halfedges(int n) {
    target.assign(n, -1);
    prev = next = twin = face = target;
  }
  void set(int i, int to, int in_face, int before, int after, int opposite) {
    target[i] = to;
    face[i] = in_face;
    prev[i] = before;
    next[i] = after;
    twin[i] = opposite;
  }
};

ToolLevel tool_level0(int nv, const Mesh& m) {
  ToolLevel L;
  L.V = nv;
  L.F = m.num_faces();
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto fv = m.face(f);
    const int n = static_cast<int>(fv.size()), first = L.H();
    for (int i = 0; i < n; ++i) {
      L.target.push_back(fv[i]);
      L.prev.push_back(first + (i + n - 1) % n);
      L.next.push_back(first + (i + 1) % n);
      L.face.push_back(f);
    }
  }
  L.S = L.H();
  L.twin.assign(L.S, -1);
  std::map<std::pair<int, int>, int> by_ends;
  for (int h = 0; h < L.S; ++h) by_ends[{L.origin(h), L.target[h]}] = h;
  for (int h = 0; h < L.S; ++h) {
    auto it = by_ends.find({L.target[h], L.origin(h)});
    if (it != by_ends.end()) L.twin[h] = it->second;
  }
  // Boundary halfedges, appended in the order of their twins.
  std::map<int, int> leaving;  // origin vertex -> boundary halfedge
  for (int h = 0; h < L.S; ++h)
    if (L.twin[h] < 0) {
      const int b = L.H();
      L.target.push_back(L.origin(h));
      L.twin[h] = b;
      L.twin.push_back(h);
      L.face.push_back(-1);
      L.prev.push_back(-1);
      L.next.push_back(-1);
      leaving[L.target[h]] = b;  // b starts where h ends
    }
  for (int b = L.S; b < L.H(); ++b) {
    auto it = leaving.find(L.target[b]);
    L.next[b] = it == leaving.end() ? -1 : it->second;
    if (L.next[b] >= 0) L.prev[L.next[b]] = b;
  }
  return L;
}

/// The tool's ternary step (subdivideTernaryStep's numbering).
ToolLevel tool_ternary(const ToolLevel& L) {
  ToolLevel T;
  const int V = L.V, H = L.H(), S = L.S;
  T.V = V + H + S;
  T.S = 9 * S;
  T.F = 2 * S + L.F;
  const int n = 6 * S + 3 * H;
  T.reset_halfedges(n);
  auto set = [&](int i, int target, int face, int prev, int next, int twin) { T.set(i, target, face, prev, next, twin); };
  for (int e = 0; e < S; ++e) {
    const int tw = L.twin[e], b = 9 * e;
    const bool inner = L.face[tw] >= 0;
    set(b + 0, V + e, 2 * e, 9 * L.prev[e] + 2, b + 3, inner ? 9 * tw + 2 : 6 * S + 3 * tw + 2);
    set(b + 1, V + tw, 2 * e + 1, b + 4, b + 5, inner ? 9 * tw + 1 : 6 * S + 3 * tw + 1);
    set(b + 2, L.target[e], 2 * L.next[e], b + 6, 9 * L.next[e], inner ? 9 * tw : 6 * S + 3 * tw);
    set(b + 3, V + H + e, 2 * e, b, 9 * L.prev[e] + 6, b + 4);
    set(b + 4, V + e, 2 * e + 1, b + 7, b + 1, b + 3);
    set(b + 5, V + H + L.next[e], 2 * e + 1, b + 1, b + 7, b + 6);
    set(b + 6, V + tw, 2 * L.next[e], 9 * L.next[e] + 3, b + 2, b + 5);
    set(b + 7, V + H + e, 2 * e + 1, b + 5, b + 4, b + 8);
    set(b + 8, V + H + L.next[e], 2 * S + L.face[e], 9 * L.prev[e] + 8, 9 * L.next[e] + 8, b + 7);
  }
  for (int e = S; e < H; ++e) {
    const int b = 6 * S + 3 * e, tw = L.twin[e];
    set(b + 0, V + e, -1, 6 * S + 3 * L.prev[e] + 2, b + 1, 9 * tw + 2);
    set(b + 1, V + tw, -1, b, b + 2, 9 * tw + 1);
    set(b + 2, L.target[e], -1, b + 1, 6 * S + 3 * L.next[e], 9 * tw);
  }
  return T;
}

/// The tool's Catmull-Clark step (subdivideCatmullClark's numbering).
ToolLevel tool_catmark(const ToolLevel& L, std::vector<int>& edge_vertex) {
  ToolLevel C;
  const int V = L.V, H = L.H(), S = L.S;
  C.V = V + H / 2 + L.F;
  C.S = 4 * S;
  C.F = S;
  edge_vertex.assign(H, -1);
  int idx = V;
  for (int i = 0; i < S; ++i)
    if (i < L.twin[i]) edge_vertex[i] = idx++;
  auto ev = [&](int e) { return edge_vertex[std::min(e, L.twin[e])]; };
  const int n = 2 * H + 2 * S;
  C.reset_halfedges(n);
  auto set = [&](int i, int target, int face, int prev, int next, int twin) { C.set(i, target, face, prev, next, twin); };
  for (int e = 0; e < S; ++e) {
    const int tw = L.twin[e], b = 4 * e;
    const bool inner = L.face[tw] >= 0;
    set(b + 0, ev(e), e, 4 * L.prev[e] + 1, b + 2, inner ? 4 * tw + 1 : 2 * S + 2 * tw + 1);
    set(b + 1, L.target[e], L.next[e], b + 3, 4 * L.next[e], inner ? 4 * tw : 2 * S + 2 * tw);
    set(b + 2, V + H / 2 + L.face[e], e, b, 4 * L.prev[e] + 3, b + 3);
    set(b + 3, ev(e), L.next[e], 4 * L.next[e] + 2, b + 1, b + 2);
  }
  for (int e = S; e < H; ++e) {
    const int b = 2 * S + 2 * e, tw = L.twin[e];
    set(b + 0, ev(e), -1, 2 * S + 2 * L.prev[e] + 1, b + 1, 4 * tw + 1);
    set(b + 1, L.target[e], -1, b, 2 * S + 2 * L.next[e], 4 * tw);
  }
  return C;
}

/// Our level's topology with an edge lookup.
struct OurLevel {
  int nv = 0, ne = 0;
  std::vector<int> face_offsets, face_verts, edge_verts;
  std::unordered_map<std::uint64_t, int> edge;
  int edge_of(int a, int b) const {
    const auto it = edge.find(static_cast<std::uint64_t>(std::min(a, b)) << 32 | static_cast<std::uint32_t>(std::max(a, b)));
    return it == edge.end() ? -1 : it->second;
  }
  int corner_of(int f, int v) const {
    for (int c = face_offsets[f]; c < face_offsets[f + 1]; ++c)
      if (face_verts[c] == v) return c;
    return -1;
  }
};

OurLevel our_level(const Refiner& r, int k) {
  OurLevel o;
  o.nv = r.num_vertices(k);
  const auto fo = r.face_offsets(k), fv = r.face_vertices(k);
  o.face_offsets.assign(fo.begin(), fo.end());
  o.face_verts.assign(fv.begin(), fv.end());
  const auto ev = r.edge_vertices(k);
  o.edge_verts.assign(ev.begin(), ev.end());
  o.ne = static_cast<int>(ev.size() / 2);
  o.edge.reserve(o.ne * 2);
  for (int e = 0; e < o.ne; ++e) {
    const int a = ev[2 * e], b = ev[2 * e + 1];
    o.edge[static_cast<std::uint64_t>(std::min(a, b)) << 32 | static_cast<std::uint32_t>(std::max(a, b))] = e;
  }
  return o;
}

struct EditLine {
  long line = 0;
  bool color = false;
  int level = 0, vertex = 0, halfedge = 0, boundary = 0;
  double a = 0, b = 0, c = 0;
};

}  // namespace

bool is_fash_obj(std::string_view text) { return is_fash_obj_text(text); }

MeshWithEdits parse_fash_obj(std::string_view text, const std::string& name, Warnings* warnings) {
  auto fail = [&](long line, const std::string& msg) { return ParseError(name, line, msg); };
  Mesh m;
  m.space = ColorSpace::SRGB;
  std::vector<EditLine> edit_lines;
  std::vector<long> face_line;
  long line = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    ++line;
    const auto t = tokens_of(text.substr(pos, end - pos));
    const bool last = end == text.size();
    pos = end + 1;
    if (!t.empty() && t[0][0] != '#') {
      if (t[0] == "v") {
        double x, y;
        if (t.size() != 3 || !to_double(t[1], x) || !to_double(t[2], y))
          throw fail(line, "expected \"v x y\" (two finite numbers; the FASH tool's vertices are 2D)");
        m.add_vertex({x, y}, {1, 1, 1});
      } else if (t[0] == "f") {
        if (t.size() < 4) throw fail(line, "a face needs at least three vertex indices");
        std::vector<int> f;
        for (size_t k = 1; k < t.size(); ++k) {
          long long i = 0;
          if (!to_int(t[k], i) || i < 1 || i > m.num_vertices())
            throw fail(line, "face index " + detail::quoted(t[k]) + " is not a vertex number in 1.." +
                                 std::to_string(m.num_vertices()) + " (1-based, vertices defined before the face)");
          f.push_back(static_cast<int>(i - 1));
        }
        m.add_face(std::span<const int>(f.data(), f.size()));
        face_line.push_back(line);
      } else if (t[0] == "ve" || t[0] == "ce") {
        EditLine e;
        e.line = line;
        e.color = t[0] == "ce";
        long long lv = 0, i1 = 0, i2 = 0, bd = 0;
        if (e.color) {
          if (t.size() != 6 || !to_int(t[1], lv) || !to_int(t[2], i1) || !to_double(t[3], e.a) ||
              !to_double(t[4], e.b) || !to_double(t[5], e.c))
            throw fail(line, "expected \"ce level halfedge r g b\"");
          if (e.a < 0 || e.a > 1 || e.b < 0 || e.b > 1 || e.c < 0 || e.c > 1)
            throw fail(line, "colour components must be in [0, 1]");
          e.halfedge = static_cast<int>(i1);
        } else {
          if (t.size() != 7 || !to_int(t[1], lv) || !to_int(t[2], i1) || !to_int(t[3], i2) ||
              !to_double(t[4], e.a) || !to_double(t[5], e.b) || !to_int(t[6], bd) || (bd != 0 && bd != 1))
            throw fail(line, "expected \"ve level vertex halfedge val1 val2 boundary\" (boundary 0 or 1)");
          e.vertex = static_cast<int>(i1);
          e.halfedge = static_cast<int>(i2);
          e.boundary = static_cast<int>(bd);
        }
        if (lv < 0 || lv > 10) throw fail(line, "edit level " + std::to_string(lv) + " is outside 0..10");
        if (i1 < 0 || i2 < 0) throw fail(line, "indices must be >= 0");
        e.level = static_cast<int>(lv);
        edit_lines.push_back(e);
      } else {
        throw fail(line, detail::quoted(t[0]) + " is not a statement of the FASH tool's OBJ files (v, f, ve, ce)");
      }
    }
    if (last) break;
  }
  if (m.num_faces() == 0) throw fail(0, "no faces");
  const int nv = m.num_vertices();
  {
    Warnings vw;
    validate(m, name, &vw);
    if (m.num_vertices() != nv)
      throw InputError(name + ": " + std::to_string(nv - m.num_vertices()) +
                       " vertices are in no face; the tool's numbering counts them, remove them first");
    if (warnings) warnings->insert(warnings->end(), vw.begin(), vw.end());
  }
  MeshWithEdits out;
  out.mesh = m;
  out.edits.scheme = Scheme::Ternary;
  out.edits.space = m.space;
  if (edit_lines.empty()) return out;
  auto report = [&](const EditLine& e, const std::string& msg) {
    const std::string s = name + ":" + std::to_string(e.line) + ": " + (e.color ? "ce" : "ve") + " level " +
                          std::to_string(e.level) + ": " + msg;
    if (!warnings) throw InputError(s);
    warnings->push_back(s);
  };

  // The tool's levels and ours side by side.
  int max_level = 0;
  long deepest_line = 0;
  for (const auto& e : edit_lines)
    if (e.level > max_level || deepest_line == 0) max_level = std::max(max_level, e.level), deepest_line = e.line;
  RefineOptions ro;
  ro.scheme = Scheme::Ternary;
  ro.levels = max_level + 1;
  {
    // Placing an edit of tool level L refines the whole mesh to our level
    // L + 1 (faces grow 4x per level): bounded up front, so that a short file
    // cannot ask for minutes and gigabytes (a 141-byte file with an edit at
    // level 9 on two quads needed 12 s and 2 GB).
    constexpr long long kMaxRefinedFaces = 1LL << 18;
    std::set<std::pair<int, int>> edges;
    for (int f = 0; f < m.num_faces(); ++f) {
      const int n = m.face_size(f);
      for (int k = 0; k < n; ++k) {
        const int a = m.face_vertices[m.face_offsets[f] + k], b = m.face_vertices[m.face_offsets[f] + (k + 1) % n];
        edges.insert({std::min(a, b), std::max(a, b)});
      }
    }
    const RefineEstimate est =
        estimate_refinement(m.num_vertices(), static_cast<long long>(edges.size()), m.num_faces(),
                            static_cast<long long>(m.face_vertices.size()), Scheme::Ternary, ro.levels, 0);
    // (level 1, which every file needs, and one level of edits beyond it are
    // always allowed: the bound is on what edits add, not on the mesh's size)
    const long long allowed = std::max(kMaxRefinedFaces, 4 * est.faces[1]);
    if (!edit_lines.empty() && est.faces.back() > allowed)
      throw fail(deepest_line, "an edit at level " + std::to_string(max_level) + " needs the mesh refined to " +
                                   std::to_string(est.faces.back()) + " faces; surf2d reads FASH edits that need at most " +
                                   std::to_string(allowed) +
                                   ". Remove the edits of the deepest levels, or apply them in the FASH tool first");
  }
  const Refiner ours(m, ro);
  std::vector<ToolLevel> tool{tool_level0(nv, m)};
  std::vector<OurLevel> our{our_level(ours, 0)};
  // vmap[k][tool vertex] / fmap[k][tool face]: ours at our level k (tool level k - 1).
  std::vector<std::vector<int>> vmap{std::vector<int>(nv)}, fmap{std::vector<int>(m.num_faces())};
  for (int i = 0; i < nv; ++i) vmap[0][i] = i;
  for (int f = 0; f < m.num_faces(); ++f) fmap[0][f] = f;
  for (int k = 0; k <= max_level; ++k) {
    const ToolLevel& P = tool.back();
    const OurLevel& po = our.back();
    const std::vector<int>& pv = vmap.back();
    const std::vector<int>& pf = fmap.back();
    OurLevel co = our_level(ours, k + 1);
    std::vector<int> cv, cf;
    if (k == 0) {
      ToolLevel T = tool_ternary(P);
      cv.assign(T.V, -1);
      cf.assign(T.F, -1);
      // Our ternary faces: per parent face, the centre, then per corner its corner quad and edge quad.
      std::vector<int> base(m.num_faces() + 1, 0);
      for (int f = 0; f < m.num_faces(); ++f) base[f + 1] = base[f] + 2 * m.face_size(f) + 1;
      for (int i = 0; i < P.V; ++i) cv[i] = pv[i];
      for (int e = 0; e < P.H(); ++e) {
        const int o = pv[P.target[P.twin[e]]], t = pv[P.target[e]];
        const int ed = po.edge_of(o, t);
        cv[P.V + e] = po.nv + 2 * ed + (po.edge_verts[2 * ed] == o ? 0 : 1);
      }
      for (int e = 0; e < P.S; ++e) {
        const int f = pf[P.face[e]];
        const int c = po.corner_of(f, pv[P.origin(e)]);
        cv[P.V + P.H() + e] = po.nv + 2 * po.ne + c;
        const int corner = c - po.face_offsets[f];
        cf[2 * e] = base[f] + 1 + 2 * corner;
        cf[2 * e + 1] = base[f] + 2 + 2 * corner;
      }
      for (int f = 0; f < P.F; ++f) cf[2 * P.S + f] = base[pf[f]];
      tool.push_back(std::move(T));
    } else {
      std::vector<int> edge_vertex;
      ToolLevel C = tool_catmark(P, edge_vertex);
      cv.assign(C.V, -1);
      cf.assign(C.F, -1);
      for (int i = 0; i < P.V; ++i) cv[i] = pv[i];
      for (int e = 0; e < P.H(); ++e)
        if (edge_vertex[e] >= 0) cv[edge_vertex[e]] = po.nv + po.edge_of(pv[P.origin(e)], pv[P.target[e]]);
      for (int f = 0; f < P.F; ++f) cv[P.V + P.H() / 2 + f] = po.nv + po.ne + pf[f];
      for (int e = 0; e < P.S; ++e) {
        const int f = pf[P.face[e]];
        cf[e] = po.corner_of(f, pv[P.origin(e)]);  // the child of corner c is face c
      }
      tool.push_back(std::move(C));
    }
    vmap.push_back(std::move(cv));
    fmap.push_back(std::move(cf));
    our.push_back(std::move(co));
  }

  // Edits, level by level: positions on our geometry with the coarser edits.
  std::stable_sort(edit_lines.begin(), edit_lines.end(),
                   [](const EditLine& a, const EditLine& b) { return a.level < b.level; });
  std::map<std::pair<int, int>, std::pair<Color3, long>> pinned;  // (our level, vertex) -> colour, line
  size_t at = 0;
  while (at < edit_lines.size()) {
    const int lv = edit_lines[at].level, ours_level = lv + 1;
    const ToolLevel& T = tool[lv + 1];
    const std::vector<int>& vm = vmap[lv + 1];
    std::vector<Vec2> positions;
    {
      RefineOptions eo = ro;
      eo.levels = ours_level;
      EditEvaluator ev(m, out.edits, eo, false);
      positions = ev.positions(ours_level);
    }
    for (; at < edit_lines.size() && edit_lines[at].level == lv; ++at) {
      const EditLine& e = edit_lines[at];
      if (e.halfedge >= T.H()) {
        report(e, "halfedge " + std::to_string(e.halfedge) + " does not exist at that level (" + std::to_string(T.H()) +
                      " halfedges); skipped");
        continue;
      }
      if (e.color) {
        if (T.face[e.halfedge] < 0) {
          report(e, "halfedge " + std::to_string(e.halfedge) + " is a boundary halfedge (no face corner); skipped");
          continue;
        }
        const int v = vm[T.origin(e.halfedge)];
        const Color3 col{static_cast<float>(e.a), static_cast<float>(e.b), static_cast<float>(e.c)};
        auto [it, fresh] = pinned.emplace(std::pair{ours_level, v}, std::pair{col, e.line});
        if (!fresh) {
          if (it->second.first != col)
            report(e, "halfedge " + std::to_string(e.halfedge) + " colours a corner of a vertex line " +
                          std::to_string(it->second.second) +
                          " coloured differently (a colour discontinuity); surf2d colours the vertex once, "
                          "the colour of line " + std::to_string(it->second.second) + " is kept");
          continue;
        }
        VertexEdit ve = out.edits.get(ours_level, v);
        ve.color_mode = ColorEditMode::Pin;
        ve.pin = col;
        out.edits.set(ours_level, v, ve);
      } else {
        const int e1 = e.boundary ? T.twin[e.halfedge] : e.halfedge;
        if (T.face[e1] < 0 || T.prev[e1] < 0) {
          report(e, "halfedge " + std::to_string(e.halfedge) + " does not lead into a face as the edit needs; skipped");
          continue;
        }
        const int e2 = T.twin[T.prev[e1]];
        const int tv = T.origin(e1);
        if (tv != e.vertex)
          report(e, "names vertex " + std::to_string(e.vertex) + " but halfedge " + std::to_string(e.halfedge) +
                        " starts at vertex " + std::to_string(tv) + "; the halfedge's vertex is edited");
        const int v = vm[tv];
        const Vec2 P = positions[v];
        const Vec2 vec1 = positions[vm[T.target[e1]]] - P, vec2 = positions[vm[T.target[e2]]] - P;
        Vec2 delta;
        if (!e.boundary) {
          delta = e.a * vec1 + e.b * vec2;
        } else {
          double alpha = std::atan2(vec2.y, vec2.x) - std::atan2(vec1.y, vec1.x);
          if (alpha < 0) alpha += 2 * kPi;
          const double angle = std::atan2(vec1.y, vec1.x) + alpha * e.a;
          const double length = std::sqrt(std::max(0.0, e.b * std::sqrt(dot(vec1, vec1) * dot(vec2, vec2))));
          delta = length * Vec2{std::cos(angle), std::sin(angle)};
        }
        VertexEdit ve = out.edits.get(ours_level, v);
        ve.move = ve.move + delta;
        out.edits.set(ours_level, v, ve);
      }
    }
  }
  return out;
}

MeshWithEdits read_fash_obj(const std::filesystem::path& path, Warnings* warnings) {
  return parse_fash_obj(detail::read_file_bytes(path), path.string(), warnings);
}

}  // namespace surf2d
