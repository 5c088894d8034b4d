// The only translation unit that includes CGAL's Segment Delaunay graph (slow to compile).
#include "distance/voronoi.h"

#include <CGAL/Segment_Delaunay_graph_2.h>
#include <CGAL/Segment_Delaunay_graph_filtered_traits_2.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <unordered_map>

#include "core/errors.h"
#include "core/geometry.h"

namespace surf2d::distance {

namespace {

using K = CGAL::Simple_cartesian<double>;
using Gt = CGAL::Segment_Delaunay_graph_filtered_traits_without_intersections_2<K, CGAL::Field_with_sqrt_tag>;
using SDG = CGAL::Segment_Delaunay_graph_2<Gt>;

Vec2 to_vec(const K::Point_2& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

// True if closed segments ab and cd share a point other than a common end point
// (an end point of one on the other, a crossing, or a collinear overlap).
bool bad_intersection(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const SegmentContact k = segment_contact(a, b, c, d);
  const bool share = a == c || a == d || b == c || b == d;
  return k == SegmentContact::Proper || k == SegmentContact::Overlap || (k == SegmentContact::Touch && !share);
}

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

double angle_between(Vec2 u, Vec2 v) {
  const double nu = norm(u), nv = norm(v);
  if (!(nu > 0) || !(nv > 0)) return -1;  // undefined
  return std::acos(std::clamp(dot(u, v) / (nu * nv), -1.0, 1.0));
}

// Cell size and dimensions of a uniform grid over a w x h box holding about
// n items: about one item per cell, at most 1024 cells a side. False when no
// usable cell size exists (degenerate or non-finite box).
bool size_grid(double w, double h, std::size_t n, double& cell, int& gw, int& gh) {
  cell = std::max({std::sqrt(std::max(w * h, 0.0) / double(n)), std::max(w, h) / 1024.0, 1e-300});
  if (!(cell > 0) || !std::isfinite(cell)) return false;
  gw = std::clamp(static_cast<int>(w / cell) + 1, 1, 1025);
  gh = std::clamp(static_cast<int>(h / cell) + 1, 1, 1025);
  return true;
}

}  // namespace

struct VoronoiDiagram::Impl {
  std::vector<Segment> segments;
  VoronoiOptions opt;
  Box2 domain;
  double tol = 0, eps = 0;
  SDG sdg;
  std::vector<Vec2> points;                       // distinct end points
  std::map<std::pair<double, double>, int> point_id;
  std::vector<std::vector<int>> point_segments;  // segments ending at each point
  std::map<std::pair<int, int>, int> segment_of;  // (point, point) -> first segment
  std::vector<std::array<int, 2>> seg_points;
  std::map<std::pair<int, int>, int> piece_ids;
  std::vector<int> seg_piece;
  std::vector<std::vector<int>> piece_segments;
  std::vector<VoronoiSite> sites;
  std::unordered_map<const void*, int> site_of_vertex;
  std::vector<VoronoiEdge> edges;
  std::vector<Box2> edge_box;
  std::vector<VoronoiVertex> vertices;
  std::vector<std::vector<int>> boundary;
  // Start vertices for nearest_neighbor's walk (which otherwise starts at an
  // arbitrary vertex, O(n) steps on long curves): per cell of a uniform grid
  // over the end points, the point site of a nearby end point.
  Box2 hint_box;
  double hint_cell = 1;
  int hint_w = 0, hint_h = 0;
  std::vector<SDG::Vertex_handle> hints;
  void build_hints();
  // Uniform grid of segment ids over the segments' bounding box, for exact
  // nearest distances without the SDG walk (whose exact predicates are slow
  // on points equidistant from several sites).
  Box2 seg_box;
  double seg_cell = 1;
  int seg_w = 0, seg_h = 0;
  std::vector<std::vector<int>> seg_grid;
  void build_segment_grid();
  double nearest_distance(Vec2 p) const;
  // Uniform grid of medial polyline segments (edge, segment index), for
  // first_medial_hit().
  Box2 med_box;
  double med_cell = 1;
  int med_w = 0, med_h = 0;
  std::vector<std::vector<std::pair<int, int>>> med_grid;
  void build_medial_grid();
  SDG::Vertex_handle hint(Vec2 p) const {
    if (hints.empty()) return SDG::Vertex_handle();
    const int x = static_cast<int>(std::clamp(std::floor((p.x - hint_box.x0) / hint_cell), 0.0, double(hint_w - 1)));
    const int y = static_cast<int>(std::clamp(std::floor((p.y - hint_box.y0) / hint_cell), 0.0, double(hint_h - 1)));
    return hints[static_cast<std::size_t>(y) * hint_w + x];
  }

