// A VoronoiDiagram does not depend on where the heap puts CGAL's faces and
// vertices: CGAL's containers iterate in address order (and its edge
// iterator picks one of an edge's two representations by address), so a
// diagram numbered or oriented in that order changed with the process's
// environment size or with earlier allocations (Solution 1 then made other
// meshes from the same drawing depending on the working directory). Here the
// same inputs are built after different patterns of earlier allocations
// (holes of many sizes in malloc's free lists, so CGAL's blocks land below
// and above each other in other orders) and everything the diagram exposes
// — sites, vertices, edges and their polylines bit for bit, the medial axis,
// piece boundaries, nearest segments (also at Voronoi vertices, where three
// sites tie), ray exits, medial hits and traces — must be identical.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/types.h"
#include "distance/segment.h"
#include "distance/trace.h"
#include "distance/voronoi.h"
#include "tests/support/heap_noise.h"

using namespace surf2d;
using namespace surf2d::distance;

using surf2d::test::HeapNoise;

namespace {

void put(std::ostringstream& o, Vec2 p) {
  char buf[80];
  std::snprintf(buf, sizeof buf, " %a %a", p.x, p.y);
  o << buf;
}
void put(std::ostringstream& o, double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, " %a", x);
  o << buf;
}

// Everything the diagram exposes, one item a line, doubles in hex.
std::vector<std::string> describe(const VoronoiDiagram& vd) {
  std::vector<std::string> out;
  auto line = [&](const std::ostringstream& o) { out.push_back(o.str()); };
  for (std::size_t k = 0; k < vd.sites().size(); ++k) {
    const VoronoiSite& s = vd.sites()[k];
    std::ostringstream o;
    o << "site " << k << ' ' << s.is_point << ' ' << s.segment << ' ' << s.corner;
    put(o, s.a);
    put(o, s.b);
    for (int p : s.pieces) o << ' ' << p;
    line(o);
  }
  for (std::size_t k = 0; k < vd.vertices().size(); ++k) {
    const VoronoiVertex& v = vd.vertices()[k];
    std::ostringstream o;
    o << "vertex " << k;
    put(o, v.p);
    put(o, v.radius);
    for (int e : v.edges) o << ' ' << e;
    line(o);
  }
  for (std::size_t k = 0; k < vd.edges().size(); ++k) {
    const VoronoiEdge& e = vd.edges()[k];
    std::ostringstream o;
    o << "edge " << k << " sites " << e.site[0] << ' ' << e.site[1] << " vertices " << e.vertex[0] << ' '
      << e.vertex[1] << ' ' << e.medial_candidate << e.medial << " polyline";
    for (Vec2 p : e.polyline) put(o, p);
    line(o);
  }
  for (const auto& pl : vd.medial_axis()) {
    std::ostringstream o;
    o << "medial";
    for (Vec2 p : pl) put(o, p);
    line(o);
  }
  for (int p = 0; p < vd.piece_count(); ++p) {
    std::ostringstream o;
    o << "boundary " << p;
    for (int e : vd.piece_boundary(p)) o << ' ' << e;
    line(o);
  }
  // Queries: nearest segments at every vertex (three-way ties) and on a
  // grid; rays and traces from points next to every tenth segment.
  {
    std::ostringstream o;
    o << "nearest";
    for (const VoronoiVertex& v : vd.vertices()) o << ' ' << vd.nearest_segment(v.p);
    const Box2& b = vd.domain();
    for (int j = 0; j <= 16; ++j)
      for (int i = 0; i <= 16; ++i) o << ' ' << vd.nearest_segment({b.x0 + (b.x1 - b.x0) * i / 16, b.y0 + (b.y1 - b.y0) * j / 16});
    line(o);
  }
  const auto& segs = vd.segments();
  for (std::size_t s = 0; s < segs.size(); s += 10) {
    const Vec2 a = segs[s].a, b = segs[s].b, mid = 0.5 * (a + b);
    const Vec2 n = normalized(Vec2{a.y - b.y, b.x - a.x});
    if (!(norm(n) > 0)) continue;
    for (double side : {1.0, -1.0}) {
      const Vec2 start = mid + (side * 1e-3 * norm(b - a)) * n, dir = side * n;
      std::ostringstream o;
      o << "ray " << s << ' ' << side;
      const RayHit h = vd.ray_exit(vd.segment_piece(int(s)), start, dir, 1e3);
      o << ' ' << int(h.stop) << ' ' << h.other_piece << ' ' << h.segment << ' ' << h.edge;
      put(o, h.t);
      const VoronoiDiagram::MedialHit m = vd.first_medial_hit(start, dir, 0, 1e3);
      o << " medial " << m.edge << ' ' << m.segment;
      put(o, m.t);
      TraceOptions to;
      to.extent = 1e3;
      const Trace t = trace_voronoi(vd, start, dir, to);
      o << " trace " << int(t.stop) << ' ' << t.medial_index;
      put(o, t.end_distance);
      for (Vec2 p : t.path) put(o, p);
      line(o);
    }
  }
  return out;
}

