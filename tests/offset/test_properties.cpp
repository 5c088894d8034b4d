// Property tests over random non-crossing curve sets (random_drawings.h:
// closed and open B-splines, spirals, nested shapes, narrow regions, corners,
// junctions, slope curves): Solution 1 satisfies Conditions 1 and 2 for any
// extents, by its construction alone (the final check-and-shrink safety net
// is counted and must not be needed); Solution 2 does for extents below the
// local feature size, and flags (warns about) every fold it produces
// otherwise, which the fold fix (the default) removes. Split into batches so ctest can run
// them in parallel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "offset/check.h"
#include "offset/offset.h"
#include "random_drawings.h"

using namespace surf2d;
using namespace surf2d::offset;
using namespace surf2d::offset::testing;

namespace {

/// Distance from p to the nearest control-polygon segment not incident to it.
double feature_size(const Drawing& d, int curve, int point) {
  const Vec2 p = d.curves[curve].curve.points[point];
  double best = INFINITY;
  for (size_t c = 0; c < d.curves.size(); ++c)
    for (const auto& s : control_polygon(d.curves[c].curve, static_cast<int>(c))) {
      if (s.a == p || s.b == p) continue;
      best = std::min(best, distance::segment_distance(s, p));
    }
  return best;
}

std::string dump(const Drawing& d) { return drawing_to_json(d); }

/// Solution 1 on `runs` random drawings with random extents (20 % infinite),
/// random threshold T (half of the runs): the output satisfies Conditions 1
/// and 2, and no drawing needed the safety net.
void solution1_batch(bool raster, unsigned seed0, int runs) {
  int needed = 0, shrunk = 0;
  std::array<int, kShapeKinds> made{};
  for (int k = 0; k < runs; ++k) {
    Gen g(seed0 + k);
    Drawing d = g.drawing();
    for (int s = 0; s < kShapeKinds; ++s) made[s] += g.made[s];
    for (auto& c : d.curves)
      for (int s = 0; s < 2; ++s)
        for (auto& a : c.attributes[s]) a.extent = g.u(0, 1) < 0.2 ? INFINITY : g.u(0, 150);
    OffsetOptions o;
    o.solution = Solution::Rays;
    o.raster = raster;
    o.pixel = 0.5;
    o.threshold = g.u(0, 1) < 0.5 ? g.u(2, 30) : -1;
    const OffsetResult r = make_control_meshes(d, o);
    // an independent re-check of the output
    const CheckReport check = check_control_meshes(r.meshes);
    ASSERT_TRUE(check.ok()) << "seed " << seed0 + k << " raster " << raster << "\n"
                            << check.describe() << dump(d);
    if (r.safety_net_columns > 0) {
      ++needed;
      shrunk += r.safety_net_columns;
      ADD_FAILURE() << "seed " << seed0 + k << " raster " << raster << ": the safety net shrank "
                    << r.safety_net_columns << " column(s)\n" << dump(d);
    }
  }
  std::cout << "[ info ] Solution 1 (" << (raster ? "raster" : "exact") << "), seeds " << seed0 << ".."
            << seed0 + runs - 1 << ": " << needed << " of " << runs << " drawings needed the safety net (" << shrunk
            << " columns); shapes:";
  for (int s = 0; s < kShapeKinds; ++s) std::cout << " " << shape_name(s) << " " << made[s];
  std::cout << "\n";
  for (int s = 0; s < kShapeKinds; ++s) EXPECT_GT(made[s], 0) << "no " << shape_name(s) << " shape generated";
  EXPECT_EQ(needed, 0);
}

/// Solution 2 with all extents 0.3 x the smallest local feature size of the
/// drawing: Conditions 1 and 2 hold without any fix.
void solution2_batch(bool raster, unsigned seed, int runs) {
  {
    for (int k = 0; k < runs; ++k) {
      Gen g(seed++);
      Drawing d = g.drawing();
      // Local feature size at Q_i: the distance to the nearest segment not
      // incident to Q_i, and, at a turn of the control polygon by the angle
      // theta between its legs, sin(theta / 2) times the shorter leg (there
      // the medial axis leaves Q_i along the bisector and the distance grows
      // only by sin(theta / 2) per unit length).
      double e = INFINITY;
      for (size_t c = 0; c < d.curves.size(); ++c) {
        const Curve& cv = d.curves[c].curve;
        const int n = static_cast<int>(cv.points.size());
        for (int i = 0; i < n; ++i) {
          e = std::min(e, 0.3 * feature_size(d, static_cast<int>(c), i));
          auto turn = [&](Vec2 a, Vec2 b) {
            const double theta = std::acos(std::clamp(dot(a, b) / (norm(a) * norm(b)), -1.0, 1.0));
            e = std::min(e, 0.3 * std::sin(theta / 2) * std::min(norm(a), norm(b)));
          };
          if (cv.closed || (i > 0 && i < n - 1)) {
            turn(cv.points[(i + n - 1) % n] - cv.points[i], cv.points[(i + 1) % n] - cv.points[i]);
            continue;
          }
          // a junction: the angles between this end's leg and the other curves' legs there
          const Vec2 leg = (i == 0 ? cv.points[1] : cv.points[n - 2]) - cv.points[i];
          for (size_t c2 = 0; c2 < d.curves.size(); ++c2) {
            const Curve& o = d.curves[c2].curve;
            const int m = static_cast<int>(o.points.size());
            if (c2 == c || o.closed) continue;
            if (o.points[0] == cv.points[i]) turn(leg, o.points[1] - o.points[0]);
            if (o.points[m - 1] == cv.points[i]) turn(leg, o.points[m - 2] - o.points[m - 1]);
          }
        }
      }
      // the raster variant resolves nothing below a few pixels (0.5 here)
      if (raster && e < 2.0) {
        --k;
        continue;
      }
      for (auto& c : d.curves)
        for (int s = 0; s < 2; ++s)
          for (auto& a : c.attributes[s]) a.extent = e;
      OffsetOptions o;
      o.solution = Solution::Particles;
      o.raster = raster;
      o.pixel = 0.5;
      o.max_angle = 180;
      o.fix_folds = false;  // below the local feature size nothing needs fixing
      const OffsetResult r = make_control_meshes(d, o);
      const CheckReport check = check_control_meshes(r.meshes);
      ASSERT_TRUE(check.ok()) << "run " << k << " raster " << raster << " e " << e << "\n"
                              << check.describe() << dump(d);
    }
  }
}

}  // namespace

