#pragma once
// Exact Voronoi diagram of segments (CGAL Segment_Delaunay_graph_2 with
// filtered exact predicates, CGAL only in voronoi.cpp), with the cells merged
// per curve piece (dissertation §4.2.3, Solution 1) and the medial axis.
//
// Sites: every segment (open interior) and every distinct end point are
// sites, as in CGAL. A point site belongs to the piece of its segments; an end
// point shared by two different pieces (a tagged corner, or a junction) is a
// corner site: it belongs to every piece meeting there.
// Piece cell of piece P: the union of the cells of P's sites, including the
// corner sites at P's ends (so the cells of two pieces meeting at a corner
// overlap in that corner's wedge — the deleted edge b_k of §4.2.3).
// Piece boundary: Voronoi edges with one side in P's cell and the other not.
// Medial axis: Voronoi edges (sampled) minus (a) edges between a segment and
// its own end point and (b) stretches where the angle at x between the two
// nearest site points is below `medial_min_angle` (removes the spokes between
// consecutive samples of one smooth curve; keeps the Blum axis of polygons,
// e.g. the 45° diagonals of a rectangle and its central segment).
#include <memory>
#include <vector>

#include "core/types.h"
#include "distance/segment.h"

namespace surf2d::distance {

struct VoronoiOptions {
  Box2 domain;                   ///< clip box; empty: segments' bbox grown by its diagonal
  double sample_tolerance = 0;   ///< max chord error of sampled parabolic arcs; 0: 1e-3 * domain diagonal
  double medial_min_angle = 0.5235987755982988;  ///< radians (30°)
  /// Threads of the construction's own loops (core/parallel.h: 0 the
  /// caller's arena or all cores, 1 serial, K); CGAL's graph is built on the
  /// calling thread. The diagram is the same bits for every count.
  int threads = 0;
};

struct VoronoiSite {
  bool is_point = false;   ///< point site (segment end point) or segment site
  int segment = -1;        ///< segment site: its segment; point site: one segment ending there
  Vec2 a, b;               ///< the segment (a == b for a point site)
  bool corner = false;     ///< point site shared by different pieces
  std::vector<int> pieces; ///< dense piece ids it belongs to (one, or several for a corner)
};

/// A Voronoi edge clipped to the domain, sampled as a polyline (exact at the
/// samples; lines and rays are 2-point polylines, parabolic arcs sampled to
/// sample_tolerance). Equidistant from its two sites.
struct VoronoiEdge {
  std::vector<Vec2> polyline;
  int site[2] = {-1, -1};
  int vertex[2] = {-1, -1};  ///< Voronoi vertex ids at polyline.front() / back(), -1 if clipped (infinite or outside domain)
  bool medial_candidate = false;  ///< not between a segment and its own end point
  bool medial = false;  ///< candidate and the object angle at its mid-point >= medial_min_angle (trace_voronoi walks these)
};

/// Voronoi vertex: equidistant (radius) from three or more sites.
struct VoronoiVertex {
  Vec2 p;
  double radius = 0;
  std::vector<int> edges;  ///< incident edges (indices into edges())
};

/// What ended a ray (ray_exit) or trace.
enum class RayStop {
  max_t,          ///< reached max_t inside the piece cell (case iv)
  cell_boundary,  ///< left the piece cell: hit the medial axis towards another piece (case ii)
  own_segment,    ///< hit a segment of its own piece (case v)
  domain,         ///< left the domain box (case i)
};
struct RayHit {
  double t = 0;
  Vec2 point;
  RayStop stop = RayStop::max_t;
  int other_piece = -1;  ///< cell_boundary: the dense piece id on the other side (first one for corners)
  int segment = -1;      ///< own_segment: the segment hit
  int edge = -1;         ///< cell_boundary: the Voronoi edge crossed
};

class VoronoiDiagram {
 public:
  /// Builds the diagram. O(n log n) expected. Throws InputError for
  /// non-finite coordinates or two segments crossing (names both), since the
  /// sites must not intersect except at shared end points.
  VoronoiDiagram(std::vector<Segment> segments, const VoronoiOptions& options = {});
  ~VoronoiDiagram();
  VoronoiDiagram(VoronoiDiagram&&) noexcept;
  VoronoiDiagram& operator=(VoronoiDiagram&&) noexcept;

