// The queries of a VoronoiDiagram (voronoi.h) on its CGAL-free arrays
// (detail/voronoi_impl.h): accessors, exact nearest distances through a
// uniform grid of segments, the medial axis, Solution 1's ray exits, and the
// first medial hit of a ray through a uniform grid of medial segments. The
// grids are built here too (the construction in voronoi.cpp calls them).
// nearest_segment, which walks CGAL's graph, is in voronoi.cpp.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/geometry.h"
#include "distance/detail/voronoi_impl.h"
#include "distance/voronoi.h"

namespace surf2d::distance {

using detail::size_grid;

const std::vector<Segment>& VoronoiDiagram::segments() const { return impl_->segments; }
const Box2& VoronoiDiagram::domain() const { return impl_->domain; }
const std::vector<VoronoiSite>& VoronoiDiagram::sites() const { return impl_->sites; }
const std::vector<VoronoiEdge>& VoronoiDiagram::edges() const { return impl_->edges; }
const std::vector<VoronoiVertex>& VoronoiDiagram::vertices() const { return impl_->vertices; }
int VoronoiDiagram::piece_count() const { return int(impl_->piece_ids.size()); }

int VoronoiDiagram::piece_id(int curve, int piece) const {
  auto it = impl_->piece_ids.find({curve, piece});
  if (it == impl_->piece_ids.end())
    throw ArgumentError("VoronoiDiagram::piece_id: no segment has curve " + std::to_string(curve) + ", piece " +
                        std::to_string(piece));
  return it->second;
}

int VoronoiDiagram::segment_piece(int s) const {
  if (s < 0 || s >= int(impl_->segments.size()))
    throw ArgumentError("VoronoiDiagram::segment_piece: segment " + std::to_string(s) + " out of range");
  return impl_->seg_piece[s];
}

int VoronoiDiagram::piece_at(Vec2 p) const { return impl_->seg_piece[nearest_segment(p)]; }

double VoronoiDiagram::distance(Vec2 p) const {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw ArgumentError("VoronoiDiagram::distance: non-finite point");
  if (impl_->seg_grid.empty()) return segment_distance(impl_->segments[nearest_segment(p)], p);
  return impl_->nearest_distance(p);  // the same minimum, without the SDG walk
}

const std::vector<int>& VoronoiDiagram::piece_boundary(int piece) const {
  if (piece < 0 || piece >= piece_count())
    throw ArgumentError("VoronoiDiagram::piece_boundary: piece " + std::to_string(piece) + " out of range");
  return impl_->boundary[piece];
}

void VoronoiDiagram::Impl::build_segment_grid() {
  for (const Segment& sg : segments) seg_box.add(sg.a), seg_box.add(sg.b);
  if (segments.empty()) return;
  const double w = seg_box.x1 - seg_box.x0, h = seg_box.y1 - seg_box.y0;
  if (!size_grid(w, h, segments.size(), seg_cell, seg_w, seg_h)) {
    seg_w = seg_h = 0;
    return;
  }
  seg_grid.assign(static_cast<std::size_t>(seg_w) * seg_h, {});
  auto cx = [&](double x) { return static_cast<int>(std::clamp(std::floor((x - seg_box.x0) / seg_cell), 0.0, double(seg_w - 1))); };
  auto cy = [&](double y) { return static_cast<int>(std::clamp(std::floor((y - seg_box.y0) / seg_cell), 0.0, double(seg_h - 1))); };
  for (int i = 0; i < int(segments.size()); ++i) {
    const Segment& sg = segments[i];
    for (int y = cy(std::min(sg.a.y, sg.b.y)); y <= cy(std::max(sg.a.y, sg.b.y)); ++y)
      for (int x = cx(std::min(sg.a.x, sg.b.x)); x <= cx(std::max(sg.a.x, sg.b.x)); ++x)
        seg_grid[static_cast<std::size_t>(y) * seg_w + x].push_back(i);
  }
}

namespace {

// The square of segment_distance(s, p) (segment.cpp), the same operations in
// the same order: sqrt of the smallest square == the smallest distance, bit
// for bit (sqrt is correctly rounded and monotone), one sqrt instead of many.
inline double squared_distance(const Segment& s, Vec2 p) {
  const Vec2 d = s.b - s.a;
  const double len2 = dot(d, d);
  Vec2 q = s.a;
  if (len2 > 0) {
    double t = dot(p - s.a, d) / len2;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    q = s.a + t * d;
  }
  const Vec2 e = p - q;
  return dot(e, e);
}

// squared_distance() of the segment from a to a + d, len2 = dot(d, d), the
// same operations on the same values: the same bits.
inline double squared_distance(Vec2 a, Vec2 d, double len2, Vec2 p) {
  Vec2 q = a;
  if (len2 > 0) {
    double t = dot(p - a, d) / len2;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    q = a + t * d;
  }
  const Vec2 e = p - q;
  return dot(e, e);
}

}  // namespace

bool VoronoiDiagram::segments_within(Vec2 p, double r, std::vector<int>* out) const {
  const Impl& m = *impl_;
  out->clear();
  if (m.seg_grid.empty()) return false;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !(r >= 0))
    throw ArgumentError("VoronoiDiagram::segments_within: non-finite point or negative radius");
  auto cx = [&](double x) { return static_cast<int>(std::clamp(std::floor((x - m.seg_box.x0) / m.seg_cell), 0.0, double(m.seg_w - 1))); };
  auto cy = [&](double y) { return static_cast<int>(std::clamp(std::floor((y - m.seg_box.y0) / m.seg_cell), 0.0, double(m.seg_h - 1))); };
  const double r2 = r * r;
  const int x0 = cx(p.x - r), x1 = cx(p.x + r), y0 = cy(p.y - r), y1 = cy(p.y + r);
  if (double(x1 - x0 + 1) * double(y1 - y0 + 1) > double(m.segments.size())) {
    // More cells than segments (a grid of tiny cells along a thin box): every
    // segment once, in order.
    for (int i = 0; i < int(m.segments.size()); ++i)
      if (squared_distance(m.segments[i], p) <= r2) out->push_back(i);
    return true;
  }
  // (a segment within r of p has a point in the square, and is listed in
  // that point's cell: the cell maps are monotone)
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      for (int i : m.seg_grid[static_cast<std::size_t>(y) * m.seg_w + x]) out->push_back(i);
  std::sort(out->begin(), out->end());
  out->erase(std::unique(out->begin(), out->end()), out->end());
  out->erase(std::remove_if(out->begin(), out->end(), [&](int i) { return squared_distance(m.segments[i], p) > r2; }),
             out->end());
  return true;
}

