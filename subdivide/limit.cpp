#include "subdivide/limit.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "core/parallel.h"
#include "core/progress.h"
#include "subdivide/evaluate.h"
#include "subdivide/rules.h"

namespace surf2d {

bool has_semi_sharp_features(const Level& L) { return max_finite_sharpness(L) > 0; }

double max_finite_sharpness(const Level& L) {
  double m = 0;
  for (double s : L.edge_sharpness)
    if (std::isfinite(s) && s > m) m = s;
  for (double s : L.vert_sharpness)
    if (std::isfinite(s) && s > m) m = s;
  return m;
}

namespace {

struct LimitClass {
  VertexRule rule;
  int crease[2];
  bool dart;
};

// Exact limit mask of a dart (one infinitely sharp incident edge, the others
// smooth) whose faces are all quads: the left eigenvector of the local
// subdivision matrix S of the ring (v, e_0..e_{n-1}, d_0..d_{n-1}), found by
// iterating l <- l S from the smooth mask. Returns false when the ring is not
// made of quads (the caller refines once first).
bool dart_limit_row(const Level& L, int v, RowBuilder& row) {
  auto edges = L.edges_of(v);
  auto faces = L.faces_of(v);
  const int n = static_cast<int>(edges.size());
  if (static_cast<int>(faces.size()) != n || n < 2) return false;
  // Cyclic order: for each face, its corner at v gives (edge out, diagonal, edge in).
  std::vector<int> out_e(n), in_e(n), diag(n);
  for (int j = 0; j < n; ++j) {
    const int f = faces[j];
    if (L.face_size(f) != 4) return false;
    const int b = L.face_offsets[f];
    int i = 0;
    while (L.face_verts[b + i] != v) ++i;
    out_e[j] = L.face_edges[b + i];
    in_e[j] = L.face_edges[b + (i + 3) % 4];
    diag[j] = L.face_verts[b + (i + 2) % 4];
  }
  // ring order: edge E_0 = out_e[face 0], face F_0 = face 0, E_1 = in_e of F_0... walk
  std::vector<int> ring_e, ring_d;
  std::vector<char> used(n, 0);
  int cur = 0;
  for (int step = 0; step < n; ++step) {
    used[cur] = 1;
    ring_e.push_back(out_e[cur]);
    ring_d.push_back(diag[cur]);
    // next face: the one whose out edge is this face's in edge
    int nxt = -1;
    for (int j = 0; j < n; ++j)
      if (!used[j] && out_e[j] == in_e[cur]) nxt = j;
    if (nxt < 0) {
      if (step != n - 1) return false;
      break;
    }
    cur = nxt;
  }
  if (static_cast<int>(ring_e.size()) != n) return false;
  // ring_e[j] and ring_e[j+1] bound face j (ring_d[j]).
  int dart = -1;
  for (int j = 0; j < n; ++j)
    if (L.edge_sharpness[ring_e[j]] > 0) dart = j;
  if (dart < 0) return false;
  // l indexes: 0 = v, 1 + j = e_j, 1 + n + j = d_j
  const int m = 2 * n + 1;
  std::vector<double> l(m, 0.0), nl(m);
  const QuadLimitMask q = smooth_limit_mask_quads(n);
  l[0] = q.vertex;
  for (int j = 0; j < n; ++j) {
    l[1 + j] = q.edge;
    l[1 + n + j] = q.diagonal;
  }
  const SmoothVertexMask sm = smooth_vertex_mask(n);
  for (int it = 0; it < 200; ++it) {
    std::fill(nl.begin(), nl.end(), 0.0);
    auto add_face = [&](int j, double w) {  // f'_j = (v + e_j + e_{j+1} + d_j) / 4
      nl[0] += 0.25 * w;
      nl[1 + j] += 0.25 * w;
      nl[1 + (j + 1) % n] += 0.25 * w;
      nl[1 + n + j] += 0.25 * w;
    };
    // v'
    nl[0] += l[0] * sm.vertex;
    for (int j = 0; j < n; ++j) {
      nl[1 + j] += l[0] * sm.edge;
      add_face(j, l[0] * sm.face);
    }
    // e'_j
    for (int j = 0; j < n; ++j) {
      const double w = l[1 + j];
      if (j == dart) {
        nl[0] += 0.5 * w;
        nl[1 + j] += 0.5 * w;
      } else {
        nl[0] += 0.25 * w;
        nl[1 + j] += 0.25 * w;
        add_face((j + n - 1) % n, 0.25 * w);
        add_face(j, 0.25 * w);
      }
    }
    // d'_j = f'_j
    for (int j = 0; j < n; ++j) add_face(j, l[1 + n + j]);
    double change = 0;
    for (int i = 0; i < m; ++i) change = std::max(change, std::fabs(nl[i] - l[i]));
    l.swap(nl);
    if (change < 1e-17) break;
  }
  row.clear();
  row.add(v, l[0]);
  for (int j = 0; j < n; ++j) {
    row.add(L.other_vertex(ring_e[j], v), l[1 + j]);
    row.add(ring_d[j], l[1 + n + j]);
  }
  row.merged();
  return true;
}

LimitClass limit_class(const Level& L, int v, CornerRule corner_rule) {
  LimitClass lc{VertexRule::Smooth, {-1, -1}, false};
  if (is_corner_vertex(L, v, corner_rule)) {
    lc.rule = VertexRule::Corner;
    return lc;
  }
  int n = 0;
  for (int e : L.edges_of(v)) {
    if (L.edge_sharpness[e] > 0) {
      if (n < 2) lc.crease[n] = L.other_vertex(e, v);
      ++n;
    }
  }
  lc.rule = rule_from_sharp_count(n);
  lc.dart = n == 1;
  return lc;
}

}  // namespace

bool has_nonquad_dart(const Level& L) {
  for (int v = 0; v < L.num_vertices; ++v) {
    if (L.vert_boundary[v] || L.vertex_sharpness(v) > 0) continue;  // (a corner is no dart)
    int n = 0;
    for (int e : L.edges_of(v)) n += L.edge_sharpness[e] > 0 ? 1 : 0;
    if (n != 1) continue;
    for (int f : L.faces_of(v))
      if (L.face_size(f) != 4) return true;
  }
  return false;
}

void limit_row(const Level& L, int v, CornerRule corner_rule, RowBuilder& row) {
  row.clear();
  const LimitClass lc = limit_class(L, v, corner_rule);
  switch (lc.rule) {
    case VertexRule::Corner:
      row.add(v, 1.0);
      break;
    case VertexRule::Crease:
      row.add(v, kCreaseLimitVertex);
      row.add(lc.crease[0], kCreaseLimitNeighbour);
      row.add(lc.crease[1], kCreaseLimitNeighbour);
      break;
    case VertexRule::Smooth: {
      if (lc.dart && dart_limit_row(L, v, row)) return;
      const int n = L.vert_valence(v);
      const SmoothLimitMask m = smooth_limit_mask(n);
      row.add(v, m.vertex);
      for (int e : L.edges_of(v)) row.add(L.other_vertex(e, v), m.edge);
      for (int f : L.faces_of(v)) {
        const double w = m.centroid / L.face_size(f);
        for (int u : L.face(f)) row.add(u, w);
      }
      break;
    }
  }
  row.merged();
}

namespace {

// The limit of one vertex (shared by apply_limit and apply_limit_subset so
// both produce the same bits). acc and cen hold `width` doubles of scratch.
// W > 0: the width is W, known at compile time (the shading surfaces' 3 and
// 6 channels, the vector export's 5: xy + colour): the same operations in the same order as W = 0 (any width),
// only without the loop overhead and the scratch in memory.
template <int W>
void limit_vertex(const Level& L, CornerRule corner_rule, int v, const double* src, int ss, double* dst, int ds,
                  int width_arg, double* acc_arg, double* cen_arg, RowBuilder& dart_row) {
  const int width = W > 0 ? W : width_arg;
  double acc_local[W > 0 ? W : 1], cen_local[W > 0 ? W : 1];
  double* acc = W > 0 ? acc_local : acc_arg;
  double* cen = W > 0 ? cen_local : cen_arg;
  const double* me = src + static_cast<size_t>(v) * ss;
  double* out = dst + static_cast<size_t>(v) * ds;
  const LimitClass lc = limit_class(L, v, corner_rule);
  if (lc.rule == VertexRule::Corner) {
    for (int k = 0; k < width; ++k) out[k] = me[k];
  } else if (lc.rule == VertexRule::Crease) {
    const double* a = src + static_cast<size_t>(lc.crease[0]) * ss;
    const double* b = src + static_cast<size_t>(lc.crease[1]) * ss;
    for (int k = 0; k < width; ++k) out[k] = kCreaseLimitVertex * me[k] + kCreaseLimitNeighbour * (a[k] + b[k]);
  } else if (lc.dart && dart_limit_row(L, v, dart_row)) {
    for (int k = 0; k < width; ++k) out[k] = 0;
    for (const auto& [i, w] : dart_row.merged()) {
      const double* o = src + static_cast<size_t>(i) * ss;
      for (int k = 0; k < width; ++k) out[k] += w * o[k];
    }
  } else {
    const int n = L.vert_valence(v);
    const SmoothLimitMask m = smooth_limit_mask(n);
    for (int k = 0; k < width; ++k) acc[k] = 0;
    for (int e : L.edges_of(v)) {
      const double* o = src + static_cast<size_t>(L.other_vertex(e, v)) * ss;
      for (int k = 0; k < width; ++k) acc[k] += o[k];
    }
    for (int k = 0; k < width; ++k) out[k] = m.vertex * me[k] + m.edge * acc[k];
    for (int k = 0; k < width; ++k) acc[k] = 0;
    for (int f : L.faces_of(v)) {
      for (int k = 0; k < width; ++k) cen[k] = 0;
      for (int u : L.face(f)) {
        const double* o = src + static_cast<size_t>(u) * ss;
        for (int k = 0; k < width; ++k) cen[k] += o[k];
      }
      const double inv = 1.0 / L.face_size(f);
      for (int k = 0; k < width; ++k) acc[k] += cen[k] * inv;
    }
    for (int k = 0; k < width; ++k) out[k] += m.centroid * acc[k];
  }
}

// Calls f(std::integral_constant<int, W>) for the widths that have their
// own instance of limit_vertex, else with W = 0.
template <class F>
void with_limit_width(int width, F&& f) {
  switch (width) {
    case 3: f(std::integral_constant<int, 3>{}); break;
    case 5: f(std::integral_constant<int, 5>{}); break;
    case 6: f(std::integral_constant<int, 6>{}); break;
    default: f(std::integral_constant<int, 0>{}); break;
  }
}

}  // namespace

void apply_limit(const Level& L, CornerRule corner_rule, const double* src, int ss, double* dst, int ds, int width,
                 int threads) {
  with_limit_width(width, [&](auto w) {
    for_range(threads, L.num_vertices, kEvalGrain, [&](int v0, int v1) {
      std::vector<double> acc(width), cen(width);
      RowBuilder dart_row;
      for (int v = v0; v < v1; ++v)
        limit_vertex<decltype(w)::value>(L, corner_rule, v, src, ss, dst, ds, width, acc.data(), cen.data(), dart_row);
      progress_add(v1 - v0);  // (core/progress.h: to the caller's stage, if any)
    });
  });
}

void apply_limit_subset(const Level& L, CornerRule corner_rule, std::span<const int> verts, const double* src, int ss,
                        double* dst, int ds, int width, int threads) {
  with_limit_width(width, [&](auto w) {
    for_range(threads, static_cast<int>(verts.size()), kEvalGrain, [&](int i0, int i1) {
      std::vector<double> acc(width), cen(width);
      RowBuilder dart_row;
      for (int i = i0; i < i1; ++i)
        limit_vertex<decltype(w)::value>(L, corner_rule, verts[i], src, ss, dst, ds, width, acc.data(), cen.data(), dart_row);
    });
  });
}

void limit_dependents(const Level& L, std::span<const int> changed, std::vector<int>& out) {
  const size_t first = out.size();
  for (int s : changed)
    for (int f : L.faces_of(s))
      for (int u : L.face(f)) out.push_back(u);
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  out.erase(std::unique(out.begin() + static_cast<std::ptrdiff_t>(first), out.end()), out.end());
}

}  // namespace surf2d