  const std::vector<Segment>& segments() const;
  const Box2& domain() const;
  const std::vector<VoronoiSite>& sites() const;
  const std::vector<VoronoiEdge>& edges() const;
  const std::vector<VoronoiVertex>& vertices() const;

  /// Dense piece ids: piece_id(curve, piece) in [0, piece_count()), numbered in
  /// order of first appearance of (curve, piece) in the segment vector; throws
  /// ArgumentError if unknown.
  int piece_id(int curve, int piece) const;
  int piece_count() const;
  /// Dense piece id of segments()[s].
  int segment_piece(int s) const;

  /// Nearest segment to p (exact nearest site via CGAL; for a point site the
  /// nearest of its segments). O(sqrt n) expected walk.
  int nearest_segment(Vec2 p) const;
  /// Dense piece id whose piece cell contains p (the nearest segment's piece).
  int piece_at(Vec2 p) const;
  /// Distance from p to the nearest site.
  double distance(Vec2 p) const;
  /// Every segment whose distance to p is at most r, ascending ids, through
  /// the segment grid: O(cells the square of side 2r covers + their
  /// segments). False (and *out empty) when the diagram has no segment grid
  /// (degenerate boxes; distance() then walks CGAL's graph).
  bool segments_within(Vec2 p, double r, std::vector<int>* out) const;

  /// Medial axis polylines (see the header comment), clipped to the domain.
  std::vector<std::vector<Vec2>> medial_axis() const;
  /// Edge indices of the boundary of the piece cell of dense piece `piece`.
  const std::vector<int>& piece_boundary(int piece) const;

  /// First crossing of the ray origin + t dir (dir used as given) with a
  /// medial edge's polyline segment: the smallest t with min_t < t < max_t,
  /// ties to the lowest (edge, segment); edge = -1 when there is none. The
  /// same arithmetic and tie rule as testing every medial segment in order,
  /// through a uniform grid: expected O(cells crossed + segments in them).
  struct MedialHit {
    int edge = -1, segment = -1;
    double t = 0;
  };
  MedialHit first_medial_hit(Vec2 origin, Vec2 dir, double min_t, double max_t) const;

  /// Solution 1, step 1: first t in (0, max_t] where the ray origin + t dir
  /// (dir normalised internally) leaves the piece cell of `piece` (crosses one
  /// of its boundary edges), hits one of the piece's own segments (t > 1e-9 *
  /// domain size, so a ray starting on the curve does not hit it at t = 0), or
  /// leaves the domain; max_t otherwise. O(boundary + piece segments).
  RayHit ray_exit(int piece, Vec2 origin, Vec2 dir, double max_t) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// VoronoiDiagram::distance() for many points close together (bisections,
/// dense samples along a path), bit for bit the same values: cover(c, rho)
/// collects once every segment that can be nearest to a point within rho of
/// c (those within distance(c) + 2 rho of c: a segment farther than that is
/// farther from every such point than the segment nearest to c), and a query
/// in that disk takes the minimum of the same segment distances over them
/// only. A query outside the disk asks the diagram. O(cover: one distance()
/// + segments_within); O(candidates) a query. One per thread (not shared).
class LocalDistance {
 public:
  explicit LocalDistance(const VoronoiDiagram& vd) : vd_(&vd) {}
  /// Makes distance(p) cheap for |p - centre| <= radius.
  void cover(Vec2 centre, double radius);
  bool covers(Vec2 p) const { return covered_ && norm(p - centre_) <= radius_; }
  double distance(Vec2 p) const;

 private:
  const VoronoiDiagram* vd_;
  bool covered_ = false;
  Vec2 centre_;
  double radius_ = 0;
  std::vector<int> near_;
  /// near_'s segments as a, b - a and |b - a|^2 (what every query computes
  /// first), side by side.
  struct Candidate {
    Vec2 a, d;
    double len2;
  };
  std::vector<Candidate> cand_;
};

}  // namespace surf2d::distance