void LocalDistance::cover(Vec2 centre, double radius) {
  // The reach only needs an upper bound of distance(centre): the least
  // distance to the previous cover's candidates is one (a minimum over some
  // of the segments), cheaper than the diagram's query, and as tight where
  // the disk moves along a path. A larger reach gives more candidates, never
  // other values.
  double d = std::numeric_limits<double>::infinity();
  if (covered_ && std::isfinite(centre.x) && std::isfinite(centre.y)) {
    double best = d;
    for (const Candidate& c : cand_) best = std::min(best, squared_distance(c.a, c.d, c.len2, centre));
    d = std::sqrt(best);
  }
  covered_ = false;
  if (!std::isfinite(d)) d = vd_->distance(centre);  // (throws for a non-finite centre)
  // A margin for the rounding of the segment distances (relative to the
  // magnitudes involved): a superset of the candidates changes nothing.
  const double reach = d + 2 * radius + 1e-9 * (d + 2 * radius + std::fabs(centre.x) + std::fabs(centre.y));
  if (!(radius >= 0) || !std::isfinite(reach) || !vd_->segments_within(centre, reach, &near_) || near_.empty()) return;
  const auto& segs = vd_->segments();
  cand_.resize(near_.size());
  for (size_t k = 0; k < near_.size(); ++k) {
    const Segment& s = segs[near_[k]];
    const Vec2 dd = s.b - s.a;
    cand_[k] = {s.a, dd, dot(dd, dd)};
  }
  centre_ = centre;
  radius_ = radius;
  covered_ = true;
}

double LocalDistance::distance(Vec2 p) const {
  if (!covers(p)) return vd_->distance(p);
  double best = std::numeric_limits<double>::infinity();
  for (const Candidate& c : cand_) best = std::min(best, squared_distance(c.a, c.d, c.len2, p));
  return std::sqrt(best);
}

