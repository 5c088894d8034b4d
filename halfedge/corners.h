#pragma once
// Corners of the outline: which boundary vertices a picture should keep as
// corners (OpenSubdiv's boundary interpolation "edge and corner", extended by
// an angle), and marking them with a corner sharpness (Mesh::corners).
#include <vector>

#include "halfedge/mesh.h"

namespace surf2d {

/// The interior angle of the mesh at boundary vertex v, in degrees: the sum
/// of the angles of v's faces at v (measured inside each face, so a reflex
/// corner gives more than 180). 180 on a straight stretch of the outline.
/// Precondition: a validated mesh and a boundary vertex. O(faces at v).
double boundary_angle_degrees(const Mesh& mesh, int v);

/// The boundary vertices to keep as corners, ascending: every boundary
/// vertex of valence 2 (it lies in one face only) and every boundary vertex
/// whose boundary_angle_degrees() is below `max_angle_degrees` (0: valence 2
/// only; 180: every convex bend; 360: every boundary vertex). Throws
/// ArgumentError unless 0 <= max_angle_degrees <= 360. Precondition: a
/// validated mesh (validate.h). O(C log C) for C face corners.
std::vector<int> find_boundary_corners(const Mesh& mesh, double max_angle_degrees);

/// Gives every vertex of find_boundary_corners() the corner sharpness
/// `sharpness` (default: infinitely sharp), unless it already has a larger
/// one. Returns how many vertices changed. Throws ArgumentError for a NaN or
/// negative sharpness (and as find_boundary_corners()).
int mark_boundary_corners(Mesh& mesh, double max_angle_degrees, double sharpness = kInfiniteSharpness);

}  // namespace surf2d
