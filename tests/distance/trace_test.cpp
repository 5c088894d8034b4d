#include "distance/trace.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/errors.h"
#include "distance/detail/voronoi_impl.h"

using namespace surf2d;
using namespace surf2d::distance;

namespace {

// Rectangle [0,40] x [0,20], counter-clockwise, one piece per side.
std::vector<Segment> rectangle() {
  const std::vector<Vec2> p = {{0, 0}, {40, 0}, {40, 20}, {0, 20}};
  std::vector<Segment> s;
  for (int i = 0; i < 4; ++i) s.push_back({p[i], p[(i + 1) % 4], 0, i, i});
  return s;
}
double to_skeleton(Vec2 p) {
  const std::vector<std::pair<Vec2, Vec2>> sk = {
      {{10, 10}, {30, 10}}, {{0, 0}, {10, 10}}, {{0, 20}, {10, 10}}, {{40, 0}, {30, 10}}, {{40, 20}, {30, 10}}};
  double d = INFINITY;
  for (auto& [a, b] : sk) d = std::min(d, segment_distance(Segment{a, b}, p));
  return d;
}
std::vector<Segment> ellipse(double a, double b, int n) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) p.push_back({a * std::cos(2 * M_PI * i / n), b * std::sin(2 * M_PI * i / n)});
  return polyline_segments(p, true, 0, 0);
}

}  // namespace

TEST(Gradient, UnitAndAwayFromNearestSegment) {
  const auto segs = rectangle();
  const DistanceField f = distance_transform(Grid{{-5, -5}, 0.5, 100, 60}, segs);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ux(-4, 44), uy(-4, 24);
  int n = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p{ux(rng), uy(rng)};
    if (to_skeleton(p) < 1.0) continue;  // away from the medial axis (and its extension outside)
    const int l = nearest_segment_brute_force(segs, p);
    const Vec2 c = closest_point(segs[l], p).point;
    if (norm(p - c) < 1e-9) continue;
    const Vec2 g = f.gradient(p);
    EXPECT_NEAR(norm(g), 1, 1e-12);
    const Vec2 away{(p - c).x / norm(p - c), (p - c).y / norm(p - c)};
    EXPECT_NEAR(dot(g, away), 1, 1e-9) << p.x << "," << p.y;
    // Central differences of the stored raster agree with the exact gradient away from creases.
    if (to_skeleton(p) > 2 && norm(p - c) > 2) {
      const double h = 0.5;
      const Vec2 fd{(f.interpolated_distance(p + Vec2{h, 0}) - f.interpolated_distance(p - Vec2{h, 0})) / (2 * h),
                    (f.interpolated_distance(p + Vec2{0, h}) - f.interpolated_distance(p - Vec2{0, h})) / (2 * h)};
      EXPECT_NEAR(fd.x, g.x, 0.1);
      EXPECT_NEAR(fd.y, g.y, 0.1);
    }
    ++n;
  }
  EXPECT_GT(n, 1000);
}

TEST(TraceGradient, EndsOnTheRectangleMedialAxis) {
  const DistanceField f = distance_transform(Grid{{-5, -5}, 0.5, 100, 60}, rectangle());
  TraceOptions o;
  o.step = 0.1;
  for (double x : {3.0, 7.0, 15.0, 22.5, 36.0}) {
    const Trace t = trace_gradient(f, {x, 0.3}, o);
    EXPECT_EQ(t.stop, TraceStop::local_maximum) << x;
    // Within two steps of the skeleton (the ridge walk resolves junctions to about a step).
    EXPECT_LT(to_skeleton(t.path.back()), 2 * o.step) << x << " -> " << t.path.back().x << "," << t.path.back().y;
    ASSERT_GE(t.medial_index, 0);
    EXPECT_LT(to_skeleton(t.path[t.medial_index]), 1e-6);
    // First phase is along the normal of the bottom side.
    EXPECT_NEAR(t.path[t.medial_index].x, x, 1e-6);
    // Uphill all the way.
    for (std::size_t k = 1; k < t.path.size(); ++k) EXPECT_GE(f.distance(t.path[k]), f.distance(t.path[k - 1]) - 1e-9);
    // Ends high: on the central segment (distance 10) or on a diagonal moving towards it.
    EXPECT_GT(t.end_distance, 9.5) << x;
  }
  // Extent stops the particle at the right height.
  o.extent = 5;
  const Trace t = trace_gradient(f, {15, 0.3}, o);
  EXPECT_EQ(t.stop, TraceStop::extent);
  EXPECT_NEAR(t.path.back().y, 5, 1e-9);
  EXPECT_NEAR(t.end_distance, 5, 1e-9);
}

TEST(TraceGradient, LeavesTheDomainNextToAnOpenSegment) {
  const DistanceField f = distance_transform(Grid{{0, 0}, 1, 40, 20}, {{{5, 5}, {35, 5}, 0, 0, 0}});
  const Trace t = trace_gradient(f, {20, 5.5}, {});
  EXPECT_EQ(t.stop, TraceStop::domain);
  EXPECT_NEAR(t.path.back().y, 20, 1e-9);
  EXPECT_NEAR(t.path.back().x, 20, 1e-9);
  EXPECT_THROW(trace_gradient(f, {20, 5}, {}), ArgumentError);  // on the curve
}