double VoronoiDiagram::Impl::nearest_distance(Vec2 p) const {
  const int x0 = static_cast<int>(std::clamp(std::floor((p.x - seg_box.x0) / seg_cell), 0.0, double(seg_w - 1)));
  const int y0 = static_cast<int>(std::clamp(std::floor((p.y - seg_box.y0) / seg_cell), 0.0, double(seg_h - 1)));
  double best2 = std::numeric_limits<double>::infinity();  // the smallest squared distance so far
  auto visit = [&](int x, int y) {
    for (int i : seg_grid[static_cast<std::size_t>(y) * seg_w + x]) best2 = std::min(best2, squared_distance(segments[i], p));
  };
  // How far p lies outside the segments' box in x and in y (0 inside).
  const double out_x = std::max({seg_box.x0 - p.x, p.x - seg_box.x1, 0.0});
  const double out_y = std::max({seg_box.y0 - p.y, p.y - seg_box.y1, 0.0});
  for (int r = 0;; ++r) {
    const int xa = x0 - r, xb = x0 + r, ya = y0 - r, yb = y0 + r;
    // ring r only: its rows ya and yb, then its columns xa and xb between them
    const int cx0 = std::max(xa, 0), cx1 = std::min(xb, seg_w - 1);
    auto row = [&](int y) {
      if (y >= 0 && y < seg_h)
        for (int x = cx0; x <= cx1; ++x) visit(x, y);
    };
    auto column = [&](int x) {
      if (x >= 0 && x < seg_w)
        for (int y = std::max(ya + 1, 0); y <= std::min(yb - 1, seg_h - 1); ++y) visit(x, y);
    };
    row(ya);
    if (r > 0) row(yb), column(xa), column(xb);
    // Past as many cells as segments (tiny cells along a thin box), the
    // plain minimum over all segments is cheaper than more rings.
    if (double(2 * r + 1) * double(2 * r + 1) > double(segments.size())) {
      for (const Segment& sg : segments) best2 = std::min(best2, squared_distance(sg, p));
      return std::sqrt(best2);
    }
    // Every segment not yet seen lies in the box beyond one side of the
    // square of rings <= r (and inside the segments' box): `reach` is the
    // smallest distance from p to those boxes. (The distance across the other
    // axis matters for points far outside a thin box: a straight curve's
    // single column of cells, seen from the side, needed r ~ distance / cell.)
    double reach = std::numeric_limits<double>::infinity();
    auto side = [&](double across, double along) { reach = std::min(reach, std::hypot(std::max(across, 0.0), along)); };
    if (xa > 0) side(p.x - (seg_box.x0 + xa * seg_cell), out_y);
    if (xb < seg_w - 1) side(seg_box.x0 + (xb + 1) * seg_cell - p.x, out_y);
    if (ya > 0) side(p.y - (seg_box.y0 + ya * seg_cell), out_x);
    if (yb < seg_h - 1) side(seg_box.y0 + (yb + 1) * seg_cell - p.y, out_x);
    const double best = std::sqrt(best2);
    if (best <= reach * (1 - 1e-12)) return best;  // (margin for the rounding of reach)
    if (xa <= 0 && ya <= 0 && xb >= seg_w - 1 && yb >= seg_h - 1) return best;
  }
}

void VoronoiDiagram::Impl::build_medial_grid() {
  std::size_t n = 0;
  for (const VoronoiEdge& e : edges) {
    if (!e.medial) continue;
    for (std::size_t k = 0; k + 1 < e.polyline.size(); ++k) {
      const Vec2 a = e.polyline[k], b = e.polyline[k + 1];
      if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y)) continue;
      med_box.add(a), med_box.add(b);
      ++n;
    }
  }
  if (n == 0) return;
  const double w = med_box.x1 - med_box.x0, h = med_box.y1 - med_box.y0;
  // About one segment per cell, at most 1024 cells per side (a ray that hits
  // nothing crosses at most ~2048 cells).
  if (!size_grid(w, h, n, med_cell, med_w, med_h)) {
    med_w = med_h = 0;
    return;
  }
  med_grid.assign(static_cast<std::size_t>(med_w) * med_h, {});
  // Boxes grown by a small margin, so a hit on a cell border is found from
  // either side.
  const double margin = 1e-7 * med_cell;
  auto cx = [&](double x) { return static_cast<int>(std::clamp(std::floor((x - med_box.x0) / med_cell), 0.0, double(med_w - 1))); };
  auto cy = [&](double y) { return static_cast<int>(std::clamp(std::floor((y - med_box.y0) / med_cell), 0.0, double(med_h - 1))); };
  for (int e = 0; e < int(edges.size()); ++e) {
    if (!edges[e].medial) continue;
    const auto& pl = edges[e].polyline;
    for (int k = 0; k + 1 < int(pl.size()); ++k) {
      const Vec2 a = pl[k], b = pl[k + 1];
      if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y)) continue;
      for (int y = cy(std::min(a.y, b.y) - margin); y <= cy(std::max(a.y, b.y) + margin); ++y)
        for (int x = cx(std::min(a.x, b.x) - margin); x <= cx(std::max(a.x, b.x) + margin); ++x)
          med_grid[static_cast<std::size_t>(y) * med_w + x].emplace_back(e, k);
    }
  }
}

