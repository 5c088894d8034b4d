#pragma once
// Test helpers of the vector export: the exporter's level values, patch
// evaluation, and the dense check of a surface against the exact limit at
// points the exporter does not check (patch_at() finds the covering patch,
// also inside coarse faces).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/color.h"
#include "interchange/colour_difference.h"
#include "interchange/vector_surface.h"
#include "subdivide/patches.h"
#include "subdivide/refiner.h"

namespace surf2d::test {

inline /// Level values (xy + working colour) of the report's level, as the exporter sees them.
std::vector<double> level_values(const Refiner& r, const Mesh& m, int k) {
  const auto pos = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, k);
  const auto col = r.evaluate(Channel::Color, Refiner::control_colors(m), 3, k);
  std::vector<double> out(5 * static_cast<size_t>(r.num_vertices(k)));
  for (int v = 0; v < r.num_vertices(k); ++v) {
    out[5 * v] = pos[2 * v];
    out[5 * v + 1] = pos[2 * v + 1];
    for (int c = 0; c < 3; ++c) out[5 * v + 2 + c] = col[3 * v + c];
  }
  return out;
}

inline Vec2 patch_position(const TensorPatches& P, long long p, double s, double t) {
  const double su = 1 - s, sv = 1 - t;
  const double bu[4] = {su * su * su, 3 * s * su * su, 3 * s * s * su, s * s * s};
  const double bv[4] = {sv * sv * sv, 3 * t * sv * sv, 3 * t * t * sv, t * t * t};
  Vec2 q{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) q = q + (bv[r] * bu[c]) * P.point(p, r, c);
  return q;
}

inline std::array<double, 3> patch_bilinear(const TensorPatches& P, long long p, double s, double t) {
  const float* c = P.rgb.data() + 12 * p;
  std::array<double, 3> out{};
  for (int k = 0; k < 3; ++k)
    out[k] = (1 - s) * (1 - t) * c[k] + s * (1 - t) * c[3 + k] + s * t * c[6 + k] + (1 - s) * t * c[9 + k];
  return out;
}

inline Lab shown(const double* working, ColorSpace space) {
  auto s = working_to_srgb({working[0], working[1], working[2]}, space);
  return srgb_to_lab(s);
}

struct DenseCheck {
  double worst_color = 0;     ///< CIEDE2000, covering patch's bilinear colour vs the exact limit
  double worst_position = 0;  ///< patch position vs the exact limit position
};

/// At 9 x 9 parameter points of every exact face of the patch level (not the
/// points the exporter checks): the covering patch's bilinear colour against
/// the exact limit colour, and its position against the limit position.
inline DenseCheck dense_check(const Mesh& m, const VectorSurface& s, RefineOptions ro) {
  const VectorExportReport& rep = s.report;
  ro.levels = rep.level;
  Refiner r(m, ro);
  const Level& L = r.level_with_adjacency(rep.level);
  const auto vals = level_values(r, m, rep.level);
  const BezierPatches P = build_patches(L, ro.corner_rule, vals.data(), 5, 5);
  std::vector<int> exact;
  for (int f = 0; f < L.num_faces(); ++f)
    if (P.exact[f]) exact.push_back(f);
  EXPECT_EQ(static_cast<int>(exact.size()), rep.exact_faces);
  EXPECT_EQ(static_cast<int>(s.faces.size()), L.num_faces());
  if (static_cast<int>(s.faces.size()) != L.num_faces()) return {1e9, 1e9};
  const auto samples = sample_limit(L, ro.corner_rule, vals.data(), 5, 5, exact, 3);
  DenseCheck out;
  for (size_t t = 0; t < exact.size(); ++t) {
    for (int j = 0; j <= 8; ++j)
      for (int i = 0; i <= 8; ++i) {
        // (patch_at: a face inside a coarse face is covered by its parent's patch)
        const PatchAt at = patch_at(s, exact[t], i / 8.0, j / 8.0);
        const double su = at.s, sv = at.t;
        const long long p = at.patch;
        const double* truth = samples.data() + ((t * 9 + j) * 9 + i) * 5;
        const Vec2 q = patch_position(s.patches, p, su, sv);
        out.worst_position = std::max(out.worst_position, std::hypot(q.x - truth[0], q.y - truth[1]));
        out.worst_color = std::max(out.worst_color, delta_e2000(srgb_to_lab(patch_bilinear(s.patches, p, su, sv)),
                                                                shown(truth + 2, m.space)));
      }
  }
  return out;
}

}  // namespace surf2d::test
