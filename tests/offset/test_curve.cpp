#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/errors.h"
#include "offset/curve.h"

using namespace surf2d;
using namespace surf2d::offset;

namespace {

Curve make(std::vector<Vec2> p, bool closed = false, std::vector<int> corners = {}) {
  Curve c;
  c.points = std::move(p);
  c.corner.assign(c.points.size(), false);
  for (int k : corners) c.corner[k] = true;
  c.closed = closed;
  return c;
}

/// Independent reference: Cox-de Boor recursion on an explicit knot vector.
double basis(const std::vector<double>& U, int i, int p, double u) {
  if (p == 0) {
    if (U[i] <= u && u < U[i + 1]) return 1;
    // right end: make the last non-empty span closed
    if (u == U.back() && U[i] < U[i + 1] && U[i + 1] == U.back()) return 1;
    return 0;
  }
  double a = 0, b = 0;
  if (U[i + p] > U[i]) a = (u - U[i]) / (U[i + p] - U[i]) * basis(U, i, p - 1, u);
  if (U[i + p + 1] > U[i + 1]) b = (U[i + p + 1] - u) / (U[i + p + 1] - U[i + 1]) * basis(U, i + 1, p - 1, u);
  return a + b;
}
Vec2 reference(const std::vector<Vec2>& P, const std::vector<double>& U, double u) {
  Vec2 r;
  for (size_t i = 0; i < P.size(); ++i) r = r + basis(U, static_cast<int>(i), 3, u) * P[i];
  return r;
}

}  // namespace

TEST(Curve, OpenCurveInterpolatesItsEndPoints) {
  const Curve c = make({{0, 0}, {1, 2}, {3, 2}, {4, 0}, {6, 1}});
  const auto ps = pieces(c);
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(evaluate(c, ps[0], 0).position, (Vec2{0, 0}));
  const Vec2 e = evaluate(c, ps[0], 1).position;
  EXPECT_NEAR(e.x, 6, 1e-12);
  EXPECT_NEAR(e.y, 1, 1e-12);
  // end tangent along the first / last leg of the control polygon
  const Vec2 d0 = evaluate(c, ps[0], 0).derivative;
  EXPECT_NEAR(cross(d0, Vec2{1, 2}), 0, 1e-9);
  EXPECT_GT(dot(d0, Vec2{1, 2}), 0);
}

TEST(Curve, TripleKnotsEqualClampedPieces) {
  // control points 0..6, corner at 3: knot vector with a triple knot
  const std::vector<Vec2> P = {{0, 0}, {1, 3}, {3, 4}, {4, 1}, {6, 3}, {7, 5}, {9, 4}};
  const Curve c = make(P, false, {3});
  const auto ps = pieces(c);
  ASSERT_EQ(ps.size(), 2u);
  EXPECT_EQ(ps[0].first, 0);
  EXPECT_EQ(ps[0].count, 4);
  EXPECT_EQ(ps[1].first, 3);
  EXPECT_EQ(ps[1].count, 4);
  // n = 7 control points, degree 3: 11 knots; corner at 3 -> t4 = t5 = t6
  const std::vector<double> U = {0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2};
  for (int k = 0; k <= 40; ++k) {
    const double u = 2.0 * k / 40;
    const Vec2 ref = reference(P, U, u);
    const Vec2 got = u <= 1 ? evaluate(c, ps[0], u).position : evaluate(c, ps[1], u - 1).position;
    EXPECT_NEAR(got.x, ref.x, 1e-12) << u;
    EXPECT_NEAR(got.y, ref.y, 1e-12) << u;
  }
  // passes through the corner, C0 there
  EXPECT_EQ(evaluate(c, ps[0], 1).position, P[3]);
  const auto f = frames(c);
  EXPECT_TRUE(f[3].is_corner);
  EXPECT_GT(norm(f[3].normal_in - f[3].normal_out), 0.1);
}

TEST(Curve, UniformOpenCurveMatchesReference) {
  const std::vector<Vec2> P = {{0, 0}, {1, 3}, {3, 4}, {4, 1}, {6, 3}, {7, 5}};
  const Curve c = make(P);
  const std::vector<double> U = {0, 0, 0, 0, 1, 2, 3, 3, 3, 3};
  for (int k = 0; k <= 30; ++k) {
    const double u = 3.0 * k / 30;
    const Vec2 ref = reference(P, U, u);
    const Vec2 got = evaluate(c, pieces(c)[0], u / 3).position;
    EXPECT_NEAR(norm(got - ref), 0, 1e-12) << u;
  }
}

TEST(Curve, DerivativeMatchesFiniteDifferences) {
  const Curve open = make({{0, 0}, {1, 3}, {3, 4}, {4, 1}, {6, 3}, {7, 5}});
  const Curve closed = make({{0, 0}, {4, 0}, {5, 3}, {2, 5}, {-1, 3}}, true);
  for (const Curve* c : {&open, &closed}) {
    const Piece p = pieces(*c)[0];
    for (double t : {0.05, 0.21, 0.5, 0.77, 0.93}) {
      const double h = 1e-6;
      const Vec2 fd = (1 / (2 * h)) * (evaluate(*c, p, t + h).position - evaluate(*c, p, t - h).position);
      const Vec2 d = evaluate(*c, p, t).derivative;
      EXPECT_NEAR(norm(fd - d), 0, 1e-5 * (1 + norm(d)));
    }
  }
}

