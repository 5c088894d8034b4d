// Solution 2 (§4.2.4, detail/mesher.h): a particle per control point climbs
// the distance surface from Q_i along N_i until the extent or the medial axis
// (exact: Voronoi traversal, A.2.2; --raster: the pixel hill-climb of A.2.1,
// continuous gradient tracing for end, corner and junction columns), clipped
// at barriers; coinciding particles merge; the fold fix re-traces shorter.
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "distance/trace.h"
#include "offset/detail/mesher.h"
#include "offset/geometry.h"

namespace surf2d::offset::detail {

/// The particle of column c (extent > 0).
void Mesher::trace_particle(Col& c) const {
  distance::TraceOptions to;
  to.extent = c.e;
  distance::Trace tr;
  if (o_.raster && c.tagged) {
    // Ends, corners and junctions: the 8-neighbour hill-climb of A.2.1 runs
    // at 45 degrees off the normal where the distance surface is a cone
    // around a point (beyond an open end, in a corner wedge): strictly larger
    // values lie diagonally. Trace those columns continuously instead, with
    // the exact gradient of the field's labelled segments (sub-pixel).
    to.step = 0.5 * pixel_;
    tr = distance::trace_gradient(*df_, c.q + (0.75 * pixel_) * c.dir, to);
  } else if (o_.raster) {
    tr = distance::trace_discrete(*df_, c.q + (0.75 * pixel_) * c.dir, c.dir, to);
  } else {
    const Vec2 start = c.q + (1e-7 * scale_) * c.dir;
    if (!(start.x > domain_.x0 && start.x < domain_.x1 && start.y > domain_.y0 && start.y < domain_.y1)) {
      c.outer = c.q;  // Q_i on the domain edge, N_i pointing out: case (i) at once
      return;
    }
    tr = distance::trace_voronoi(*vd_, start, c.dir, to);
  }
  std::vector<Vec2> path = tr.path;
  if (path.empty()) path.push_back(c.q);
  path.insert(path.begin(), c.q);
  path = uphill(path, c.e);
  Vec2 last = path.back();
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    const double t = barrier_clip(path[k], path[k + 1]);
    if (t < 1) {
      last = path[k] + t * (path[k + 1] - path[k]);
      break;
    }
  }
  c.outer = last;
  // A path that ends on the wrong side of a leg of the control polygon at Q_i
  // (it ran along the curve, or across the medial axis) would twist the quads
  // next to that leg: fall back to the first phase only, straight along N_i
  // uphill to the medial axis or the extent.
  if (!(c.outer == c.q) && !c.valid(c.outer - c.q)) {
    const double far = std::min(c.e, box_exit(domain_, c.q, c.dir));
    std::vector<Vec2> straight = uphill({c.q, c.q + far * c.dir}, c.e);
    Vec2 end = straight.back();
    end = c.q + barrier_clip(c.q, end) * (end - c.q);
    c.outer = end;
  }
}

/// The particle only climbs: cut `path` where the distance to the curves
/// first reaches `extent` or first stops increasing (it crossed a ridge of the
/// distance surface, i.e. the medial axis). Sampled every 1/2000 of the
/// domain diagonal (or half a pixel), the crossing refined by bisection.
std::vector<Vec2> Mesher::uphill(const std::vector<Vec2>& path, double extent) const {
  const double step = o_.raster ? 0.5 * pixel_ : scale_ / 2000.0;
  // Exact mode: the samples' distances from the few segments that can be
  // nearest around them (distance::LocalDistance: the same values), a disk
  // of 4 steps ahead at a time.
  std::optional<distance::LocalDistance> near;
  if (vd_) near.emplace(*vd_);
  Vec2 ahead;  // the unit direction of the current leg
  auto dist = [&](Vec2 p) {
    if (!near) return df_->distance(p);
    if (!near->covers(p)) near->cover(p + (4 * step) * ahead, 4.5 * step);
    return near->distance(p);
  };
  std::vector<Vec2> out{path.front()};
  double prev = dist(path.front());
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    const Vec2 a = path[k], b = path[k + 1];
    const double len = norm(b - a);
    ahead = len > 0 ? (1 / len) * (b - a) : Vec2{};
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int s = 1; s <= n; ++s) {
      const Vec2 p = a + (static_cast<double>(s) / n) * (b - a);
      const double d = dist(p);
      if (d >= extent) {
        // refine the point where the distance equals the extent
        Vec2 lo = out.back(), hi = p;
        if (near) near->cover(0.5 * (lo + hi), 0.5 * norm(hi - lo) * (1 + 1e-9) + 1e-12 * scale_);
        for (int it = 0; it < 40; ++it) {
          const Vec2 mid = 0.5 * (lo + hi);
          if (dist(mid) < extent) lo = mid;
          else hi = mid;
        }
        out.push_back(hi);
        return out;
      }
      if (d < prev - 1e-12 * scale_) return out;  // went downhill: stop at the ridge
      prev = d;
      out.push_back(p);
    }
  }
  return out;
}

/// Particles that (nearly) coincide merge into one control point.
void Mesher::merge_particles() {
  const double tol = o_.raster ? 0.25 * pixel_ : 1e-9 * scale_;
  for (const Strip& s : strips_)
    for (size_t k = 1; k < s.cols.size(); ++k) {
      Col& a = cols_[s.cols[k - 1]];
      Col& b = cols_[s.cols[k]];
      if (!(a.outer == b.outer) && norm(a.outer - b.outer) <= tol) b.outer = a.outer;
    }
}

/// The fold fix (--fix-folds): re-trace column c (now len long) with 0.7 of
/// that extent.
void Mesher::shrink_particle(Col& c, double len) {
  const Vec2 before = c.outer;
  c.e = 0.7 * len;
  trace(c);
  // a particle may stop at a peak below the new extent: shrink L_i itself
  if (norm(c.outer - c.q) > 0.7 * len + 1e-12 * scale_) c.outer = c.q + 0.7 * (before - c.q);
}

}  // namespace surf2d::offset::detail