// Star-shaped closed polygon around c (never self-crossing).
std::vector<Vec2> star(std::mt19937& rng, Vec2 c, double r, int n) {
  std::uniform_real_distribution<double> u(0.6, 1.0);
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n, rr = r * u(rng);
    p.push_back({c.x + rr * std::cos(t), c.y + rr * std::sin(t)});
  }
  return p;
}

struct Input {
  std::string name;
  std::vector<Segment> segments;
};

std::vector<Input> inputs() {
  std::vector<Input> out;
  {  // a rectangle with tagged corners: co-circular sites, zero-length edges
    const std::vector<Vec2> p = {{0, 0}, {4, 0}, {4, 2}, {0, 2}};
    std::vector<Segment> s;
    for (int i = 0; i < 4; ++i) s.push_back({p[i], p[(i + 1) % 4], 0, i, i});
    out.push_back({"rectangle", s});
  }
  {  // a regular 48-gon (many co-circular vertices) and a square inside it
    std::vector<Vec2> p, q;
    for (int i = 0; i < 48; ++i) p.push_back({10 * std::cos(2 * M_PI * i / 48), 10 * std::sin(2 * M_PI * i / 48)});
    q = {{-2, -2}, {2, -2}, {2, 2}, {-2, 2}};
    auto s = polyline_segments(p, true, 0, 0);
    const auto t = polyline_segments(q, true, 1, 0);
    s.insert(s.end(), t.begin(), t.end());
    out.push_back({"48-gon and square", s});
  }
  {  // random star polygons side by side, and an open zig-zag between them
    std::mt19937 rng(7);
    std::vector<Segment> s;
    for (int k = 0; k < 3; ++k) {
      const auto t = polyline_segments(star(rng, {30.0 * k, 0}, 12, 40 + 20 * k), true, k, 0);
      s.insert(s.end(), t.begin(), t.end());
    }
    std::vector<Vec2> z;
    for (int i = 0; i < 30; ++i) z.push_back({-10 + 2.0 * i, 20 + (i % 2 ? 1.5 : -1.5)});
    const auto t = polyline_segments(z, false, 3, 0);
    s.insert(s.end(), t.begin(), t.end());
    out.push_back({"stars and zig-zag", s});
  }
  {  // a straight line sampled in floating point (nearly collinear sites:
     // the MPFR vertex construction) and a parallel one
    std::vector<Vec2> a, b;
    for (int i = 0; i <= 20; ++i) a.push_back({0.1 * i, 0.3 * 0.1 * i}), b.push_back({0.1 * i, 0.3 * 0.1 * i + 1});
    auto s = polyline_segments(a, false, 0, 0);
    const auto t = polyline_segments(b, false, 1, 0);
    s.insert(s.end(), t.begin(), t.end());
    out.push_back({"sampled straight lines", s});
  }
  return out;
}

}  // namespace

TEST(VoronoiLayout, TheDiagramDoesNotDependOnEarlierAllocations) {
  for (const Input& in : inputs()) {
    std::vector<std::string> first;
    for (unsigned trial = 0; trial < 6; ++trial) {
      std::vector<std::string> got;
      {
        const HeapNoise noise(1000 + trial, trial == 0 ? 0 : 300 * int(trial));
        const VoronoiDiagram vd(in.segments);
        got = describe(vd);
      }
      if (trial == 0) {
        first = got;
        ASSERT_GT(first.size(), 10u) << in.name;
        continue;
      }
      ASSERT_EQ(got.size(), first.size()) << in.name << ", trial " << trial;
      for (std::size_t k = 0; k < got.size(); ++k)
        ASSERT_EQ(got[k], first[k]) << in.name << ", trial " << trial << ": item " << k << " differs";
    }
  }
}

