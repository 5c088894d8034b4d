// The profile across a curve: a scan line across a straight boundary curve
// over a flat region follows the surface (the cubic B-spline of the column
// with DeRose's boundary rule), is h at the curve, 0 from the extent on and
// monotone between for the default shape; a slope curve is C1 across.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "util.h"

namespace surf2d::shading {
namespace {

/// The cross-section of a regular 4-row strip: rows at distances d_j with
/// heights z_j; both outer rows are boundaries (phantom points 2 P_1 - P_2,
/// 2 P_4 - P_3), so the section is the uniform cubic B-spline of the
/// extended polygon. Returns z at distance t (0 beyond d_4).
double reference_profile(const double d[4], const double z[4], double t) {
  if (t > d[3]) return 0;
  double ex[6], ez[6];
  ex[0] = 2 * d[0] - d[1], ez[0] = 2 * z[0] - z[1];
  for (int j = 0; j < 4; ++j) ex[j + 1] = d[j], ez[j + 1] = z[j];
  ex[5] = 2 * d[3] - d[2], ez[5] = 2 * z[3] - z[2];
  // Bisection on the monotone x(u), u in [0, 3].
  auto at = [&](double u, double* x, double* zz) {
    const int j = std::min(2, static_cast<int>(u));
    const double s = u - j, r = 1 - s;
    const double b[4] = {r * r * r / 6, (3 * s * s * s - 6 * s * s + 4) / 6, (-3 * s * s * s + 3 * s * s + 3 * s + 1) / 6,
                         s * s * s / 6};
    *x = *zz = 0;
    for (int k = 0; k < 4; ++k) *x += b[k] * ex[j + k], *zz += b[k] * ez[j + k];
  };
  double lo = 0, hi = 3;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    double x, zz;
    at(mid, &x, &zz);
    (x < t ? lo : hi) = mid;
  }
  double x, zz;
  at(lo, &x, &zz);
  return zz;
}

std::string line_drawing(const std::string& kind, const std::string& left, const std::string& right) {
  return R"({"domain": [0, 0, 400, 300],
    "curves": [{"name": "page", "role": "outline", "closed": true, "points": [{"x":1,"y":1,"corner":true},{"x":399,"y":1,"corner":true},{"x":399,"y":299,"corner":true},{"x":1,"y":299,"corner":true}]},
               {"name": "line", "kind": ")" + kind + R"(", "left": )" + left + R"(, "right": )" + right + R"(,
                "points": [[20,100],[110,100],[200,100],[290,100],[380,100]]}],
    "regions": [{"fill": "#808080", "boundary": "page"}]})";
}

TEST(Profile, ScanLineAcrossABoundaryCurveFollowsTheSurface) {
  const auto s = test::scene(test::drawing(line_drawing("boundary", R"({"extent": 50, "height": 20})",
                                                        R"({"enabled": false})")),
                             0, 0, 400, 300, 4);
  const int col = 200;
  // "left" of a curve running in +x is +y (y down).
  const double d[4] = {0, 0.15 * 50, 0.4 * 50, 50}, z[4] = {20, 20, 0, 0};
  double prev = 1e9;
  for (int row = 100; row < 160; ++row) {
    const double y = row + 0.5;
    const double S = test::depth_at(*s, 0, col, row);
    EXPECT_NEAR(S, reference_profile(d, z, y - 100), 0.15) << "row " << row;
    EXPECT_LE(S, prev + 1e-4) << "not monotone at row " << row;
    prev = S;
    if (y > 151) {
      EXPECT_EQ(S, 0.0f) << "beyond the extent at row " << row;
    }
  }
  EXPECT_NEAR(test::depth_at(*s, 0, col, 100), 20, 0.05);  // h at the curve
  // Nothing on the disabled side.
  for (int row = 60; row < 100; ++row) EXPECT_EQ(test::depth_at(*s, 0, col, row), 0.0f) << row;
}

/// Largest |second difference| of S along column `col` within rows [a, b).
double max_second_difference(const Scene& s, int col, int a, int b) {
  double worst = 0;
  for (int r = a; r < b; ++r)
    worst = std::max(worst, (double)std::fabs(test::depth_at(s, 0, col, r + 1) - 2 * test::depth_at(s, 0, col, r) +
                                      test::depth_at(s, 0, col, r - 1)));
  return worst;
}

TEST(Profile, SlopeCurveIsSmoothAcrossBoundaryCurveIsNot) {
  // A ridge: heights 20 at the curve, shape points lower (alpha2 = 0.5), so a
  // boundary curve has a kink there; a slope curve shares P_{i,1} and the
  // surface is one smooth Catmull-Clark surface across.
  const std::string side = R"({"extent": 50, "height": 20, "alpha2": 0.5, "beta2": 0.3, "alpha3": 0.2})";
  const std::string side2 = R"({"extent": 40, "height": 20, "alpha2": 0.4, "beta2": 0.25, "alpha3": 0.1})";
  const auto slope = test::scene(test::drawing(line_drawing("slope", side, side2)), 0, 0, 400, 300, 4);
  const auto boundary = test::scene(test::drawing(line_drawing("boundary", side, side2)), 0, 0, 400, 300, 4);
  const int col = 200;
  const double slope_near = max_second_difference(*slope, col, 97, 103);
  const double slope_away = std::max(max_second_difference(*slope, col, 80, 94), max_second_difference(*slope, col, 106, 120));
  const double boundary_near = max_second_difference(*boundary, col, 97, 103);
  // C1 (indeed C2): the second difference at the curve is no outlier.
  EXPECT_LT(slope_near, 2.0 * slope_away + 0.02) << slope_near << " vs " << slope_away;
  // The boundary curve's kink (slopes of opposite signs) is an outlier.
  EXPECT_GT(boundary_near, 5.0 * slope_near);
  // First differences across the slope curve change as gradually as away
  // from it (the boundary curve's jump from rising to falling does not).
  auto d = [&](const Scene& s, int r) { return test::depth_at(s, 0, col, r) - test::depth_at(s, 0, col, r - 1); };
  EXPECT_LT(std::fabs(d(*slope, 100) - d(*slope, 99)), 2.0 * slope_away + 0.02);
  EXPECT_LT(std::fabs(d(*slope, 101) - d(*slope, 100)), 2.0 * slope_away + 0.02);
  EXPECT_GT(std::fabs(d(*boundary, 101) - d(*boundary, 99)), 5.0 * slope_away);
}

TEST(Profile, ShapePointsChangeTheProfileAsSpecified) {
  // A bell (P2 at outward 0.3 full height, P3 at 0.6 height 0.5) against the
  // reference section.
  const auto s = test::scene(
      test::drawing(line_drawing("boundary", R"({"extent": 60, "height": -30, "alpha2": 1, "beta2": 0.3, "alpha3": 0.5, "beta3": 0.6})",
                                 R"({"enabled": false})")),
      0, 0, 400, 300, 4);
  const double d[4] = {0, 18, 36, 60}, z[4] = {-30, -30, -15, 0};
  for (int row = 100; row < 165; ++row)
    EXPECT_NEAR(test::depth_at(*s, 0, 200, row), reference_profile(d, z, row + 0.5 - 100), 0.2) << row;
}

}  // namespace
}  // namespace surf2d::shading
