#include "distance/voronoi.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/errors.h"
#include "distance/detail/voronoi_impl.h"

using namespace surf2d;
using namespace surf2d::distance;

namespace {

double point_segment(Vec2 p, Vec2 a, Vec2 b) { return segment_distance(Segment{a, b}, p); }

// Distance from p to the union of skeleton segments.
double to_skeleton(Vec2 p, const std::vector<std::pair<Vec2, Vec2>>& sk) {
  double d = INFINITY;
  for (auto& [a, b] : sk) d = std::min(d, point_segment(p, a, b));
  return d;
}
double to_polylines(Vec2 p, const std::vector<std::vector<Vec2>>& pls) {
  double d = INFINITY;
  for (auto& pl : pls)
    for (std::size_t k = 0; k + 1 < pl.size(); ++k) d = std::min(d, point_segment(p, pl[k], pl[k + 1]));
  return d;
}

// Rectangle [0,4] x [0,2], counter-clockwise, one piece per side (tagged corners) or one piece.
std::vector<Segment> rectangle(bool corners) {
  const std::vector<Vec2> p = {{0, 0}, {4, 0}, {4, 2}, {0, 2}};
  std::vector<Segment> s;
  for (int i = 0; i < 4; ++i) s.push_back({p[i], p[(i + 1) % 4], 0, corners ? i : 0, i});
  return s;
}

std::vector<Segment> ellipse(double a, double b, int n) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    p.push_back({a * std::cos(t), b * std::sin(t)});
  }
  return polyline_segments(p, true, 0, 0);
}

// The 9-point straight curve of the fuzz regression (x = 119.5 up to
// rounding): its segments' box is one grid cell wide.
std::vector<Segment> nearly_straight_9() {
  std::vector<Vec2> p;
  for (int i = 0; i <= 8; ++i) p.push_back({119.5 - (i % 3 == 1 ? 6e-14 : 0.0), 0.5 + 15 * i});
  return polyline_segments(p, false, 0, 0);
}

}  // namespace

TEST(Voronoi, RectangleMedialAxisIsTheFiveSegmentSkeleton) {
  const std::vector<std::pair<Vec2, Vec2>> sk = {
      {{1, 1}, {3, 1}}, {{0, 0}, {1, 1}}, {{0, 2}, {1, 1}}, {{4, 0}, {3, 1}}, {{4, 2}, {3, 1}}};
  for (bool corners : {true, false}) {
    const VoronoiDiagram vd(rectangle(corners));
    const auto ma = vd.medial_axis();
    ASSERT_FALSE(ma.empty());
    for (auto& pl : ma)
      for (Vec2 p : pl) EXPECT_LT(to_skeleton(p, sk), 1e-9) << p.x << "," << p.y << " corners " << corners;
    for (auto& [a, b] : sk)
      for (int k = 0; k <= 20; ++k) {
        const Vec2 p = a + (k / 20.0) * (b - a);
        EXPECT_LT(to_polylines(p, ma), 1e-9) << p.x << "," << p.y;
      }
  }
}

TEST(Voronoi, DiskMedialAxisNearCentre) {
  // Points on a circle of radius 10, irregularly spaced (a cyclic polygon).
  std::vector<Vec2> p;
  const int n = 160;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * (i + 0.3 * std::sin(1.7 * i)) / n, r = 10;
    p.push_back({3 + r * std::cos(t), -2 + r * std::sin(t)});
  }
  const VoronoiDiagram vd(polyline_segments(p, true, 0, 0));
  const auto ma = vd.medial_axis();
  ASSERT_FALSE(ma.empty());
  for (auto& pl : ma)
    for (Vec2 q : pl) EXPECT_LT(norm(q - Vec2{3, -2}), 0.5) << q.x << "," << q.y;
  // Unfiltered, the sampled disk has spokes to every vertex: the filter matters.
  VoronoiOptions all;
  all.medial_min_angle = 0;
  double far = 0;
  for (auto& pl : VoronoiDiagram(polyline_segments(p, true, 0, 0), all).medial_axis())
    for (Vec2 q : pl) far = std::max(far, norm(q - Vec2{3, -2}));
  EXPECT_GT(far, 9);
}

