#pragma once
// Fold detection (§6.3.3): a face of the refined surface whose orientation is
// opposite to the mesh's majority orientation (or degenerate) marks a fold of
// the spline surface over itself. The rasteriser still draws it (higher face
// index wins, so the picture is deterministic); callers warn.
//
// This file is the one definition of a fold. Its primitives (the majority
// vote, "opposes the majority", the face test) are used by detect_folds()
// below, by the rasteriser (which flags folded triangles, rasterize.h) and
// by the viewer's incremental FoldTracker (viewer/fold_tracker.h).
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "core/types.h"
#include "halfedge/mesh.h"
#include "subdivide/refine.h"

namespace surf2d {

/// The majority orientation of a set of signed areas: +1 when more are
/// positive than negative, -1 when more are negative; on a tie, the sign of
/// `total` (the sum of the finite areas), +1 when that is 0.
inline int majority_orientation(long long positive, long long negative, double total) {
  if (positive != negative) return positive > negative ? 1 : -1;
  return total < 0 ? -1 : 1;
}

/// A running majority vote over signed areas (add and remove keep it current).
struct OrientationVote {
  long long positive = 0, negative = 0;
  double total = 0;  ///< sum of the finite areas added (minus those removed)
  void add(double area2) {
    positive += area2 > 0;
    negative += area2 < 0;
    if (std::isfinite(area2)) total += area2;
  }
  void remove(double area2) {
    positive -= area2 > 0;
    negative -= area2 < 0;
    if (std::isfinite(area2)) total -= area2;
  }
  int majority() const { return majority_orientation(positive, negative, total); }
};

/// True when a signed area is zero, non-finite or of the sign opposite to
/// `majority` (+1 or -1): the element folds over the rest of the mesh.
inline bool opposes(double area2, int majority) {
  const int sign = area2 > 0 ? 1 : area2 < 0 ? -1 : 0;  // NaN -> 0
  return sign != majority;
}

/// Twice the signed area of face f (shoelace, in the positions' coordinates);
/// NaN when the face has fewer than 3 vertices or an index out of range.
/// O(face size).
double face_area2(std::span<const Vec2> positions, std::span<const int> face_offsets,
                  std::span<const int> face_vertices, int f);

/// True when face f, of twice signed area `area2` (face_area2()), folds: the
/// area or that of any triangle the rasteriser splits the face into
/// (rasterize.h) opposes `majority`. O(face size).
bool face_folds(std::span<const Vec2> positions, std::span<const int> face_offsets,
                std::span<const int> face_vertices, int f, double area2, int majority);

/// Majority orientation of a refined mesh: the OrientationVote of its faces'
/// signed areas (shoelace, in mesh coordinates).
int majority_orientation(const RefinedMesh& mesh);

/// Indices (ascending) of refined faces that are flipped or degenerate: the
/// face's signed area, or that of any triangle the rasteriser splits it into
/// (see rasterize.h), is zero, non-finite or of sign opposite to
/// majority_orientation(). O(faces). Never throws for out-of-range indices:
/// such faces are reported as folded.
std::vector<int> detect_folds(const RefinedMesh& mesh);
/// detect_folds() of any polygon mesh (positions and CSR faces).
std::vector<int> detect_folds(std::span<const Vec2> positions, std::span<const int> face_offsets,
                              std::span<const int> face_vertices);

/// Centroid (vertex average) of refined face f (0 <= f < num_faces; vertex
/// indices out of range are skipped).
Vec2 face_centroid(const RefinedMesh& mesh, int f);

/// The control face each refined face descends from, per refined face; empty
/// when `refined` does not have the face count `levels` steps of `scheme`
/// give `control` (then the numbering cannot be trusted). Relies on
/// subdivide's numbering (subdivide/refine_ternary.h, refine_quad.h): the
/// children of a face form a contiguous block, blocks in parent order, with
/// 2n+1 children of an n-gon in the ternary step and n in a quad split.
/// O(control faces + refined faces).
std::vector<int> control_faces_of(const Mesh& control, Scheme scheme, const RefinedMesh& refined);

/// Control faces (ascending, unique) that the refined faces `folds` descend
/// from; empty when control_faces_of() is.
std::vector<int> folded_control_faces(const Mesh& control, Scheme scheme, const RefinedMesh& refined,
                                      const std::vector<int>& folds);

/// One warning line: "N of M refined faces (level L) fold over ...: face F at
/// (x, y) in control face C, ..." naming the first `max_named` faces. When
/// `control` is given each named face is attributed to its control face:
/// exactly through control_faces_of(*control, scheme, mesh) when that works,
/// else "near control face C" (the face whose polygon contains the centroid,
/// or the nearest one). Empty string when `folds` is empty.
std::string fold_warning(const RefinedMesh& mesh, const std::vector<int>& folds, const Mesh* control = nullptr,
                         int max_named = 5, Scheme scheme = Scheme::Ternary);

/// Index of the control face whose polygon contains p (even-odd test), else
/// the face with the nearest edge; -1 for a mesh without faces.
int locate_control_face(const Mesh& control, Vec2 p);

}  // namespace surf2d