TEST(Curve, PeriodicCurveIsClosedAndAtGrevillePoints) {
  const std::vector<Vec2> P = {{0, 0}, {4, 0}, {5, 3}, {2, 5}, {-1, 3}};
  const Curve c = make(P, true);
  const auto ps = pieces(c);
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_TRUE(ps[0].periodic);
  const Vec2 a = evaluate(c, ps[0], 0).position, b = evaluate(c, ps[0], 1).position;
  EXPECT_NEAR(norm(a - b), 0, 1e-12);
  const auto f = frames(c);
  for (int i = 0; i < 5; ++i) {
    const Vec2 expect = (1.0 / 6) * (P[(i + 4) % 5] + 4 * P[i] + P[(i + 1) % 5]);
    EXPECT_NEAR(norm(f[i].on_curve - expect), 0, 1e-12);
  }
}

TEST(Curve, AffineInvariance) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5, 5);
  std::vector<Vec2> P(7);
  for (auto& p : P) p = {u(rng), u(rng)};
  const Curve c = make(P, false, {3});
  auto T = [](Vec2 p) { return Vec2{2 * p.x - 0.5 * p.y + 3, 0.3 * p.x + 1.5 * p.y - 1}; };
  std::vector<Vec2> Q;
  for (Vec2 p : P) Q.push_back(T(p));
  const Curve d = make(Q, false, {3});
  for (size_t k = 0; k < pieces(c).size(); ++k)
    for (double t = 0; t <= 1; t += 0.1) {
      const Vec2 a = T(evaluate(c, pieces(c)[k], t).position), b = evaluate(d, pieces(d)[k], t).position;
      EXPECT_NEAR(norm(a - b), 0, 1e-10);
    }
}

TEST(Curve, NormalsAreUnitPerpendicularAndLeftOriented) {
  // counter-clockwise closed curve: left normals point inside
  std::vector<Vec2> P;
  for (int k = 0; k < 12; ++k) P.push_back({10 * std::cos(k * M_PI / 6), 7 * std::sin(k * M_PI / 6)});
  const Curve c = make(P, true);
  for (const PointFrame& f : frames(c)) {
    EXPECT_NEAR(norm(f.normal), 1, 1e-12);
    EXPECT_NEAR(dot(f.normal, f.tangent), 0, 1e-12);
    EXPECT_GT(dot(f.normal, Vec2{0, 0} - f.on_curve), 0);
  }
}

TEST(Curve, NormalPointsIntoTheLeftWedgeAtHairpins) {
  // hairpin with very unequal legs: the Greville normal would leave the wedge
  const Curve c = make({{-1, 0}, {0, 0}, {-0.1, 0.05}, {-1.2, 0.4}});
  const auto f = frames(c);
  const Vec2 q = c.points[1];
  const Vec2 d_out = c.points[2] - q, d_in = c.points[0] - q;
  auto ccw = [](Vec2 a, Vec2 b) {
    double t = std::atan2(cross(a, b), dot(a, b));
    return t < 0 ? t + 2 * M_PI : t;
  };
  const double wedge = ccw(d_out, d_in), a = ccw(d_out, f[1].normal);
  EXPECT_GT(a, 0);
  EXPECT_LT(a, wedge);
}

TEST(Curve, ClosedCurveWithCornersSplitsIntoPieces) {
  const Curve c = make({{0, 0}, {4, 0}, {4, 4}, {0, 4}}, true, {0, 2});
  const auto ps = pieces(c);
  ASSERT_EQ(ps.size(), 2u);
  EXPECT_EQ(ps[0].count, 3);
  EXPECT_EQ(ps[1].count, 3);
  EXPECT_EQ(evaluate(c, ps[1], 1).position, (Vec2{0, 0}));
  const auto segs = control_polygon(c, 7);
  ASSERT_EQ(segs.size(), 4u);
  EXPECT_EQ(segs[0].curve, 7);
  EXPECT_EQ(segs[0].piece, 0);
  EXPECT_EQ(segs[3].piece, 1);
  const auto samp = sample(c, 7, 4);
  EXPECT_EQ(samp.front().a, samp.back().b);
}

TEST(Curve, TooFewPointsThrow) {
  EXPECT_THROW(pieces(make({{0, 0}})), ArgumentError);
  EXPECT_THROW(pieces(make({{0, 0}, {1, 0}}, true)), ArgumentError);
  const Curve line = make({{0, 0}, {2, 0}});
  const auto p = pieces(line);
  EXPECT_NEAR(evaluate(line, p[0], 0.25).position.x, 0.5, 1e-12);
}
