// The construction of a VoronoiDiagram (voronoi.h, detail/voronoi_impl.h):
// the only translation unit that includes CGAL's segment Delaunay graph (slow
// to compile). It also answers nearest_segment, the one query that walks the
// graph; the others are in voronoi_queries.cpp, and the CGAL-free geometry of
// the edges (parabolas, bisector lines, clipping) is in voronoi_edges.cpp.
#include "distance/voronoi.h"

// The insertion's bookkeeping inside the faces (CGAL's own options): the
// conflict region's edge list in place (LTag = Tag_true below) and the face
// marks and in-circle signs in the faces' data (CGAL_SDG_NO_FACE_MAP) instead
// of std::maps keyed by face handle, which allocated a tree node per face
// visited. The same insertion steps in the same order: the same graph.
#define CGAL_SDG_NO_FACE_MAP 1
#include <CGAL/Gmpfr.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Segment_Delaunay_graph_2.h>
#include <CGAL/Segment_Delaunay_graph_filtered_traits_2.h>
#include <CGAL/Segment_Delaunay_graph_traits_2.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <unordered_map>

#include "core/errors.h"
#include "core/geometry.h"
#include "core/parallel.h"
#include "distance/detail/voronoi_impl.h"

namespace surf2d::distance {

namespace {

using K = CGAL::Simple_cartesian<double>;
using FilteredGt = CGAL::Segment_Delaunay_graph_filtered_traits_without_intersections_2<K, CGAL::Field_with_sqrt_tag>;

// CGAL's filtered traits compute a Voronoi vertex with interval arithmetic
// and, where that is inconclusive, again with its exact kernel, whose number
// type (Gmpq) has no square root: the construction then rounds the square
// root to a double, and for two nearly parallel segments (one ending at the
// third site; an angle of 1e-15 rad, as a straight curve sampled in floating
// point makes) the rounded denominator is exactly zero and GMP raises
// SIGFPE. The interval result can also be unbounded without being reported
// (a NaN vertex). These traits keep CGAL's exact, filtered predicates and
// replace the one construction: the interval result where it is finite and
// tight (then bit for bit what CGAL computes), otherwise the construction
// with square roots in 1024-bit MPFR (CGAL::Gmpfr), far beyond the
// cancellation two double-coordinate segments can cause. (CORE::Expr, CGAL's
// exact square roots, writes warnings to a file "Core_Diagnostics" in the
// working directory and exits the program on its errors: not usable here.)
std::atomic<bool> g_exact_only{false};  // detail::set_vertex_construction

struct Gt : FilteredGt {
  using IK = CGAL::Simple_cartesian<CGAL::Interval_nt<false>>;
  using MpK = CGAL::Simple_cartesian<CGAL::Gmpfr>;
  using IntervalTraits = CGAL::Segment_Delaunay_graph_traits_without_intersections_2<IK, CGAL::Field_with_sqrt_tag>;
  using MpTraits = CGAL::Segment_Delaunay_graph_traits_without_intersections_2<MpK, CGAL::Field_with_sqrt_tag>;
  template <class From, class To, class Numbers>
  using SiteConverter = CGAL::SegmentDelaunayGraph_2::Cartesian_converter<
      CGAL::SegmentDelaunayGraph_2::Kernel_wrapper_2<From, CGAL::Tag_false>,
      CGAL::SegmentDelaunayGraph_2::Kernel_wrapper_2<To, CGAL::Tag_false>, CGAL::Cartesian_converter<From, To, Numbers>>;
  using ToInterval = SiteConverter<K, IK, CGAL::To_interval<double>>;
  using FromInterval = SiteConverter<IK, K, CGAL::To_double<CGAL::Interval_nt<false>>>;
  struct DoubleToMp {
    CGAL::Gmpfr operator()(double d) const { return CGAL::Gmpfr(d, kBits); }
  };
  using ToMp = SiteConverter<K, MpK, DoubleToMp>;
  static constexpr int kBits = 1024;