TEST(PropertiesSolution1, ExactBatch1) { solution1_batch(false, 1000, 500); }
TEST(PropertiesSolution1, ExactBatch2) { solution1_batch(false, 1500, 500); }
TEST(PropertiesSolution1, ExactBatch3) { solution1_batch(false, 2000, 500); }
TEST(PropertiesSolution1, ExactBatch4) { solution1_batch(false, 2500, 500); }
TEST(PropertiesSolution1, RasterBatch1) { solution1_batch(true, 101000, 200); }
TEST(PropertiesSolution1, RasterBatch2) { solution1_batch(true, 101200, 200); }

TEST(PropertiesSolution2, ExactBelowTheLocalFeatureSize1) { solution2_batch(false, 5000, 200); }
TEST(PropertiesSolution2, ExactBelowTheLocalFeatureSize2) { solution2_batch(false, 5200, 200); }
TEST(PropertiesSolution2, RasterBelowTheLocalFeatureSize) { solution2_batch(true, 105000, 60); }

/// Solution 2 with random extents up to 80: whatever folds is flagged (a
/// warning and a failing check in the result), and --fix-folds removes it.
void solution2_flags(unsigned seed0, int runs) {
  int flagged = 0;
  for (int k = 0; k < runs; ++k) {
    Gen g(seed0 + k);
    Drawing d = g.drawing();
    for (auto& c : d.curves)
      for (int s = 0; s < 2; ++s)
        for (auto& a : c.attributes[s]) a.extent = g.u(0, 80);
    OffsetOptions o;
    o.solution = Solution::Particles;
    o.fix_folds = false;  // plain Solution 2 (the fix is the default)
    const OffsetResult r = make_control_meshes(d, o);
    const CheckReport check = check_control_meshes(r.meshes);
    if (!check.ok()) {
      ++flagged;
      bool warned = false;
      for (const auto& w : r.warnings) warned = warned || w.find("fold/overlap") != std::string::npos;
      EXPECT_TRUE(warned) << "run " << k;
      EXPECT_FALSE(r.check.ok());
      o.fix_folds = true;
      const OffsetResult f = make_control_meshes(d, o);
      ASSERT_TRUE(check_control_meshes(f.meshes).ok()) << "run " << k << "\n"
                                                       << check_control_meshes(f.meshes).describe() << dump(d);
    } else {
      EXPECT_TRUE(r.check.ok());
    }
  }
  std::cout << "[ info ] Solution 2 with random extents: " << flagged << " of " << runs << " drawings folded (flagged)\n";
}

TEST(PropertiesSolution2, FlagsItsFoldsAndFixesThem1) { solution2_flags(9000, 50); }
TEST(PropertiesSolution2, FlagsItsFoldsAndFixesThem2) { solution2_flags(9050, 50); }
