// Cornsweet surfaces (§7.3.3): the rational quadratic profile, the gain
// threshold step, the NURBS surface on Solution 1's meshes (its boundary is
// the fitted curve, its outer edge the B-spline of the outer points), and
// the tessellation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cornsweet/surfaces.h"
#include "tests/cornsweet/synthetic.h"

using namespace surf2d;
using namespace surf2d::cornsweet;

TEST(Profile, RationalQuadraticFromTheEdgeToTheExtent) {
  for (double w : {0.5, 0.8, 1.0, 2.0}) {
    EXPECT_NEAR(profile(0, w).f, 0, 1e-15);
    EXPECT_NEAR(profile(0, w).p, 1, 1e-15);
    EXPECT_NEAR(profile(1, w).f, 1, 1e-15);
    EXPECT_NEAR(profile(1, w).p, 0, 1e-15);
    double f0 = -1, p0 = 2;
    for (int k = 0; k <= 100; ++k) {
      const ProfilePoint q = profile(k / 100.0, w);
      EXPECT_GT(q.f, f0);  // moves outwards
      EXPECT_LT(q.p, p0);  // and falls
      f0 = q.f;
      p0 = q.p;
      EXPECT_NEAR(profile_at(q.f, w), q.p, 1e-9);
    }
  }
  // w = 0.8: mostly levelled out by 40 % of the extent (the neighbourhood M_i)
  EXPECT_LT(profile_at(0.4, 0.8), 0.2);
  EXPECT_LT(profile_at(0.6, 0.8), 0.08);
  EXPECT_GT(profile_at(0.05, 0.8), 0.5);
}

TEST(ThresholdHeights, NeighbouringGainsDifferByAtMostT) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> z(-0.4, 0.4);
  for (int trial = 0; trial < 200; ++trial) {
    const bool closed = trial % 2;
    std::vector<double> h(3 + trial % 17);
    for (double& v : h) v = z(rng);
    if (trial % 5 == 0) h[trial % h.size()] = 0;  // an anchor
    const std::vector<double> before = h;
    const double t = 0.13;
    threshold_heights(h, t, closed);
    const int n = static_cast<int>(h.size());
    for (int i = 0; i < n; ++i) {
      EXPECT_LE(std::abs(h[i]), std::abs(before[i]) + 1e-12);             // never larger
      EXPECT_TRUE(h[i] == 0 || (h[i] > 0) == (before[i] > 0)) << i;        // sign kept or zeroed
      if (i + 1 < n || closed) {
        const int j = (i + 1) % n;
        const double du = std::abs(std::pow(10.0, h[i]) - std::pow(10.0, h[j]));
        const bool sign_change = (h[i] > 0 && h[j] < 0) || (h[i] < 0 && h[j] > 0);
        EXPECT_LE(du, (sign_change ? 2 : 1) * t + 1e-9) << "trial " << trial << " at " << i;
      }
    }
  }
  std::vector<double> flat(10, 0.25);
  threshold_heights(flat, 0.13, false);
  for (double v : flat) EXPECT_DOUBLE_EQ(v, 0.25);  // already smooth: unchanged
}

namespace {

/// A drawing of one open wavy curve (fitted from a chain) with its meshes.
struct OneCurve {
  std::vector<FittedCurve> curves;
  offset::OffsetResult meshes;
  std::vector<CornsweetSurface> surfaces;
};

OneCurve one_curve(double extent) {
  OneCurve oc;
  const Chain ch = test::noisy_chain([](double t) { return Vec2{30 + 240 * t, 100 + 25 * std::sin(5 * t)}; }, 250, false, 0, 1);
  FittedCurve fc = fit_chain(ch);
  fc.chain = 0;
  oc.curves.push_back(fc);
  SurfaceOptions so;
  so.extent = extent;
  Signs signs(1);
  for (int s = 0; s < 2; ++s) signs[0][s].assign(fc.curve.points.size(), s == 0 ? 1 : -1);
  const offset::Drawing d = make_drawing(oc.curves, signs, 300, 200, so);
  oc.meshes = control_meshes(d, so);
  // heights without an image: no textureness, no clipping
  SurfaceOptions plain = so;
  plain.avoid_clipping = false;
  plain.use_textureness = false;
  oc.surfaces = make_surfaces(oc.meshes, Plane(), Headroom{}, plain);
  return oc;
}

}  // namespace