VoronoiDiagram::MedialHit VoronoiDiagram::first_medial_hit(Vec2 origin, Vec2 d, double min_t, double max_t) const {
  const Impl& m = *impl_;
  MedialHit best;
  best.t = max_t;
  auto test = [&](int e, int k) {
    const auto& pl = m.edges[e].polyline;
    const auto hit = line_intersection(origin, d, pl[k], pl[k + 1] - pl[k]);
    if (!hit) return;
    const double t = hit->t, u = hit->u;
    if (!(u >= 0 && u <= 1 && t > min_t)) return;
    if (t < best.t || (t == best.t && best.edge >= 0 && std::pair{e, k} < std::pair{best.edge, best.segment})) {
      best.t = t;
      best.edge = e;
      best.segment = k;
    }
  };
  const bool finite_ray = std::isfinite(origin.x) && std::isfinite(origin.y) && std::isfinite(d.x) &&
                          std::isfinite(d.y) && (d.x != 0 || d.y != 0);
  if (m.med_w == 0 || !finite_ray) {
    // No grid (no finite medial segment, or a degenerate query): test all.
    for (int e = 0; e < int(m.edges.size()); ++e)
      if (m.edges[e].medial)
        for (int k = 0; k + 1 < int(m.edges[e].polyline.size()); ++k) test(e, k);
    if (best.edge < 0) best.t = max_t;
    return best;
  }
  // Clip the ray to the grid box (slabs), then walk its cells in order.
  const Box2& B = m.med_box;
  const double gx1 = B.x0 + m.med_w * m.med_cell, gy1 = B.y0 + m.med_h * m.med_cell;
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  auto slab = [&](double o, double dd, double lo, double hi) {
    if (dd == 0) {
      if (o < lo || o > hi) t1 = -1;
      return;
    }
    double a = (lo - o) / dd, b = (hi - o) / dd;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  };
  slab(origin.x, d.x, B.x0, gx1);
  slab(origin.y, d.y, B.y0, gy1);
  if (!(t0 <= t1)) return best;
  const Vec2 p0 = origin + t0 * d;
  int ix = static_cast<int>(std::clamp(std::floor((p0.x - B.x0) / m.med_cell), 0.0, double(m.med_w - 1)));
  int iy = static_cast<int>(std::clamp(std::floor((p0.y - B.y0) / m.med_cell), 0.0, double(m.med_h - 1)));
  const int sx = d.x > 0 ? 1 : (d.x < 0 ? -1 : 0), sy = d.y > 0 ? 1 : (d.y < 0 ? -1 : 0);
  const double inf = std::numeric_limits<double>::infinity();
  auto next_x = [&](int i) { return sx == 0 ? inf : (B.x0 + (sx > 0 ? i + 1 : i) * m.med_cell - origin.x) / d.x; };
  auto next_y = [&](int j) { return sy == 0 ? inf : (B.y0 + (sy > 0 ? j + 1 : j) * m.med_cell - origin.y) / d.y; };
  double tx = next_x(ix), ty = next_y(iy);
  int extra = -1;  // cells still to visit after the stop test first held
  for (;;) {
    for (const auto& [e, k] : m.med_grid[static_cast<std::size_t>(iy) * m.med_w + ix]) test(e, k);
    const double t_exit = std::min(tx, ty);
    if (extra < 0 && best.edge >= 0 && best.t <= t_exit) extra = 1;  // one more cell for ties on the border
    if (extra == 0 || t_exit > max_t || t_exit > t1) break;
    if (extra > 0) --extra;
    if (tx < ty) {
      ix += sx;
      tx = next_x(ix);
    } else {
      iy += sy;
      ty = next_y(iy);
    }
    if (ix < 0 || iy < 0 || ix >= m.med_w || iy >= m.med_h) break;
  }
  if (best.edge < 0) best.t = max_t;
  return best;
}

