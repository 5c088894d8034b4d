#pragma once
// Fold detection (§6.3.3): a face of the refined surface whose orientation is
// opposite to the mesh's majority orientation (or degenerate) marks a fold of
// the spline surface over itself. The rasteriser still draws it (higher face
// index wins, so the picture is deterministic); callers warn.
#include <string>
#include <vector>

#include "halfedge/mesh.h"
#include "subdivide/refine.h"

namespace surf2d {

/// Majority orientation of a refined mesh: +1 when most non-degenerate faces
/// have positive signed area (shoelace, in mesh coordinates), -1 otherwise
/// (ties: the sign of the total signed area, +1 when that is 0).
int majority_orientation(const RefinedMesh& mesh);

/// Indices (ascending) of refined faces that are flipped or degenerate: the
/// face's signed area, or that of any triangle the rasteriser splits it into
/// (see rasterize.h), is zero, non-finite or of sign opposite to
/// majority_orientation(). O(faces). Never throws for out-of-range indices:
/// such faces are reported as folded.
std::vector<int> detect_folds(const RefinedMesh& mesh);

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