TEST(TraceDiscrete, HillClimbReachesTheCentralRidge) {
  const DistanceField f = distance_transform(Grid{{-5, -5}, 1, 50, 30}, rectangle());
  const Trace t = trace_discrete(f, {15.2, 0.4}, {0, 1});
  EXPECT_EQ(t.stop, TraceStop::local_maximum);
  const Vec2 e = t.path.back();
  EXPECT_TRUE(std::fabs(e.y - 9.5) < 1e-9 || std::fabs(e.y - 10.5) < 1e-9) << e.y;
  EXPECT_NEAR(e.x, 15.5, 1.0);  // ties broken towards the ray
  EXPECT_GE(t.medial_index, 0);
  TraceOptions o;
  o.extent = 4;
  const Trace s = trace_discrete(f, {15.2, 0.4}, {0, 1}, o);
  EXPECT_EQ(s.stop, TraceStop::extent);
  EXPECT_NEAR(s.end_distance, 4.5, 1e-6);  // first pixel centre at or above the extent
}

// From the bottom side of the 40 x 20 rectangle straight up: to the centre
// line (x = 15), and from x = 3 to the diagonal, then up it to the junction.
static void expect_rectangle_traces(const VoronoiDiagram& vd) {
  Trace t = trace_voronoi(vd, {15, 0.01}, {0, 1});
  EXPECT_EQ(t.stop, TraceStop::local_maximum);
  EXPECT_NEAR(t.path.back().x, 15, 1e-9);
  EXPECT_NEAR(t.path.back().y, 10, 1e-9);
  t = trace_voronoi(vd, {3, 0.01}, {0, 1});
  EXPECT_EQ(t.stop, TraceStop::local_maximum);
  ASSERT_GE(t.medial_index, 0);
  EXPECT_NEAR(t.path[t.medial_index].y, 3, 1e-9);  // hit the diagonal y = x
  EXPECT_NEAR(t.path.back().x, 10, 1e-9);        // then up the diagonal to the junction
  EXPECT_NEAR(t.path.back().y, 10, 1e-9);
}

TEST(TraceVoronoi, RectangleAndEllipse) {
  const VoronoiDiagram vd(rectangle());
  expect_rectangle_traces(vd);
  Trace t;
  TraceOptions o;
  o.extent = 6;
  t = trace_voronoi(vd, {3, 0.01}, {0, 1}, o);
  EXPECT_EQ(t.stop, TraceStop::extent);
  EXPECT_NEAR(t.end_distance, 6, 1e-9);
  EXPECT_NEAR(t.path.back().x, 6, 1e-6);
  EXPECT_NEAR(t.path.back().y, 6, 1e-6);

  // Ellipse: from the curve near (8, -3) along the inward normal to the major
  // axis, then along it up to the centre (the peak of the distance surface).
  const double a = 10, b = 5;
  const VoronoiDiagram ve(ellipse(a, b, 720));
  const Vec2 q{8, -3};
  const Vec2 n{-q.x / (a * a), -q.y / (b * b)};
  const Vec2 nn{n.x / norm(n), n.y / norm(n)};
  t = trace_voronoi(ve, q + 0.01 * nn, nn);
  EXPECT_EQ(t.stop, TraceStop::local_maximum);
  ASSERT_GE(t.medial_index, 0);
  EXPECT_NEAR(t.path[t.medial_index].y, 0, 0.02);
  EXPECT_NEAR(t.path[t.medial_index].x, 6, 0.05);
  EXPECT_NEAR(t.path.back().x, 0, 0.1);
  EXPECT_NEAR(t.path.back().y, 0, 0.02);
  EXPECT_NEAR(t.end_distance, 5, 0.01);
  // The same on the dense field with the continuous tracer.
  const DistanceField f = distance_transform(Grid{{-12, -7}, 0.05, 480, 280}, ellipse(a, b, 720));
  TraceOptions g;
  g.step = 0.02;
  const Trace u = trace_gradient(f, q + 0.01 * nn, g);
  // The axis is very flat near the centre (d = 5 - O(x^2)): the particle stalls close to the peak.
  EXPECT_EQ(u.stop, TraceStop::local_maximum);
  EXPECT_NEAR(u.path.back().x, 0, 1.5);
  EXPECT_NEAR(u.path.back().y, 0, 0.05);
  EXPECT_GT(u.end_distance, 4.9);
}

// The traces of RectangleAndEllipse with every Voronoi vertex built by the
// 1024-bit MPFR construction (voronoi.cpp's fallback for nearly degenerate
// sites) end where the interval construction's do.
TEST(TraceVoronoi, RectangleWithExactVertices) {
  struct Reset {
    ~Reset() { detail::set_vertex_construction(detail::VertexConstruction::automatic); }
  } reset;
  detail::set_vertex_construction(detail::VertexConstruction::exact_only);
  const VoronoiDiagram vd(rectangle());
  detail::set_vertex_construction(detail::VertexConstruction::automatic);
  expect_rectangle_traces(vd);
}
