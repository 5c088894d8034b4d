// The offset property tests on copies of the random drawings placed
// elsewhere (tests/meshes/transform.h): scaled by 2^27 and 2^-27 (exact in
// binary), by 1e8 and 1e-8, and translated far from the origin.
//
// * Every placement: the placed drawing is accepted and the properties of
//   test_properties.cpp hold on it: Solution 1's meshes satisfy Conditions 1
//   and 2 without the safety net; whatever Solution 2's meshes fold is
//   flagged (a warning).
// * Exact scalings, Solution 1 (exact and raster): the control meshes are
//   the scaled control meshes of the original, bit for bit (every tolerance
//   of its construction is relative to the drawing's size). Compared with TBB limited to one thread: with more, the results
//   are not bit-reproducible from run to run under load (the last bits of a
//   few Solution 1 columns vary), a separate issue.
// * Rounded placements, and Solution 2 under any scaling: the meshes are not
//   always the placed meshes. The construction is discontinuous where a ray
//   meets a Voronoi vertex or a particle a ridge exactly, so a change of the
//   input in its last bits (the rounding of the placement; in raster mode
//   also the float distances of the grid) moves a column there. Solution 2
//   raster's tracing has tolerances with an absolute part (distance/trace.cpp:
//   1e-6 * (1 + d) in the hill-climb, 1e-12 * (1 + x) in the gradient
//   tracing); making them relative makes it exactly scale-covariant but moves
//   the columns of four examples (up to 0.56 units), so it is left to a
//   change that may alter outputs. Solution 2 exact differs on about 1
//   drawing in 6 even when scaled by 2 (not yet explained: the diagram and
//   the traversal alone are exactly scale-invariant). The share of drawings
//   that give the placed meshes (within kUnits rounding units) is printed,
//   not asserted.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <iostream>
#include <sstream>

#include "offset/check.h"
#include "offset/offset.h"
#include "random_drawings.h"
#include "tests/meshes/transform.h"

using namespace surf2d;
using namespace surf2d::offset;
using namespace surf2d::offset::testing;