TEST(Voronoi, EllipseMedialAxisOnMajorAxis) {
  const double a = 10, b = 5, end = a - b * b / a;  // 7.5
  const VoronoiDiagram vd(ellipse(a, b, 720));
  const auto ma = vd.medial_axis();
  ASSERT_FALSE(ma.empty());
  for (auto& pl : ma)
    for (Vec2 q : pl) {
      EXPECT_LT(std::fabs(q.y), 0.02) << q.x << "," << q.y;
      EXPECT_LT(std::fabs(q.x), end + 0.05) << q.x << "," << q.y;
    }
  for (double x = -7; x <= 7; x += 0.25) EXPECT_LT(to_polylines({x, 0}, ma), 0.05) << x;
}

TEST(Voronoi, PieceCellsAndRayExit) {
  const VoronoiDiagram vd(rectangle(true));
  ASSERT_EQ(vd.piece_count(), 4);
  const int bottom = vd.piece_id(0, 0), right = vd.piece_id(0, 1), top = vd.piece_id(0, 2), left = vd.piece_id(0, 3);
  EXPECT_EQ(vd.piece_at({2, 0.5}), bottom);
  EXPECT_EQ(vd.piece_at({2, 1.5}), top);
  EXPECT_EQ(vd.piece_at({0.3, 1.0}), left);
  EXPECT_EQ(vd.piece_at({3.9, 1.2}), right);
  // Up from the middle of the bottom side: leaves at the central segment.
  RayHit h = vd.ray_exit(bottom, {2, 0}, {0, 1}, 100);
  EXPECT_EQ(h.stop, RayStop::cell_boundary);
  EXPECT_NEAR(h.t, 1, 1e-12);
  EXPECT_EQ(h.other_piece, top);
  // Near the left end: leaves at the 45° diagonal.
  h = vd.ray_exit(bottom, {0.5, 0}, {0, 1}, 100);
  EXPECT_EQ(h.stop, RayStop::cell_boundary);
  EXPECT_NEAR(h.t, 0.5, 1e-12);
  EXPECT_EQ(h.other_piece, left);
  EXPECT_NEAR(h.point.x, 0.5, 1e-12);
  // Extent shorter than the cell.
  h = vd.ray_exit(bottom, {2, 0}, {0, 1}, 0.25);
  EXPECT_EQ(h.stop, RayStop::max_t);
  EXPECT_NEAR(h.t, 0.25, 0);
  // Outwards: leaves the domain box.
  h = vd.ray_exit(bottom, {2, 0}, {0, -1}, 1e9);
  EXPECT_EQ(h.stop, RayStop::domain);
  EXPECT_NEAR(h.point.y, vd.domain().y0, 1e-9);
  // One piece: the ray crosses the whole rectangle and hits its own top side (case v).
  const VoronoiDiagram one(rectangle(false));
  h = one.ray_exit(0, {2, 0}, {0, 1}, 100);
  EXPECT_EQ(h.stop, RayStop::own_segment);
  EXPECT_NEAR(h.t, 2, 1e-12);
  EXPECT_EQ(h.segment, 2);
}

TEST(Voronoi, NearestSegmentMatchesBruteForce) {
  std::mt19937 rng(9);
  const auto segs = ellipse(10, 4, 90);
  const VoronoiDiagram vd(segs);
  std::uniform_real_distribution<double> ux(-15, 15), uy(-10, 10);
  for (int k = 0; k < 500; ++k) {
    const Vec2 p{ux(rng), uy(rng)};
    const int s = vd.nearest_segment(p), r = nearest_segment_brute_force(segs, p);
    EXPECT_NEAR(segment_distance(segs[s], p), segment_distance(segs[r], p), 1e-12);
    EXPECT_NEAR(vd.distance(p), segment_distance(segs[r], p), 1e-12);
  }
}

// distance() (a ring search in a grid of segments) is the exact minimum
// over all segments, also for points far outside a thin box of segments (a
// straight curve sampled in floating point: one column of cells), which the
// search used to reach only after distance / cell rings (Solution 2 on a
// 9-point straight drawing took seconds).
TEST(Voronoi, DistanceIsTheExactMinimumAroundThinCurves) {
  std::mt19937 rng(11);
  std::vector<std::vector<Segment>> inputs{nearly_straight_9()};
  {
    std::vector<Vec2> p;
    for (int i = 0; i <= 200; ++i) p.push_back({0.5 * i, 3 + 1e-9 * (i % 2)});
    inputs.push_back(polyline_segments(p, false, 0, 0));
  }
  inputs.push_back(ellipse(10, 4, 90));
  for (const auto& segs : inputs) {
    const VoronoiDiagram vd(segs);
    const Box2 b = vd.domain();
    std::uniform_real_distribution<double> ux(b.x0, b.x1), uy(b.y0, b.y1);
    for (int k = 0; k < 2000; ++k) {
      const Vec2 p{ux(rng), uy(rng)};
      double want = INFINITY;
      for (const Segment& s : segs) want = std::min(want, segment_distance(s, p));
      ASSERT_EQ(vd.distance(p), want) << p.x << "," << p.y;
    }
  }
}