std::vector<std::vector<Vec2>> VoronoiDiagram::medial_axis() const {
  const Impl& m = *impl_;
  const double th = m.opt.medial_min_angle;
  std::vector<std::vector<Vec2>> out;
  for (const VoronoiEdge& e : m.edges) {
    if (!e.medial_candidate) continue;
    const std::vector<Vec2>& pl = e.polyline;
    // Angle at every sample; an undefined angle (sample on the curve) takes its neighbour's.
    std::vector<double> ang(pl.size());
    for (std::size_t k = 0; k < pl.size(); ++k) ang[k] = m.object_angle(e, pl[k]);
    for (std::size_t k = 0; k < pl.size(); ++k)
      if (ang[k] < 0) ang[k] = (k + 1 < pl.size() && ang[k + 1] >= 0) ? ang[k + 1] : (k > 0 ? ang[k - 1] : 0);
    auto pass = [&](Vec2 x) {
      const double a = m.object_angle(e, x);
      return a < 0 || a >= th;
    };
    std::vector<Vec2> run;
    for (std::size_t k = 0; k < pl.size(); ++k) {
      const bool ok = ang[k] >= th;
      if (k > 0 && ok != (ang[k - 1] >= th)) {
        // Locate the transition on (pl[k-1], pl[k]) by bisection.
        Vec2 lo = pl[k - 1], hi = pl[k];  // lo has the previous state
        const bool lo_ok = ang[k - 1] >= th;
        for (int it = 0; it < 40; ++it) {
          const Vec2 mid = 0.5 * (lo + hi);
          (pass(mid) == lo_ok ? lo : hi) = mid;
        }
        const Vec2 x = 0.5 * (lo + hi);
        if (lo_ok) {
          run.push_back(x);
          if (run.size() >= 2) out.push_back(run);
          run.clear();
        } else {
          run = {x};
        }
      }
      if (ok) run.push_back(pl[k]);
    }
    if (run.size() >= 2) out.push_back(run);
  }
  return out;
}

namespace {
// Ray o + t d (|d| = 1) against segment pq: smallest t > eps, or +inf.
double ray_segment(Vec2 o, Vec2 d, Vec2 p, Vec2 q, double eps) {
  const auto hit = line_intersection(o, d, p, q - p);
  if (!hit) {
    // Parallel: hits only if collinear; take the nearer end point ahead.
    if (cross(p - o, d) != 0) return INFINITY;
    double best = INFINITY;
    for (Vec2 x : {p, q}) {
      const double t = dot(x - o, d);
      if (t > eps) best = std::min(best, t);
    }
    return best;
  }
  const double t = hit->t, u = hit->u;
  if (u < 0 || u > 1 || !(t > eps)) return INFINITY;
  return t;
}
}  // namespace

namespace {

Box2 segment_box(const Segment& sg) {
  Box2 b;
  b.add(sg.a);
  b.add(sg.b);
  return b;
}

/// The box of blocks of `block` consecutive boxes: every field the extreme
/// of the members' (a NaN makes the block box infinite: it meets any box,
/// as a member with a NaN does).
std::vector<Box2> block_boxes(std::size_t count, std::size_t block,
                              const std::function<Box2(std::size_t)>& box_of) {
  std::vector<Box2> out;
  for (std::size_t first = 0; first < count; first += block) {
    const double inf = std::numeric_limits<double>::infinity();
    Box2 u{inf, inf, -inf, -inf};
    for (std::size_t x = first; x < std::min(count, first + block); ++x) {
      const Box2 b = box_of(x);
      if (std::isnan(b.x0) || std::isnan(b.y0) || std::isnan(b.x1) || std::isnan(b.y1)) {
        u = {-inf, -inf, inf, inf};
        break;
      }
      u.x0 = std::min(u.x0, b.x0), u.y0 = std::min(u.y0, b.y0);
      u.x1 = std::max(u.x1, b.x1), u.y1 = std::max(u.y1, b.y1);
    }
    out.push_back(u);
  }
  return out;
}

}  // namespace

