#pragma once
// Internal interface of make_control_meshes (offset.h), split by layer:
//   offset.cpp     the pipeline: options, the steps in order, mesh assembly,
//                  the final check-and-shrink loop
//   columns.cpp    what both solutions share: the domain and the distance
//                  structures, the columns of every curve side with the
//                  special cases of §4.2.5 (junctions, corners, ends), the
//                  extra columns at high-curvature points (Eq. 4.6), barriers
//   solution1.cpp  Solution 1 (§4.2.3): rays in the piece cells (exact and
//                  raster), intersection resolution, threshold, containment
//   solution1_crossings.cpp  its step 2 on plain rays (detail/crossings.h)
//   solution2.cpp  Solution 2 (§4.2.4): particles climbing the distance
//                  surface (Voronoi traversal, pixel hill-climb, gradient)
// Not installed (detail/).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "distance/distance_field.h"
#include "distance/segment.h"
#include "distance/voronoi.h"
#include "offset/curve.h"
#include "offset/offset.h"

namespace surf2d::offset::detail {

inline constexpr double kPi = std::numbers::pi;

inline double ccw_angle(Vec2 from, Vec2 to) {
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
  ColumnSource src;        ///< provenance, kept in the control meshes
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

inline Vec2 rotate(Vec2 v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}
inline double diag(const Box2& b) { return std::hypot(b.x1 - b.x0, b.y1 - b.y0); }
/// Finite extents above this multiple of the curves' bounding-box diagonal
/// do not grow the default domain (they act as "inf" there).
inline constexpr double kHugeExtent = 1000;

/// Parameter t >= 0 where origin + t dir leaves the box (dir unit).
inline double box_exit(const Box2& b, Vec2 o, Vec2 d) {
  double t = std::numeric_limits<double>::infinity();
  if (d.x > 0) t = std::min(t, (b.x1 - o.x) / d.x);
  if (d.x < 0) t = std::min(t, (b.x0 - o.x) / d.x);
  if (d.y > 0) t = std::min(t, (b.y1 - o.y) / d.y);
  if (d.y < 0) t = std::min(t, (b.y0 - o.y) / d.y);
  return std::max(t, 0.0);
}

/// The state of one make_control_meshes call: the distance structures, the
/// columns and the strips they form. Each step is a member function defined
/// in the file of its layer (see above).
class Mesher {
 public:
  Mesher(const Drawing& d, const OffsetOptions& o) : d_(d), o_(o) {}

  OffsetResult run();  // offset.cpp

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
  std::vector<std::pair<std::vector<int>, std::vector<int>>> edge_sides_;  ///< per Voronoi edge: its sites' pieces

  // columns.cpp: shared by both solutions.
  void setup();
  void make_columns();
  int piece_of(Vec2 p) const;
  double barrier_clip(Vec2 from, Vec2 to) const;
  void trace(Col& c);
  /// trace() without touching the Mesher (a failure's warning goes to
  /// *warning): Solution 2's columns are traced in parallel with it.
  void trace(Col& c, std::string* warning) const;
  void high_curvature();

  // solution1.cpp
  void trace_ray(Col& c) const;
  void settle_rays();
  double march(const Col& c, double max_t) const;
  double union_exit(const Col& c, double max_t) const;
  void resolve_intersections();
  void apply_threshold();
  void contain();

  // solution2.cpp
  void trace_particle(Col& c) const;
  std::vector<Vec2> uphill(const std::vector<Vec2>& path, double extent) const;
  void merge_particles();
  void shrink_particle(Col& c, double len);

  // offset.cpp
  /// The meshes of the strips (mesh_cols: each mesh's column ids). With
  /// `previous` (this function's earlier result) and `moved` (per column:
  /// changed since then), the meshes with no moved column are taken from
  /// `previous` (moved out of it) instead of being assembled again.
  /// *rebuilt (if given): per mesh, 1 if it was assembled (not taken from
  /// `previous`).
  std::vector<ControlMesh> build(std::vector<std::vector<int>>* mesh_cols, std::vector<bool>* mesh_closed = nullptr,
                                 std::vector<ControlMesh>* previous = nullptr, const std::vector<char>* moved = nullptr,
                                 std::vector<char>* rebuilt = nullptr);
};

}  // namespace surf2d::offset::detail