TEST(Voronoi, EdgesAreEquidistantAndInsideTheDomain) {
  const auto segs = ellipse(10, 4, 60);
  const VoronoiDiagram vd(segs);
  const Box2 b = vd.domain();
  ASSERT_GT(vd.edges().size(), 100u);
  for (const VoronoiEdge& e : vd.edges()) {
    for (Vec2 p : e.polyline) {
      EXPECT_TRUE(p.x >= b.x0 - 1e-9 && p.x <= b.x1 + 1e-9 && p.y >= b.y0 - 1e-9 && p.y <= b.y1 + 1e-9);
      auto site_d = [&](int k) {
        const VoronoiSite& s = vd.sites()[k];
        return s.is_point ? norm(p - s.a) : segment_distance(Segment{s.a, s.b}, p);
      };
      const double d0 = site_d(e.site[0]), d1 = site_d(e.site[1]);
      EXPECT_NEAR(d0, d1, 1e-6 * (1 + d0));
      EXPECT_NEAR(vd.distance(p), d0, 1e-6 * (1 + d0));
    }
  }
  for (const VoronoiVertex& v : vd.vertices()) EXPECT_NEAR(vd.distance(v.p), v.radius, 1e-6 * (1 + v.radius));
}

// Checks what every diagram promises: finite vertices equidistant from
// their sites, edges equidistant from their two sites.
void expect_consistent(const VoronoiDiagram& vd, const std::string& what) {
  for (const VoronoiVertex& v : vd.vertices()) {
    ASSERT_TRUE(std::isfinite(v.p.x) && std::isfinite(v.p.y) && std::isfinite(v.radius)) << what;
    EXPECT_NEAR(vd.distance(v.p), v.radius, 1e-6 * (1 + v.radius)) << what;
  }
  for (const VoronoiEdge& e : vd.edges())
    for (Vec2 p : e.polyline) {
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y)) << what;
      auto site_d = [&](int k) {
        const VoronoiSite& s = vd.sites()[k];
        return s.is_point ? norm(p - s.a) : segment_distance(Segment{s.a, s.b}, p);
      };
      EXPECT_NEAR(site_d(e.site[0]), site_d(e.site[1]), 1e-6 * (1 + site_d(e.site[0]))) << what;
    }
}

TEST(Voronoi, NearlyCollinearSamplesOfAStraightCurve) {
  // A straight curve sampled in floating point (a Cornsweet drawing's edge):
  // x wobbles by a few ulps, so neighbouring segments meet at angles of
  // 1e-15 rad. CGAL's exact construction of such a vertex divided by zero
  // (SIGFPE in GMP) and its interval construction returned NaN.
  const std::vector<Vec2> pts = {{119.5, 0.5},
                                 {119.49999999999994, 15.499999999999998},
                                 {119.49999999999999, 30.499999999999996},
                                 {119.49999999999999, 45.5},
                                 {119.49999999999999, 60.500000000000014},
                                 {119.49999999999999, 75.5},
                                 {119.49999999999999, 90.49999999999999},
                                 {119.49999999999999, 105.5},
                                 {119.5, 119.5}};
  std::vector<Segment> segs;
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) segs.push_back({pts[k], pts[k + 1], 0, 0, int(k)});
  const VoronoiDiagram vd(segs);
  EXPECT_GT(vd.vertices().size(), 5u);
  expect_consistent(vd, "the Cornsweet edge");
  // Variations: random chains along a line (vertical, horizontal, diagonal)
  // whose points are moved off it by 0-4 ulps.
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> ulps(-4, 4), count(3, 12);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = count(rng);
    const Vec2 dir = trial % 3 == 0 ? Vec2{0, 1} : (trial % 3 == 1 ? Vec2{1, 0} : Vec2{0.6, 0.8});
    std::vector<Segment> chain;
    Vec2 prev{};
    for (int k = 0; k < n; ++k) {
      Vec2 p = Vec2{119.5, 0.5} + (15.0 * k) * dir;
      for (int u = ulps(rng); u != 0; u += u > 0 ? -1 : 1) p.x = std::nextafter(p.x, u > 0 ? INFINITY : -INFINITY);
      for (int u = ulps(rng); u != 0; u += u > 0 ? -1 : 1) p.y = std::nextafter(p.y, u > 0 ? INFINITY : -INFINITY);
      if (k > 0) chain.push_back({prev, p, 0, 0, k - 1});
      prev = p;
    }
    try {
      const VoronoiDiagram d(chain);
      expect_consistent(d, "chain " + std::to_string(trial));
    } catch (const InputError& e) {
      // A wobble can fold a chain back onto itself: refused, never a crash.
      EXPECT_NE(std::string(e.what()).find("intersect"), std::string::npos) << e.what();
    }
  }
}

