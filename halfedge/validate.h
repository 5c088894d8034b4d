#pragma once
// Validation of a gradient mesh before anything else touches it.
#include <string>

#include "core/errors.h"
#include "halfedge/mesh.h"

namespace surf2d {

/// Largest |x| or |y| of a vertex (the drawings' limit too): within it every
/// product of two coordinates (areas, cross products) and every refinement,
/// limit projection and edit stays finite, with room for the edits' moves
/// (at most 1e15 each). Larger coordinates are bad input: scale the mesh.
inline constexpr double kMaxCoordinate = 1e15;

/// Most faces around one vertex (its valence, less one on a boundary). Every
/// stage is linear in the valence (a fan of 10^5 triangles around one vertex
/// refines like any 10^5 triangles); the limit keeps the per-vertex rules'
/// weights (1/n, 1/n^2) and the index arithmetic far from their ranges.
inline constexpr int kMaxValence = 1 << 20;

/// Checks, in this order, and throws TopologyError (or InputError for values)
/// naming `source` (a file name or "mesh"), the element index and the problem:
/// at least one face; finite coordinates within kMaxCoordinate; colours
/// finite and in [0,1];
/// face indices in range; >= 3 vertices per face, none repeated; at least one
/// face of non-zero area (faces of zero area are accepted with one warning
/// naming them: refined nets have them, see validate.cpp); each edge in at most two faces, with opposite orientations
/// (consistent orientation); each vertex's faces forming a single fan (no
/// bow-ties); weights in [0,2] on existing halfedges; sharpness >= 0 on
/// existing edges; corner sharpness >= 0 on existing vertices.
/// Unused vertices are removed (indices renumbered, keys of weights, sharpness
/// and corners remapped; an unused vertex's corner is dropped) with a warning. Weight pairs d_ab + d_ba > 2 fold the surface
/// (§6.3.3): a warning names the edge. Several components are fine.
/// Sharpness keys given as (max, min) are normalised to (min, max).
/// Also throws InputError when positions and colours differ in size or the
/// CSR face arrays are inconsistent. O(C log C) for C face corners.
/// `first_index` is the number messages give the first vertex or face: 0,
/// or 1 for a file that numbers its elements from 1 (OBJ), so that messages
/// number them as the file does.
void validate(Mesh& mesh, const std::string& source, Warnings* warnings = nullptr, int first_index = 0);

/// True when face f (indices in range) has zero area relative to its size:
/// shoelace area at most 1e-12 of its squared diameter (coincident or
/// collinear vertices). Scale invariant. O(face size).
bool face_has_zero_area(const Mesh& mesh, int f);

}  // namespace surf2d