  struct Construct_svd_vertex_2 {
    using result_type = Point_2;
    Point_2 operator()(const Site_2& p, const Site_2& q, const Site_2& r) const {
      if (!g_exact_only.load(std::memory_order_relaxed)) {
        CGAL::Protect_FPU_rounding<true> rounding;
        try {
          const ToInterval to;
          const IntervalTraits::Point_2 v = IntervalTraits::Construct_svd_vertex_2()(to(p), to(q), to(r));
          // Relative to the vertex and to the sites' own size: the same
          // decision at every power-of-two scale (Solution 1 is exactly scale
          // covariant: OffsetScale tests), and a vertex at or near 0 (whose
          // relative width is large) is judged against the sites' size.
          const auto site_size = [](const Site_2& s) {
            const auto of = [](const Point_2& a) { return std::max(std::fabs(a.x()), std::fabs(a.y())); };
            return s.is_point() ? of(s.point()) : std::max(of(s.source()), of(s.target()));
          };
          const double scale = std::max({site_size(p), site_size(q), site_size(r)});
          const auto tight = [scale](const CGAL::Interval_nt<false>& x) {
            return std::isfinite(x.inf()) && std::isfinite(x.sup()) &&
                   x.sup() - x.inf() <= 1e-9 * std::max({std::fabs(x.inf()), std::fabs(x.sup()), scale});
          };
          if (tight(v.x()) && tight(v.y())) return FromInterval()(v);
        } catch (CGAL::Uncertain_conversion_exception&) {
        }
      }
      // Every intermediate result at kBits or more (CGAL's Gmpfr keeps the
      // larger of an operand's and the default precision).
      struct Precision {  // (MPFR's default precision is per thread)
        CGAL::Gmpfr::Precision_type saved = CGAL::Gmpfr::set_default_precision(kBits);
        ~Precision() { CGAL::Gmpfr::set_default_precision(saved); }
      };
      Point_2 out;
      {
        const Precision precision;
        const ToMp to;
        const MpTraits::Point_2 v = MpTraits::Construct_svd_vertex_2()(to(p), to(q), to(r));
        out = Point_2(CGAL::to_double(v.x()), CGAL::to_double(v.y()));
      }
      if (!std::isfinite(out.x()) || !std::isfinite(out.y())) {
        const Point_2 at = p.is_point() ? p.point() : p.source();
        throw InputError("VoronoiDiagram: the Voronoi vertex of the sites near (" + std::to_string(at.x()) + ", " +
                         std::to_string(at.y()) + ") is not finite");
      }
      return out;
    }
  };
  Construct_svd_vertex_2 construct_svd_vertex_2_object() const { return {}; }
};
using SDG = CGAL::Segment_Delaunay_graph_2<
    Gt, CGAL::Segment_Delaunay_graph_storage_traits_2<Gt>,
    CGAL::Triangulation_data_structure_2<CGAL::Segment_Delaunay_graph_vertex_base_2<CGAL::Segment_Delaunay_graph_storage_traits_2<Gt>>,
                                         CGAL::Segment_Delaunay_graph_face_base_2<Gt>>,
    CGAL::Tag_true>;

}  // namespace

void detail::set_vertex_construction(VertexConstruction c) {
  g_exact_only.store(c == VertexConstruction::exact_only, std::memory_order_relaxed);
}

namespace {

Vec2 to_vec(const K::Point_2& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

// Exact (filtered) orientation sign: a double cross product can call a point
// that lies exactly on a segment off it, and CGAL's traits "without
// intersections" need exact answers to these.
int exact_orientation(Vec2 a, Vec2 b, Vec2 c) {
  using E = CGAL::Exact_predicates_inexact_constructions_kernel;
  return static_cast<int>(CGAL::orientation(E::Point_2(a.x, a.y), E::Point_2(b.x, b.y), E::Point_2(c.x, c.y)));
}
// True if closed segments ab and cd share a point other than a common end point
// (an end point of one on the other, a crossing, or a collinear overlap).
bool bad_intersection(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const SegmentContact k = segment_contact_with(exact_orientation, a, b, c, d);
  const bool share = a == c || a == d || b == c || b == d;
  return k == SegmentContact::Proper || k == SegmentContact::Overlap || (k == SegmentContact::Touch && !share);
}


}  // namespace

using detail::exact_bisector_line;
using detail::pull_in;
using detail::size_grid;

struct VoronoiDiagram::Impl::Cgal {
  SDG sdg;
  std::unordered_map<const void*, int> site_of_vertex;
  // Start vertices for nearest_neighbor's walk (which otherwise starts at an
  // arbitrary vertex, O(n) steps on long curves): per cell of a uniform grid
  // over the end points, the point site of a nearby end point.
  Box2 hint_box;
  double hint_cell = 1;
  int hint_w = 0, hint_h = 0;
  std::vector<SDG::Vertex_handle> hints;
  std::vector<SDG::Vertex_handle> site_vertex;  // by site id
  void build_hints();
  SDG::Vertex_handle hint(Vec2 p) const {
    if (hints.empty()) return SDG::Vertex_handle();
    const int x = static_cast<int>(std::clamp(std::floor((p.x - hint_box.x0) / hint_cell), 0.0, double(hint_w - 1)));
    const int y = static_cast<int>(std::clamp(std::floor((p.y - hint_box.y0) / hint_cell), 0.0, double(hint_h - 1)));
    return hints[static_cast<std::size_t>(y) * hint_w + x];
  }