  int site_of(SDG::Vertex_handle v) {
    auto it = site_of_vertex.find(&*v);
    if (it != site_of_vertex.end()) return it->second;
    const SDG::Site_2 st = v->site();
    VoronoiSite s;
    if (st.is_point()) {
      const Vec2 p = to_vec(st.point());
      const int pid = point_id.at({p.x, p.y});
      s.is_point = true;
      s.segment = point_segments[pid].front();
      s.a = s.b = p;
      for (int g : point_segments[pid]) {
        const int pc = seg_piece[g];
        if (std::find(s.pieces.begin(), s.pieces.end(), pc) == s.pieces.end()) s.pieces.push_back(pc);
      }
      s.corner = s.pieces.size() > 1;
    } else {
      const Vec2 a = to_vec(st.source()), b = to_vec(st.target());
      const int pa = point_id.at({a.x, a.y}), pb = point_id.at({b.x, b.y});
      auto f = segment_of.find({std::min(pa, pb), std::max(pa, pb)});
      s.segment = f->second;
      s.a = segments[s.segment].a;
      s.b = segments[s.segment].b;
      s.pieces = {seg_piece[s.segment]};
    }
    sites.push_back(std::move(s));
    site_of_vertex.emplace(&*v, int(sites.size()) - 1);
    return int(sites.size()) - 1;
  }

  // Nearest point of site k to x.
  Vec2 site_point(int k, Vec2 x) const {
    const VoronoiSite& s = sites[k];
    if (s.is_point) return s.a;
    return closest_point(segments[s.segment], x).point;
  }
  double object_angle(const VoronoiEdge& e, Vec2 x) const {
    return angle_between(site_point(e.site[0], x) - x, site_point(e.site[1], x) - x);
  }
  bool point_is_end_of(const VoronoiSite& p, const VoronoiSite& s) const {
    return p.is_point && !s.is_point && (p.a == s.a || p.a == s.b);
  }

  std::vector<Vec2> parabola(Vec2 focus, const VoronoiSite& seg, Vec2 P, Vec2 Q) const {
    const Vec2 u = normalized(seg.b - seg.a);
    Vec2 n{-u.y, u.x};
    double yf = dot(focus - seg.a, n);
    if (yf < 0) { n = -1.0 * n; yf = -yf; }
    if (!(yf > 1e-12 * (1 + norm(focus)))) return {P, Q};
    const double tf = dot(focus - seg.a, u), tp = dot(P - seg.a, u), tq = dot(Q - seg.a, u);
    const double dt = std::sqrt(8 * tol * yf);
    const int m = std::clamp(int(std::ceil(std::fabs(tq - tp) / dt)), 1, 10000);
    std::vector<Vec2> out{P};
    for (int k = 1; k < m; ++k) {
      const double t = tp + (tq - tp) * k / m;
      const double y = ((t - tf) * (t - tf) + yf * yf) / (2 * yf);
      out.push_back(seg.a + t * u + y * n);
    }
    out.push_back(Q);
    return out;
  }

