// The subdivision property tests on copies of the inputs scaled by 1e8 and
// 1e-8 and translated far from the origin (tests/meshes/transform.h): the
// refinement commutes with the placement (every scheme, creases, limit,
// limit projection) and the limit projection still interpolates the placed
// control points. Colours do not depend on positions, so they are the same
// bits; positions agree up to rounding, measured in units of one rounding
// of the placed magnitude (eps * (scale * extent + |shift|)).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "subdivide/refine.h"
#include "tests/meshes/meshes.h"
#include "tests/meshes/transform.h"

using namespace surf2d;

namespace {

std::vector<Mesh> random_meshes(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Mesh> out;
  for (int attempts = 0; static_cast<int>(out.size()) < count && attempts < 4 * count; ++attempts) {
    Mesh m = attempts % 3 == 0 ? test::random_fan_mesh(rng) : test::random_grid_mesh(rng, 2 + rng() % 4, 1 + rng() % 4);
    if (m.num_faces() == 0) continue;
    if (attempts % 2) test::add_creases(m);
    out.push_back(std::move(m));
  }
  return out;
}

double magnitude(const std::vector<Vec2>& ps) {
  double m = 0;
  for (Vec2 p : ps) m = std::max({m, std::fabs(p.x), std::fabs(p.y)});
  return m;
}

// Tolerances in rounding units: a level's value is a weighted sum of a few
// dozen parent values (<= 1 ulp each), levels compound it, and the limit
// masks add one more such sum. Seen (printed): at most 3 units when scaled,
// 20 when translated (the weights sum to 1 only up to rounding, which the
// shift multiplies); 64 allowed. The level-0 solve of catmull-clark's limit
// projection (a sparse LU) may amplify rounding by the condition number of
// the limit matrix: 256 allowed (20 seen).
constexpr double kUnits = 64, kSolveUnits = 256;

TEST(SubdivideScale, RefinementCommutesWithScalingAndTranslation) {
  const std::vector<Mesh> meshes = random_meshes(60, 77);
  for (const test::Placement& t : test::placements()) {
    double worst = 0, worst_solve = 0;
    for (Scheme s : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark})
      for (int variant = 0; variant < 3; ++variant)
        for (size_t mi = 0; mi < meshes.size(); ++mi) {
          RefineOptions o;
          o.scheme = s;
          o.levels = 3;
          o.limit = variant >= 1;
          o.interpolate_positions = variant == 2;
          const RefinedMesh a = refine(meshes[mi], o);
          const Mesh moved = test::placed(meshes[mi], t);
          const RefinedMesh b = refine(moved, o);
          const std::string what = t.name + ", " + to_string(s) + ", variant " + std::to_string(variant) + ", mesh " +
                                   std::to_string(mi);
          ASSERT_EQ(a.face_vertices, b.face_vertices) << what;
          ASSERT_EQ(0, std::memcmp(a.colors.data(), b.colors.data(), a.colors.size() * sizeof(a.colors[0]))) << what;
          const double unit = 0x1p-52 * (t.scale * magnitude(a.positions) + std::fabs(t.shift.x) + std::fabs(t.shift.y));
          const bool solve = s == Scheme::CatmullClark && o.interpolate_positions;
          double d = 0;
          for (int v = 0; v < a.num_vertices(); ++v) {
            const Vec2 want = t.apply(a.positions[v]);
            d = std::max({d, std::fabs(want.x - b.positions[v].x) / unit, std::fabs(want.y - b.positions[v].y) / unit});
          }
          ASSERT_LE(d, solve ? kSolveUnits : kUnits) << what;
          (solve ? worst_solve : worst) = std::max(solve ? worst_solve : worst, d);
          // Limit projection: the placed surface passes through the placed
          // control points (the property of test_properties.cpp, which holds
          // on meshes without creases; with creases the projection misses the
          // control points by up to ~1% of the mesh size, at every scale, a
          // limitation of the projection reported with this change).
          if (o.interpolate_positions && meshes[mi].sharpness.empty()) {
            const double cunit = 0x1p-52 * magnitude(moved.positions);
            for (int v = 0; v < moved.num_vertices(); ++v) {
              ASSERT_NEAR(b.positions[v].x, moved.positions[v].x, kSolveUnits * cunit) << what << " vertex " << v;
              ASSERT_NEAR(b.positions[v].y, moved.positions[v].y, kSolveUnits * cunit) << what << " vertex " << v;
            }
          }
        }
    std::cout << "[ info ] " << t.name << ": worst position difference " << worst << " rounding units ("
              << worst_solve << " with the catmull-clark limit-projection solve)\n";
  }
}

}  // namespace
