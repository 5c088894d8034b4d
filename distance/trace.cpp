#include "distance/trace.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.h"

namespace surf2d::distance {

namespace {

constexpr double kRidgeCos = 0.8660254037844387;  // gradients more than 30° apart: a ridge (medial axis)

// Largest t in [0, 1] with p + t (q - p) inside b (p inside).
double exit_param(const Box2& b, Vec2 p, Vec2 q) {
  double t = 1;
  const Vec2 d = q - p;
  if (d.x > 0) t = std::min(t, (b.x1 - p.x) / d.x);
  if (d.x < 0) t = std::min(t, (b.x0 - p.x) / d.x);
  if (d.y > 0) t = std::min(t, (b.y1 - p.y) / d.y);
  if (d.y < 0) t = std::min(t, (b.y0 - p.y) / d.y);
  return std::max(0.0, t);
}
void check_options(const TraceOptions& o, const char* fn) {
  if (!(o.extent >= 0) || !(o.step >= 0) || !std::isfinite(o.step) || o.max_steps <= 0)
    throw ArgumentError(std::string(fn) + ": need extent >= 0, a finite step >= 0 and max_steps > 0");
}
// Gradient of the distance to segment l at p (unit, away from it).
Vec2 seg_gradient(const DistanceQuery& f, int l, Vec2 p) {
  return normalized(p - closest_point(f.segments()[l], p).point);
}

}  // namespace

Trace trace_discrete(const DistanceField& field, Vec2 start, Vec2 dir, const TraceOptions& options) {
  check_options(options, "trace_discrete");
  if (field.width() == 0 || field.segments().empty())
    throw ArgumentError("trace_discrete: the field is empty (no pixels or no segments)");
  const Grid& g = field.grid();
  int i = std::clamp(int(std::floor((start.x - g.origin.x) / g.pixel)), 0, g.width - 1);
  int j = std::clamp(int(std::floor((start.y - g.origin.y) / g.pixel)), 0, g.height - 1);
  const Vec2 d = normalized(dir);
  Trace tr;
  tr.path.push_back(g.centre(i, j));
  for (int step = 0; step < options.max_steps; ++step) {
    const double v = field.distance_at(i, j);
    tr.end_distance = v;
    if (v >= options.extent) { tr.stop = TraceStop::extent; return tr; }
    double best = v;
    int bi = -1, bj = -1;
    double bline = 0;
    bool border = false;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (!di && !dj) continue;
        const int ni = i + di, nj = j + dj;
        if (ni < 0 || nj < 0 || ni >= g.width || nj >= g.height) { border = true; continue; }
        const double nv = field.distance_at(ni, nj);
        const Vec2 c = g.centre(ni, nj);
        const double line = std::fabs(cross(c - start, d));  // distance to the ray's line
        const double tol = 1e-6 * (1 + std::fabs(best));
        if (nv > best + tol || (bi >= 0 && std::fabs(nv - best) <= tol && line < bline)) {
          best = nv;
          bi = ni;
          bj = nj;
          bline = line;
        }
      }
    if (bi < 0) {
      // No higher neighbour: a peak, unless the surface still rises out of the grid.
      const Vec2 gr = field.gradient(g.centre(i, j));
      const bool out = border && ((i == 0 && gr.x < 0) || (i == g.width - 1 && gr.x > 0) || (j == 0 && gr.y < 0) ||
                                  (j == g.height - 1 && gr.y > 0));
      tr.stop = out ? TraceStop::domain : TraceStop::local_maximum;
      return tr;
    }
    i = bi;
    j = bj;
    tr.path.push_back(g.centre(i, j));
    if (tr.medial_index < 0) {
      // First pixel whose 8-neighbourhood holds a different, far-apart label: on the discrete medial axis.
      const int l = field.label_at(i, j);
      for (int dj = -1; dj <= 1 && tr.medial_index < 0; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ni = i + di, nj = j + dj;
          if (ni < 0 || nj < 0 || ni >= g.width || nj >= g.height) continue;
          const int m = field.label_at(ni, nj);
          if (m != l && m >= 0 && l >= 0) {
            const Vec2 c = g.centre(i, j);
            if (dot(seg_gradient(field, l, c), seg_gradient(field, m, c)) < kRidgeCos) {
              tr.medial_index = int(tr.path.size()) - 1;
              break;
            }
          }
        }
    }
  }
  tr.stop = TraceStop::max_steps;
  return tr;
}