void VoronoiDiagram::Impl::build_ray_blocks() const {
  boundary_blocks.resize(boundary.size());
  for (std::size_t p = 0; p < boundary.size(); ++p)
    boundary_blocks[p] =
        block_boxes(boundary[p].size(), kRayBlock, [&](std::size_t x) { return edge_box[boundary[p][x]]; });
  segment_blocks.resize(piece_segments.size());
  for (std::size_t p = 0; p < piece_segments.size(); ++p)
    segment_blocks[p] = block_boxes(piece_segments[p].size(), kRayBlock,
                                    [&](std::size_t x) { return segment_box(segments[piece_segments[p][x]]); });
}

RayHit VoronoiDiagram::ray_exit(int piece, Vec2 origin, Vec2 dir, double max_t) const {
  const Impl& m = *impl_;
  std::call_once(m.ray_blocks_once, [&] { m.build_ray_blocks(); });
  if (piece < 0 || piece >= piece_count())
    throw ArgumentError("VoronoiDiagram::ray_exit: piece " + std::to_string(piece) + " out of range");
  const Vec2 d = normalized(dir);
  if (!(norm(d) > 0) || !std::isfinite(origin.x) || !std::isfinite(origin.y) || !(max_t >= 0))
    throw ArgumentError("VoronoiDiagram::ray_exit: need a finite origin, a non-zero direction and max_t >= 0");
  RayHit hit;
  hit.t = max_t;
  hit.stop = RayStop::max_t;
  // Domain exit.
  {
    double t1 = INFINITY;
    const Box2& b = m.domain;
    if (d.x > 0) t1 = std::min(t1, (b.x1 - origin.x) / d.x);
    if (d.x < 0) t1 = std::min(t1, (b.x0 - origin.x) / d.x);
    if (d.y > 0) t1 = std::min(t1, (b.y1 - origin.y) / d.y);
    if (d.y < 0) t1 = std::min(t1, (b.y0 - origin.y) / d.y);
    if (t1 < hit.t) { hit.t = std::max(0.0, t1); hit.stop = RayStop::domain; }
  }
  const Vec2 far = origin + hit.t * d;
  Box2 rb;
  rb.add(origin);
  rb.add(far);
  auto overlaps = [&](const Box2& b) { return !(b.x1 < rb.x0 || b.x0 > rb.x1 || b.y1 < rb.y0 || b.y0 > rb.y1); };
  const std::vector<int>& boundary = m.boundary[piece];
  for (std::size_t x = 0; x < boundary.size(); ++x) {
    if (x % Impl::kRayBlock == 0 && !overlaps(m.boundary_blocks[piece][x / Impl::kRayBlock])) {
      x += Impl::kRayBlock - 1;  // (the whole block)
      continue;
    }
    const int k = boundary[x];
    if (!overlaps(m.edge_box[k])) continue;
    const std::vector<Vec2>& pl = m.edges[k].polyline;
    for (std::size_t j = 0; j + 1 < pl.size(); ++j) {
      const double t = ray_segment(origin, d, pl[j], pl[j + 1], m.eps);
      if (t < hit.t) {
        hit.t = t;
        hit.stop = RayStop::cell_boundary;
        hit.edge = k;
        const auto& pa = m.sites[m.edges[k].site[0]].pieces;
        const bool mine0 = std::find(pa.begin(), pa.end(), piece) != pa.end();
        hit.other_piece = m.sites[m.edges[k].site[mine0 ? 1 : 0]].pieces.front();
        hit.segment = -1;
      }
    }
  }
  const std::vector<int>& own = m.piece_segments[piece];
  for (std::size_t x = 0; x < own.size(); ++x) {
    if (x % Impl::kRayBlock == 0 && !overlaps(m.segment_blocks[piece][x / Impl::kRayBlock])) {
      x += Impl::kRayBlock - 1;
      continue;
    }
    const int s = own[x];
    const Segment& sg = m.segments[s];
    if (!overlaps(segment_box(sg))) continue;
    const double t = ray_segment(origin, d, sg.a, sg.b, m.eps);
    if (t < hit.t) {
      hit.t = t;
      hit.stop = RayStop::own_segment;
      hit.segment = s;
      hit.edge = -1;
      hit.other_piece = -1;
    }
  }
  hit.point = origin + hit.t * d;
  return hit;
}

}  // namespace surf2d::distance
