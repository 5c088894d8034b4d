#pragma once
// Internal: the state of a VoronoiDiagram (voronoi.h), split by layer so that
// only the construction includes CGAL (slow to compile):
//   voronoi.cpp          the construction with CGAL's segment Delaunay graph
//                        (sites, vertices, sampled and clipped edges, piece-cell
//                        boundaries) and nearest_segment (CGAL's nearest-site walk)
//   voronoi_edges.cpp    the CGAL-free geometry of the edges: sampled
//                        parabolas, bisector lines, clipping to the domain
//   voronoi_queries.cpp  every other query, on the CGAL-free arrays below:
//                        accessors, distances through a segment grid, the medial
//                        axis, ray exits, first medial hits through a medial grid
// Not installed (detail/).
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "distance/voronoi.h"

namespace surf2d::distance {

namespace detail {

inline double angle_between(Vec2 u, Vec2 v) {
  const double nu = norm(u), nv = norm(v);
  if (!(nu > 0) || !(nv > 0)) return -1;  // undefined
  return std::acos(std::clamp(dot(u, v) / (nu * nv), -1.0, 1.0));
}

// Cell size and dimensions of a uniform grid over a w x h box holding about
// n items: about one item per cell, at most 1024 cells a side. False when no
// usable cell size exists (degenerate or non-finite box).
inline bool size_grid(double w, double h, std::size_t n, double& cell, int& gw, int& gh) {
  cell = std::max({std::sqrt(std::max(w * h, 0.0) / double(n)), std::max(w, h) / 1024.0, 1e-300});
  if (!(cell > 0) || !std::isfinite(cell)) return false;
  gw = std::clamp(static_cast<int>(w / cell) + 1, 1, 1025);
  gh = std::clamp(static_cast<int>(h / cell) + 1, 1, 1025);
  return true;
}

// Testing only: which construction of Voronoi vertices diagrams built from
// now on use. automatic: the interval result where it is finite and tight,
// 1024-bit MPFR otherwise (what VoronoiDiagram always does); exact_only:
// MPFR for every vertex, so that a test can compare the two paths on inputs
// where the automatic choice never reaches MPFR. Process-wide (voronoi.cpp).
enum class VertexConstruction { automatic, exact_only };
void set_vertex_construction(VertexConstruction c);

// The line a straight Voronoi edge of sites a and b lies on, from the sites'
// own coordinates (voronoi_edges.cpp); false for pairs whose edge is no line.
bool exact_bisector_line(const VoronoiSite& a, const VoronoiSite& b, Vec2& anchor, Vec2& dir);
// The point of that line nearest p, at most `reach` from the anchor.
Vec2 pull_in(Vec2 p, Vec2 anchor, Vec2 dir, double reach);

}  // namespace detail

struct VoronoiDiagram::Impl {
  Impl();   // (voronoi.cpp, where Cgal is complete)
  ~Impl();
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  std::vector<Segment> segments;
  VoronoiOptions opt;
  Box2 domain;
  double tol = 0, eps = 0;
  std::vector<Vec2> points;                       // distinct end points
  std::map<std::pair<double, double>, int> point_id;
  std::vector<std::vector<int>> point_segments;  // segments ending at each point
  std::map<std::pair<int, int>, int> segment_of;  // (point, point) -> first segment
  std::vector<std::array<int, 2>> seg_points;
  std::map<std::pair<int, int>, int> piece_ids;
  std::vector<int> seg_piece;
  std::vector<std::vector<int>> piece_segments;
  std::vector<VoronoiSite> sites;
  std::vector<VoronoiEdge> edges;
  std::vector<Box2> edge_box;
  std::vector<VoronoiVertex> vertices;
  std::vector<std::vector<int>> boundary;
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
  // Per piece, the boxes of blocks of kRayBlock consecutive boundary edges
  // and segments (in the order of boundary / piece_segments): ray_exit()
  // skips the blocks its ray's box misses, so a ray from a long curve looks
  // at the edges near it only (same hits: a box meeting the ray's box lies
  // in a block box meeting it). Built on the first ray_exit()
  // (voronoi_queries.cpp).
  static constexpr std::size_t kRayBlock = 32;
  mutable std::once_flag ray_blocks_once;
  mutable std::vector<std::vector<Box2>> boundary_blocks, segment_blocks;
  void build_ray_blocks() const;
  // CGAL's segment Delaunay graph, its vertex -> site map and the start hints
  // of its nearest-site walk (voronoi.cpp only).
  struct Cgal;
  std::unique_ptr<Cgal> cgal;

  // Nearest point of site k to x.
  Vec2 site_point(int k, Vec2 x) const {
    const VoronoiSite& s = sites[k];
    if (s.is_point) return s.a;
    return closest_point(segments[s.segment], x).point;
  }
  double object_angle(const VoronoiEdge& e, Vec2 x) const {
    return detail::angle_between(site_point(e.site[0], x) - x, site_point(e.site[1], x) - x);
  }
  bool point_is_end_of(const VoronoiSite& p, const VoronoiSite& s) const {
    return p.is_point && !s.is_point && (p.a == s.a || p.a == s.b);
  }

  // Construction helpers (voronoi_edges.cpp).
  std::vector<Vec2> parabola(Vec2 focus, const VoronoiSite& seg, Vec2 P, Vec2 Q) const;
  /// The pieces of polyline pl inside the domain as edges of sites s0, s1
  /// (v0 / v1 at the ends the clip keeps), with their boxes, appended to
  /// *edges and *edge_box. Reads only the sites and options (parallel-safe).
  void clip_edge(const std::vector<Vec2>& pl, int s0, int s1, int v0, int v1, std::vector<VoronoiEdge>* edges,
                 std::vector<Box2>* edge_box) const;
  std::vector<Vec2> long_line(Vec2 p, Vec2 d, bool both) const;
};

}  // namespace surf2d::distance