  void add_edge(std::vector<Vec2> pl, int s0, int s1, int v0, int v1) {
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
      edges.push_back(std::move(e));
      edge_box.push_back(bb);
    }
  }

  // A long polyline for a ray / line, clipped later.
  std::vector<Vec2> long_line(Vec2 p, Vec2 d, bool both) const {
    const double L = 4 * (std::fabs(domain.x1 - domain.x0) + std::fabs(domain.y1 - domain.y0)) +
                     norm(p - Vec2{domain.x0, domain.y0});
    d = normalized(d);
    if (both) return {p - L * d, p + L * d};
    return {p, p + L * d};
  }
};

VoronoiDiagram::VoronoiDiagram(std::vector<Segment> segments, const VoronoiOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  validate_segments(segments);
  if (segments.empty()) throw ArgumentError("VoronoiDiagram: no segments");
  if (!(options.medial_min_angle >= 0) || !(options.sample_tolerance >= 0))
    throw ArgumentError("VoronoiDiagram: medial_min_angle and sample_tolerance must be >= 0");
  m.segments = std::move(segments);
  m.opt = options;
  Box2 bb;
  for (const Segment& s : m.segments) { bb.add(s.a); bb.add(s.b); }
  const double diag = std::max(norm(Vec2{bb.x1 - bb.x0, bb.y1 - bb.y0}), 1e-9 * (1 + std::fabs(bb.x0) + std::fabs(bb.y0)));
  m.domain = options.domain.empty() ? Box2{bb.x0 - diag, bb.y0 - diag, bb.x1 + diag, bb.y1 + diag} : options.domain;
  const double dsize = norm(Vec2{m.domain.x1 - m.domain.x0, m.domain.y1 - m.domain.y0});
  m.tol = options.sample_tolerance > 0 ? options.sample_tolerance : 1e-3 * dsize;
  m.eps = 1e-9 * dsize;

  // Pieces, points, segments.
  const std::size_t n = m.segments.size();
  m.seg_piece.resize(n);
  m.seg_points.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Segment& s = m.segments[i];
    auto [it, fresh] = m.piece_ids.emplace(std::make_pair(s.curve, s.piece), int(m.piece_ids.size()));
    m.seg_piece[i] = it->second;
    if (fresh) m.piece_segments.emplace_back();
    m.piece_segments[it->second].push_back(int(i));
    for (int e = 0; e < 2; ++e) {
      const Vec2 p = e ? s.b : s.a;
      auto [pt, pfresh] = m.point_id.emplace(std::make_pair(p.x, p.y), int(m.points.size()));
      if (pfresh) { m.points.push_back(p); m.point_segments.emplace_back(); }
      m.seg_points[i][e] = pt->second;
      if (m.point_segments[pt->second].empty() || m.point_segments[pt->second].back() != int(i))
        m.point_segments[pt->second].push_back(int(i));
    }
  }
  // The sites must not intersect except at shared end points (CGAL's
  // "without intersections" traits): sweep over x to find offending pairs.
  {
    std::vector<int> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = int(i);
    auto xmin = [&](int i) { return std::min(m.segments[i].a.x, m.segments[i].b.x); };
    std::sort(order.begin(), order.end(), [&](int i, int j) { return xmin(i) < xmin(j); });
    for (std::size_t oi = 0; oi < n; ++oi) {
      const Segment& s = m.segments[order[oi]];
      const double x1 = std::max(s.a.x, s.b.x), y0 = std::min(s.a.y, s.b.y), y1 = std::max(s.a.y, s.b.y);
      for (std::size_t oj = oi + 1; oj < n && xmin(order[oj]) <= x1; ++oj) {
        const Segment& t = m.segments[order[oj]];
        if (std::max(t.a.y, t.b.y) < y0 || std::min(t.a.y, t.b.y) > y1) continue;
        const bool sp = s.a == s.b, tp = t.a == t.b;
        bool bad;
        if (sp && tp) bad = false;  // coincident points are merged
        else if (sp) bad = !(s.a == t.a || s.a == t.b) && orientation(t.a, t.b, s.a) == 0 && in_segment_box(t.a, t.b, s.a);
        else if (tp) bad = !(t.a == s.a || t.a == s.b) && orientation(s.a, s.b, t.a) == 0 && in_segment_box(s.a, s.b, t.a);
        else bad = (s.a == t.a && s.b == t.b) || (s.a == t.b && s.b == t.a) ? false : bad_intersection(s.a, s.b, t.a, t.b);
        if (bad) {
          const int i = std::min(order[oi], order[oj]), j = std::max(order[oi], order[oj]);
          throw InputError("VoronoiDiagram: segments " + std::to_string(i) + " (curve " +
                           std::to_string(m.segments[i].curve) + ") and " + std::to_string(j) + " (curve " +
                           std::to_string(m.segments[j].curve) +
                           ") intersect away from a shared end point; split the curves at their crossings");
        }
      }
    }
  }