TEST(Voronoi, BadInput) {
  std::vector<Segment> cross = {{{0, 0}, {2, 2}, 0, 0, 0}, {{0, 2}, {2, 0}, 1, 0, 0}};
  try {
    VoronoiDiagram vd(cross);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("segments 0 (curve 0) and 1 (curve 1) intersect"), std::string::npos) << e.what();
  }
  std::vector<Segment> tee = {{{0, 0}, {2, 0}, 0, 0, 0}, {{1, 0}, {1, 2}, 1, 0, 0}};
  EXPECT_THROW(VoronoiDiagram{tee}, InputError);
  EXPECT_THROW(VoronoiDiagram{{}}, ArgumentError);
  const VoronoiDiagram vd(rectangle(true));
  EXPECT_THROW(vd.piece_id(5, 5), ArgumentError);
  EXPECT_THROW(vd.ray_exit(0, {0, 0}, {0, 0}, 1), ArgumentError);
}

TEST(Voronoi, FirstMedialHitEqualsTestingEveryMedialSegment) {
  // The grid walk must give the brute-force answer exactly: same t, same
  // (edge, segment), including rays that start on the curves, rays that miss,
  // and rays along the grid's axes.
  for (int shape = 0; shape < 3; ++shape) {
    std::vector<Segment> segs = shape == 0 ? rectangle(true) : shape == 1 ? ellipse(60, 25, 400) : std::vector<Segment>{};
    if (shape == 2) {  // a long zig-zag: a thin, wide grid
      std::vector<Vec2> p;
      for (int i = 0; i < 600; ++i) p.push_back({2.0 * i, (i % 2) * 3.0});
      segs = polyline_segments(p, false, 0, 0);
    }
    const VoronoiDiagram vd(segs);
    const auto& edges = vd.edges();
    const Box2 box = vd.domain();
    std::mt19937 rng(7 + shape);
    std::uniform_real_distribution<double> ux(box.x0, box.x1), uy(box.y0, box.y1), ua(0, 2 * M_PI);
    int hits = 0;
    for (int r = 0; r < 3000; ++r) {
      Vec2 o{ux(rng), uy(rng)};
      if (r % 5 == 0) {  // on a curve
        const Segment& s = segs[r % segs.size()];
        o = s.a + 0.5 * (s.b - s.a);
      }
      const double a = r % 7 == 0 ? (r % 4) * M_PI / 2 : ua(rng);
      const Vec2 d{std::cos(a), std::sin(a)};
      const double min_t = 1e-9, max_t = r % 3 == 0 ? 5.0 : 1e6;
      double bt = max_t;
      int be = -1, bk = -1;
      for (int e = 0; e < int(edges.size()); ++e) {
        if (!edges[e].medial) continue;
        const auto& pl = edges[e].polyline;
        for (int k = 0; k + 1 < int(pl.size()); ++k) {
          const Vec2 p = pl[k], q = pl[k + 1], ed = q - p, w = p - o;
          const double den = cross(d, ed);
          if (den == 0) continue;
          const double t = cross(w, ed) / den, u = cross(w, d) / den;
          if (u >= 0 && u <= 1 && t > min_t && t < bt) bt = t, be = e, bk = k;
        }
      }
      const VoronoiDiagram::MedialHit h = vd.first_medial_hit(o, d, min_t, max_t);
      ASSERT_EQ(h.edge, be) << "shape " << shape << " ray " << r;
      ASSERT_EQ(h.segment, bk) << "shape " << shape << " ray " << r;
      ASSERT_EQ(h.t, bt) << "shape " << shape << " ray " << r;
      hits += be >= 0;
    }
    EXPECT_GT(hits, 100) << "shape " << shape;  // many rays do reach the medial axis
  }
}