namespace {

Drawing placed(Drawing d, const test::Placement& t) {
  for (auto& c : d.curves) {
    for (Vec2& p : c.curve.points) p = t.apply(p);
    for (int s = 0; s < 2; ++s)
      for (auto& a : c.attributes[s]) a.extent *= t.scale;  // inf stays inf
  }
  if (!d.domain.empty()) {
    const Vec2 lo = t.apply({d.domain.x0, d.domain.y0}), hi = t.apply({d.domain.x1, d.domain.y1});
    d.domain = Box2{lo.x, lo.y, hi.x, hi.y};
  }
  for (auto& b : d.barriers)
    for (Vec2& p : b) p = t.apply(p);
  for (auto& [a, b] : d.mask_segments) a = t.apply(a), b = t.apply(b);
  return d;
}

OffsetOptions placed(OffsetOptions o, const test::Placement& t) {
  if (o.pixel > 0) o.pixel *= t.scale;
  if (o.threshold >= 0) o.threshold *= t.scale;
  return o;
}

double magnitude(const OffsetResult& r) {
  double m = 0;
  for (const ControlMesh& c : r.meshes)
    for (Vec2 p : c.mesh.positions) m = std::max({m, std::fabs(p.x), std::fabs(p.y)});
  return m;
}

/// Largest position difference between `b` and `a` placed by `t`, in
/// rounding units (eps * placed magnitude); -1 when the meshes differ in
/// number, names or faces.
double difference(const OffsetResult& a, const OffsetResult& b, const test::Placement& t) {
  if (a.meshes.size() != b.meshes.size()) return -1;
  const double unit = 0x1p-52 * (t.scale * magnitude(a) + std::fabs(t.shift.x) + std::fabs(t.shift.y));
  double worst = 0;
  for (size_t i = 0; i < a.meshes.size(); ++i) {
    const ControlMesh &ma = a.meshes[i], &mb = b.meshes[i];
    if (ma.name != mb.name || ma.mesh.face_offsets != mb.mesh.face_offsets ||
        ma.mesh.face_vertices != mb.mesh.face_vertices || ma.mesh.num_vertices() != mb.mesh.num_vertices())
      return -1;
    for (int v = 0; v < ma.mesh.num_vertices(); ++v) {
      const Vec2 want = t.apply(ma.mesh.positions[v]), got = mb.mesh.positions[v];
      worst = std::max({worst, std::fabs(want.x - got.x) / unit, std::fabs(want.y - got.y) / unit});
      if (ma.heights[v] != mb.heights[v]) worst = std::max(worst, std::fabs(ma.heights[v] - mb.heights[v]) / (0x1p-52 * (1 + std::fabs(ma.heights[v]))));
    }
  }
  return worst;
}

/// Rounding units within which a rounded placement counts as giving the
/// placed meshes: rays, Voronoi vertices and column points take a few dozen
/// operations each on inputs that are themselves rounded once.
constexpr double kUnits = 1e4;

struct Case {
  Drawing drawing;
  OffsetOptions options;
};

std::vector<Case> cases(Solution solution, bool raster, unsigned seed0, int runs) {
  std::vector<Case> out;
  for (int k = 0; k < runs; ++k) {
    Gen g(seed0 + k);
    Case c{g.drawing(), {}};
    for (auto& cv : c.drawing.curves)
      for (int s = 0; s < 2; ++s)
        for (auto& a : cv.attributes[s]) a.extent = g.u(0, 1) < 0.2 ? INFINITY : g.u(0, 60);
    c.options.solution = solution;
    c.options.raster = raster;
    c.options.pixel = 0.5;
    c.options.threshold = solution == Solution::Rays && g.u(0, 1) < 0.5 ? g.u(2, 30) : -1;
    out.push_back(std::move(c));
  }
  return out;
}

void scale_batch(Solution solution, bool raster, unsigned seed0, int runs) {
  const std::vector<Case> all = cases(solution, raster, seed0, runs);
  std::vector<OffsetResult> base;
  for (const Case& c : all) base.push_back(make_control_meshes(c.drawing, c.options));
  const std::string mode = std::string(solution == Solution::Rays ? "Solution 1" : "Solution 2") +
                           (raster ? " raster" : " exact");
  const bool exactly_covariant = solution == Solution::Rays;
  std::vector<test::Placement> every = test::exact_placements();
  every.insert(every.end(), test::placements().begin(), test::placements().end());
  for (size_t pi = 0; pi < every.size(); ++pi) {
    const test::Placement& t = every[pi];
    const bool exact = pi < test::exact_placements().size();
    std::vector<unsigned> moved_seeds;
    double worst = 0;
    for (size_t k = 0; k < all.size(); ++k) {
      const std::string what = mode + ", seed " + std::to_string(seed0 + k) + ", " + t.name;
      OffsetOptions o = placed(all[k].options, t);
      const OffsetResult moved = make_control_meshes(placed(all[k].drawing, t), o);
      const CheckReport check = check_control_meshes(moved.meshes);
      if (solution == Solution::Rays) {
        EXPECT_TRUE(check.ok()) << what << "\n" << check.describe();
        EXPECT_EQ(moved.safety_net_columns, 0) << what;
      } else if (!check.ok()) {
        bool warned = false;
        for (const auto& w : moved.warnings) warned = warned || w.find("fold/overlap") != std::string::npos;
        EXPECT_TRUE(warned) << what << ": a fold that is not flagged";
      }
      if (exact && exactly_covariant) {
        const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        const OffsetResult a = make_control_meshes(all[k].drawing, all[k].options);
        const OffsetResult b = make_control_meshes(placed(all[k].drawing, t), o);
        ASSERT_EQ(difference(a, b, t), 0.0) << what << ": not the scaled meshes";
      }
      const double d = difference(base[k], moved, t);
      if (d >= 0 && d <= kUnits) worst = std::max(worst, d);
      else moved_seeds.push_back(seed0 + static_cast<unsigned>(k));
    }
    std::ostringstream names;
    for (unsigned s : moved_seeds) names << ' ' << s;
    std::cout << "[ info ] " << mode << ", " << t.name << ": " << all.size() - moved_seeds.size() << " of "
              << all.size() << " drawings give the placed meshes (worst " << worst << " rounding units); others:"
              << (moved_seeds.empty() ? " none" : names.str()) << "\n";
  }
}

}  // namespace

TEST(OffsetScale, Solution1Exact) { scale_batch(Solution::Rays, false, 1000, 60); }
TEST(OffsetScale, Solution1Raster) { scale_batch(Solution::Rays, true, 101000, 30); }
TEST(OffsetScale, Solution2Exact) { scale_batch(Solution::Particles, false, 5000, 60); }
TEST(OffsetScale, Solution2Raster) { scale_batch(Solution::Particles, true, 105000, 30); }