  // Build the SDG: distinct points (spatially sorted by CGAL), then segments by index.
  std::vector<K::Point_2> pts;
  pts.reserve(m.points.size());
  for (Vec2 p : m.points) pts.emplace_back(p.x, p.y);
  std::vector<std::pair<std::size_t, std::size_t>> idx;
  for (std::size_t i = 0; i < n; ++i) {
    const int a = m.seg_points[i][0], b = m.seg_points[i][1];
    if (a == b) continue;
    if (m.segment_of.emplace(std::make_pair(std::min(a, b), std::max(a, b)), int(i)).second)
      idx.emplace_back(std::size_t(a), std::size_t(b));
  }
  m.sdg.insert_segments(pts, idx.begin(), idx.end());
  m.build_hints();
  m.build_segment_grid();

  // Vertices: one per finite face.
  std::unordered_map<const void*, int> face_id;
  for (auto f = m.sdg.finite_faces_begin(); f != m.sdg.finite_faces_end(); ++f) {
    if (m.sdg.dimension() < 2) break;
    VoronoiVertex v;
    v.p = to_vec(m.sdg.primal(f));
    const int s = m.site_of(f->vertex(0));
    v.radius = norm(m.site_point(s, v.p) - v.p);
    face_id.emplace(&*f, int(m.vertices.size()));
    m.vertices.push_back(v);
  }
  // Edges.
  for (auto e = m.sdg.finite_edges_begin(); e != m.sdg.finite_edges_end(); ++e) {
    const SDG::Face_handle f = e->first;
    const int i = e->second;
    const int s0 = m.site_of(f->vertex(SDG::ccw(i))), s1 = m.site_of(f->vertex(SDG::cw(i)));
    const SDG::Face_handle g = f->neighbor(i);
    const bool fin_f = m.sdg.dimension() == 2 && !m.sdg.is_infinite(f);
    const bool fin_g = m.sdg.dimension() == 2 && !m.sdg.is_infinite(g);
    if (fin_f && fin_g) {
      const int v0 = face_id.at(&*f), v1 = face_id.at(&*g);
      const Vec2 P = m.vertices[v0].p, Q = m.vertices[v1].p;
      const VoronoiSite &a = m.sites[s0], &b = m.sites[s1];
      std::vector<Vec2> pl;
      if (a.is_point && !b.is_point && !m.point_is_end_of(a, b)) pl = m.parabola(a.a, b, P, Q);
      else if (b.is_point && !a.is_point && !m.point_is_end_of(b, a)) pl = m.parabola(b.a, a, P, Q);
      else pl = {P, Q};
      m.add_edge(std::move(pl), s0, s1, v0, v1);
    } else {
      CGAL::Object o = m.sdg.primal(*e);
      K::Ray_2 ray;
      K::Line_2 line;
      K::Segment_2 seg;
      if (CGAL::assign(ray, o)) {
        const Vec2 src = to_vec(ray.source());
        const int v = fin_f ? face_id.at(&*f) : (fin_g ? face_id.at(&*g) : -1);
        const Vec2 d{CGAL::to_double(ray.direction().dx()), CGAL::to_double(ray.direction().dy())};
        m.add_edge(m.long_line(src, d, false), s0, s1, v, -1);
      } else if (CGAL::assign(line, o)) {
        const Vec2 p = to_vec(line.point(0));
        const Vec2 d{CGAL::to_double(line.direction().dx()), CGAL::to_double(line.direction().dy())};
        m.add_edge(m.long_line(p, d, true), s0, s1, -1, -1);
      } else if (CGAL::assign(seg, o)) {
        m.add_edge({to_vec(seg.source()), to_vec(seg.target())}, s0, s1, -1, -1);
      }
    }
  }
  for (std::size_t k = 0; k < m.edges.size(); ++k)
    for (int end = 0; end < 2; ++end)
      if (m.edges[k].vertex[end] >= 0) m.vertices[m.edges[k].vertex[end]].edges.push_back(int(k));
  m.build_medial_grid();
  // Piece-cell boundaries.
  m.boundary.assign(m.piece_ids.size(), {});
  for (std::size_t k = 0; k < m.edges.size(); ++k) {
    const auto &pa = m.sites[m.edges[k].site[0]].pieces, &pb = m.sites[m.edges[k].site[1]].pieces;
    for (int p : pa)
      if (std::find(pb.begin(), pb.end(), p) == pb.end()) m.boundary[p].push_back(int(k));
    for (int p : pb)
      if (std::find(pa.begin(), pa.end(), p) == pa.end()) m.boundary[p].push_back(int(k));
  }
}

