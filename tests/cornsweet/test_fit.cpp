// B-spline fitting (§7.3.2): the Medioni–Yasumoto measures, control-point
// spacing, curves within a pixel of noisy edges of known shape, corners where
// they are and nowhere else.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cornsweet/curves.h"
#include "cornsweet/fit.h"
#include "tests/cornsweet/synthetic.h"

using namespace surf2d;
using namespace surf2d::cornsweet;
using surf2d::test::noisy_chain;

namespace {

constexpr double kPi = std::numbers::pi;

/// Largest distance from densely sampled points of the fitted curve to `dist`.
template <class D>
double max_deviation(const FittedCurve& fc, D&& dist) {
  double worst = 0;
  for (const auto& pc : offset::pieces(fc.curve))
    for (int k = 0; k <= 40 * pc.count; ++k)
      worst = std::max(worst, dist(offset::evaluate(fc.curve, pc, double(k) / (40 * pc.count)).position));
  return worst;
}

double square_distance(Vec2 p, Vec2 c, double half) {
  // distance to the boundary of the axis-aligned square of centre c, half side `half`
  const double dx = std::abs(p.x - c.x) - half, dy = std::abs(p.y - c.y) - half;
  if (dx > 0 || dy > 0) return std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
  return -std::max(dx, dy);
}

}  // namespace

TEST(MedioniYasumoto, MeasuresOfKnownTurns) {
  const std::vector<Vec2> line = {{0, 0}, {1, 0}, {2, 0}};
  EXPECT_EQ(my_curvature(line, 1, false), 0);
  EXPECT_EQ(my_displacement(line, 1, false), 0);
  const std::vector<Vec2> turn = {{0, 0}, {1, 1}, {2, 0}};  // a 90-degree turn of a thinned chain
  EXPECT_NEAR(std::abs(my_curvature(turn, 1, false)), 2.0, 1e-12);
  EXPECT_NEAR(my_displacement(turn, 1, false), 1.0 / 3, 1e-12);
  const std::vector<Vec2> step = {{0, 0}, {1, 0}, {2, 1}};  // a one-pixel step: curved, but a small displacement
  EXPECT_GT(std::abs(my_curvature(step, 1, false)), 0.4);
  EXPECT_LT(my_displacement(step, 1, false), 0.2);
  EXPECT_EQ(my_curvature(turn, 0, false), 0);  // ends of open chains
}

TEST(Fit, ControlPointsAreAtEdgePixelsSpacedTenToTwenty) {
  const Chain ch = noisy_chain([](double t) { return Vec2{10 + 300 * t, 50 + 20 * std::sin(4 * t)}; }, 305, false, 0, 1);
  const FittedCurve fc = fit_chain(ch);
  const Chain smooth = smooth_chain(ch, FitOptions{}.smoothing);
  ASSERT_GE(fc.chain_index.size(), 3u);
  EXPECT_EQ(fc.chain_index.front(), 0);
  EXPECT_EQ(fc.chain_index.back(), static_cast<int>(ch.points.size()) - 1);
  for (std::size_t k = 0; k < fc.chain_index.size(); ++k) {
    // on the smoothed pixel, moved along the normal by the adjustment
    EXPECT_LT(norm(fc.curve.points[k] - smooth.points[fc.chain_index[k]]), 1.0);
    EXPECT_LT(norm(fc.curve.points[k] - ch.points[fc.chain_index[k]]), 1.5);
    if (k > 0) {
      const int gap = fc.chain_index[k] - fc.chain_index[k - 1];
      EXPECT_LE(gap, 20) << k;
      EXPECT_GE(gap, 5) << k;  // halved only where the corner test asked for it
    }
  }
  EXPECT_LT(max_deviation(fc, [&](Vec2 p) { return distance_to_chain(ch, p, 0, static_cast<int>(ch.points.size()) - 1); }), 1.0);
  for (bool c : fc.curve.corner) EXPECT_FALSE(c);
}

