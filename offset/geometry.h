#pragma once
// Polygon predicates of the drawing validator, the meshing solutions and the
// checker, on top of core/geometry.h (orientation, segment contact, areas).
// Plain doubles; tolerances are explicit.
#include <array>
#include <span>
#include <vector>

#include "core/geometry.h"
#include "core/types.h"

namespace surf2d::offset {

/// The polygon's non-adjacent edges intersect (or adjacent ones overlap).
bool self_intersects(std::span<const Vec2> poly);

/// Triangulates a simple polygon by ear clipping (O(n^2)); the triangles keep
/// the polygon's orientation. Returns vertex index triples into `poly`.
/// An empty result means the polygon is degenerate or not simple.
std::vector<std::array<int, 3>> triangulate(std::span<const Vec2> poly);

/// Two closed triangles have overlapping interiors: no separating axis among
/// their edge normals with a gap or contact within `eps` (absolute length).
bool triangles_overlap(const std::array<Vec2, 3>& t, const std::array<Vec2, 3>& u, double eps);

}  // namespace surf2d::offset
