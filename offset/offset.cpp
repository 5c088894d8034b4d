#include "offset/offset.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <queue>
#include <set>
#include <tuple>
#include <sstream>

#include "distance/distance_field.h"
#include "distance/trace.h"
#include "distance/voronoi.h"
#include "offset/geometry.h"

namespace surf2d::offset {
namespace {

constexpr double kPi = std::numbers::pi;

double ccw_angle(Vec2 from, Vec2 to) {
  double a = std::atan2(cross(from, to), dot(from, to));
  if (a < 0) a += 2 * kPi;
  return a;
}

/// One column of a future mesh: a ray / particle out from Q along dir.
struct Col {
  Vec2 q, dir;
  double e = 0, h = 0;
  SideAttributes a;
  bool tagged = false;     ///< corner, junction or end ray r̂
  std::vector<int> cells;  ///< dense piece ids whose (merged) cell the ray lives in
  Vec2 outer;
  int curve = 0, side = 0, point = 0;
  bool extra = false;      ///< added at a high-curvature point
  /// Travel directions of the control polygon's legs into and out of Q
  /// (zero where absent or for junction columns) and the side sign: a ray
  /// direction v is valid when it lies strictly on the side's side of both.
  Vec2 t_in, t_out;
  double sign = 1;
  bool valid(Vec2 v) const {
    // at least ~2 degrees away from the legs: a path running along its own
    // curve is never a climb on the distance surface
    const double eps = 0.035 * norm(v);
    return (norm(t_in) == 0 || sign * cross(t_in, v) > eps) && (norm(t_out) == 0 || sign * cross(t_out, v) > eps);
  }
};

struct Strip {
  std::vector<int> cols;
  bool closed = false;
  int curve = 0, side = 0;
  bool slope = false;
  int next = -1, prev = -1;  ///< junction links (strip ids)
};

Vec2 rotate(Vec2 v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}
double diag(const Box2& b) { return std::hypot(b.x1 - b.x0, b.y1 - b.y0); }
/// Finite extents above this multiple of the curves' bounding-box diagonal
/// do not grow the default domain (they act as "inf" there).
constexpr double kHugeExtent = 1000;

/// Parameter t >= 0 where origin + t dir leaves the box (dir unit).
double box_exit(const Box2& b, Vec2 o, Vec2 d) {
  double t = std::numeric_limits<double>::infinity();
  if (d.x > 0) t = std::min(t, (b.x1 - o.x) / d.x);
  if (d.x < 0) t = std::min(t, (b.x0 - o.x) / d.x);
  if (d.y > 0) t = std::min(t, (b.y1 - o.y) / d.y);
  if (d.y < 0) t = std::min(t, (b.y0 - o.y) / d.y);
  return std::max(t, 0.0);
}


class Mesher {
 public:
  Mesher(const Drawing& d, const OffsetOptions& o) : d_(d), o_(o) {}

  OffsetResult run();

 private:
  const Drawing& d_;
  const OffsetOptions& o_;
  Box2 domain_;
  double scale_ = 1;
  std::vector<distance::Segment> segs_;
  std::map<std::pair<int, int>, int> piece_id_;
  std::vector<int> seg_piece_;                 ///< dense piece id per segment
  std::vector<std::vector<int>> piece_segs_;   ///< segments per dense piece
  std::vector<std::vector<Piece>> pieces_;
  std::vector<std::vector<PointFrame>> frames_;
  std::vector<std::pair<Vec2, Vec2>> barriers_;
  std::unique_ptr<distance::VoronoiDiagram> vd_;
  std::unique_ptr<distance::DistanceField> df_;
  double pixel_ = 1;
  std::vector<Col> cols_;
  std::vector<Strip> strips_;
  Warnings warnings_;