TEST(Fit, NoisyCirclesLieWithinAPixelAndHaveNoCorners) {
  for (double r : {40.0, 60.0, 120.0})
    for (unsigned seed : {1u, 2u, 3u}) {
      const Vec2 c{200, 200};
      const Chain ch = noisy_chain([&](double t) { return c + r * Vec2{std::cos(2 * kPi * t), std::sin(2 * kPi * t)}; },
                                   2 * kPi * r, true, 0.35, seed);
      const FittedCurve fc = fit_chain(ch);
      ASSERT_TRUE(fc.curve.closed);
      int corners = 0;
      for (bool b : fc.curve.corner) corners += b;
      EXPECT_EQ(corners, 0) << "r " << r << " seed " << seed;
      const double dev = max_deviation(fc, [&](Vec2 p) { return std::abs(norm(p - c) - r); });
      EXPECT_LE(dev, 1.0) << "r " << r << " seed " << seed;
    }
}

TEST(Fit, NoisySquareHasFourCornersAtItsCorners) {
  const Vec2 c{150, 150};
  const double half = 60;
  for (unsigned seed : {4u, 5u, 6u}) {
    // perimeter walk of the square, starting mid-side so that no corner is a chain end
    auto walk = [&](double t) {
      double s = std::fmod(t * 8 * half + half, 8 * half);
      const Vec2 corners[4] = {{c.x - half, c.y - half}, {c.x + half, c.y - half}, {c.x + half, c.y + half}, {c.x - half, c.y + half}};
      const int side = static_cast<int>(s / (2 * half));
      const double f = (s - side * 2 * half) / (2 * half);
      return corners[side] + f * (corners[(side + 1) % 4] - corners[side]);
    };
    const Chain ch = noisy_chain(walk, 8 * half, true, 0.3, seed);
    const FittedCurve fc = fit_chain(ch);
    std::vector<Vec2> found;
    for (std::size_t k = 0; k < fc.curve.points.size(); ++k)
      if (fc.curve.corner[k]) found.push_back(fc.curve.points[k]);
    ASSERT_EQ(found.size(), 4u) << "seed " << seed;
    for (Vec2 q : found) {
      const double to_corner = std::min({norm(q - Vec2{c.x - half, c.y - half}), norm(q - Vec2{c.x + half, c.y - half}),
                                         norm(q - Vec2{c.x + half, c.y + half}), norm(q - Vec2{c.x - half, c.y + half})});
      EXPECT_LE(to_corner, 2.5) << "a corner at (" << q.x << ", " << q.y << ")";
    }
    EXPECT_LE(max_deviation(fc, [&](Vec2 p) { return std::abs(square_distance(p, c, half)); }), 1.0) << seed;
  }
}

TEST(Fit, ShortChainsGetTheirEnds) {
  Chain ch;
  for (int i = 0; i < 6; ++i) ch.points.push_back({10.5 + i, 10.5});
  const FittedCurve fc = fit_chain(ch);
  ASSERT_EQ(fc.curve.points.size(), 2u);
  EXPECT_EQ(fc.curve.points.front(), ch.points.front());
  EXPECT_EQ(fc.curve.points.back(), ch.points.back());
}

TEST(FitNetwork, CrossingsOfNearlyParallelEdgesAreRemoved) {
  // two wavy edges one to two pixels apart: their splines would cross
  EdgeNetwork net;
  net.width = 400;
  net.height = 100;
  net.chains.push_back(noisy_chain([](double t) { return Vec2{20 + 360 * t, 50 + 3 * std::sin(20 * t)}; }, 360, false, 0.5, 7));
  net.chains.push_back(noisy_chain([](double t) { return Vec2{20 + 360 * t, 52.5 + 3 * std::sin(20 * t + 0.4)}; }, 360, false, 0.5, 8));
  const CurveSet cs = fit_network(net);
  EXPECT_TRUE(offset::find_crossings(curves_drawing(cs.curves, net.width, net.height)).empty());
  EXPECT_EQ(cs.curves.size() + cs.dropped, 2u);
  // serial and parallel fits agree
  const CurveSet serial = fit_network(net, {}, false);
  ASSERT_EQ(serial.curves.size(), cs.curves.size());
  for (std::size_t i = 0; i < cs.curves.size(); ++i) EXPECT_EQ(serial.curves[i].curve.points, cs.curves[i].curve.points);
}