Trace trace_gradient(const DistanceQuery& field, Vec2 start, const TraceOptions& options) {
  check_options(options, "trace_gradient");
  const Box2 b = field.bounds();
  if (b.empty() || field.segments().empty()) throw ArgumentError("trace_gradient: the field is empty");
  if (!b.contains(start)) throw ArgumentError("trace_gradient: start lies outside the field's bounds");
  const double h = options.step > 0 ? options.step : 1e-3 * norm(Vec2{b.x1 - b.x0, b.y1 - b.y0});
  Trace tr;
  tr.path.push_back(start);
  Vec2 x = start;
  double dx = field.distance(x);
  if (!(dx > 0))
    throw ArgumentError("trace_gradient: start lies on a curve (distance 0); start just off it on the wanted side");
  auto finish = [&](TraceStop s, Vec2 p, double d) {
    if (!(tr.path.back() == p)) tr.path.push_back(p);
    tr.end_distance = d;
    tr.stop = s;
    return tr;
  };
  if (dx >= options.extent) return finish(TraceStop::extent, x, dx);
  Vec2 g = field.gradient(x);
  // Crossing search: along direction u from p, the first s in (0, len] where the
  // gradient turns by more than 30° from gp; returns false if none.
  auto crossing = [&](Vec2 p, Vec2 u, Vec2 gp, double len, Vec2& before, Vec2& after) {
    const Vec2 q = p + len * u;
    if (dot(field.gradient(q), gp) >= kRidgeCos) return false;
    double lo = 0, hi = len;
    for (int it = 0; it < 50 && hi - lo > 1e-12 * (1 + len); ++it) {
      const double mid = 0.5 * (lo + hi);
      (dot(field.gradient(p + mid * u), gp) >= kRidgeCos ? lo : hi) = mid;
    }
    before = p + lo * u;
    after = p + hi * u;
    return true;
  };
  bool ridge = false;
  Vec2 ga, gb;  // gradients on the two sides of the ridge at x
  for (int step = 0; step < options.max_steps; ++step) {
    if (!ridge) {
      // Straight uphill (the distance grows at rate 1 along the gradient).
      const double len = std::min(h, options.extent - dx);
      Vec2 q = x + len * g;
      if (!b.contains(q)) {
        q = x + exit_param(b, x, q) * (q - x);
        Vec2 bef, aft;
        if (!crossing(x, g, g, norm(q - x), bef, aft)) return finish(TraceStop::domain, q, field.distance(q));
      }
      Vec2 bef, aft;
      if (crossing(x, g, g, norm(q - x), bef, aft)) {
        ga = field.gradient(bef);
        gb = field.gradient(aft);
        x = 0.5 * (bef + aft);
        dx = field.distance(x);
        tr.path.push_back(x);
        if (tr.medial_index < 0) tr.medial_index = int(tr.path.size()) - 1;
        ridge = true;
        if (dx >= options.extent) return finish(TraceStop::extent, x, dx);
        continue;
      }
      x = q;
      dx = field.distance(x);
      g = field.gradient(x);
      tr.path.push_back(x);
      if (dx >= options.extent - 1e-12 * (1 + dx)) return finish(TraceStop::extent, x, dx);
      if (!b.contains(x + 1e-9 * h * g) && norm(g) > 0) return finish(TraceStop::domain, x, dx);
      continue;
    }
    // On the ridge: step along the uphill bisector of the two gradients, then
    // re-project onto the ridge by going uphill to the next crossing.
    const Vec2 s = ga + gb;
    if (norm(s) < 1e-6) return finish(TraceStop::local_maximum, x, dx);
    const Vec2 t = normalized(s);
    Vec2 y = x + h * t;
    if (!b.contains(y)) return finish(TraceStop::domain, x + exit_param(b, x, y) * (y - x), field.distance(x + exit_param(b, x, y) * (y - x)));
    const Vec2 gy = field.gradient(y);
    Vec2 bef, aft;
    Vec2 r = y;
    bool on = false;
    if (norm(gy) > 0 && crossing(y, gy, gy, h, bef, aft)) {
      r = 0.5 * (bef + aft);
      on = true;
    }
    const double dr = field.distance(r);
    if (!(dr > dx + 1e-9 * h)) return finish(TraceStop::local_maximum, x, dx);
    if (dr >= options.extent) {
      const double f = (options.extent - dx) / (dr - dx);
      const Vec2 p = x + f * (r - x);
      return finish(TraceStop::extent, p, field.distance(p));
    }
    x = r;
    dx = dr;
    tr.path.push_back(x);
    if (on) {
      ga = field.gradient(bef);
      gb = field.gradient(aft);
    } else {
      // The ridge ended (e.g. it bends away): continue straight uphill.
      ridge = false;
      g = field.gradient(x);
    }
  }
  tr.stop = TraceStop::max_steps;
  tr.end_distance = dx;
  return tr;
}

