// Solution 1 (§4.2.3, detail/mesher.h): a ray per control point inside its
// piece's cell of the Voronoi partition (exact exits, or marched through the
// discrete cells of the distance transform), then step 2 (rays crossing a
// tagged ray fan onto its end, other crossings truncated pairwise), the
// optional threshold step 3, and the containment that keeps every face inside
// its cells.
#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <span>
#include <vector>

#include "offset/detail/crossings.h"
#include "offset/detail/mesher.h"
#include "offset/geometry.h"

namespace surf2d::offset::detail {

/// Step 1: the ray of column c (extent > 0): exact exit from its piece cell,
/// from the union of its cells (tagged rays), or marched through the
/// discrete cells (--raster); clipped at barriers.
void Mesher::trace_ray(Col& c) const {
  const double max_t = std::min(c.e, 4 * scale_);
  double len;
  if (o_.raster) {
    len = march(c, max_t);
  } else if (c.tagged) {
    len = union_exit(c, max_t);
  } else {
    const distance::RayHit hit = vd_->ray_exit(c.cells[0], c.q, c.dir, max_t);
    len = hit.stop == distance::RayStop::own_segment ? hit.t / 2 : hit.t;
  }
  Vec2 to = c.q + len * c.dir;
  to = c.q + barrier_clip(c.q, to) * (to - c.q);
  c.outer = to;
}

/// Marching ray in the union of the cells `c.cells` (corner / junction rays,
/// and every ray in raster mode): cases (i) domain, (ii) cell exit located by
/// bisection, (iv) max_t, (v) own segment (halved). Returns c_i.
double Mesher::march(const Col& c, double max_t) const {
  const double t_dom = box_exit(domain_, c.q, c.dir);
  double t_own = std::numeric_limits<double>::infinity();
  const double far = std::min(max_t, t_dom);
  const Vec2 end = c.q + far * c.dir;
  for (int p : c.cells)
    for (int s : piece_segs_[p]) {
      const distance::Segment& sg = segs_[s];
      if (sg.a == c.q || sg.b == c.q) continue;
      if (auto t = segment_hit(c.q, end, sg.a, sg.b)) t_own = std::min(t_own, *t * far);
    }
  auto in_cells = [&](double t) {
    const int p = piece_of(c.q + t * c.dir);
    return std::find(c.cells.begin(), c.cells.end(), p) != c.cells.end();
  };
  const double step = o_.raster ? pixel_ * 0.5 : scale_ / 1000.0;
  const double limit = std::min(far, t_own);
  double t_cell = std::numeric_limits<double>::infinity();
  double prev = 0;
  for (double t = step; prev < limit; t += step) {
    const double tt = std::min(t, limit);
    if (!in_cells(tt)) {
      double lo = prev, hi = tt;
      for (int k = 0; k < 30; ++k) {
        const double mid = 0.5 * (lo + hi);
        if (in_cells(mid)) lo = mid;
        else hi = mid;
      }
      t_cell = lo;
      break;
    }
    prev = tt;
  }
  if (t_cell < limit) return t_cell;
  if (t_own <= far) return t_own / 2;
  return far;
}

/// Exact Step 1 for rays in the union of several piece cells (corner, end
/// and junction rays): the first crossing of a Voronoi edge that separates a
/// site of the union from one outside it (case ii), the domain (i), max_t
/// (iv), or a segment of the union's pieces not incident to Q (v, halved).
double Mesher::union_exit(const Col& c, double max_t) const {
  auto in = [&](const std::vector<int>& ps) {
    for (int p : ps)
      if (std::find(c.cells.begin(), c.cells.end(), p) != c.cells.end()) return true;
    return false;
  };
  const double far = std::min(max_t, box_exit(domain_, c.q, c.dir));
  const Vec2 end = c.q + far * c.dir;
  const double tiny = 1e-9 * scale_;
  double t_cell = far;
  const auto& edges = vd_->edges();
  for (int p : c.cells)
    for (int k : vd_->piece_boundary(p)) {
      if (in(edge_sides_[k].first) == in(edge_sides_[k].second)) continue;  // inside the union
      const std::vector<Vec2>& pl = edges[k].polyline;
      for (size_t j = 0; j + 1 < pl.size(); ++j)
        if (auto t = segment_hit(c.q, end, pl[j], pl[j + 1]); t && *t * far > tiny) t_cell = std::min(t_cell, *t * far);
    }
  double t_own = std::numeric_limits<double>::infinity();
  for (int p : c.cells)
    for (int s : piece_segs_[p]) {
      const distance::Segment& sg = segs_[s];
      if (sg.a == c.q || sg.b == c.q) continue;
      if (auto t = segment_hit(c.q, end, sg.a, sg.b)) t_own = std::min(t_own, *t * far);
    }
  if (t_own < t_cell) return t_own / 2;
  return t_cell;
}

/// Solution 1, step 2 (Eq. 4.4 and the lowest-intersection-count pairing,
/// detail/crossings.h).
void Mesher::resolve_intersections() {
  const int n = static_cast<int>(cols_.size());
  std::vector<Ray> rays(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) rays[i] = {cols_[i].q, cols_[i].outer, cols_[i].tagged};
  // (a) rays crossing a tagged ray become fans onto its end point.
  {
    std::vector<std::pair<double, Vec2>> snap(n, {2.0, Vec2{}});
    for (auto [i, k] : crossing_pairs(rays)) {
      double ti = 0, tk = 0;
      if (!rays_cross(rays[i], rays[k], ti, tk)) continue;
      // Eq. 4.4, as long as the new L_i still leaves Q_i into its own side
      if (cols_[k].tagged && !cols_[i].tagged && ti < snap[i].first && cols_[i].valid(cols_[k].outer - cols_[i].q))
        snap[i] = {ti, cols_[k].outer};
      if (cols_[i].tagged && !cols_[k].tagged && tk < snap[k].first && cols_[k].valid(cols_[i].outer - cols_[k].q))
        snap[k] = {tk, cols_[i].outer};
    }
    for (int i = 0; i < n; ++i)
      if (snap[i].first <= 1) cols_[i].outer = rays[i].outer = snap[i].second;
  }
  // (b) the remaining crossings: truncate the pair with the lowest count
  // (the crossings on both rays between their base points and the pair's
  // intersection), repeatedly.
  truncate_crossings(rays);
  for (int i = 0; i < n; ++i) cols_[i].outer = rays[i].outer;
}

/// Solution 1, optional step 3 (Eq. 4.5), both directions along each strip.
void Mesher::apply_threshold() {
  if (o_.threshold < 0) return;
  const double T = o_.threshold;
  for (Strip& s : strips_) {
    const int n = static_cast<int>(s.cols.size());
    std::vector<double> c(n);
    for (int k = 0; k < n; ++k) c[k] = norm(cols_[s.cols[k]].outer - cols_[s.cols[k]].q);
    const int passes = s.closed ? 2 : 1;
    for (int p = 0; p < passes; ++p) {
      for (int k = (s.closed ? 0 : 1); k < n; ++k) c[k] = std::min(c[k], c[(k + n - 1) % n] + T);
      for (int k = n - (s.closed ? 1 : 2); k >= 0; --k) c[k] = std::min(c[k], c[(k + 1) % n] + T);
    }
    for (int k = 0; k < n; ++k) {
      Col& col = cols_[s.cols[k]];
      const Vec2 d = col.outer - col.q;
      const double len = norm(d);
      if (len > c[k]) col.outer = col.q + (c[k] / len) * d;
    }
  }
}

namespace {

/// The part of [u, v] strictly inside the counter-clockwise triangle t shrunk
/// by eps is longer than eps.
bool intrudes(Vec2 u, Vec2 v, const std::array<Vec2, 3>& t, double eps) {
  double s0 = 0, s1 = 1;
  for (int i = 0; i < 3; ++i) {
    const Vec2 p = t[i], e = t[(i + 1) % 3] - t[i];
    const double len = norm(e);
    if (len == 0) return false;
    const double du = cross(e, u - p) / len - eps, dv = cross(e, v - p) / len - eps;  // > 0: inside
    if (du <= 0 && dv <= 0) return false;
    if (du < 0) s0 = std::max(s0, du / (du - dv));
    else if (dv < 0) s1 = std::min(s1, du / (du - dv));
    if (s0 >= s1) return false;
  }
  return (s1 - s0) * norm(v - u) > eps;
}

/// The box Box2::add() makes of finite points (without its NaN handling,
/// which costs two library calls per coordinate).
Box2 bounds(std::span<const Vec2> ps) {
  Box2 b{ps[0].x, ps[0].y, ps[0].x, ps[0].y};
  for (Vec2 p : ps.subspan(1)) {
    b.x0 = std::min(b.x0, p.x), b.x1 = std::max(b.x1, p.x);
    b.y0 = std::min(b.y0, p.y), b.y1 = std::max(b.y1, p.y);
  }
  return b;
}
Box2 bounds(std::initializer_list<Vec2> ps) { return bounds(std::span<const Vec2>(ps.begin(), ps.size())); }

/// A polygon of at most four points (a face's row or outline).
struct Quad {
  std::array<Vec2, 4> p;
  int n = 0;
  std::span<const Vec2> points() const { return {p.data(), static_cast<size_t>(n)}; }
};

/// The polygon without points within eps of the one before (and of the
/// first, at the end).
Quad reduce(std::initializer_list<Vec2> poly, double eps) {
  Quad g;
  for (Vec2 p : poly)
    if (g.n == 0 || norm(p - g.p[g.n - 1]) > eps) g.p[g.n++] = p;
  while (g.n > 1 && norm(g.p[0] - g.p[g.n - 1]) <= eps) --g.n;
  return g;
}

/// The triangles of a simple polygon of at most four points (at most two).
struct Tris {
  std::array<std::array<Vec2, 3>, 2> t;
  int n = 0;
  const std::array<Vec2, 3>* begin() const { return t.data(); }
  const std::array<Vec2, 3>* end() const { return t.data() + n; }
};
Tris triangles(const Quad& q) {
  Tris out;
  for (const auto& t : triangulate(q.points())) out.t[out.n++] = {q.p[t[0]], q.p[t[1]], q.p[t[2]]};
  return out;
}

}  // namespace

/// Solution 1, containment (the guarantee of §4.2.3 made explicit): every
/// face between consecutive columns must lie inside the union of its
/// columns' piece cells (the Voronoi partition, so meshes of different pieces
/// cannot overlap), be simple and counter-clockwise in every row, and be
/// crossed by no other ray, outer edge, control polygon or barrier. The
/// straight outer edge P_{i,m} P_{i+1,m} of two rays ending on a concave
/// stretch of the cell boundary (the medial axis bends between them) leaves
/// the cell; so can outer edges over a much shorter neighbour, and rays that
/// fan past each other without crossing. Such a face gets its outer points
/// pulled in along their rays (both, or only one of them: whichever keeps
/// more extent), by bisection, until it is clean; in the limit a column
/// degenerates to its base point (a triangle). Repeated until nothing
/// changes. Shrinking only removes area, so clean faces stay clean.
void Mesher::contain() {
  const int m = d_.profile == Profile::Shading ? 4 : 3;
  const double eps = 1e-11 * scale_;  // stricter than the checker's default tolerance
  struct Obstacle {
    int kind;  ///< 0 static segment, 1 Voronoi edge segment, 2 ray of column a, 3 outer edge a -> b
    int a = -1, b = -1, edge = -1;
    Vec2 u, v;
  };
  std::vector<Obstacle> obs;
  std::vector<std::pair<int, int>> faces;
  for (const Strip& s : strips_) {
    const int n = static_cast<int>(s.cols.size());
    for (int k = 0; k + 1 < n || (s.closed && k < n && n > 2); ++k) faces.push_back({s.cols[k], s.cols[(k + 1) % n]});
  }
  for (const auto& sg : segs_) obs.push_back({0, -1, -1, -1, sg.a, sg.b});
  for (const auto& [a, b] : barriers_) obs.push_back({0, -1, -1, -1, a, b});
  const auto& edges = vd_->edges();
  for (int k = 0; k < static_cast<int>(edges.size()); ++k) {
    if (edge_sides_[k].first == edge_sides_[k].second) continue;  // inside one piece's cell
    const auto& pl = edges[k].polyline;
    for (size_t j = 0; j + 1 < pl.size(); ++j) obs.push_back({1, -1, -1, k, pl[j], pl[j + 1]});
  }
  for (int c = 0; c < static_cast<int>(cols_.size()); ++c) obs.push_back({2, c, -1, -1, {}, {}});
  for (auto [a, b] : faces) obs.push_back({3, a, b, -1, {}, {}});
  auto seg_of = [&](const Obstacle& o) -> std::pair<Vec2, Vec2> {
    if (o.kind == 2) return {cols_[o.a].q, cols_[o.a].outer};
    if (o.kind == 3) return {cols_[o.a].outer, cols_[o.b].outer};
    return {o.u, o.v};
  };
  // where an obstacle is and will be (an outer edge moves with its columns'
  // outer points)
  auto reach = [&](const Obstacle& o) {
    if (o.kind == 3) return bounds({cols_[o.a].q, cols_[o.a].outer, cols_[o.b].q, cols_[o.b].outer});
    auto [u, v] = seg_of(o);
    return bounds({u, v});
  };
  // uniform grid; live obstacles (rays, outer edges) only shrink inside the
  // box of their columns, which is what is registered
  // about one obstacle per cell (the cell size changes only the candidates
  // found, never the answer), at most ~4096 cells per side
  const Box2 g = domain_;
  const double area = std::max((g.x1 - g.x0) * (g.y1 - g.y0), 0.0);
  const double cell = std::max(std::min(scale_ / 96.0, 2.0 * std::sqrt(area / std::max<double>(1.0, obs.size()))),
                               scale_ / 4096.0);
  const int gw = static_cast<int>(std::ceil((g.x1 - g.x0) / cell)) + 1;
  const int gh = static_cast<int>(std::ceil((g.y1 - g.y0) / cell)) + 1;
  auto gx = [&](double x) { return std::clamp(static_cast<int>(std::floor((x - g.x0) / cell)), 0, gw - 1); };
  auto gy = [&](double y) { return std::clamp(static_cast<int>(std::floor((y - g.y0) / cell)), 0, gh - 1); };
  std::vector<std::vector<int>> grid(static_cast<size_t>(gw) * gh);
  for (int i = 0; i < static_cast<int>(obs.size()); ++i) {
    const Box2 b = reach(obs[i]);
    for (int y = gy(b.y0); y <= gy(b.y1); ++y)
      for (int x = gx(b.x0); x <= gx(b.x1); ++x) grid[static_cast<size_t>(y) * gw + x].push_back(i);
  }
  // Per face, the obstacles that can meet it (found in the grid once: its
  // polygons only shrink towards the base points, so later boxes are inside
  // the first, and so do the obstacles; those whose box misses the face's
  // and the kinds that never count for it left out), and the columns whose
  // moves can change its verdict: its own and those of the rays and outer
  // edges among them.
  struct Near {
    bool found = false;
    std::vector<int> obstacles, cols;
  };
  std::vector<Near> near(faces.size());
  std::vector<int> stamp(obs.size(), -1);
  int query = 0;
  auto find_near = [&](int f) {
    Near& nf = near[f];
    const int a = faces[f].first, b = faces[f].second;
    const Col &A = cols_[a], &B = cols_[b];
    std::vector<int> cells = A.cells;
    cells.insert(cells.end(), B.cells.begin(), B.cells.end());
    auto in = [&](const std::vector<int>& ps) {
      for (int p : ps)
        if (std::find(cells.begin(), cells.end(), p) != cells.end()) return true;
      return false;
    };
    Box2 box = bounds({A.q, B.q, B.outer, A.outer});
    // (a rounding of q + s (outer - q) past the box cannot lose a cell)
    box.x0 -= eps, box.y0 -= eps, box.x1 += eps, box.y1 += eps;
    ++query;
    nf.cols = {a, b};
    for (int y = gy(box.y0); y <= gy(box.y1); ++y)
      for (int x = gx(box.x0); x <= gx(box.x1); ++x)
        for (int i : grid[static_cast<size_t>(y) * gw + x]) {
          if (stamp[i] == query) continue;
          stamp[i] = query;
          const Obstacle& o = obs[i];
          if (o.kind == 2 && (o.a == a || o.a == b)) continue;
          if (o.kind == 3 && o.a == a && o.b == b) continue;
          if (o.kind == 1 && in(edge_sides_[o.edge].first) == in(edge_sides_[o.edge].second)) continue;
          const Box2 ob = reach(o);
          if (ob.x1 < box.x0 || ob.x0 > box.x1 || ob.y1 < box.y0 || ob.y0 > box.y1) continue;
          nf.obstacles.push_back(i);
          if (o.kind >= 2) nf.cols.push_back(o.a);
          if (o.kind == 3) nf.cols.push_back(o.b);
        }
    nf.found = true;
  };

  // Face f with outer points pa, pb: simple, counter-clockwise rows that do
  // not overlap, and nothing near it intruding.
  auto clean = [&](int f, Vec2 pa, Vec2 pb) {
    const int a = faces[f].first, b = faces[f].second;
    const Col &A = cols_[a], &B = cols_[b];
    const Column ca{A.q, pa, A.a, A.h, A.src}, cb{B.q, pb, B.a, B.h, B.src};
    std::array<Tris, 3> row_tris;  // m - 1 <= 3 rows
    int rows = 0;
    for (int j = 0; j + 1 < m; ++j) {
      const Quad poly = reduce(
          {row_point(ca, j, m).xy, row_point(cb, j, m).xy, row_point(cb, j + 1, m).xy, row_point(ca, j + 1, m).xy},
          eps);
      if (poly.n < 3) continue;
      if (self_intersects(poly.points()) || signed_area2(poly.points()) <= eps * eps) return false;
      const Tris ts = triangles(poly);
      if (ts.n == 0) return false;
      for (int r = 0; r < rows; ++r)
        for (const auto& t : ts)
          for (const auto& u : row_tris[r])
            if (triangles_overlap(t, u, eps)) return false;
      row_tris[rows++] = ts;
    }
    const Quad outer = reduce({A.q, B.q, pb, pa}, eps);
    if (outer.n < 3) return true;
    if (self_intersects(outer.points()) || signed_area2(outer.points()) <= eps * eps) return false;
    const Tris ts = triangles(outer);
    if (ts.n == 0) return false;
    const Box2 box = bounds(outer.points());
    if (!near[f].found) find_near(f);
    for (int i : near[f].obstacles) {
      auto [u, v] = seg_of(obs[i]);
      if (std::max(u.x, v.x) < box.x0 || std::min(u.x, v.x) > box.x1 || std::max(u.y, v.y) < box.y0 ||
          std::min(u.y, v.y) > box.y1)
        continue;
      for (const auto& t : ts)
        if (intrudes(u, v, t, eps)) return false;
    }
    return true;
  };

  // A face found clean stays clean until one of its columns (see Near)
  // moves: rounds after the first re-test only those (the same verdicts).
  long epoch = 0;
  std::vector<long> moved(cols_.size(), 0);  // per column: the epoch of its last move
  std::vector<long> clean_at(faces.size(), -1);  // per face: the epoch it was last found clean, -1 not clean
  auto unchanged = [&](int f) {
    if (clean_at[f] < 0) return false;
    for (int c : near[f].cols)
      if (moved[c] > clean_at[f]) return false;
    return true;
  };
  for (int round = 0; round < 12; ++round) {
    bool changed = false;
    for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
      if (unchanged(f)) continue;
      const int a = faces[f].first, b = faces[f].second;
      Col &A = cols_[a], &B = cols_[b];
      if (clean(f, A.outer, B.outer)) {
        clean_at[f] = epoch;
        continue;
      }
      clean_at[f] = -1;
      const Vec2 la = A.outer - A.q, lb = B.outer - B.q;
      // families: both pulled in by s, only a, only b
      double best_keep = -1, best_sa = 0, best_sb = 0;
      for (int fam = 0; fam < 3; ++fam) {
        auto at = [&](double s) {
          const double sa = fam == 2 ? 1.0 : s, sb = fam == 1 ? 1.0 : s;
          return std::pair{sa, sb};
        };
        auto ok = [&](double s) {
          auto [sa, sb] = at(s);
          return clean(f, A.q + sa * la, B.q + sb * lb);
        };
        if (fam > 0 && (fam == 1 ? norm(la) : norm(lb)) == 0) continue;
        if (!ok(0)) continue;
        double lo = 0, hi = 1;
        for (int it = 0; it < 24; ++it) {
          const double mid = 0.5 * (lo + hi);
          if (ok(mid)) lo = mid;
          else hi = mid;
        }
        // back off from the touching position, so the checker (whose
        // tolerance may be tighter) sees a clear gap
        auto [sa, sb] = at(std::max(0.0, lo - 1e-6));
        const double keep = sa * norm(la) + sb * norm(lb);
        if (keep > best_keep) best_keep = keep, best_sa = sa, best_sb = sb;
      }
      if (best_keep < 0) best_sa = best_sb = 0;  // cannot happen: both at 0 collapses the face
      if (best_sa < 1) A.outer = A.q + best_sa * la, moved[a] = ++epoch;
      if (best_sb < 1) B.outer = B.q + best_sb * lb, moved[b] = ++epoch;
      changed = true;
    }
    if (!changed) break;
  }
}

/// Steps 2 and 3 and the containment, after every ray is traced.
void Mesher::settle_rays() {
  resolve_intersections();
  apply_threshold();
  contain();
  if (o_.threshold >= 0) {  // both only shrink: alternate once more
    apply_threshold();
    contain();
  }
}

}  // namespace surf2d::offset::detail