void VoronoiDiagram::Impl::build_hints() {
  std::vector<std::pair<Vec2, SDG::Vertex_handle>> vs;
  for (auto v = sdg.finite_vertices_begin(); v != sdg.finite_vertices_end(); ++v)
    if (v->site().is_point()) {
      const Vec2 p = to_vec(v->site().point());
      vs.push_back({p, v});
      hint_box.add(p);
    }
  if (vs.empty()) return;
  const double w = hint_box.x1 - hint_box.x0, h = hint_box.y1 - hint_box.y0;
  // about one end point per cell, at most 1024 x 1024 cells
  if (!size_grid(w, h, vs.size(), hint_cell, hint_w, hint_h)) {
    hint_w = hint_h = 0;
    return;
  }
  hints.assign(static_cast<std::size_t>(hint_w) * hint_h, SDG::Vertex_handle());
  std::vector<std::size_t> queue;
  for (const auto& [p, v] : vs) {
    const int x = std::clamp(static_cast<int>(std::floor((p.x - hint_box.x0) / hint_cell)), 0, hint_w - 1);
    const int y = std::clamp(static_cast<int>(std::floor((p.y - hint_box.y0) / hint_cell)), 0, hint_h - 1);
    const std::size_t c = static_cast<std::size_t>(y) * hint_w + x;
    if (hints[c] == SDG::Vertex_handle()) hints[c] = v, queue.push_back(c);
  }
  // empty cells inherit a neighbour's hint (breadth first: a near one)
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const int x = static_cast<int>(queue[k] % hint_w), y = static_cast<int>(queue[k] / hint_w);
    const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
    for (const auto& n : nb) {
      if (n[0] < 0 || n[1] < 0 || n[0] >= hint_w || n[1] >= hint_h) continue;
      const std::size_t c = static_cast<std::size_t>(n[1]) * hint_w + n[0];
      if (hints[c] == SDG::Vertex_handle()) hints[c] = hints[queue[k]], queue.push_back(c);
    }
  }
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

