// The defaults of `offset` are safe (issue #10): on tightly wound spirals,
// nested (interleaved) double spirals and zig-zags whose extents exceed the
// gaps between their turns — where Solution 2 without its fold fix writes
// meshes that overlap — the DEFAULT options of both solutions, exact and
// raster, give control meshes that satisfy Conditions 1 and 2 (checked again
// independently of the construction).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "offset/check.h"
#include "offset/offset.h"
#include "random_drawings.h"

using namespace surf2d;
using namespace surf2d::offset;
using namespace surf2d::offset::testing;

namespace {

enum TightKind { kTightSpiral, kDoubleSpiral, kZigZag, kTightKinds };
const char* tight_name(int k) {
  static const char* names[] = {"tight spiral", "double spiral", "zig-zag"};
  return names[k];
}

/// Points of an Archimedean spiral r = a + b t around c (t from t0 over
/// `turns` turns), `n` points.
std::vector<Vec2> spiral_points(Vec2 c, double a, double b, double turns, double phase, int n, bool cw) {
  std::vector<Vec2> p;
  for (int j = 0; j < n; ++j) {
    const double t = 0.6 + 2 * turns * std::numbers::pi * j / (n - 1);
    const double ang = (cw ? -1 : 1) * t + phase;
    p.push_back({c.x + (a + b * t) * std::cos(ang), c.y + (a + b * t) * std::sin(ang)});
  }
  return p;
}

/// A drawing of one tight shape with extents larger than its gaps (so that
/// the construction itself has to keep the meshes apart), validated.
Drawing tight_drawing(Gen& g, int kind, double* gap_out) {
  for (;;) {
    Drawing d;
    d.domain = {0, 0, 200, 200};
    const Vec2 c{g.u(90, 110), g.u(90, 110)};
    double gap = 0;
    switch (kind) {
      case kTightSpiral: {
        const double b = g.u(0.6, 1.6);  // gap between turns 2 pi b: 3.8 .. 10
        gap = 2 * std::numbers::pi * b;
        const double turns = g.u(2.5, 5);
        d.curves.push_back(g.curve(spiral_points(c, g.u(1, 4), b, turns, g.u(0, 6.3), g.i(40, 90), g.u(0, 1) < 0.5), false));
        break;
      }
      case kDoubleSpiral: {  // two interleaved spirals: each turn of one lies between two of the other
        const double b = g.u(1.0, 2.0), turns = g.u(2, 3.5), ph = g.u(0, 6.3);
        gap = std::numbers::pi * b;
        const bool cw = g.u(0, 1) < 0.5;
        const int n = g.i(40, 70);
        d.curves.push_back(g.curve(spiral_points(c, 3, b, turns, ph, n, cw), false));
        d.curves.push_back(g.curve(spiral_points(c, 3, b, turns, ph + std::numbers::pi, n, cw), false));
        break;
      }
      default: {  // zig-zag: an open polyline of sharp alternating turns, teeth `gap` apart
        gap = g.u(3, 10);
        const double depth = g.u(15, 50);
        const int teeth = g.i(5, 14);
        std::vector<Vec2> p;
        const double x0 = c.x - teeth * gap / 2;
        for (int k = 0; k <= teeth; ++k) p.push_back({x0 + k * gap, c.y + (k % 2 ? depth / 2 : -depth / 2)});
        d.curves.push_back(g.curve(p, false));
        break;
      }
    }
    for (auto& cv : d.curves)
      for (int s = 0; s < 2; ++s)
        for (auto& a : cv.attributes[s]) a.extent = gap * g.u(1.5, 6);  // well beyond the gap
    bool inside = true;
    for (const auto& cv : d.curves)
      for (Vec2 p : cv.curve.points) inside = inside && p.x > 1 && p.y > 1 && p.x < 199 && p.y < 199;
    if (!inside) continue;
    try {
      validate_drawing(d);
    } catch (const InputError&) {
      continue;
    }
    *gap_out = gap;
    return d;
  }
}

/// The default options of `solution` (raster or exact) on `runs` tight
/// drawings of every kind: Conditions 1 and 2 hold.
void defaults_are_safe(Solution solution, bool raster, unsigned seed0, int runs) {
  int fixed = 0;
  for (int kind = 0; kind < kTightKinds; ++kind)
    for (int k = 0; k < runs; ++k) {
      const unsigned seed = seed0 + 1000 * kind + k;
      Gen g(seed);
      double gap = 0;
      const Drawing d = tight_drawing(g, kind, &gap);
      OffsetOptions o;  // the defaults, as the CLI uses them
      o.solution = solution;
      o.raster = raster;
      const OffsetResult r = make_control_meshes(d, o);
      const CheckReport check = check_control_meshes(r.meshes);
      ASSERT_TRUE(check.ok()) << tight_name(kind) << ", seed " << seed << ", solution " << static_cast<int>(solution)
                              << (raster ? " raster" : " exact") << ", gap " << gap << ":\n"
                              << check.describe() << drawing_to_json(d);
      EXPECT_TRUE(r.check.ok()) << "the result's own check disagrees, seed " << seed;
      fixed += r.safety_net_columns > 0;
    }
  std::cout << "[ info ] solution " << static_cast<int>(solution) << (raster ? " raster" : " exact") << ": "
            << kTightKinds * runs << " tight drawings, Conditions 1 and 2 hold; " << fixed
            << " needed the final check-and-shrink\n";
}

TEST(DefaultsOnTightShapes, Solution1Exact) { defaults_are_safe(Solution::Rays, false, 71000, 30); }
TEST(DefaultsOnTightShapes, Solution1Raster) { defaults_are_safe(Solution::Rays, true, 72000, 15); }
TEST(DefaultsOnTightShapes, Solution2Exact) { defaults_are_safe(Solution::Particles, false, 73000, 30); }
TEST(DefaultsOnTightShapes, Solution2Raster) { defaults_are_safe(Solution::Particles, true, 74000, 15); }

TEST(DefaultsOnTightShapes, WithoutTheFoldFixSolution2Overlaps) {
  // The reason for the default: the same drawings fold without it (so the
  // tests above exercise the fix, not easy cases).
  int folded = 0, runs = 0;
  for (int kind = 0; kind < kTightKinds; ++kind)
    for (int k = 0; k < 6; ++k, ++runs) {
      Gen g(73000 + 1000 * kind + k);
      double gap = 0;
      const Drawing d = tight_drawing(g, kind, &gap);
      OffsetOptions o;
      o.solution = Solution::Particles;
      o.fix_folds = false;
      folded += !check_control_meshes(make_control_meshes(d, o).meshes).ok();
    }
  std::cout << "[ info ] without the fold fix, " << folded << " of " << runs << " tight drawings fold\n";
  EXPECT_GT(folded, runs / 3);
}

}  // namespace