// The two constructions of a Voronoi vertex (voronoi.cpp): the interval one,
// used where its result is tight, and the 1024-bit MPFR one, reached only for
// nearly degenerate sites. Forcing MPFR for every vertex must give the same
// diagram: the same vertices (to 1e-9 of the sites' size; the interval result
// is itself within 1e-9 relative), the same edges and medial flags, and the
// same traces. (Once the fallback was reached for vertices near 0 and the
// trace of the rectangle ended elsewhere: this compares the paths directly.)
TEST(Voronoi, TheExactVertexConstructionGivesTheSameDiagram) {
  struct Case {
    std::string what;
    std::vector<Segment> segments;
  };
  std::vector<Case> cases = {{"rectangle", rectangle(false)},
                             {"rectangle with corners", rectangle(true)},
                             {"ellipse", ellipse(10, 5, 360)}};
  {  // the rectangle of the trace tests, [0,40] x [0,20], one piece per side
    const std::vector<Vec2> p = {{0, 0}, {40, 0}, {40, 20}, {0, 20}};
    std::vector<Segment> s;
    for (int i = 0; i < 4; ++i) s.push_back({p[i], p[(i + 1) % 4], 0, i, i});
    cases.push_back({"40 x 20 rectangle", s});
  }
  {  // a random star polygon around the origin (vertices near 0 and far from it)
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> r(0.5, 3);
    std::vector<Vec2> p;
    for (int i = 0; i < 40; ++i) {
      const double t = 2 * M_PI * i / 40, rad = r(rng);
      p.push_back({rad * std::cos(t), rad * std::sin(t)});
    }
    cases.push_back({"star", polyline_segments(p, true, 0, 0)});
  }
  struct Reset {
    ~Reset() { detail::set_vertex_construction(detail::VertexConstruction::automatic); }
  } reset;
  for (const Case& c : cases) {
    detail::set_vertex_construction(detail::VertexConstruction::automatic);
    const VoronoiDiagram a(c.segments);
    detail::set_vertex_construction(detail::VertexConstruction::exact_only);
    const VoronoiDiagram e(c.segments);
    detail::set_vertex_construction(detail::VertexConstruction::automatic);
    const Box2& d = a.domain();
    const double size = std::max(d.x1 - d.x0, d.y1 - d.y0), tol = 1e-9 * size;
    // The same sets (the arrays' order follows CGAL's, which may differ
    // where coordinates differ in the last bits): every vertex and every
    // edge's end points of one diagram within tol of one of the other's.
    ASSERT_EQ(a.vertices().size(), e.vertices().size()) << c.what;
    ASSERT_EQ(a.edges().size(), e.edges().size()) << c.what;
    const auto same_vertices = [tol](const VoronoiDiagram& x, const VoronoiDiagram& y) {
      int missing = 0;
      for (const VoronoiVertex& v : x.vertices()) {
        bool found = false;
        for (const VoronoiVertex& w : y.vertices())
          found = found || (norm(v.p - w.p) <= tol && std::fabs(v.radius - w.radius) <= tol);
        missing += !found;
      }
      return missing;
    };
    EXPECT_EQ(same_vertices(a, e), 0) << c.what << ": vertices of the interval diagram not in the exact one";
    EXPECT_EQ(same_vertices(e, a), 0) << c.what << ": vertices of the exact diagram not in the interval one";
    const auto same_edges = [tol](const VoronoiDiagram& x, const VoronoiDiagram& y) {
      int missing = 0;
      for (const VoronoiEdge& u : x.edges()) {
        bool found = false;
        for (const VoronoiEdge& w : y.edges()) {
          const bool ends = (norm(u.polyline.front() - w.polyline.front()) <= tol &&
                             norm(u.polyline.back() - w.polyline.back()) <= tol) ||
                            (norm(u.polyline.front() - w.polyline.back()) <= tol &&
                             norm(u.polyline.back() - w.polyline.front()) <= tol);
          found = found || (ends && u.medial == w.medial);
        }
        missing += !found;
      }
      return missing;
    };
    EXPECT_EQ(same_edges(a, e), 0) << c.what << ": edges of the interval diagram not in the exact one";
    EXPECT_EQ(same_edges(e, a), 0) << c.what << ": edges of the exact diagram not in the interval one";
    expect_consistent(e, c.what + " (exact vertices)");
  }
}

