#pragma once
// Small planar predicates shared by the drawing validator, the meshing
// solutions and the checker. Plain doubles; tolerances are explicit.
#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "core/types.h"

namespace surf2d::offset {

/// Twice the signed area of triangle (a, b, c): > 0 counter-clockwise.
inline double orient(Vec2 a, Vec2 b, Vec2 c) { return cross(b - a, c - a); }

enum class SegmentContact {
  None,        ///< disjoint
  Proper,      ///< cross at one point interior to both
  Touch,       ///< meet at one point that is an end point of at least one of them
  Overlap,     ///< collinear and sharing more than one point
};
/// How segments [a,b] and [c,d] meet; `where` gets a common point.
SegmentContact segment_contact(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Vec2* where = nullptr);

/// Parameter s in [0,1] along [a,b] where the segment [a,b] meets [c,d]
/// first, if it does (collinear overlap: the first shared point).
std::optional<double> segment_hit(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// Twice the signed area of a polygon (shoelace); > 0 counter-clockwise.
double signed_area2(const std::vector<Vec2>& poly);

/// The polygon's non-adjacent edges intersect (or adjacent ones overlap).
bool self_intersects(const std::vector<Vec2>& poly);

/// Triangulates a simple polygon by ear clipping (O(n^2)); the triangles keep
/// the polygon's orientation. Returns vertex index triples into `poly`.
/// An empty result means the polygon is degenerate or not simple.
std::vector<std::array<int, 3>> triangulate(const std::vector<Vec2>& poly);

/// Two closed triangles have overlapping interiors: no separating axis among
/// their edge normals with a gap or contact within `eps` (absolute length).
bool triangles_overlap(const std::array<Vec2, 3>& t, const std::array<Vec2, 3>& u, double eps);

}  // namespace surf2d::offset