namespace {
double site_distance(const VoronoiSite& s, Vec2 p) {
  return s.is_point ? norm(p - s.a) : segment_distance(Segment{s.a, s.b}, p);
}
}  // namespace

Trace trace_voronoi(const VoronoiDiagram& vd, Vec2 start, Vec2 dir, const TraceOptions& options) {
  check_options(options, "trace_voronoi");
  const Vec2 d = normalized(dir);
  if (!(norm(d) > 0)) throw ArgumentError("trace_voronoi: direction must be non-zero");
  const Box2& box = vd.domain();
  if (!box.contains(start)) throw ArgumentError("trace_voronoi: start lies outside the diagram's domain");
  const auto& edges = vd.edges();
  const auto& verts = vd.vertices();
  const auto& sites = vd.sites();
  auto dist_on = [&](int e, Vec2 p) { return site_distance(sites[edges[e].site[0]], p); };
  Trace tr;
  tr.path.push_back(start);
  auto finish = [&](TraceStop s, Vec2 p, double dd) {
    if (!(tr.path.back() == p)) tr.path.push_back(p);
    tr.end_distance = dd;
    tr.stop = s;
    return tr;
  };
  // Point on segment a->b (distance da -> db along it) where the distance equals extent.
  auto at_extent = [&](Vec2 a, Vec2 b2, double da, double db) {
    const double f = db > da ? (options.extent - da) / (db - da) : 1.0;
    return a + std::clamp(f, 0.0, 1.0) * (b2 - a);
  };
  // Phase 1: the ray to the first medial edge.
  double tmax = exit_param(box, start, start + 4 * (std::fabs(box.x1 - box.x0) + std::fabs(box.y1 - box.y0)) * d) *
                4 * (std::fabs(box.x1 - box.x0) + std::fabs(box.y1 - box.y0));
  int hit_edge = -1, hit_seg = -1;
  double hit_t = tmax;
  // Tolerances relative to the domain, so a scaled drawing traces the same.
  const double diag = norm(Vec2{box.x1 - box.x0, box.y1 - box.y0});
  const double eps = 1e-12 * diag;
  const double zero_len = 1e-9 * diag;
  {
    const VoronoiDiagram::MedialHit h = vd.first_medial_hit(start, d, eps, hit_t);
    if (h.edge >= 0) {
      hit_t = h.t;
      hit_edge = h.edge;
      hit_seg = h.segment;
    }
  }
  const Vec2 hit = start + hit_t * d;
  const double d0 = vd.distance(start);
  const double dh = hit_edge >= 0 ? dist_on(hit_edge, hit) : vd.distance(hit);
  if (dh >= options.extent) {
    // Bisect along the ray for distance == extent.
    double lo = 0, hi = hit_t;
    if (d0 >= options.extent) return finish(TraceStop::extent, start, d0);
    // The distances come from the few segments that can be nearest in the
    // bracket (the same values: LocalDistance): first those of the whole
    // bracket, once it is short those of the short one (its cover bounded by
    // the first one's candidates).
    LocalDistance near(vd);
    bool hi_tested = false;  // hi's distance was near's (>= extent), not dh
    for (int it = 0; it < 60; ++it) {
      if (it == 0 || it == 5) near.cover(start + (0.5 * (lo + hi)) * d, 0.5 * (hi - lo) * (1 + 1e-9) + eps);
      const double mid = 0.5 * (lo + hi);
      // Converged (mid is lo, whose distance is < extent, or a tested hi):
      // the remaining iterations would each set lo or hi to itself.
      if (mid == lo || (mid == hi && hi_tested)) break;
      if (near.distance(start + mid * d) < options.extent) lo = mid;
      else hi = mid, hi_tested = true;
    }
    const Vec2 p = start + hi * d;
    return finish(TraceStop::extent, p, near.distance(p));
  }
  tr.path.push_back(hit);
  if (hit_edge < 0) return finish(TraceStop::domain, hit, dh);
  tr.medial_index = int(tr.path.size()) - 1;
  // Phase 2: along the medial axis uphill.
  int e = hit_edge;
  Vec2 cur = hit;
  double dcur = dh;
  // Direction along edge e: towards the higher end.
  // Locally uphill direction along the hit polyline segment (the distance
  // along a Voronoi edge has no interior maximum).
  const auto& pl0 = edges[e].polyline;
  const Vec2 sd = pl0[hit_seg + 1] - pl0[hit_seg];
  const double delta = 1e-6;
  const double dplus = dist_on(e, hit + delta * sd), dminus = dist_on(e, hit - delta * sd);
  if (dplus <= dh && dminus <= dh) return finish(TraceStop::local_maximum, hit, dh);
  int dir_along = dplus >= dminus ? 1 : -1;
  int k = dir_along > 0 ? hit_seg + 1 : hit_seg;  // next polyline index
  for (int step = 0; step < options.max_steps; ++step) {
    const auto& pl = edges[e].polyline;
    // Walk the polyline from cur to its end in the chosen direction.
    for (; k >= 0 && k < int(pl.size()); k += dir_along) {
      const double dk = dist_on(e, pl[k]);
      if (dk >= options.extent) return finish(TraceStop::extent, at_extent(cur, pl[k], dcur, dk), options.extent);
      if (dk < dcur - 1e-12 * (diag + dcur)) return finish(TraceStop::local_maximum, cur, dcur);  // peak inside the edge
      cur = pl[k];
      dcur = dk;
      tr.path.push_back(cur);
    }
    const int v = edges[e].vertex[dir_along > 0 ? 1 : 0];
    if (v < 0) return finish(TraceStop::domain, cur, dcur);
    // At vertex v: the medial edge leading highest out of v, looking through
    // zero-length edges (degenerate vertices of co-circular sites) as one vertex.
    std::vector<int> cluster{v};
    for (std::size_t c = 0; c < cluster.size() && cluster.size() < 64; ++c)
      for (int f : verts[cluster[c]].edges) {
        const auto& fp = edges[f].polyline;
        if (norm(fp.back() - fp.front()) > zero_len || fp.size() > 2) continue;
        for (int w : edges[f].vertex)
          if (w >= 0 && std::find(cluster.begin(), cluster.end(), w) == cluster.end()) cluster.push_back(w);
      }
    int best = -1, best_dir = 0;
    double best_r = verts[v].radius;
    for (int cv : cluster)
      for (int f : verts[cv].edges) {
        if (f == e || !edges[f].medial) continue;
        const auto& fp = edges[f].polyline;
        if (fp.size() == 2 && norm(fp.back() - fp.front()) <= zero_len) continue;
        const int fd = edges[f].vertex[0] == cv ? 1 : -1;
        const Vec2 far = fd > 0 ? fp.back() : fp.front();
        const double r = dist_on(f, far);
        if (r > best_r + 1e-12 * (diag + best_r)) { best_r = r; best = f; best_dir = fd; }
      }
    if (best < 0) return finish(TraceStop::local_maximum, cur, dcur);
    e = best;
    dir_along = best_dir;
    k = dir_along > 0 ? 1 : int(edges[e].polyline.size()) - 2;
  }
  tr.stop = TraceStop::max_steps;
  tr.end_distance = dcur;
  return tr;
}

}  // namespace surf2d::distance