// One LocalDistance covering disk after disk along a path (as the uphill
// samples of Solution 2 do: each cover bounds its reach by the previous
// candidates instead of asking the diagram), with jumps far away between:
// the same values as distance(), bit for bit, inside and outside each disk.
TEST(Voronoi, LocalDistanceMovingCoversAreDistanceBitForBit) {
  std::mt19937 rng(29);
  std::vector<std::vector<Segment>> inputs{nearly_straight_9(), ellipse(10, 4, 90)};
  {
    std::vector<Vec2> p;
    for (int i = 0; i < 400; ++i) p.push_back({10 + 980.0 * i / 399, 500 + 200 * std::sin(6 * M_PI * i / 399)});
    inputs.push_back(polyline_segments(p, false, 0, 0));
  }
  for (const auto& segs : inputs) {
    const VoronoiDiagram vd(segs);
    const Box2 b = vd.domain();
    const double size = std::hypot(b.x1 - b.x0, b.y1 - b.y0);
    std::uniform_real_distribution<double> ux(b.x0, b.x1), uy(b.y0, b.y1), u01(0, 1);
    LocalDistance walker(vd);
    Vec2 c{ux(rng), uy(rng)};
    int compared = 0;
    for (int k = 0; k < 400; ++k) {
      const double rho = size * 0.01 * (0.2 + u01(rng));
      if (k % 50 == 49) c = {ux(rng), uy(rng)};  // a jump: the old candidates are far away
      else c = c + (rho * (1 + u01(rng))) * Vec2{std::cos(0.3 * k), std::sin(0.3 * k)};
      c = {std::clamp(c.x, b.x0, b.x1), std::clamp(c.y, b.y0, b.y1)};
      walker.cover(c, rho);
      ASSERT_TRUE(walker.covers(c));
      for (int q = 0; q < 12; ++q) {
        const double t = 2 * M_PI * u01(rng), s = q < 8 ? rho * u01(rng) : rho * (1 + 2 * u01(rng));
        const Vec2 p = c + s * Vec2{std::cos(t), std::sin(t)};
        ASSERT_EQ(walker.distance(p), vd.distance(p)) << "cover " << k << " at " << p.x << "," << p.y;
        ++compared;
      }
    }
    EXPECT_EQ(compared, 400 * 12);
  }
}

// segments_within() is exactly the segments within r (brute force), and
// LocalDistance gives distance()'s values bit for bit inside its disk (and
// asks the diagram outside it), on a dense curve, an ellipse and the thin
// boxes whose grids have tiny cells.
TEST(Voronoi, LocalDistanceIsDistanceBitForBit) {
  std::mt19937 rng(23);
  std::vector<std::vector<Segment>> inputs{nearly_straight_9()};
  {
    std::vector<Vec2> p;
    for (int i = 0; i < 400; ++i) p.push_back({10 + 980.0 * i / 399, 500 + 200 * std::sin(6 * M_PI * i / 399)});
    inputs.push_back(polyline_segments(p, false, 0, 0));
  }
  inputs.push_back(ellipse(10, 4, 90));
  for (const auto& segs : inputs) {
    const VoronoiDiagram vd(segs);
    const Box2 b = vd.domain();
    const double size = std::hypot(b.x1 - b.x0, b.y1 - b.y0);
    std::uniform_real_distribution<double> ux(b.x0, b.x1), uy(b.y0, b.y1), u01(0, 1);
    std::vector<int> near;
    for (int k = 0; k < 300; ++k) {
      const Vec2 c{ux(rng), uy(rng)};
      const double r = size * 0.05 * u01(rng);
      ASSERT_TRUE(vd.segments_within(c, r, &near));
      std::vector<int> want;
      for (int i = 0; i < int(segs.size()); ++i)
        if (segment_distance(segs[i], c) <= r) want.push_back(i);
      // (the squared comparison may keep a segment at r up to rounding)
      for (int i : want) EXPECT_TRUE(std::binary_search(near.begin(), near.end(), i)) << i;
      for (int i : near) EXPECT_LE(segment_distance(segs[i], c), r * (1 + 1e-12)) << i;
      EXPECT_TRUE(std::is_sorted(near.begin(), near.end()));
      LocalDistance local(vd);
      const double rho = size * 0.02 * u01(rng);
      local.cover(c, rho);
      for (int q = 0; q < 20; ++q) {
        // inside the disk, on its rim and outside it
        const double t = 2 * M_PI * u01(rng), s = q < 10 ? rho * u01(rng) : q < 15 ? rho : rho * (1 + 3 * u01(rng));
        const Vec2 p = c + s * Vec2{std::cos(t), std::sin(t)};
        ASSERT_EQ(local.distance(p), vd.distance(p)) << p.x << "," << p.y;
      }
    }
  }
}
