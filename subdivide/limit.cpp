#include "subdivide/limit.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <vector>

#include "subdivide/evaluate.h"
#include "subdivide/rules.h"

namespace surf2d {

bool has_semi_sharp_edges(const Level& L) { return max_finite_sharpness(L) > 0; }

double max_finite_sharpness(const Level& L) {
  double m = 0;
  for (double s : L.edge_sharpness)
    if (std::isfinite(s) && s > m) m = s;
  return m;
}

namespace {

struct LimitClass {
  VertexRule rule;
  int crease[2];
};

LimitClass limit_class(const Level& L, int v, CornerRule corner_rule) {
  LimitClass lc{VertexRule::Smooth, {-1, -1}};
  if (is_sharp_corner(L, v, corner_rule)) {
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
  return lc;
}

}  // namespace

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

void apply_limit(const Level& L, CornerRule corner_rule, const double* src, int ss, double* dst, int ds, int width,
                 bool serial) {
  auto body = [&](int v0, int v1) {
    std::vector<double> acc(width), cen(width);
    for (int v = v0; v < v1; ++v) {
      const double* me = src + static_cast<size_t>(v) * ss;
      double* out = dst + static_cast<size_t>(v) * ds;
      const LimitClass lc = limit_class(L, v, corner_rule);
      if (lc.rule == VertexRule::Corner) {
        for (int k = 0; k < width; ++k) out[k] = me[k];
      } else if (lc.rule == VertexRule::Crease) {
        const double* a = src + static_cast<size_t>(lc.crease[0]) * ss;
        const double* b = src + static_cast<size_t>(lc.crease[1]) * ss;
        for (int k = 0; k < width; ++k) out[k] = kCreaseLimitVertex * me[k] + kCreaseLimitNeighbour * (a[k] + b[k]);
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
  };
  const int V = L.num_vertices;
  if (serial || V <= kEvalGrain) body(0, V);
  else
    tbb::parallel_for(tbb::blocked_range<int>(0, V, kEvalGrain),
                      [&](const tbb::blocked_range<int>& r) { body(r.begin(), r.end()); });
}

}  // namespace surf2d