// The numbering and orientation the diagram promises: sites are the points
// in order of first appearance, then the segments by index; vertices sorted
// by position; every edge runs from the vertex of the side where its lower
// site is first (so site[0] < site[1], up to edges of one site), every
// vertex's edges are listed in increasing order, and edges are sorted by
// (site[0], site[1]).
TEST(VoronoiLayout, NumberingAndOrientationAreCanonical) {
  for (const Input& in : inputs()) {
    const VoronoiDiagram vd(in.segments);
    const auto& sites = vd.sites();
    const auto& segs = vd.segments();
    // points first, by first appearance among the segments' ends
    std::vector<Vec2> order;
    for (const Segment& s : segs)
      for (Vec2 p : {s.a, s.b})
        if (std::find(order.begin(), order.end(), p) == order.end()) order.push_back(p);
    std::size_t k = 0;
    for (; k < sites.size() && sites[k].is_point; ++k) {
      ASSERT_LT(k, order.size()) << in.name;
      EXPECT_EQ(sites[k].a, order[k]) << in.name << ": point site " << k;
    }
    EXPECT_EQ(k, order.size()) << in.name;
    for (std::size_t j = k + 1; j < sites.size(); ++j) {
      EXPECT_FALSE(sites[j].is_point) << in.name;
      EXPECT_LT(sites[j - 1].segment, sites[j].segment) << in.name << ": segment sites " << j - 1 << ", " << j;
    }
    const auto& vs = vd.vertices();
    for (std::size_t j = 1; j < vs.size(); ++j)
      EXPECT_TRUE(vs[j - 1].p.x < vs[j].p.x || (vs[j - 1].p.x == vs[j].p.x && vs[j - 1].p.y <= vs[j].p.y))
          << in.name << ": vertices " << j - 1 << ", " << j;
    const auto& es = vd.edges();
    for (std::size_t j = 0; j < es.size(); ++j) {
      EXPECT_LE(es[j].site[0], es[j].site[1]) << in.name << ": edge " << j;
      if (j > 0)
        EXPECT_LE(std::make_pair(es[j - 1].site[0], es[j - 1].site[1]), std::make_pair(es[j].site[0], es[j].site[1]))
            << in.name << ": edges " << j - 1 << ", " << j;
      // the polyline starts / ends at its vertices exactly
      if (es[j].vertex[0] >= 0) EXPECT_EQ(es[j].polyline.front(), vs[es[j].vertex[0]].p) << in.name << ": edge " << j;
      if (es[j].vertex[1] >= 0) EXPECT_EQ(es[j].polyline.back(), vs[es[j].vertex[1]].p) << in.name << ": edge " << j;
    }
    for (const VoronoiVertex& v : vs)
      for (std::size_t j = 1; j < v.edges.size(); ++j) EXPECT_LT(v.edges[j - 1], v.edges[j]) << in.name;
  }
}

// The construction's own loops (vertex positions, sampled and clipped edges,
// medial tests) run in parallel for VoronoiOptions::threads != 1: the diagram
// must be the same bits as the serial one, whatever the thread count.
TEST(VoronoiLayout, ParallelConstructionEqualsSerial) {
  std::vector<Input> all = inputs();
  {  // many blobs (thousands of edges, so the loops are cut into pieces)
    std::mt19937 rng(11);
    std::vector<Segment> s;
    for (int k = 0; k < 24; ++k) {
      const auto t = polyline_segments(star(rng, {30.0 * (k % 6), 30.0 * (k / 6)}, 11, 24), true, k, 0);
      s.insert(s.end(), t.begin(), t.end());
    }
    all.push_back({"24 stars", s});
  }
  for (const Input& in : all) {
    VoronoiOptions serial;
    serial.threads = 1;
    const std::vector<std::string> want = describe(VoronoiDiagram(in.segments, serial));
    ASSERT_GT(want.size(), 10u) << in.name;
    for (int threads : {2, 3, 0}) {
      VoronoiOptions o;
      o.threads = threads;
      const std::vector<std::string> got = describe(VoronoiDiagram(in.segments, o));
      ASSERT_EQ(got.size(), want.size()) << in.name << ", " << threads << " threads";
      for (std::size_t k = 0; k < got.size(); ++k)
        ASSERT_EQ(got[k], want[k]) << in.name << ", " << threads << " threads: item " << k << " differs";
    }
  }
  VoronoiOptions bad;
  bad.threads = -1;
  EXPECT_THROW(VoronoiDiagram(all[0].segments, bad), surf2d::ArgumentError);
}