  void setup();
  void make_columns();
  int piece_of(Vec2 p) const;
  void trace(Col& c);
  void trace_column(Col& c);
  double march(const Col& c, double max_t) const;
  double barrier_clip(Vec2 from, Vec2 to) const;
  std::vector<Vec2> uphill(const std::vector<Vec2>& path, double extent) const;
  void high_curvature();
  void resolve_intersections();
  void apply_threshold();
  double union_exit(const Col& c, double max_t) const;
  void contain();
  std::vector<std::pair<std::vector<int>, std::vector<int>>> edge_sides_;  ///< per Voronoi edge: its sites' pieces
  std::vector<ControlMesh> build(std::vector<std::vector<int>>* mesh_cols, std::vector<bool>* mesh_closed = nullptr);
};

void Mesher::setup() {
  const int nc = static_cast<int>(d_.curves.size());
  Box2 box;
  double max_extent = 0;
  for (int c = 0; c < nc; ++c) {
    const DrawingCurve& dc = d_.curves[c];
    pieces_.push_back(pieces(dc.curve));
    frames_.push_back(frames(dc.curve));
    for (Vec2 p : dc.curve.points) box.add(p);
    for (int s = 0; s < 2; ++s)
      for (const SideAttributes& a : dc.attributes[s])
        if (std::isfinite(a.extent)) max_extent = std::max(max_extent, a.extent);
    for (int k = 0; k < static_cast<int>(pieces_[c].size()); ++k) {
      const int id = static_cast<int>(piece_id_.size());
      piece_id_[{c, k}] = id;
    }
    auto poly = control_polygon(dc.curve, c);
    segs_.insert(segs_.end(), poly.begin(), poly.end());
  }
  for (const auto& line : d_.barriers) {
    for (size_t i = 0; i + 1 < line.size(); ++i) barriers_.push_back({line[i], line[i + 1]});
    for (Vec2 p : line) box.add(p);
  }
  barriers_.insert(barriers_.end(), d_.mask_segments.begin(), d_.mask_segments.end());
  // Extents far beyond the drawing's size act as "inf" (as far as possible)
  // for the default domain, which would otherwise dwarf the curves and every
  // tolerance relative to it (docs/drawing.md).
  if (max_extent > kHugeExtent * diag(box)) {
    max_extent = 0;
    for (const DrawingCurve& dc : d_.curves)
      for (int s = 0; s < 2; ++s)
        for (const SideAttributes& a : dc.attributes[s])
          if (std::isfinite(a.extent) && a.extent <= kHugeExtent * diag(box)) max_extent = std::max(max_extent, a.extent);
  }
  if (!d_.domain.empty()) {
    domain_ = d_.domain;
  } else {
    const double grow = std::max({diag(box) * 0.25, max_extent * 1.05, 1.0});
    domain_ = {box.x0 - grow, box.y0 - grow, box.x1 + grow, box.y1 + grow};
  }
  scale_ = diag(domain_);
  piece_segs_.resize(piece_id_.size());
  for (int s = 0; s < static_cast<int>(segs_.size()); ++s) {
    const int id = piece_id_.at({segs_[s].curve, segs_[s].piece});
    seg_piece_.push_back(id);
    piece_segs_[id].push_back(s);
  }
  if (o_.raster) {
    pixel_ = o_.pixel > 0 ? o_.pixel : scale_ / 1024.0;
    const distance::Grid grid = distance::grid_covering(domain_, pixel_);
    distance::EdtOptions eo;
    eo.parallel = o_.parallel;
    df_ = std::make_unique<distance::DistanceField>(distance::distance_transform(grid, segs_, eo));
  }
  // The exact diagram: Solution 2 --exact traverses it; Solution 1 needs its
  // piece cells in both modes (the containment step keeps every face inside
  // its cell, which the discrete cells of --raster only approximate).
  if (!o_.raster || o_.solution == 1) {
    distance::VoronoiOptions vo;
    vo.domain = domain_;
    vd_ = std::make_unique<distance::VoronoiDiagram>(segs_, vo);
    for (const auto& [key, id] : piece_id_)
      if (vd_->piece_id(key.first, key.second) != id)
        throw Error("offset: internal error: piece numbering differs from the Voronoi diagram's");
    for (const distance::VoronoiEdge& e : vd_->edges()) {
      auto side = [&](int site) { return site < 0 ? std::vector<int>{} : vd_->sites()[site].pieces; };
      edge_sides_.push_back({side(e.site[0]), side(e.site[1])});
    }
  }
}

int Mesher::piece_of(Vec2 p) const {
  if (vd_ && !df_) {
    const int s = vd_->nearest_segment(p);
    return s < 0 ? -1 : seg_piece_[s];
  }
  const int s = df_->label(p);
  return s < 0 ? -1 : seg_piece_[s];
}

/// Junction analysis and the columns of every enabled curve side.
void Mesher::make_columns() {
  const int nc = static_cast<int>(d_.curves.size());
  // per (curve, point, side): override of the default column
  struct Override {
    Vec2 dir;
    std::vector<int> cells;
    std::optional<SideAttributes> attr;
  };
  std::map<std::tuple<int, int, int>, Override> over;
  // (curve, side, end) -> linked strip (curve, side, end) ; end 0 start, 1 end
  std::vector<std::tuple<int, int, int, int, int, int>> links;  // from (c,s,at end of left-oriented) to
  std::map<std::pair<double, double>, std::vector<std::pair<int, int>>> ends;  // point -> (curve, 0 start / 1 end)
  for (int c = 0; c < nc; ++c) {
    const Curve& cv = d_.curves[c].curve;
    if (cv.closed) continue;
    ends[{cv.points.front().x, cv.points.front().y}].push_back({c, 0});
    ends[{cv.points.back().x, cv.points.back().y}].push_back({c, 1});
  }
  std::set<std::pair<int, int>> junction_point;  // (curve, point index)
  for (auto& [key, list] : ends) {
    if (list.size() < 2) continue;
    const Vec2 j{key.first, key.second};
    struct Entry {
      int curve, end, point;
      Vec2 u;
      double angle;
    };
    std::vector<Entry> es;
    for (auto [c, end] : list) {
      const Curve& cv = d_.curves[c].curve;
      const int n = static_cast<int>(cv.points.size());
      const int pt = end == 0 ? 0 : n - 1;
      const Vec2 nb = end == 0 ? cv.points[1] : cv.points[n - 2];
      const Vec2 u = normalized(nb - j);
      es.push_back({c, end, pt, u, std::atan2(u.y, u.x)});
      junction_point.insert({c, pt});
    }
    std::sort(es.begin(), es.end(), [](const Entry& a, const Entry& b) { return a.angle < b.angle; });
    const int m = static_cast<int>(es.size());
    for (int k = 0; k < m; ++k) {
      const Entry& ea = es[k];            // sector CCW after ea.u ...
      const Entry& eb = es[(k + 1) % m];  // ... and before eb.u
      const int side_a = ea.end == 0 ? 0 : 1;  // side of ea facing the sector
      const int side_b = eb.end == 0 ? 1 : 0;  // side of eb facing the sector
      const double span = ccw_angle(ea.u, eb.u);
      const Vec2 dir = normalized(rotate(ea.u, (span > 0 ? span : 2 * kPi) / 2));
      const int pa = piece_id_.at({ea.curve, ea.end == 0 ? 0 : static_cast<int>(pieces_[ea.curve].size()) - 1});
      const int pb = piece_id_.at({eb.curve, eb.end == 0 ? 0 : static_cast<int>(pieces_[eb.curve].size()) - 1});
      const DrawingCurve& ca = d_.curves[ea.curve];
      const DrawingCurve& cb = d_.curves[eb.curve];
      const bool en_a = ca.enabled[side_a] || ca.kind == CurveKind::Slope;
      const bool en_b = cb.enabled[side_b] || cb.kind == CurveKind::Slope;
      const SideAttributes& A1 = ca.attributes[side_a][ea.point];
      const SideAttributes& A2 = cb.attributes[side_b][eb.point];
      std::optional<SideAttributes> aa, ab;
      if (en_a && en_b) {
        if (A1.height * A2.height > 0) {
          SideAttributes avg;
          avg.extent = (std::isinf(A1.extent) || std::isinf(A2.extent)) ? std::min(A1.extent, A2.extent)
                                                                         : (A1.extent + A2.extent) / 2;
          avg.height = (A1.height + A2.height) / 2;
          avg.alpha2 = (A1.alpha2 + A2.alpha2) / 2;
          avg.beta2 = (A1.beta2 + A2.beta2) / 2;
          avg.alpha3 = (A1.alpha3 + A2.alpha3) / 2;
          avg.beta3 = (A1.beta3 + A2.beta3) / 2;
          avg.weight = (A1.weight + A2.weight) / 2;
          aa = ab = avg;
          const bool mergeable = o_.merge_junctions && ca.kind == CurveKind::Boundary &&
                                 cb.kind == CurveKind::Boundary && !(ea.curve == eb.curve && side_a == side_b);
          // the strip of eb (arriving) continues into the strip of ea (leaving)
          if (mergeable) links.push_back({eb.curve, side_b, 0, ea.curve, side_a, 0});
        } else {
          SideAttributes z1 = A1, z2 = A2;
          z1.extent = z1.height = z2.extent = z2.height = 0;
          aa = z1;
          ab = z2;
        }
      }
      over[{ea.curve, ea.point, side_a}] = {dir, {pa, pb}, aa};
      over[{eb.curve, eb.point, side_b}] = {dir, {pa, pb}, ab};
    }
  }

  for (int c = 0; c < nc; ++c) {
    const DrawingCurve& dc = d_.curves[c];
    const Curve& cv = dc.curve;
    const int n = static_cast<int>(cv.points.size());
    const int np = static_cast<int>(pieces_[c].size());
    const bool slope = dc.kind == CurveKind::Slope;
    for (int s = 0; s < 2; ++s) {
      if (!slope && !dc.enabled[s]) continue;
      Strip strip;
      strip.curve = c;
      strip.side = s;
      strip.slope = slope;
      strip.closed = cv.closed;
      std::vector<int> ids;
      for (int i = 0; i < n; ++i) {
        const PointFrame& f = frames_[c][i];
        Col col;
        col.curve = c;
        col.side = s;
        col.point = i;
        col.q = cv.points[i];
        col.dir = s == 0 ? f.normal : -1.0 * f.normal;
        col.a = dc.attributes[s][i];
        col.e = col.a.extent;
        col.h = slope ? 0.5 * (dc.attributes[0][i].height + dc.attributes[1][i].height) : col.a.height;
        col.cells = {piece_id_.at({c, f.piece})};
        const bool end_point = !cv.closed && (i == 0 || i == n - 1);
        if (f.is_corner) {
          col.tagged = true;
          if (!end_point) {
            const int prev = cv.closed ? (f.piece + np - 1) % np : f.piece - 1;
            col.cells.push_back(piece_id_.at({c, prev}));
          }
        }
        auto it = over.find({c, i, s});
        if (it != over.end()) {
          col.dir = it->second.dir;
          col.cells = it->second.cells;
          col.tagged = true;
          if (it->second.attr) {
            col.a = *it->second.attr;
            col.e = col.a.extent;
            col.h = col.a.height;
          }
        } else if (end_point && dc.ends == EndStyle::Fade) {
          col.e = 0;
          col.h = 0;
        }
        // the legs of the control polygon at Q_i
        if (it == over.end()) {
          if (cv.closed || i < n - 1) col.t_out = normalized(cv.points[(i + 1) % n] - col.q);
          if (cv.closed || i > 0) col.t_in = normalized(col.q - cv.points[(i + n - 1) % n]);
          col.sign = s == 0 ? 1 : -1;
        }
        ids.push_back(static_cast<int>(cols_.size()));
        cols_.push_back(col);
      }
      if (s == 1) std::reverse(ids.begin(), ids.end());  // left-oriented
      strip.cols = ids;
      strips_.push_back(strip);
    }
  }
  // junction links: strip of (c1, s1) ends at the junction, strip of (c2, s2) starts there
  auto find_strip = [&](int c, int s) {
    for (int k = 0; k < static_cast<int>(strips_.size()); ++k)
      if (strips_[k].curve == c && strips_[k].side == s) return k;
    return -1;
  };
  for (auto [c1, s1, e1, c2, s2, e2] : links) {
    (void)e1;
    (void)e2;
    const int a = find_strip(c1, s1), b = find_strip(c2, s2);
    if (a < 0 || b < 0 || a == b || strips_[a].next >= 0 || strips_[b].prev >= 0) continue;
    strips_[a].next = b;
    strips_[b].prev = a;
  }
}

double Mesher::barrier_clip(Vec2 from, Vec2 to) const {
  double best = 1;
  for (const auto& [a, b] : barriers_) {
    if (std::max(a.x, b.x) < std::min(from.x, to.x) || std::min(a.x, b.x) > std::max(from.x, to.x) ||
        std::max(a.y, b.y) < std::min(from.y, to.y) || std::min(a.y, b.y) > std::max(from.y, to.y))
      continue;
    if (auto t = segment_hit(from, to, a, b)) best = std::min(best, *t);
  }
  return best;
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

/// The particle only climbs: cut `path` where the distance to the curves
/// first reaches `extent` or first stops increasing (it crossed a ridge of the
/// distance surface, i.e. the medial axis). Sampled every 1/2000 of the
/// domain diagonal (or half a pixel), the crossing refined by bisection.
std::vector<Vec2> Mesher::uphill(const std::vector<Vec2>& path, double extent) const {
  auto dist = [&](Vec2 p) { return vd_ ? vd_->distance(p) : df_->distance(p); };
  const double step = o_.raster ? 0.5 * pixel_ : scale_ / 2000.0;
  std::vector<Vec2> out{path.front()};
  double prev = dist(path.front());
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    const Vec2 a = path[k], b = path[k + 1];
    const double len = norm(b - a);
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int s = 1; s <= n; ++s) {
      const Vec2 p = a + (static_cast<double>(s) / n) * (b - a);
      const double d = dist(p);
      if (d >= extent) {
        // refine the point where the distance equals the extent
        Vec2 lo = out.back(), hi = p;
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

/// trace_column(), made total: a ray / particle that cannot start (its start
/// lies on the domain edge, outside the raster, or on another curve within
/// the first pixel) has no room, so its column degenerates to Q_i (a
/// triangle fan there), with a warning naming the control point.
void Mesher::trace(Col& c) {
  try {
    trace_column(c);
  } catch (const ArgumentError& e) {
    c.outer = c.q;
    warnings_.push_back(d_.curves[c.curve].label(c.curve) + ".points[" + std::to_string(c.point) + "] (" +
                        (c.side == 0 ? "left" : "right") + " side): no room to trace its column (" + e.what() +
                        "); its extent is 0 there");
  }
}

void Mesher::trace_column(Col& c) {
  if (!(c.e > 0)) {
    c.outer = c.q;
    return;
  }
  const double max_t = std::min(c.e, 4 * scale_);
  if (o_.solution == 1) {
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
    return;
  }
  // Solution 2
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

/// Eq. 4.6: an extra column at Q_l between columns l-1 and l when their
/// directions turn by more than max_angle.
void Mesher::high_curvature() {
  if (o_.max_angle >= 180) return;
  const double limit = o_.max_angle * kPi / 180.0;
  for (Strip& s : strips_) {
    std::vector<int> out;
    const int n = static_cast<int>(s.cols.size());
    for (int k = 0; k < n; ++k) {
      const int b = s.cols[k];
      if (k > 0 || s.closed) {
        const int a = s.cols[(k + n - 1) % n];
        const Col& ca = cols_[a];
        const Col& cb = cols_[b];
        const Vec2 la = ca.outer - ca.q, lb = cb.outer - cb.q;
        if (norm(la) > 0 && norm(lb) > 0 && !(ca.q == cb.q) && std::acos(std::clamp(dot(ca.dir, cb.dir), -1.0, 1.0)) > limit) {
          Col x = cb;
          x.extra = true;
          x.tagged = false;
          const Vec2 mid = 0.5 * (ca.outer + cb.outer);
          x.dir = normalized(mid - cb.q);
          // only where the rays diverge (a convex turn), with x between a and b, so
          // the fan triangle (Q_l, P_{l,2}, P*_2) keeps the strip's orientation
          if (norm(x.dir) > 0 && x.valid(x.dir) && cross(cb.dir, x.dir) > 1e-9 && cross(x.dir, ca.dir) > 1e-9) {
            x.e = ca.e;
            trace(x);
            cols_.push_back(x);
            out.push_back(static_cast<int>(cols_.size()) - 1);
          }
        }
      }
      out.push_back(b);
    }
    s.cols = out;
  }
}

/// Solution 1, step 2 (Eq. 4.4 and the lowest-intersection-count pairing).
void Mesher::resolve_intersections() {
  const int n = static_cast<int>(cols_.size());
  auto crosses = [&](int i, int k, double& ti, double& tk) {
    const Col &a = cols_[i], &b = cols_[k];
    if (a.q == b.q || a.outer == b.outer || a.outer == a.q || b.outer == b.q) return false;
    const Vec2 r = a.outer - a.q, s = b.outer - b.q;
    const double den = cross(r, s);
    if (den == 0) return false;
    const Vec2 ab = b.q - a.q;
    ti = cross(ab, s) / den;
    tk = cross(ab, r) / den;
    const double eps = 1e-12;
    return ti > eps && ti <= 1 && tk > eps && tk <= 1;
  };
  // Sweep over x for candidate pairs.
  auto pairs = [&]() {
    std::vector<std::pair<int, int>> out;
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    auto x0 = [&](int i) { return std::min(cols_[i].q.x, cols_[i].outer.x); };
    auto x1 = [&](int i) { return std::max(cols_[i].q.x, cols_[i].outer.x); };
    std::sort(order.begin(), order.end(), [&](int a, int b) { return x0(a) < x0(b); });
    std::vector<int> active;
    for (int i : order) {
      active.erase(std::remove_if(active.begin(), active.end(), [&](int k) { return x1(k) < x0(i); }), active.end());
      const double y0 = std::min(cols_[i].q.y, cols_[i].outer.y), y1 = std::max(cols_[i].q.y, cols_[i].outer.y);
      for (int k : active) {
        if (std::max(cols_[k].q.y, cols_[k].outer.y) < y0 || std::min(cols_[k].q.y, cols_[k].outer.y) > y1) continue;
        double a, b;
        if (crosses(i, k, a, b)) out.push_back({std::min(i, k), std::max(i, k)});
      }
      active.push_back(i);
    }
    return out;
  };
  // (a) rays crossing a tagged ray become fans onto its end point.
  {
    std::vector<std::pair<double, Vec2>> snap(n, {2.0, Vec2{}});
    for (auto [i, k] : pairs()) {
      double ti = 0, tk = 0;
      if (!crosses(i, k, ti, tk)) continue;
      // Eq. 4.4, as long as the new L_i still leaves Q_i into its own side
      if (cols_[k].tagged && !cols_[i].tagged && ti < snap[i].first && cols_[i].valid(cols_[k].outer - cols_[i].q))
        snap[i] = {ti, cols_[k].outer};
      if (cols_[i].tagged && !cols_[k].tagged && tk < snap[k].first && cols_[k].valid(cols_[i].outer - cols_[k].q))
        snap[k] = {tk, cols_[i].outer};
    }
    for (int i = 0; i < n; ++i)
      if (snap[i].first <= 1) cols_[i].outer = snap[i].second;
  }
  // (b) the remaining crossings: truncate the pair with the lowest count
  // (the crossings on both rays between their base points and the pair's
  // intersection), repeatedly. Truncating only shortens rays, so crossings
  // only disappear and counts only fall: the crossing pairs are found once and
  // then maintained incrementally, with a priority queue of pairs keyed by
  // (count, i, k) that gets a fresh entry whenever a pair's count may have
  // fallen (stale entries are skipped when popped). O(P log P) for P crossing
  // pairs, instead of a full sweep per truncation.
  struct Hit {
    int other;
    double t;  // parameter along this ray
  };
  std::vector<std::vector<Hit>> hits(n);  // per ray, sorted by t
  for (auto [i, k] : pairs()) {
    double ti = 0, tk = 0;
    if (!crosses(i, k, ti, tk)) continue;
    hits[i].push_back({k, ti});
    hits[k].push_back({i, tk});
  }
  for (auto& h : hits) std::sort(h.begin(), h.end(), [](const Hit& a, const Hit& b) { return a.t < b.t || (a.t == b.t && a.other < b.other); });
  auto find_hit = [&](int i, int k) -> const Hit* {
    for (const Hit& h : hits[i])
      if (h.other == k) return &h;
    return nullptr;
  };
  auto count_before = [&](int i, double t) {
    int c = 0;
    for (const Hit& h : hits[i]) {
      if (h.t >= t) break;
      ++c;
    }
    return c;
  };
  using Entry = std::tuple<int, int, int>;  // (count, i, k) with i < k
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  auto push_pair = [&](int i, int k) {
    const Hit* hi = find_hit(i, k);
    const Hit* hk = find_hit(k, i);
    if (!hi || !hk) return;
    queue.push({count_before(i, hi->t) + count_before(k, hk->t), std::min(i, k), std::max(i, k)});
  };
  for (int i = 0; i < n; ++i)
    for (const Hit& h : hits[i])
      if (i < h.other) push_pair(i, h.other);
  // re-tests every pair of ray i after its outer point moved
  auto refresh = [&](int i) {
    std::vector<int> partners;
    for (const Hit& h : hits[i]) partners.push_back(h.other);
    hits[i].clear();
    for (int k : partners) {
      auto& hk = hits[k];
      hk.erase(std::remove_if(hk.begin(), hk.end(), [&](const Hit& h) { return h.other == i; }), hk.end());
      double ti = 0, tk = 0;
      if (crosses(i, k, ti, tk)) {
        hits[i].push_back({k, ti});
        hk.push_back({i, tk});
        std::sort(hk.begin(), hk.end(), [](const Hit& a, const Hit& b) { return a.t < b.t || (a.t == b.t && a.other < b.other); });
      }
    }
    std::sort(hits[i].begin(), hits[i].end(), [](const Hit& a, const Hit& b) { return a.t < b.t || (a.t == b.t && a.other < b.other); });
    // counts on ray i and on its partners' rays may have fallen
    for (const Hit& h : hits[i]) push_pair(i, h.other);
    for (int k : partners)
      for (const Hit& h : hits[k]) push_pair(k, h.other);
  };
  for (int iter = 0; iter < 4 * n + 10 && !queue.empty();) {
    const auto [key, i, k] = queue.top();
    queue.pop();
    const Hit* hi = find_hit(i, k);
    const Hit* hk = find_hit(k, i);
    if (!hi || !hk) continue;  // no longer crossing
    if (count_before(i, hi->t) + count_before(k, hk->t) != key) continue;  // stale (a fresher entry exists)
    ++iter;
    const Vec2 I = cols_[i].q + hi->t * (cols_[i].outer - cols_[i].q);
    const bool both = cols_[i].tagged && cols_[k].tagged;
    if (!cols_[i].tagged || both) cols_[i].outer = I;
    if (!cols_[k].tagged || both) cols_[k].outer = I;
    refresh(i);
    refresh(k);
    // the pair now meets at I (an end point of at least one ray): resolved,
    // even where rounding still reports a crossing at t ~ 1
    auto drop = [&](int a, int b) {
      auto& h = hits[a];
      h.erase(std::remove_if(h.begin(), h.end(), [&](const Hit& x) { return x.other == b; }), h.end());
    };
    drop(i, k);
    drop(k, i);
  }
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

std::vector<Vec2> reduce(const std::vector<Vec2>& poly, double eps) {
  std::vector<Vec2> g;
  for (Vec2 p : poly)
    if (g.empty() || norm(p - g.back()) > eps) g.push_back(p);
  while (g.size() > 1 && norm(g.front() - g.back()) <= eps) g.pop_back();
  return g;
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
    const Obstacle& o = obs[i];
    Box2 b;
    if (o.kind == 3) {
      for (int c : {o.a, o.b}) b.add(cols_[c].q), b.add(cols_[c].outer);
    } else {
      auto [u, v] = seg_of(o);
      b.add(u);
      b.add(v);
    }
    for (int y = gy(b.y0); y <= gy(b.y1); ++y)
      for (int x = gx(b.x0); x <= gx(b.x1); ++x) grid[static_cast<size_t>(y) * gw + x].push_back(i);
  }
  std::vector<int> stamp(obs.size(), -1);
  int query = 0;

  auto clean = [&](int a, int b, Vec2 pa, Vec2 pb) {
    const Col &A = cols_[a], &B = cols_[b];
    const Column ca{A.q, pa, A.a, A.h}, cb{B.q, pb, B.a, B.h};
    std::vector<std::vector<std::array<Vec2, 3>>> row_tris;
    for (int j = 0; j + 1 < m; ++j) {
      const std::vector<Vec2> poly = reduce(
          {row_point(ca, j, m).xy, row_point(cb, j, m).xy, row_point(cb, j + 1, m).xy, row_point(ca, j + 1, m).xy}, eps);
      if (poly.size() < 3) continue;
      if (self_intersects(poly) || signed_area2(poly) <= eps * eps) return false;
      std::vector<std::array<Vec2, 3>> ts;
      for (const auto& t : triangulate(poly)) ts.push_back({poly[t[0]], poly[t[1]], poly[t[2]]});
      if (ts.empty()) return false;
      for (const auto& other : row_tris)
        for (const auto& t : ts)
          for (const auto& u : other)
            if (triangles_overlap(t, u, eps)) return false;
      row_tris.push_back(std::move(ts));
    }
    const std::vector<Vec2> outer = reduce({A.q, B.q, pb, pa}, eps);
    if (outer.size() < 3) return true;
    if (self_intersects(outer) || signed_area2(outer) <= eps * eps) return false;
    std::vector<std::array<Vec2, 3>> ts;
    for (const auto& t : triangulate(outer)) ts.push_back({outer[t[0]], outer[t[1]], outer[t[2]]});
    if (ts.empty()) return false;
    std::vector<int> cells = A.cells;
    cells.insert(cells.end(), B.cells.begin(), B.cells.end());
    auto in = [&](const std::vector<int>& ps) {
      for (int p : ps)
        if (std::find(cells.begin(), cells.end(), p) != cells.end()) return true;
      return false;
    };
    Box2 box;
    for (Vec2 p : outer) box.add(p);
    ++query;
    for (int y = gy(box.y0); y <= gy(box.y1); ++y)
      for (int x = gx(box.x0); x <= gx(box.x1); ++x)
        for (int i : grid[static_cast<size_t>(y) * gw + x]) {
          if (stamp[i] == query) continue;
          stamp[i] = query;
          const Obstacle& o = obs[i];
          if (o.kind == 2 && (o.a == a || o.a == b)) continue;
          if (o.kind == 3 && o.a == a && o.b == b) continue;
          if (o.kind == 1 && in(edge_sides_[o.edge].first) == in(edge_sides_[o.edge].second)) continue;
          auto [u, v] = seg_of(o);
          if (std::max(u.x, v.x) < box.x0 || std::min(u.x, v.x) > box.x1 || std::max(u.y, v.y) < box.y0 ||
              std::min(u.y, v.y) > box.y1)
            continue;
          for (const auto& t : ts)
            if (intrudes(u, v, t, eps)) return false;
        }
    return true;
  };

  for (int round = 0; round < 12; ++round) {
    bool changed = false;
    for (auto [a, b] : faces) {
      Col &A = cols_[a], &B = cols_[b];
      if (clean(a, b, A.outer, B.outer)) continue;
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
          return clean(a, b, A.q + sa * la, B.q + sb * lb);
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
      if (best_sa < 1) A.outer = A.q + best_sa * la;
      if (best_sb < 1) B.outer = B.q + best_sb * lb;
      changed = true;
    }
    if (!changed) break;
  }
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

std::vector<ControlMesh> Mesher::build(std::vector<std::vector<int>>* mesh_cols, std::vector<bool>* mesh_closed) {
  const int m = d_.profile == Profile::Shading ? 4 : 3;
  std::vector<ControlMesh> meshes;
  mesh_cols->clear();
  if (mesh_closed) mesh_closed->clear();
  auto column = [&](int id) {
    const Col& c = cols_[id];
    return Column{c.q, c.outer, c.a, c.h};
  };
  auto name_of = [&](const Strip& s) {
    std::string base = d_.curves[s.curve].name.empty() ? "curve" + std::to_string(s.curve) : d_.curves[s.curve].name;
    return base + (s.slope ? "_slope" : s.side == 0 ? "_left" : "_right");
  };
  std::vector<bool> done(strips_.size(), false);
  // slope curves: both strips in one mesh
  for (size_t k = 0; k < strips_.size(); ++k) {
    if (done[k] || !strips_[k].slope) continue;
    for (size_t k2 = k + 1; k2 < strips_.size(); ++k2) {
      if (!strips_[k2].slope || strips_[k2].curve != strips_[k].curve) continue;
      std::vector<Column> a, b;
      std::vector<int> ids;
      for (int id : strips_[k].cols) { a.push_back(column(id)); ids.push_back(id); }
      for (int id : strips_[k2].cols) { b.push_back(column(id)); ids.push_back(id); }
      ControlMesh cm = assemble(a, strips_[k].closed, true, m);
      append_strip(cm, b, strips_[k2].closed, true);
      cm.name = name_of(strips_[k]);
      cm.curve = strips_[k].curve;
      cm.side = 2;
      meshes.push_back(std::move(cm));
      mesh_cols->push_back(ids);
      if (mesh_closed) mesh_closed->push_back(strips_[k].closed);
      done[k] = done[k2] = true;
    }
  }
  // chains of boundary strips linked at junctions
  for (size_t k = 0; k < strips_.size(); ++k) {
    if (done[k]) continue;
    // find the chain start (or detect a cycle)
    int start = static_cast<int>(k);
    bool cycle = false;
    for (int guard = 0; strips_[start].prev >= 0; ++guard) {
      start = strips_[start].prev;
      if (start == static_cast<int>(k) || guard > static_cast<int>(strips_.size())) { cycle = true; break; }
    }
    std::vector<int> ids;
    std::string name;
    int cur = start;
    do {
      done[cur] = true;
      for (int id : strips_[cur].cols) {
        // the junction column appears at the end of one strip and the start of the next
        if (!ids.empty() && cols_[ids.back()].q == cols_[id].q && cols_[ids.back()].dir == cols_[id].dir) continue;
        ids.push_back(id);
      }
      if (!name.empty()) name += "+";
      name += name_of(strips_[cur]);
      cur = strips_[cur].next;
    } while (cur >= 0 && cur != start && !done[cur]);
    bool closed = strips_[start].closed || cycle;
    if (cycle && ids.size() > 1 && cols_[ids.front()].q == cols_[ids.back()].q &&
        cols_[ids.front()].dir == cols_[ids.back()].dir)
      ids.pop_back();
    std::vector<Column> cs;
    for (int id : ids) cs.push_back(column(id));
    ControlMesh cm = assemble(cs, closed, true, m);
    cm.name = name;
    cm.curve = strips_[start].curve;
    cm.side = strips_[start].side;
    meshes.push_back(std::move(cm));
    mesh_cols->push_back(ids);
    if (mesh_closed) mesh_closed->push_back(closed);
  }
  return meshes;
}

OffsetResult Mesher::run() {
  if (o_.solution != 1 && o_.solution != 2)
    throw ArgumentError("offset: --solution must be 1 or 2, got " + std::to_string(o_.solution));
  if (o_.max_angle <= 0) throw ArgumentError("offset: --max-angle must be > 0 degrees");
  validate_drawing(d_);
  setup();
  make_columns();
  for (Col& c : cols_) trace(c);
  // strips merged at a junction share one junction column (build() keeps the
  // first of the two identical ones; later steps must move both together)
  for (const Strip& s : strips_) {
    if (s.next < 0 || s.cols.empty() || strips_[s.next].cols.empty()) continue;
    int& first = strips_[s.next].cols.front();
    const Col &a = cols_[s.cols.back()], &b = cols_[first];
    if (a.q == b.q && a.dir == b.dir) first = s.cols.back();
  }
  high_curvature();
  if (o_.solution == 1) {
    resolve_intersections();
    apply_threshold();
    contain();
    if (o_.threshold >= 0) {  // both only shrink: alternate once more
      apply_threshold();
      contain();
    }
  } else {
    // particles that (nearly) coincide merge into one control point
    const double tol = o_.raster ? 0.25 * pixel_ : 1e-9 * scale_;
    for (const Strip& s : strips_)
      for (size_t k = 1; k < s.cols.size(); ++k) {
        Col& a = cols_[s.cols[k - 1]];
        Col& b = cols_[s.cols[k]];
        if (!(a.outer == b.outer) && norm(a.outer - b.outer) <= tol) b.outer = a.outer;
      }
  }
  std::vector<std::vector<int>> mesh_cols;
  std::vector<bool> mesh_closed;
  std::vector<ControlMesh> meshes = build(&mesh_cols, &mesh_closed);
  CheckReport report = check_control_meshes(meshes);
  const bool fix = o_.fix_folds || (o_.solution == 1 && o_.safety_net);
  int shrunk = 0;
  for (int iter = 0; iter < o_.fix_iterations && !report.ok() && fix; ++iter) {
    std::set<int> bad;
    for (const Problem& p : report.problems) {
      for (auto [mi, fi] : {std::pair{p.mesh_a, p.face_a}, std::pair{p.mesh_b, p.face_b}}) {
        if (mi < 0 || fi < 0) continue;
        const auto& ids = mesh_cols[mi];
        const int c0 = meshes[mi].face_column[fi];
        const int nn = static_cast<int>(ids.size());
        bad.insert(ids[c0 % nn]);
        bad.insert(ids[(c0 + 1) % nn]);
      }
    }
    for (int id : bad) {
      Col& c = cols_[id];
      const double len = norm(c.outer - c.q);
      if (len == 0) continue;
      ++shrunk;
      if (o_.solution == 1) {
        c.outer = c.q + 0.7 * (c.outer - c.q);
      } else {
        const Vec2 before = c.outer;
        c.e = 0.7 * len;
        trace(c);
        // a particle may stop at a peak below the new extent: shrink L_i itself
        if (norm(c.outer - c.q) > 0.7 * len + 1e-12 * scale_) c.outer = c.q + 0.7 * (before - c.q);
      }
    }
    meshes = build(&mesh_cols, &mesh_closed);
    report = check_control_meshes(meshes);
  }
  if (shrunk > 0)
    warnings_.push_back("shrank the extents of " + std::to_string(shrunk) +
                        " column(s) where meshes folded or overlapped (the fix of §4.2.4)");
  if (!report.ok()) {
    std::vector<std::string> names;
    for (const ControlMesh& cm : meshes) names.push_back(cm.name);
    std::string text = report.describe(names);
    warnings_.push_back(std::to_string(report.problems.size()) + " fold/overlap problem(s) remain" +
                        (fix ? "" : " (use --fix-folds to shrink the extents there)") + ":\n" + text);
  }

  OffsetResult r;
  r.meshes = std::move(meshes);
  for (size_t k = 0; k < mesh_cols.size(); ++k) {
    MeshLayout layout;
    layout.closed = mesh_closed[k];
    for (int id : mesh_cols[k]) {
      const Col& c = cols_[id];
      layout.columns.push_back({c.curve, c.point, c.side, c.tagged, c.extra, c.q, c.outer, c.h, c.a});
    }
    r.layouts.push_back(std::move(layout));
  }

  r.check = report;
  r.domain = domain_;
  r.warnings = warnings_;
  r.safety_net_columns = shrunk;
  for (const Strip& s : strips_)
    for (int id : s.cols) r.debug.rays.push_back({cols_[id].q, cols_[id].outer, cols_[id].tagged});
  const double nl = scale_ * 0.02;
  for (size_t c = 0; c < d_.curves.size(); ++c)
    for (size_t i = 0; i < frames_[c].size(); ++i)
      r.debug.normals.push_back({d_.curves[c].curve.points[i], d_.curves[c].curve.points[i] + nl * frames_[c][i].normal});
  if (vd_ && !o_.raster) r.debug.medial_axis = vd_->medial_axis();
  return r;
}

}  // namespace

OffsetResult make_control_meshes(const Drawing& drawing, const OffsetOptions& options) {
  Mesher m(drawing, options);
  return m.run();
}

}  // namespace surf2d::offset
