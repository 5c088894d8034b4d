// Per-face patch levels of the vector export (VectorExportOptions::
// adaptive_levels, interchange/vector_adaptive.cpp): fewer patches than one
// level, the same colour bound against the exact limit, no crack at the
// T-junctions, serial == parallel. The viewers' side is test_clients_adaptive.cpp.
#include <gtest/gtest.h>

#include <cstring>
#include <map>

#include "dense_check.h"
#include "interchange/vector_surface.h"
#include "one_ev_mesh.h"
#include "t_junctions.h"

using namespace surf2d;

namespace {

VectorSurface build(const Mesh& m, const RefineOptions& ro, bool adaptive, int threads = 0) {
  VectorExportOptions o;
  o.level = 2;  // (Catmull-Clark: level 0 would do; two levels leave level 1 for the coarse faces)
  o.adaptive_levels = adaptive;
  o.threads = threads;
  return build_vector_surface(m, Edits{}, ro, o);
}

/// Inner patch sides seen once (not on the outline) that are not covered
/// exactly by other once-seen sides (t_junctions.h), and the T-junction sides found.
std::pair<int, int> uncovered_sides(const VectorSurface& s) {
  std::map<std::array<double, 4>, std::vector<test::Cubic>> by_ends;
  auto key = [](Vec2 a, Vec2 b) {
    std::array<double, 4> k{a.x, a.y, b.x, b.y}, r{b.x, b.y, a.x, a.y};
    return std::min(k, r);
  };
  constexpr int kR[4][4] = {{0, 0, 0, 0}, {0, 1, 2, 3}, {3, 3, 3, 3}, {3, 2, 1, 0}};
  constexpr int kC[4][4] = {{0, 1, 2, 3}, {3, 3, 3, 3}, {3, 2, 1, 0}, {0, 0, 0, 0}};
  for (long long p = 0; p < s.patches.size(); ++p)
    for (int e = 0; e < 4; ++e) {
      test::Cubic c;
      for (int k = 0; k < 4; ++k) c[k] = s.patches.point(p, kR[e][k], kC[e][k]);
      by_ends[key(c[0], c[3])].push_back(c);
    }
  for (const auto& loop : s.outline)
    for (size_t k = 0; k + 3 < loop.size(); k += 3) by_ends.erase(key(loop[k], loop[k + 3]));
  std::vector<test::Cubic> once;
  for (const auto& [k, list] : by_ends)
    if (list.size() == 1) once.push_back(list[0]);
  const test::OnceSides sides =
      test::explain_once_sides(once, 1e-9 * std::max(s.bounds.x1 - s.bounds.x0, s.bounds.y1 - s.bounds.y0));
  return {sides.uncovered(), sides.t_sides};
}

}  // namespace

TEST(AdaptiveLevels, OneExtraordinaryVertexNeedsFewerPatchesWithinTheBound) {
  const Mesh m = test::one_extraordinary_vertex();
  const RefineOptions ro = test::catmull_clark();
  const VectorSurface one = build(m, ro, false), adaptive = build(m, ro, true);
  ASSERT_TRUE(one.report.met) << one.report.summary();
  ASSERT_TRUE(adaptive.report.met) << adaptive.report.summary();
  EXPECT_EQ(one.report.coarse_faces, 0);
  EXPECT_GT(adaptive.report.coarse_faces, 50) << adaptive.report.summary();
  EXPECT_GT(adaptive.report.approximate_faces, 0) << "the extraordinary vertex's faces are approximated";
  // Fewer patches, the strips under the T-junctions included.
  const long long written = adaptive.patches.size() + adaptive.underlay.size();
  EXPECT_LT(written, one.patches.size() * 3 / 4) << adaptive.report.summary() << " vs " << one.report.summary();
  EXPECT_GT(adaptive.underlay.size(), 0);
  // The stated bound holds against the exact limit at 9 x 9 points per exact
  // face (coarse faces' points included: their parents' patches cover them).
  for (const VectorSurface* s : {&one, &adaptive}) {
    EXPECT_LE(s->report.color_error, 1.0);
    const test::DenseCheck dc = test::dense_check(m, *s, ro);
    EXPECT_LE(dc.worst_color, 1.02) << s->report.summary();
    EXPECT_GT(dc.worst_color, 0.2) << "the bound should be used";
    EXPECT_LT(dc.worst_position, 1e-9) << "a coarse patch is the same surface as its children";
  }
  // No crack: every inner side is shared or a T-junction side covered
  // exactly by the fine sides beside it.
  const auto [uncovered, t_sides] = uncovered_sides(adaptive);
  EXPECT_EQ(uncovered, 0);
  EXPECT_GT(t_sides, 0);
  EXPECT_EQ(uncovered_sides(one).first, 0);
  std::cerr << "one level: " << one.report.summary() << "\nadaptive:  " << adaptive.report.summary() << "; "
            << adaptive.underlay.size() << " strips, " << t_sides << " T-junction sides\n";
}

TEST(AdaptiveLevels, SerialEqualsParallelAndCoarseFacesAreLocated) {
  const Mesh m = test::one_extraordinary_vertex(5);
  const RefineOptions ro = test::catmull_clark();
  const VectorSurface a = build(m, ro, true, 1), b = build(m, ro, true, 2);
  ASSERT_GT(a.report.coarse_faces, 0);
  ASSERT_EQ(a.patches.xy.size(), b.patches.xy.size());
  EXPECT_EQ(std::memcmp(a.patches.xy.data(), b.patches.xy.data(), a.patches.xy.size() * 8), 0);
  EXPECT_EQ(std::memcmp(a.patches.rgb.data(), b.patches.rgb.data(), a.patches.rgb.size() * 4), 0);
  ASSERT_EQ(a.underlay.xy.size(), b.underlay.xy.size());
  EXPECT_EQ(std::memcmp(a.underlay.xy.data(), b.underlay.xy.data(), a.underlay.xy.size() * 8), 0);
  // Faces inside a coarse face write nothing; their carrier writes one patch;
  // patch_at maps the four children's corners onto the parent's corners.
  int carriers = 0, empty = 0;
  for (size_t f = 0; f < a.faces.size(); ++f) {
    if (a.faces[f].a == 0) {
      ++empty;
      EXPECT_EQ(a.faces[f].b, 0);
      for (int side = 0; side < 4; ++side) EXPECT_EQ(a.neighbors[f][side], -1);
      continue;
    }
    if (f + 1 < a.faces.size() && a.faces[f + 1].a == 0) {
      ++carriers;
      EXPECT_EQ(a.faces[f].a * a.faces[f].b, 1);
      for (int i = 0; i < 4; ++i) {  // child i's corner 0 is the parent's corner i
        const PatchAt at = patch_at(a, static_cast<int>(f) + i, 0, 0);
        EXPECT_EQ(at.patch, a.faces[f].first);
        const double cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
        EXPECT_DOUBLE_EQ(at.s, cu[i]);
        EXPECT_DOUBLE_EQ(at.t, cv[i]);
        const PatchAt mid = patch_at(a, static_cast<int>(f) + i, 1, 1);  // every child's corner 2: the parent's centre
        EXPECT_DOUBLE_EQ(mid.s, 0.5);
        EXPECT_DOUBLE_EQ(mid.t, 0.5);
      }
    }
  }
  EXPECT_EQ(carriers, a.report.coarse_faces);
  EXPECT_EQ(empty, 3 * a.report.coarse_faces);
  EXPECT_THROW(patch_at(a, -1, 0, 0), ArgumentError);
}
