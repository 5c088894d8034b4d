// What Solutions 1 and 2 share (detail/mesher.h): the domain and the distance
// structures built from the control polygons, the columns of every enabled
// curve side with the special cases of §4.2.5 (junctions, corners, curve
// ends), barrier clipping, and the extra columns at high-curvature points
// (Eq. 4.6).
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>

#include "offset/detail/mesher.h"
#include "offset/geometry.h"

namespace surf2d::offset::detail {

/// The control polygons' segments by piece, the barriers, the domain (given,
/// or the curves' box grown by the largest sensible extent) and the distance
/// structures: the dense field for --raster, the exact diagram for exact mode
/// and for Solution 1's containment step.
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
    const double grow = std::max(diag(box) * 0.25, max_extent * 1.05);  // relative: no absolute floor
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
    eo.threads = o_.threads;
    df_ = std::make_unique<distance::DistanceField>(distance::distance_transform(grid, segs_, eo));
  }
  // The exact diagram: Solution 2 --exact traverses it; Solution 1 needs its
  // piece cells in both modes (the containment step keeps every face inside
  // its cell, which the discrete cells of --raster only approximate).
  if (!o_.raster || o_.solution == Solution::Rays) {
    distance::VoronoiOptions vo;
    vo.domain = domain_;
    vo.threads = o_.threads;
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
    ColumnSource src;  ///< junction provenance (partner, averaged)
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
          const SideAttributes avg = junction_mean(A1, A2);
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
      ColumnSource ja, jb;
      ja.junction = jb.junction = aa.has_value();
      ja.averaged = jb.averaged = aa.has_value() && A1.height * A2.height > 0;
      ja.partner_curve = eb.curve, ja.partner_side = side_b, ja.partner_point = eb.point;
      jb.partner_curve = ea.curve, jb.partner_side = side_a, jb.partner_point = ea.point;
      over[{ea.curve, ea.point, side_a}] = {dir, {pa, pb}, aa, ja};
      over[{eb.curve, eb.point, side_b}] = {dir, {pa, pb}, ab, jb};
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
            col.src = it->second.src;
          }
        } else if (end_point && dc.ends == EndStyle::Fade) {
          col.e = 0;
          col.h = 0;
          col.src.fade = true;
        }
        col.src.curve = c;
        col.src.side = s;
        col.src.point = i;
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

/// The column's ray (Solution 1) or particle (Solution 2), made total: one
/// that cannot start (its start lies on the domain edge, outside the raster,
/// or on another curve within the first pixel) has no room, so its column
/// degenerates to Q_i (a triangle fan there), with a warning naming the
/// control point. A column of extent 0 stays at Q_i.
void Mesher::trace(Col& c) {
  std::string warning;
  trace(c, &warning);
  if (!warning.empty()) warnings_.push_back(std::move(warning));
}

void Mesher::trace(Col& c, std::string* warning) const {
  try {
    if (!(c.e > 0)) c.outer = c.q;
    else if (o_.solution == Solution::Rays) trace_ray(c);
    else trace_particle(c);
  } catch (const ArgumentError& e) {
    c.outer = c.q;
    *warning = d_.curves[c.curve].label(c.curve) + ".points[" + std::to_string(c.point) + "] (" +
               (c.side == 0 ? "left" : "right") + " side): no room to trace its column (" + e.what() +
               "); its extent is 0 there";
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
          x.src.extra = true;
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

}  // namespace surf2d::offset::detail
