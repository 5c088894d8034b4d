// Path data: every command, absolute and relative, against reference
// evaluations of the primitive it names (lines, cubic and quadratic
// Béziers with their reflections, elliptical arcs from a known centre).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "svg/errors.h"
#include "svg/path.h"

namespace surf2d::svg {
namespace {

constexpr double kPi = std::numbers::pi;

void expect_near(Vec2 a, Vec2 b, double tol, const std::string& what = "") {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
}

Vec2 bezier3(Vec2 a, Vec2 b, Vec2 c, Vec2 d, double t) {
  const double s = 1 - t;
  return s * s * s * a + 3 * s * s * t * b + 3 * s * t * t * c + t * t * t * d;
}
Vec2 bezier2(Vec2 a, Vec2 q, Vec2 b, double t) {
  const double s = 1 - t;
  return s * s * a + 2 * s * t * q + t * t * b;
}

const std::vector<double> kTs = {0, 0.1, 0.25, 0.5, 0.7, 0.9, 1};

TEST(PathData, MovetoLinetoAbsoluteAndRelative) {
  for (const char* d : {"M 10 20 L 40 60 L 40 20", "m 10 20 l 30 40 l 0 -40", "M10,20 40,60 40,20", "m10 20 30 40 0-40"}) {
    const Path p = parse_path_data(d);
    ASSERT_EQ(p.subpaths.size(), 1u) << d;
    const Subpath& s = p.subpaths[0];
    expect_near(s.start, {10, 20}, 0);
    ASSERT_EQ(s.segments.size(), 2u) << d;
    for (double t : kTs) {
      expect_near(evaluate(s.segments[0], t), Vec2{10 + 30 * t, 20 + 40 * t}, 1e-12, d);
      expect_near(evaluate(s.segments[1], t), Vec2{40, 60 - 40 * t}, 1e-12, d);
    }
    EXPECT_EQ(s.segments[0].source, SegmentSource::Line);
    EXPECT_FALSE(s.closed);
  }
}

TEST(PathData, HorizontalVerticalAndClose) {
  for (const char* d : {"M 1 2 H 11 V 7 H 1 Z", "m 1 2 h 10 v 5 h -10 z"}) {
    const Path p = parse_path_data(d);
    ASSERT_EQ(p.subpaths.size(), 1u);
    const Subpath& s = p.subpaths[0];
    ASSERT_EQ(s.segments.size(), 4u) << d;
    const Vec2 corners[] = {{1, 2}, {11, 2}, {11, 7}, {1, 7}, {1, 2}};
    for (int k = 0; k < 4; ++k)
      for (double t : kTs) expect_near(evaluate(s.segments[k], t), (1 - t) * corners[k] + t * corners[k + 1], 1e-12, d);
    EXPECT_TRUE(s.closed);
    EXPECT_EQ(s.segments[3].source, SegmentSource::Close);
    // Signed area of the 10 x 5 rectangle, clockwise on screen (y down):
    // positive in the y-up convention of signed_area().
    EXPECT_NEAR(signed_area(s), 50, 1e-12);
  }
}

TEST(PathData, CloseAtStartAddsNoSegmentAndNextCommandStartsThere) {
  const Path p = parse_path_data("M 0 0 L 10 0 L 0 0 Z L 5 5 z m 1 1 l 1 0");
  ASSERT_EQ(p.subpaths.size(), 3u);
  EXPECT_EQ(p.subpaths[0].segments.size(), 2u);  // no zero-length closing line
  EXPECT_TRUE(p.subpaths[0].closed);
  // "L 5 5" after Z starts a new subpath at the previous start (0, 0).
  expect_near(p.subpaths[1].start, {0, 0}, 0);
  ASSERT_EQ(p.subpaths[1].segments.size(), 2u);
  expect_near(p.subpaths[1].segments[1].p3, {0, 0}, 0);
  // "m 1 1" after z is relative to the subpath start (0, 0).
  expect_near(p.subpaths[2].start, {1, 1}, 0);
  expect_near(p.subpaths[2].segments[0].p3, {2, 1}, 0);
}

TEST(PathData, CubicAndSmoothCubic) {
  const Vec2 p0{10, 10}, c1{20, 0}, c2{40, 0}, p1{50, 10}, c4{80, 30}, p2{90, 10};
  // S reflects c2 about p1: (60, 20).
  const Vec2 r{60, 20};
  for (const char* d : {"M10 10 C20 0 40 0 50 10 S80 30 90 10", "m10 10 c10 -10 30 -10 40 0 s30 20 40 0"}) {
    const Path p = parse_path_data(d);
    const auto& seg = p.subpaths.at(0).segments;
    ASSERT_EQ(seg.size(), 2u);
    for (double t : kTs) {
      expect_near(evaluate(seg[0], t), bezier3(p0, c1, c2, p1, t), 1e-12, d);
      expect_near(evaluate(seg[1], t), bezier3(p1, r, c4, p2, t), 1e-12, d);
    }
    EXPECT_EQ(seg[1].source, SegmentSource::Cubic);
  }
  // S after a non-cubic command: the first control point is the current point.
  const Path q = parse_path_data("M0 0 L 10 0 S 20 10 30 0");
  expect_near(q.subpaths[0].segments[1].p1, {10, 0}, 0);
}

TEST(PathData, QuadraticAndSmoothQuadraticAreExactlyElevated) {
  const Vec2 a{0, 0}, q1{10, 20}, b{20, 0}, q2{30, -20}, c{40, 0}, q3{50, 20}, e{60, 0};
  for (const char* d : {"M0 0 Q10 20 20 0 T40 0 T60 0", "m0 0 q10 20 20 0 t20 0 t20 0"}) {
    const Path p = parse_path_data(d);
    const auto& seg = p.subpaths.at(0).segments;
    ASSERT_EQ(seg.size(), 3u);
    for (double t : kTs) {
      expect_near(evaluate(seg[0], t), bezier2(a, q1, b, t), 1e-12, d);
      expect_near(evaluate(seg[1], t), bezier2(b, q2, c, t), 1e-12, d);
      expect_near(evaluate(seg[2], t), bezier2(c, q3, e, t), 1e-12, d);
    }
    EXPECT_EQ(seg[0].source, SegmentSource::Quadratic);
  }
  // T after a cubic: the control point is the current point (a quadratic
  // with Q = P0: a line traversed as P0 + t^2 (P1 - P0)).
  const Path q = parse_path_data("M0 0 C 1 1 2 1 3 0 T 9 0");
  for (double t : kTs) expect_near(evaluate(q.subpaths[0].segments[1], t), bezier2({3, 0}, {3, 0}, {9, 0}, t), 1e-12);
}

/// An arc built from a known centre parameterisation; the parser must find
/// the same ellipse and sweep.
struct ArcCase {
  Vec2 centre;
  double rx, ry, phi_deg, theta1, dtheta;
};

Vec2 ellipse_point(const ArcCase& a, double theta) {
  const double phi = a.phi_deg * kPi / 180;
  const double x = a.rx * std::cos(theta), y = a.ry * std::sin(theta);
  return {a.centre.x + std::cos(phi) * x - std::sin(phi) * y, a.centre.y + std::sin(phi) * x + std::cos(phi) * y};
}

/// The angle parameter of p on the ellipse and its normalised radius
/// (1 on the ellipse).
std::pair<double, double> ellipse_coords(const ArcCase& a, Vec2 p) {
  const double phi = a.phi_deg * kPi / 180;
  const Vec2 d = p - a.centre;
  const double x = std::cos(phi) * d.x + std::sin(phi) * d.y, y = -std::sin(phi) * d.x + std::cos(phi) * d.y;
  return {std::atan2(y / a.ry, x / a.rx), std::hypot(x / a.rx, y / a.ry)};
}

void check_arc(const ArcCase& a, bool relative) {
  const Vec2 from = ellipse_point(a, a.theta1), to = ellipse_point(a, a.theta1 + a.dtheta);
  const bool large = std::fabs(a.dtheta) > kPi, sweep = a.dtheta > 0;
  std::ostringstream d;
  d.precision(17);
  d << "M " << from.x << ' ' << from.y << (relative ? " a " : " A ") << a.rx << ' ' << a.ry << ' ' << a.phi_deg << ' '
    << large << ' ' << sweep << ' ' << (relative ? to.x - from.x : to.x) << ' ' << (relative ? to.y - from.y : to.y);
  const Path p = parse_path_data(d.str());
  ASSERT_EQ(p.subpaths.size(), 1u) << d.str();
  const auto& seg = p.subpaths[0].segments;
  ASSERT_FALSE(seg.empty());
  EXPECT_LE(seg.size(), static_cast<std::size_t>(std::ceil(std::fabs(a.dtheta) / (kPi / 2) + 1e-9))) << d.str();
  expect_near(seg.front().p0, from, 1e-9 * (1 + std::max(a.rx, a.ry)), d.str());
  expect_near(seg.back().p3, to, 1e-9 * (1 + std::max(a.rx, a.ry)), d.str());
  // Every point within the stated bound of the ellipse, and the angle
  // advancing monotonically through exactly dtheta.
  const double bound = kArcRelativeError * std::max(a.rx, a.ry);
  double swept = 0, prev = a.theta1;
  for (const Cubic& c : seg) {
    EXPECT_EQ(c.source, SegmentSource::Arc);
    for (int k = 1; k <= 64; ++k) {
      const Vec2 q = evaluate(c, k / 64.0);
      const auto [theta, radius] = ellipse_coords(a, q);
      // Distance to the ellipse <= |radius - 1| * the larger radius.
      EXPECT_LE(std::fabs(radius - 1) * std::max(a.rx, a.ry), bound * 1.0001) << d.str();
      double step = theta - prev;
      while (step > kPi) step -= 2 * kPi;
      while (step < -kPi) step += 2 * kPi;
      EXPECT_TRUE(step == 0 || (step > 0) == sweep) << d.str();
      swept += step;
      prev = theta;
    }
  }
  EXPECT_NEAR(swept, a.dtheta, 1e-6) << d.str();
}

TEST(PathData, ArcsFromKnownCentresAllFlagCombinations) {
  // Small and large arcs, both sweeps, rotated ellipses.
  check_arc({{100, 50}, 40, 20, 0, 0.3, 1.2}, false);
  check_arc({{100, 50}, 40, 20, 0, 0.3, -1.2}, false);
  check_arc({{100, 50}, 40, 20, 30, 0.3, 4.5}, false);
  check_arc({{100, 50}, 40, 20, -45, 2.0, -5.0}, true);
  check_arc({{-3, 7}, 1, 5, 100, -1, 3.1}, true);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 300; ++k) {
    ArcCase a;
    a.centre = {200 * u(rng) - 100, 200 * u(rng) - 100};
    a.rx = 0.1 + 100 * u(rng);
    a.ry = 0.1 + 100 * u(rng);
    a.phi_deg = 360 * u(rng) - 180;
    a.theta1 = 2 * kPi * u(rng);
    a.dtheta = (0.05 + (2 * kPi - 0.1) * u(rng)) * (u(rng) < 0.5 ? -1 : 1);
    if (std::fabs(std::fabs(a.dtheta) - kPi) < 1e-3) continue;  // flags ambiguous at exactly pi
    check_arc(a, k % 2 == 1);
  }
}

TEST(PathData, ArcErrorBoundAtNinetyDegrees) {
  // The measured maximum of the quarter circle's radial error.
  const auto seg = arc_to_cubics({1, 0}, 1, 1, 0, false, true, {0, 1});
  ASSERT_EQ(seg.size(), 1u);
  double worst = 0;
  for (int k = 0; k <= 10000; ++k) worst = std::max(worst, std::fabs(norm(evaluate(seg[0], k / 10000.0)) - 1));
  EXPECT_GT(worst, 2.7e-4);
  EXPECT_LT(worst, kArcRelativeError);
  // Halving the angle divides it by about 64.
  const auto fine = arc_to_cubics({1, 0}, 1, 1, 0, false, true, {0, 1}, 45);
  ASSERT_EQ(fine.size(), 2u);
  double worst_fine = 0;
  for (const Cubic& c : fine)
    for (int k = 0; k <= 10000; ++k) worst_fine = std::max(worst_fine, std::fabs(norm(evaluate(c, k / 10000.0)) - 1));
  EXPECT_LT(worst_fine, worst / 50);
}

TEST(PathData, ArcRadiiTooSmallAreScaledUp) {
  // Endpoints 100 apart, radii 10: scaled to 50, a half circle about (50, 0).
  const Path p = parse_path_data("M0 0 A10 10 0 0 1 100 0");
  const auto& seg = p.subpaths[0].segments;
  ASSERT_EQ(seg.size(), 2u);
  for (const Cubic& c : seg)
    for (double t : kTs) EXPECT_NEAR(norm(evaluate(c, t) - Vec2{50, 0}), 50, 50 * kArcRelativeError);
  // sweep = 1 (positive angle, clockwise on screen) from (0,0) to (100,0)
  // passes through y < 0 ... the point at the middle: (50, -50).
  expect_near(seg[0].p3, {50, -50}, 1e-9);
}

TEST(PathData, ArcDegenerateCases) {
  // Same end point: omitted entirely.
  EXPECT_TRUE(parse_path_data("M 5 5 A 10 10 0 0 1 5 5").subpaths[0].segments.empty());
  // A zero radius: a straight line.
  const Path line = parse_path_data("M 0 0 A 0 10 0 0 1 10 10");
  ASSERT_EQ(line.subpaths[0].segments.size(), 1u);
  for (double t : kTs) expect_near(evaluate(line.subpaths[0].segments[0], t), Vec2{10 * t, 10 * t}, 1e-12);
  // Negative radii are their absolute values.
  EXPECT_EQ(to_path_data(parse_path_data("M0 0 A-10 -20 0 0 1 20 0")),
            to_path_data(parse_path_data("M0 0 A10 20 0 0 1 20 0")));
}

TEST(PathData, CompactSyntax) {
  // "1.5.5" is 1.5 then .5; signs separate numbers; exponents.
  const Path p = parse_path_data("M1.5.5L-1-2l1e1,2E-1");
  ASSERT_EQ(p.subpaths[0].segments.size(), 2u);
  expect_near(p.subpaths[0].start, {1.5, 0.5}, 0);
  expect_near(p.subpaths[0].segments[0].p3, {-1, -2}, 0);
  expect_near(p.subpaths[0].segments[1].p3, {9, -1.8}, 1e-15);
  // Arc flags without separators.
  EXPECT_EQ(to_path_data(parse_path_data("M0 0a10 10 0 1010 10")), to_path_data(parse_path_data("M0 0 a 10 10 0 1 0 10 10")));
  // Blank and empty data: no subpaths.
  EXPECT_TRUE(parse_path_data("").subpaths.empty());
  EXPECT_TRUE(parse_path_data(" \n\t ").subpaths.empty());
}

TEST(PathData, RelativeEqualsAbsoluteForEveryCommand) {
  const char* abs = "M 10 10 L 20 15 H 30 V 25 C 35 30 40 30 45 25 S 55 20 60 25 Q 65 35 70 25 T 80 25 "
                    "A 5 8 20 1 0 90 30 Z";
  const char* rel = "m 10 10 l 10 5 h 10 v 10 c 5 5 10 5 15 0 s 10 -5 15 0 q 5 10 10 0 t 10 0 a 5 8 20 1 0 10 5 z";
  const Path a = parse_path_data(abs), r = parse_path_data(rel);
  ASSERT_EQ(a.segment_count(), r.segment_count());
  for (std::size_t k = 0; k < a.subpaths[0].segments.size(); ++k) {
    const Cubic &x = a.subpaths[0].segments[k], &y = r.subpaths[0].segments[k];
    expect_near(x.p0, y.p0, 1e-12);
    expect_near(x.p1, y.p1, 1e-12);
    expect_near(x.p2, y.p2, 1e-12);
    expect_near(x.p3, y.p3, 1e-12);
    EXPECT_EQ(x.source, y.source);
    EXPECT_EQ(x.command, y.command);
  }
}

TEST(PathData, ImplicitStartForMeshGradientStops) {
  PathOptions o;
  o.start = {100, 0};
  o.implicit_start = true;
  const Path p = parse_path_data("c 25,-25 75,25 100,0", o);
  ASSERT_EQ(p.subpaths.size(), 1u);
  const Cubic& c = p.subpaths[0].segments.at(0);
  expect_near(c.p0, {100, 0}, 0);
  expect_near(c.p1, {125, -25}, 0);
  expect_near(c.p3, {200, 0}, 0);
  EXPECT_THROW(parse_path_data("c 25,-25 75,25 100,0"), SyntaxError);
}

TEST(PathData, MalformedDataIsRefusedWithThePosition) {
  auto message = [](const char* d) {
    try {
      parse_path_data(d);
    } catch (const SyntaxError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("L 10 10").find("must begin with M"), std::string::npos);
  EXPECT_NE(message("10 10").find("must begin with a command"), std::string::npos);
  EXPECT_NE(message("M 10 10 L 5").find("expected x, y for 'L'"), std::string::npos);
  EXPECT_NE(message("M 10 10 X 5 5").find("unexpected 'X' at character 9"), std::string::npos);
  EXPECT_NE(message("M 0 0 Z 5 5").find("Z takes no numbers"), std::string::npos);
  EXPECT_NE(message("M 0 0 A 1 1 0 2 0 5 5").find("large-arc flag"), std::string::npos);
  EXPECT_NE(message("M 0 0 L 1e999 0").find("out of range"), std::string::npos);
  EXPECT_NE(message("M 0 0 L 1,,2").find("expected"), std::string::npos);
  EXPECT_NE(message("M 0 0 L nan 0").find("expected"), std::string::npos);
  // The user's quotes and backslashes are escaped: the quoted excerpt ends
  // where it seems to (the message outside it is only ours).
  EXPECT_NE(message("M 0 0 L 1 x' = nan '").find("in 'M 0 0 L 1 x\\x27 = nan \\x27'"), std::string::npos)
      << message("M 0 0 L 1 x' = nan '");
  EXPECT_NE(message("M 0 0 \\'").find("unexpected '\\x5c'"), std::string::npos) << message("M 0 0 \\'");
}

TEST(PathGeometry, ShapesFollowTheSpecDirectionAndAreExact) {
  // rect: clockwise on screen from (x + rx, y); a quarter arc per corner.
  const Path r = rect_path(0, 0, 100, 50, 10, 5);
  const Subpath& s = r.subpaths.at(0);
  expect_near(s.start, {10, 0}, 0);
  EXPECT_TRUE(s.closed);
  EXPECT_EQ(s.segments.size(), 8u);
  expect_near(s.segments[0].p3, {90, 0}, 0);
  expect_near(s.segments[1].p3, {100, 5}, 1e-12);
  // Area of a rounded rectangle: w h - (4 - pi) rx ry (arc error ~1e-4 relative).
  EXPECT_NEAR(signed_area(s), 100 * 50 - (4 - kPi) * 50, 0.05);
  // ellipse: from (cx + rx, cy) through (cx, cy + ry).
  const Path e = ellipse_path(5, 6, 3, 2);
  ASSERT_EQ(e.subpaths[0].segments.size(), 4u);
  expect_near(e.subpaths[0].start, {8, 6}, 0);
  expect_near(e.subpaths[0].segments[0].p3, {5, 8}, 1e-12);
  EXPECT_NEAR(signed_area(e.subpaths[0]), kPi * 6, kPi * 6 * 1e-3);
  // Exact bounds from derivative roots.
  const Box2 b = bounds(e);
  EXPECT_NEAR(b.x0, 2, 1e-9);
  EXPECT_NEAR(b.x1, 8, 1e-9);
  EXPECT_NEAR(b.y0, 4, 2 * kArcRelativeError * 3);
  EXPECT_NEAR(b.y1, 8, 2 * kArcRelativeError * 3);
}

TEST(PathGeometry, FlattenStaysWithinTolerance) {
  const Path p = parse_path_data("M 0 0 C 0 100 100 100 100 0");
  const auto pts = flatten(p.subpaths[0], 0.01);
  ASSERT_GT(pts.size(), 10u);
  const Cubic& c = p.subpaths[0].segments[0];
  for (int k = 0; k <= 1000; ++k) {
    const Vec2 q = evaluate(c, k / 1000.0);
    double best = 1e9;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const Vec2 a = pts[i], d = pts[i + 1] - a;
      const double t = std::clamp(dot(q - a, d) / dot(d, d), 0.0, 1.0);
      best = std::min(best, norm(q - (a + t * d)));
    }
    EXPECT_LE(best, 0.01);
  }
}

TEST(PathGeometry, NumberLists) {
  EXPECT_EQ(parse_number_list("1,2 3-4 .5e1"), (std::vector<double>{1, 2, 3, -4, 5}));
  EXPECT_TRUE(parse_number_list("  ").empty());
  EXPECT_THROW(parse_number_list("1 2 x"), SyntaxError);
}

}  // namespace
}  // namespace surf2d::svg