double VoronoiDiagram::Impl::nearest_distance(Vec2 p) const {
  const int x0 = static_cast<int>(std::clamp(std::floor((p.x - seg_box.x0) / seg_cell), 0.0, double(seg_w - 1)));
  const int y0 = static_cast<int>(std::clamp(std::floor((p.y - seg_box.y0) / seg_cell), 0.0, double(seg_h - 1)));
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0;; ++r) {
    const int xa = x0 - r, xb = x0 + r, ya = y0 - r, yb = y0 + r;
    for (int y = std::max(ya, 0); y <= std::min(yb, seg_h - 1); ++y)
      for (int x = std::max(xa, 0); x <= std::min(xb, seg_w - 1); ++x) {
        if (y != ya && y != yb && x != xa && x != xb) continue;  // ring r only
        for (int i : seg_grid[static_cast<std::size_t>(y) * seg_w + x])
          best = std::min(best, segment_distance(segments[i], p));
      }
    // every segment within `reach` of p lies in the cells of rings <= r
    double reach = std::numeric_limits<double>::infinity();
    if (xa > 0) reach = std::min(reach, p.x - (seg_box.x0 + xa * seg_cell));
    if (xb < seg_w - 1) reach = std::min(reach, seg_box.x0 + (xb + 1) * seg_cell - p.x);
    if (ya > 0) reach = std::min(reach, p.y - (seg_box.y0 + ya * seg_cell));
    if (yb < seg_h - 1) reach = std::min(reach, seg_box.y0 + (yb + 1) * seg_cell - p.y);
    if (best <= reach) return best;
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

VoronoiDiagram::~VoronoiDiagram() = default;
VoronoiDiagram::VoronoiDiagram(VoronoiDiagram&&) noexcept = default;
VoronoiDiagram& VoronoiDiagram::operator=(VoronoiDiagram&&) noexcept = default;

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

int VoronoiDiagram::nearest_segment(Vec2 p) const {
  Impl& m = *impl_;
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw ArgumentError("VoronoiDiagram::nearest_segment: non-finite point");
  const SDG::Vertex_handle v = m.sdg.nearest_neighbor(K::Point_2(p.x, p.y), m.hint(p));
  const SDG::Site_2 st = v->site();
  if (st.is_segment()) {
    const Vec2 a = to_vec(st.source()), b = to_vec(st.target());
    const int pa = m.point_id.at({a.x, a.y}), pb = m.point_id.at({b.x, b.y});
    return m.segment_of.at({std::min(pa, pb), std::max(pa, pb)});
  }
  const Vec2 q = to_vec(st.point());
  int best = -1;
  double bd = 0;
  for (int s : m.point_segments[m.point_id.at({q.x, q.y})]) {
    const double d = segment_distance(m.segments[s], p);
    if (best < 0 || d < bd) { best = s; bd = d; }
  }
  return best;
}

int VoronoiDiagram::piece_at(Vec2 p) const { return impl_->seg_piece[nearest_segment(p)]; }

double VoronoiDiagram::distance(Vec2 p) const {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw ArgumentError("VoronoiDiagram::distance: non-finite point");
  if (impl_->seg_grid.empty()) return segment_distance(impl_->segments[nearest_segment(p)], p);
  return impl_->nearest_distance(p);  // the same minimum, without the SDG walk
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

const std::vector<int>& VoronoiDiagram::piece_boundary(int piece) const {
  if (piece < 0 || piece >= piece_count())
    throw ArgumentError("VoronoiDiagram::piece_boundary: piece " + std::to_string(piece) + " out of range");
  return impl_->boundary[piece];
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

RayHit VoronoiDiagram::ray_exit(int piece, Vec2 origin, Vec2 dir, double max_t) const {
  const Impl& m = *impl_;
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
  for (int k : m.boundary[piece]) {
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
  for (int s : m.piece_segments[piece]) {
    const Segment& sg = m.segments[s];
    Box2 sb;
    sb.add(sg.a);
    sb.add(sg.b);
    if (!overlaps(sb)) continue;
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