  // The site of SDG vertex v (made on first use: sites are numbered in the
  // order the construction meets them).
  int site_of(Impl& m, SDG::Vertex_handle v) {
    auto it = site_of_vertex.find(&*v);
    if (it != site_of_vertex.end()) return it->second;
    const SDG::Site_2 st = v->site();
    VoronoiSite s;
    if (st.is_point()) {
      const Vec2 p = to_vec(st.point());
      const int pid = m.point_id.at({p.x, p.y});
      s.is_point = true;
      s.segment = m.point_segments[pid].front();
      s.a = s.b = p;
      for (int g : m.point_segments[pid]) {
        const int pc = m.seg_piece[g];
        if (std::find(s.pieces.begin(), s.pieces.end(), pc) == s.pieces.end()) s.pieces.push_back(pc);
      }
      s.corner = s.pieces.size() > 1;
    } else {
      const Vec2 a = to_vec(st.source()), b = to_vec(st.target());
      const int pa = m.point_id.at({a.x, a.y}), pb = m.point_id.at({b.x, b.y});
      auto f = m.segment_of.find({std::min(pa, pb), std::max(pa, pb)});
      s.segment = f->second;
      s.a = m.segments[s.segment].a;
      s.b = m.segments[s.segment].b;
      s.pieces = {m.seg_piece[s.segment]};
    }
    m.sites.push_back(std::move(s));
    site_of_vertex.emplace(&*v, int(m.sites.size()) - 1);
    return int(m.sites.size()) - 1;
  }
};

VoronoiDiagram::Impl::Impl() : cgal(std::make_unique<Cgal>()) {}
VoronoiDiagram::Impl::~Impl() = default;


VoronoiDiagram::VoronoiDiagram(std::vector<Segment> segments, const VoronoiOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  Impl::Cgal& c = *m.cgal;
  validate_segments(segments);
  if (segments.empty()) throw ArgumentError("VoronoiDiagram: no segments");
  if (!(options.medial_min_angle >= 0) || !(options.sample_tolerance >= 0))
    throw ArgumentError("VoronoiDiagram: medial_min_angle and sample_tolerance must be >= 0");
  check_threads(options.threads, "VoronoiOptions::threads");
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
        else if (sp) bad = !(s.a == t.a || s.a == t.b) && exact_orientation(t.a, t.b, s.a) == 0 && in_segment_box(t.a, t.b, s.a);
        else if (tp) bad = !(t.a == s.a || t.a == s.b) && exact_orientation(s.a, s.b, t.a) == 0 && in_segment_box(s.a, s.b, t.a);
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
  c.sdg.insert_segments(pts, idx.begin(), idx.end());
  m.build_segment_grid();

  // A point this far from the domain's centre has a double spacing above
  // 1e-11 of the domain: edges from there are put back on their bisector.
  const Vec2 centre{0.5 * (m.domain.x0 + m.domain.x1), 0.5 * (m.domain.y0 + m.domain.y1)};
  auto far = [&](Vec2 p) { return !(norm(p - centre) <= 1e5 * dsize); };
  auto reach = [&](Vec2 anchor) { return 2 * dsize + norm(anchor - centre); };  // beyond the domain

  // Everything below is numbered and oriented by the input alone, never by
  // CGAL's containers: their iteration order follows the addresses of the
  // faces and vertices (free lists of memory blocks), and so does which of
  // the two representations (f, i) / (g, mirror) of an edge the edge
  // iterator yields, and which vertex of a face is vertex(0). Those differ
  // between processes (the environment's size moves the heap), and Solution
  // 1 gave other meshes for the same drawing depending on the working
  // directory (OffsetScale.Solution1Exact). The graph itself is not affected.
  //
  // Sites: points by point id, then segments by segment index (both in order
  // of first appearance in the input).
  {
    std::vector<std::pair<std::pair<int, int>, SDG::Vertex_handle>> order;
    for (auto v = c.sdg.finite_vertices_begin(); v != c.sdg.finite_vertices_end(); ++v) {
      const SDG::Site_2 st = v->site();
      if (st.is_point()) {
        const Vec2 p = to_vec(st.point());
        order.push_back({{0, m.point_id.at({p.x, p.y})}, v});
      } else {
        const Vec2 a = to_vec(st.source()), b = to_vec(st.target());
        const int pa = m.point_id.at({a.x, a.y}), pb = m.point_id.at({b.x, b.y});
        order.push_back({{1, m.segment_of.at({std::min(pa, pb), std::max(pa, pb)})}, v});
      }
    }
    std::sort(order.begin(), order.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& o : order) c.site_vertex.push_back(o.second), c.site_of(m, o.second);
  }
  c.build_hints();  // (in site order: the walk's start, and so its answer on ties, is canonical too)
  // Vertices: one per finite face, by position, then by the face's sites in
  // counter-clockwise order from the lowest id (two faces of co-circular
  // sites share a position). The position is constructed from the sites in
  // that order too (the construction's last bits depend on the order).
  std::unordered_map<const void*, int> face_id;
  {
    struct Face {
      Vec2 p;
      std::array<int, 3> sites;
      SDG::Face_handle f;
    };
    std::vector<Face> faces;
    if (c.sdg.dimension() == 2)
      for (auto f = c.sdg.finite_faces_begin(); f != c.sdg.finite_faces_end(); ++f) {
        std::array<int, 3> st{c.site_of(m, f->vertex(0)), c.site_of(m, f->vertex(1)), c.site_of(m, f->vertex(2))};
        std::array<int, 3> lowest = st;
        for (int r = 1; r < 3; ++r) lowest = std::min(lowest, std::array<int, 3>{st[r], st[(r + 1) % 3], st[(r + 2) % 3]});
        faces.push_back({Vec2{}, lowest, f});
      }
    // The positions (each from its own three sites only) in parallel; the
    // first failure by face order is the one reported, as in a serial loop.
    {
      std::vector<SDG::Site_2> site_obj;
      site_obj.reserve(c.site_vertex.size());
      for (const SDG::Vertex_handle& v : c.site_vertex) site_obj.push_back(v->site());
      const auto construct = c.sdg.geom_traits().construct_svd_vertex_2_object();
      std::vector<std::string> failed(faces.size());
      for_range(options.threads, faces.size(), std::size_t{64}, [&](std::size_t k0, std::size_t k1) {
        for (std::size_t k = k0; k < k1; ++k) {
          const std::array<int, 3>& t = faces[k].sites;
          try {
            faces[k].p = to_vec(construct(site_obj[t[0]], site_obj[t[1]], site_obj[t[2]]));
          } catch (const InputError& e) {
            failed[k] = e.what();
          }
        }
      });
      for (const std::string& w : failed)
        if (!w.empty()) throw InputError(w);
    }
    std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
      if (a.p.x != b.p.x) return a.p.x < b.p.x;
      if (a.p.y != b.p.y) return a.p.y < b.p.y;
      return a.sites < b.sites;
    });
    for (const Face& fc : faces) {
      VoronoiVertex v;
      v.p = fc.p;
      v.radius = norm(m.site_point(fc.sites[0], v.p) - v.p);
      face_id.emplace(&*fc.f, int(m.vertices.size()));
      m.vertices.push_back(v);
    }
  }
  // Edges: each oriented from the side of its lower site id (s0 < s1: the
  // polyline runs with the first site on its left), then sorted by key.
  // CGAL's graph is walked on this thread; the polylines of the finite
  // edges (sampled parabolas), the clipping and the medial test (each from
  // its own edge only) in parallel, appended in the walk's order.
  struct EdgeJob {
    int s0, s1, v0, v1;
    bool finite;             ///< between two finite faces: the polyline is made in parallel
    std::vector<Vec2> pl;    ///< otherwise: the polyline (from CGAL's primal)
  };
  std::vector<EdgeJob> jobs;
  for (auto e = c.sdg.finite_edges_begin(); e != c.sdg.finite_edges_end(); ++e) {
    SDG::Face_handle f = e->first;
    int i = e->second;
    if (c.sdg.dimension() == 2) {
      const SDG::Face_handle g = f->neighbor(i);
      const int j = c.sdg.tds().mirror_index(f, i);
      // Lower first site; for an edge between two sides of one site (not
      // made by these inputs, but cheap to order), the lower opposite site.
      const auto key = [&](SDG::Face_handle h, int k) {
        const auto id = [&](SDG::Vertex_handle v) { return c.sdg.is_infinite(v) ? -1 : c.site_of(m, v); };
        return std::array<int, 3>{id(h->vertex(SDG::ccw(k))), id(h->vertex(SDG::cw(k))), id(h->vertex(k))};
      };
      if (key(g, j) < key(f, i)) f = g, i = j;
    }
    const int s0 = c.site_of(m, f->vertex(SDG::ccw(i))), s1 = c.site_of(m, f->vertex(SDG::cw(i)));
    const SDG::Face_handle g = f->neighbor(i);
    const bool fin_f = c.sdg.dimension() == 2 && !c.sdg.is_infinite(f);
    const bool fin_g = c.sdg.dimension() == 2 && !c.sdg.is_infinite(g);
    if (fin_f && fin_g) {
      jobs.push_back({s0, s1, face_id.at(&*f), face_id.at(&*g), true, {}});
    } else {
      CGAL::Object o = c.sdg.primal(SDG::Edge(f, i));
      K::Ray_2 ray;
      K::Line_2 line;
      K::Segment_2 seg;
      if (CGAL::assign(ray, o)) {
        const int v = fin_f ? face_id.at(&*f) : (fin_g ? face_id.at(&*g) : -1);
        // From the vertex as numbered above (CGAL constructs the ray's
        // source from the sites in the edge's order: other last bits).
        Vec2 src = v >= 0 ? m.vertices[v].p : to_vec(ray.source());
        Vec2 d{CGAL::to_double(ray.direction().dx()), CGAL::to_double(ray.direction().dy())};
        Vec2 anchor, dir;
        if (far(src) && exact_bisector_line(m.sites[s0], m.sites[s1], anchor, dir)) {
          src = pull_in(src, anchor, dir, reach(anchor));
          d = dot(dir, d) >= 0 ? dir : -1.0 * dir;
        }
        if (fin_f || !fin_g) {
          jobs.push_back({s0, s1, v, -1, false, m.long_line(src, d, false)});
        } else {  // the finite end is at the back: the ray reversed
          std::vector<Vec2> pl = m.long_line(src, d, false);
          std::reverse(pl.begin(), pl.end());
          jobs.push_back({s0, s1, -1, v, false, std::move(pl)});
        }
      } else if (CGAL::assign(line, o)) {
        const Vec2 p = to_vec(line.point(0));
        const Vec2 d{CGAL::to_double(line.direction().dx()), CGAL::to_double(line.direction().dy())};
        jobs.push_back({s0, s1, -1, -1, false, m.long_line(p, d, true)});
      } else if (CGAL::assign(seg, o)) {
        jobs.push_back({s0, s1, -1, -1, false, {to_vec(seg.source()), to_vec(seg.target())}});
      }
    }
  }
  // In fixed blocks of jobs (the same for any thread count), each block's
  // edges in job order, the blocks joined in order.
  constexpr std::size_t kBlock = 128;
  struct Block {
    std::vector<VoronoiEdge> edges;
    std::vector<Box2> boxes;
  };
  std::vector<Block> blocks((jobs.size() + kBlock - 1) / kBlock);
  for_each_index(options.threads, blocks.size(), std::size_t{1}, [&](std::size_t bi) {
    Block& out = blocks[bi];
    out.edges.reserve(kBlock);
    out.boxes.reserve(kBlock);
    for (std::size_t k = bi * kBlock; k < std::min(jobs.size(), (bi + 1) * kBlock); ++k) {
      EdgeJob& job = jobs[k];
      if (job.finite) {
        const Vec2 P = m.vertices[job.v0].p, Q = m.vertices[job.v1].p;
        const VoronoiSite &a = m.sites[job.s0], &b = m.sites[job.s1];
        Vec2 anchor, dir;
        if (a.is_point && !b.is_point && !m.point_is_end_of(a, b)) job.pl = m.parabola(a.a, b, P, Q);
        else if (b.is_point && !a.is_point && !m.point_is_end_of(b, a)) job.pl = m.parabola(b.a, a, P, Q);
        else if ((far(P) || far(Q)) && exact_bisector_line(a, b, anchor, dir))
          job.pl = {far(P) ? pull_in(P, anchor, dir, reach(anchor)) : P, far(Q) ? pull_in(Q, anchor, dir, reach(anchor)) : Q};
        else job.pl = {P, Q};
      }
      m.clip_edge(job.pl, job.s0, job.s1, job.v0, job.v1, &out.edges, &out.boxes);
    }
  });
  {
    std::size_t total = 0;
    for (const Block& b : blocks) total += b.edges.size();
    m.edges.reserve(total);
    m.edge_box.reserve(total);
    for (Block& b : blocks) {
      for (VoronoiEdge& e : b.edges) m.edges.push_back(std::move(e));
      m.edge_box.insert(m.edge_box.end(), b.boxes.begin(), b.boxes.end());
    }
  }
  {  // sort the edges (edge_box[k] is edges[k]'s box): by sites, vertices, then first point
    std::vector<std::size_t> order(m.edges.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&m](std::size_t i, std::size_t j) {
      const VoronoiEdge &a = m.edges[i], &b = m.edges[j];
      const auto key = [](const VoronoiEdge& e) {
        const Vec2 p = e.polyline.front(), q = e.polyline.back();
        return std::make_tuple(e.site[0], e.site[1], e.vertex[0], e.vertex[1], p.x, p.y, q.x, q.y, e.polyline.size());
      };
      return key(a) < key(b);
    });
    std::vector<VoronoiEdge> edges;
    std::vector<Box2> boxes;
    edges.reserve(order.size());
    boxes.reserve(order.size());
    for (std::size_t k : order) {
      edges.push_back(std::move(m.edges[k]));
      boxes.push_back(m.edge_box[k]);
    }
    m.edges = std::move(edges);
    m.edge_box = std::move(boxes);
  }
  {  // (each list allocated once, at its size)
    std::vector<int> count(m.vertices.size(), 0);
    for (const VoronoiEdge& e : m.edges)
      for (int end = 0; end < 2; ++end)
        if (e.vertex[end] >= 0) ++count[e.vertex[end]];
    for (std::size_t v = 0; v < m.vertices.size(); ++v) m.vertices[v].edges.reserve(count[v]);
  }
  for (std::size_t k = 0; k < m.edges.size(); ++k)
    for (int end = 0; end < 2; ++end)
      if (m.edges[k].vertex[end] >= 0) m.vertices[m.edges[k].vertex[end]].edges.push_back(int(k));
  m.build_medial_grid();
  // Piece-cell boundaries.
  m.boundary.assign(m.piece_ids.size(), {});
  {  // (each list allocated once, at its size)
    std::vector<int> count(m.boundary.size(), 0);
    for (const VoronoiEdge& e : m.edges) {
      const auto &pa = m.sites[e.site[0]].pieces, &pb = m.sites[e.site[1]].pieces;
      for (int p : pa)
        if (std::find(pb.begin(), pb.end(), p) == pb.end()) ++count[p];
      for (int p : pb)
        if (std::find(pa.begin(), pa.end(), p) == pa.end()) ++count[p];
    }
    for (std::size_t p = 0; p < count.size(); ++p) m.boundary[p].reserve(count[p]);
  }
  for (std::size_t k = 0; k < m.edges.size(); ++k) {
    const auto &pa = m.sites[m.edges[k].site[0]].pieces, &pb = m.sites[m.edges[k].site[1]].pieces;
    for (int p : pa)
      if (std::find(pb.begin(), pb.end(), p) == pb.end()) m.boundary[p].push_back(int(k));
    for (int p : pb)
      if (std::find(pa.begin(), pa.end(), p) == pa.end()) m.boundary[p].push_back(int(k));
  }
}

void VoronoiDiagram::Impl::Cgal::build_hints() {
  std::vector<std::pair<Vec2, SDG::Vertex_handle>> vs;
  for (const SDG::Vertex_handle& v : site_vertex)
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

VoronoiDiagram::~VoronoiDiagram() = default;
VoronoiDiagram::VoronoiDiagram(VoronoiDiagram&&) noexcept = default;
VoronoiDiagram& VoronoiDiagram::operator=(VoronoiDiagram&&) noexcept = default;

int VoronoiDiagram::nearest_segment(Vec2 p) const {
  Impl& m = *impl_;
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw ArgumentError("VoronoiDiagram::nearest_segment: non-finite point");
  const SDG::Vertex_handle v = m.cgal->sdg.nearest_neighbor(K::Point_2(p.x, p.y), m.cgal->hint(p));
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

}  // namespace surf2d::distance
