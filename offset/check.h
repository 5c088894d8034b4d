#pragma once
// The checker of Conditions 1 and 2 (§4.1.3) for any set of 2D meshes
// (projected control meshes), independent of how they were made:
//   Condition 1: no two meshes overlap (interiors of their faces are disjoint);
//   Condition 2: no fold — no two faces of one mesh overlap, every face is a
//   simple polygon and keeps the mesh's orientation.
// Faces that collapse in projection (fewer than 3 distinct positions, e.g.
// the vertical row-1/row-2 faces of a 3-row Cornsweet mesh where P_{i,2} lies
// below P_{i,1}) have no 2D interior and are skipped (counted).
// Touching along shared edges or at points is allowed.
#include <memory>
#include <string>
#include <vector>

#include "halfedge/mesh.h"
#include "offset/control_mesh.h"
#include "offset/geometry.h"

namespace surf2d::offset {

struct CheckOptions {
  /// Overlaps thinner than tol * (diagonal of all meshes' bounding box) are
  /// treated as touching (rounding of shared edges).
  double tolerance = 1e-9;
  int max_problems = 100;  ///< stop listing after this many (counts stay exact up to it)
  int threads = 0;         ///< over the broad-phase grid cells: 0 all cores, 1 serial, K threads (same result)
};

enum class ProblemKind {
  Overlap,      ///< faces of two different meshes overlap (Condition 1)
  SelfOverlap,  ///< two faces of one mesh overlap (Condition 2)
  Flipped,      ///< face orientation opposite to its mesh's (Condition 2)
  NotSimple,    ///< face polygon intersects itself (Condition 2)
  Degenerate,   ///< >= 3 distinct positions but zero area
};

struct Problem {
  ProblemKind kind;
  int mesh_a = -1, face_a = -1;
  int mesh_b = -1, face_b = -1;  ///< the other face for (Self)Overlap
  Vec2 where;                    ///< a point in (or near) the offending region
};

struct CheckReport {
  std::vector<Problem> problems;  ///< sorted by (kind, mesh_a, face_a, mesh_b, face_b)
  int faces_checked = 0;
  int faces_collapsed = 0;        ///< skipped: no 2D interior
  bool ok() const { return problems.empty(); }
  bool condition1() const;        ///< no Overlap problem
  bool condition2() const;        ///< no other problem
  /// One line per problem, naming meshes by `names` (index if empty).
  std::string describe(const std::vector<std::string>& names = {}) const;
};

/// What a check remembers for the next one of meshes of the same topology
/// (the fold fix checks again after moving a few columns): per mesh its
/// faces' polygons, problems and triangles with the positions and faces they
/// came from (a mesh whose positions and faces are the same bytes takes them
/// again), and every overlapping pair of triangles. Opaque.
class CheckCache {
 public:
  CheckCache();
  ~CheckCache();
  CheckCache(const CheckCache&) = delete;
  CheckCache& operator=(const CheckCache&) = delete;
  struct Impl;
  std::unique_ptr<Impl> impl;
};

/// Checks the 2D meshes. O(F log F + pairs in shared grid cells).
CheckReport check_meshes(const std::vector<const Mesh*>& meshes, const CheckOptions& options = {});
/// The same report; with a cache of an earlier check of meshes with as many
/// faces each, the same tolerance and the same bounding box, only the pairs
/// of triangles with a face whose polygon changed are tested again (the rest
/// is the earlier result: a pair's test depends on its two triangles and the
/// tolerance only). Updates the cache.
CheckReport check_meshes(const std::vector<const Mesh*>& meshes, const CheckOptions& options, CheckCache* cache);
/// Same for control meshes (their projections).
CheckReport check_control_meshes(const std::vector<ControlMesh>& meshes, const CheckOptions& options = {});
CheckReport check_control_meshes(const std::vector<ControlMesh>& meshes, const CheckOptions& options, CheckCache* cache);

}  // namespace surf2d::offset
