// The CGAL-free geometry of a VoronoiDiagram's edges (detail/voronoi_impl.h):
// the sampled parabola of a point and a segment, the exact line of a straight
// edge far from the domain, the clip of an edge's polyline to the domain and
// the edge's medial test. The construction that calls these walks CGAL's
// graph in voronoi.cpp.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/geometry.h"
#include "distance/detail/voronoi_impl.h"

namespace surf2d::distance {

namespace detail {

// The line a straight Voronoi edge of sites a and b lies on, from the
// sites' own coordinates: the perpendicular bisector of two points, the
// perpendicular at a point to the segment it ends, the angle bisector of two
// segments at their shared end. False for other pairs.
//
// Nearly parallel segments (a straight curve sampled in floating point) put
// Voronoi vertices 1e16 away, where a double's spacing is 2: an edge drawn
// from such a vertex, or CGAL's Ray_2 (its source and source + direction),
// misses the bisector inside the domain by whole units. Edges whose ends lie
// that far out are put back on this line (edges of ordinary diagrams are
// unchanged).
bool exact_bisector_line(const VoronoiSite& a, const VoronoiSite& b, Vec2& anchor, Vec2& dir) {
  auto ends = [](const VoronoiSite& s, Vec2 p) { return s.a == p || s.b == p; };
  if (a.is_point && b.is_point) {
    if (a.a == b.a) return false;
    anchor = 0.5 * (a.a + b.a);
    const Vec2 d = b.a - a.a;
    dir = {-d.y, d.x};
  } else if (a.is_point != b.is_point) {
    const VoronoiSite &p = a.is_point ? a : b, &s = a.is_point ? b : a;
    if (!ends(s, p.a)) return false;
    anchor = p.a;
    const Vec2 d = (s.a == p.a ? s.b : s.a) - p.a;
    dir = {-d.y, d.x};
  } else {
    Vec2 shared;
    if (ends(b, a.a)) shared = a.a;
    else if (ends(b, a.b)) shared = a.b;
    else return false;
    const Vec2 u1 = (a.a == shared ? a.b : a.a) - shared, u2 = (b.a == shared ? b.b : b.a) - shared;
    if (!(norm(u1) > 0) || !(norm(u2) > 0)) return false;
    // unit(u1) - unit(u2) is well conditioned where the segments are nearly
    // collinear; the internal bisector is perpendicular to it.
    const Vec2 w = (1 / norm(u1)) * u1 - (1 / norm(u2)) * u2;
    anchor = shared;
    dir = {-w.y, w.x};
  }
  const double n = norm(dir);
  if (!(n > 0) || !std::isfinite(n)) return false;
  dir = (1 / n) * dir;
  return true;
}
// The point of that line nearest p, but at most `reach` from the anchor: a
// far end is replaced by a point beyond the domain whose coordinates are
// precise (1e16 itself is not).
Vec2 pull_in(Vec2 p, Vec2 anchor, Vec2 dir, double reach) {
  return anchor + std::clamp(dot(p - anchor, dir), -reach, reach) * dir;
}

}  // namespace detail

namespace {

// Clip of segment p->q to box; returns false if outside.
bool clip(const Box2& b, Vec2& p, Vec2& q, bool& cut_p, bool& cut_q) { return clip_to_box(b, p, q, &cut_p, &cut_q); }

struct Run {
  std::vector<Vec2> pts;
  bool start_cut = false, end_cut = false;
};
// Pieces of polyline inside the box.
std::vector<Run> clip_polyline(const Box2& box, const std::vector<Vec2>& pl) {
  std::vector<Run> runs;
  bool open = false;
  for (std::size_t k = 0; k + 1 < pl.size(); ++k) {
    Vec2 p = pl[k], q = pl[k + 1];
    bool cp = false, cq = false;
    if (!clip(box, p, q, cp, cq)) { open = false; continue; }
    if (!open || cp) {
      runs.push_back({{p}, cp || (k > 0 && !open), false});
      open = true;
    }
    runs.back().pts.push_back(q);
    if (cq) { runs.back().end_cut = true; open = false; }
  }
  return runs;
}

}  // namespace

std::vector<Vec2> VoronoiDiagram::Impl::parabola(Vec2 focus, const VoronoiSite& seg, Vec2 P, Vec2 Q) const {
  const Vec2 u = normalized(seg.b - seg.a);
  Vec2 n{-u.y, u.x};
  double yf = dot(focus - seg.a, n);
  if (yf < 0) { n = -1.0 * n; yf = -yf; }
  if (!(yf > 1e-3 * eps)) return {P, Q};  // degenerate: 1e-12 of the domain (scale-free)
  const double tf = dot(focus - seg.a, u);
  double tp = dot(P - seg.a, u), tq = dot(Q - seg.a, u);
  const double dt = std::sqrt(8 * tol * yf);
  std::vector<Vec2> out{P};
  if (!(std::fabs(tq - tp) / dt <= 10000)) {
    // Too long for 10000 chords within tol (an end far outside the domain,
    // as nearly parallel sites make): only the part over the domain is
    // sampled, from points of the parabola just beyond it (so the clip
    // cuts the edge there).
    double t0 = INFINITY, t1 = -INFINITY;
    for (Vec2 c : {Vec2{domain.x0, domain.y0}, Vec2{domain.x1, domain.y0}, Vec2{domain.x0, domain.y1},
                   Vec2{domain.x1, domain.y1}}) {
      t0 = std::min(t0, dot(c - seg.a, u));
      t1 = std::max(t1, dot(c - seg.a, u));
    }
    const double margin = 0.01 * (t1 - t0) + dt;
    t0 -= margin;
    t1 += margin;
    const auto at = [&](double t) { return seg.a + t * u + (((t - tf) * (t - tf) + yf * yf) / (2 * yf)) * n; };
    const double cp = std::clamp(tp, t0, t1), cq = std::clamp(tq, t0, t1);
    if (cp != tp) out = {P, at(cp)};
    tp = cp;
    if (cq != tq) Q = at(cq), tq = cq;
  }
  const int m = std::clamp(int(std::ceil(std::fabs(tq - tp) / dt)), 1, 10000);
  for (int k = 1; k < m; ++k) {
    const double t = tp + (tq - tp) * k / m;
    const double y = ((t - tf) * (t - tf) + yf * yf) / (2 * yf);
    out.push_back(seg.a + t * u + y * n);
  }
  out.push_back(Q);
  return out;
}

void VoronoiDiagram::Impl::clip_edge(const std::vector<Vec2>& pl, int s0, int s1, int v0, int v1,
                                     std::vector<VoronoiEdge>* edges, std::vector<Box2>* edge_box) const {
  for (Run& r : clip_polyline(domain, pl)) {
    if (r.pts.size() < 2) continue;
    VoronoiEdge e;
    e.site[0] = s0;
    e.site[1] = s1;
    e.vertex[0] = (!r.start_cut && r.pts.front() == pl.front()) ? v0 : -1;
    e.vertex[1] = (!r.end_cut && r.pts.back() == pl.back()) ? v1 : -1;
    e.polyline = std::move(r.pts);
    const VoronoiSite &a = sites[s0], &b = sites[s1];
    e.medial_candidate = !point_is_end_of(a, b) && !point_is_end_of(b, a);
    if (e.medial_candidate) {
      // Object angle at the arc-length mid-point.
      double len = 0;
      for (std::size_t k = 0; k + 1 < e.polyline.size(); ++k) len += norm(e.polyline[k + 1] - e.polyline[k]);
      double acc = 0;
      Vec2 mid = e.polyline.front();
      for (std::size_t k = 0; k + 1 < e.polyline.size(); ++k) {
        const double l = norm(e.polyline[k + 1] - e.polyline[k]);
        if (acc + l >= len / 2) {
          mid = e.polyline[k] + (l > 0 ? (len / 2 - acc) / l : 0.0) * (e.polyline[k + 1] - e.polyline[k]);
          break;
        }
        acc += l;
      }
      e.medial = object_angle(e, mid) >= opt.medial_min_angle;
    }
    Box2 bb;
    for (Vec2 p : e.polyline) bb.add(p);
    edges->push_back(std::move(e));
    edge_box->push_back(bb);
  }
}

// A long polyline for a ray / line, clipped later.
std::vector<Vec2> VoronoiDiagram::Impl::long_line(Vec2 p, Vec2 d, bool both) const {
  const double L = 4 * (std::fabs(domain.x1 - domain.x0) + std::fabs(domain.y1 - domain.y0)) +
                   norm(p - Vec2{domain.x0, domain.y0});
  d = normalized(d);
  if (both) return {p - L * d, p + L * d};
  return {p, p + L * d};
}

}  // namespace surf2d::distance