TEST(Surfaces, BoundaryIsTheFittedCurveAndTheProfileFallsToZero) {
  const OneCurve oc = one_curve(40);
  ASSERT_EQ(oc.surfaces.size(), 2u);  // left and right
  const offset::Curve& curve = oc.curves[0].curve;
  const auto curve_pieces = offset::pieces(curve);
  for (const CornsweetSurface& s : oc.surfaces) {
    EXPECT_TRUE(oc.meshes.check.ok());
    const auto pieces = surface_pieces(s);
    ASSERT_EQ(pieces.size(), curve_pieces.size());
    const bool right = s.columns.front().side == 1;
    for (std::size_t k = 0; k < pieces.size(); ++k)
      for (int j = 0; j <= 50; ++j) {
        const double u = j / 50.0;
        // the right side's columns run backwards along the curve
        const auto& cp = curve_pieces[right ? curve_pieces.size() - 1 - k : k];
        const Vec2 on_curve = offset::evaluate(curve, cp, right ? 1 - u : u).position;
        const SurfacePoint a = evaluate_surface(s, pieces[k], u, 0);
        EXPECT_LT(norm(a.xy - on_curve), 1e-9) << "piece " << k << " u " << u;
        const SurfacePoint b = evaluate_surface(s, pieces[k], u, 1);
        EXPECT_NEAR(b.z, 0, 1e-12);
        // heights are the threshold-stepped log10(2) inside, falling to 0 at the faded ends
        EXPECT_LE(std::abs(a.z), std::log10(2.0) + 1e-12);
      }
    // the surface reaches no further than the extent from the curve
    for (const auto& c : s.columns) EXPECT_LE(norm(c.outer - c.base), 40 + 1e-6);
  }
  // left heights positive, right negative (the signs given)
  for (const CornsweetSurface& s : oc.surfaces)
    for (std::size_t i = 0; i < s.z.size(); ++i) {
      if (s.columns[i].side == 0) EXPECT_GE(s.z[i], 0);
      else EXPECT_LE(s.z[i], 0);
    }
}

TEST(Surfaces, TessellationCoversTheMeshesWithTheirHeights) {
  const OneCurve oc = one_curve(30);
  const SurfaceMesh m = tessellate(oc.surfaces, 1.5);
  ASSERT_GT(m.positions.size(), 100u);
  ASSERT_EQ(m.values.size(), 2 * m.positions.size());
  ASSERT_EQ(m.face_offsets.back(), static_cast<int>(m.face_vertices.size()));
  double area = 0;
  for (std::size_t f = 0; f + 1 < m.face_offsets.size(); ++f) {
    const int a = m.face_offsets[f], n = m.face_offsets[f + 1] - a;
    ASSERT_EQ(n, 4);
    for (int k = 0; k < n; ++k) {
      const Vec2 p = m.positions[m.face_vertices[a + k]], q = m.positions[m.face_vertices[a + (k + 1) % n]];
      area += 0.5 * (p.x * q.y - q.x * p.y);
      ASSERT_LT(norm(p - q), 8.0);  // about `step` apart (longer only in fans)
    }
  }
  // about (curve length) x (extent) on each side, taken with signs per surface
  EXPECT_GT(std::abs(area), 250 * 5);
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    EXPECT_LE(std::abs(m.values[2 * v]), std::log10(2.0) + 1e-9);
    EXPECT_TRUE(m.values[2 * v + 1] == 0 || m.values[2 * v + 1] == 1);
  }
}

TEST(Surfaces, LayoutsMatchTheMeshes) {
  const OneCurve oc = one_curve(HUGE_VAL);
  ASSERT_EQ(oc.meshes.layouts.size(), oc.meshes.meshes.size());
  for (std::size_t k = 0; k < oc.meshes.meshes.size(); ++k) {
    const auto& L = oc.meshes.layouts[k];
    EXPECT_EQ(static_cast<int>(L.columns.size()), oc.meshes.meshes[k].columns);
    for (const auto& c : L.columns) {
      EXPECT_EQ(c.curve, 0);
      EXPECT_EQ(c.base, oc.curves[0].curve.points[c.point]);
    }
  }
}
