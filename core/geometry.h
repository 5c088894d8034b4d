#pragma once
// Planar predicates and measures shared by every module, in plain doubles
// (no exact arithmetic: callers state their tolerances). Each is O(1) except
// where a polygon's size n is named.
#include <initializer_list>
#include <optional>
#include <span>
#include <vector>

#include "core/types.h"

namespace surf2d {

/// Twice the signed area of triangle (a, b, c): > 0 counter-clockwise.
inline double orient(Vec2 a, Vec2 b, Vec2 c) { return cross(b - a, c - a); }

/// The sign of v: 1, -1, or 0 (also for NaN).
inline int sign_of(double v) { return v > 0 ? 1 : v < 0 ? -1 : 0; }

/// sign_of(orient(a, b, c)): 1 counter-clockwise, -1 clockwise, 0 collinear.
inline int orientation(Vec2 a, Vec2 b, Vec2 c) { return sign_of(orient(a, b, c)); }

/// Twice the signed area of a polygon (shoelace, O(n)); > 0 counter-clockwise.
double signed_area2(std::span<const Vec2> polygon);
/// The same for the polygon points[index[0]], points[index[1]], ... (a mesh
/// face); the indices must be in range.
double signed_area2(std::span<const Vec2> points, std::span<const int> index);

/// p lies in the closed bounding box of segment [a, b] (for points already
/// known to be collinear with it: p lies on the segment).
inline bool in_segment_box(Vec2 a, Vec2 b, Vec2 p) {
  return (a.x < b.x ? a.x : b.x) <= p.x && p.x <= (a.x < b.x ? b.x : a.x) && (a.y < b.y ? a.y : b.y) <= p.y &&
         p.y <= (a.y < b.y ? b.y : a.y);
}

/// Parameters of the intersection of the lines p + t r and q + u s:
/// t = cross(q - p, s) / cross(r, s), u = cross(q - p, r) / cross(r, s).
struct LineHit {
  double t, u;
};
/// nullopt when the lines are parallel (cross(r, s) == 0, also for zero r, s).
inline std::optional<LineHit> line_intersection(Vec2 p, Vec2 r, Vec2 q, Vec2 s) {
  const double den = cross(r, s);
  if (den == 0) return std::nullopt;
  const Vec2 w = q - p;
  return LineHit{cross(w, s) / den, cross(w, r) / den};
}

enum class SegmentContact {
  None,     ///< disjoint
  Proper,   ///< cross at one point interior to both
  Touch,    ///< meet at one point that is an end point of at least one of them
  Overlap,  ///< collinear and sharing more than one point
};
/// How the closed segments [a,b] and [c,d] meet (orientation signs, no
/// tolerance); `where` gets a common point.
SegmentContact segment_contact(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Vec2* where = nullptr);

/// The same with the orientation signs from `sign(p, q, r)` (1, -1 or 0, like
/// orientation()): a module with exact predicates (distance/voronoi.cpp uses
/// CGAL's filtered kernel) passes its own, so that a point exactly on a
/// segment is found on it. `where` of a proper crossing is computed in doubles.
template <class OrientationSign>
SegmentContact segment_contact_with(const OrientationSign& sign, Vec2 a, Vec2 b, Vec2 c, Vec2 d,
                                    Vec2* where = nullptr) {
  const int o1 = sign(a, b, c), o2 = sign(a, b, d);
  const int o3 = sign(c, d, a), o4 = sign(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) {
    if (where) {
      const double s = orient(c, d, a) / (orient(c, d, a) - orient(c, d, b));
      *where = a + s * (b - a);
    }
    return SegmentContact::Proper;
  }
  // Collinear: c and d lie on the line of [a,b] (when [a,b] is a single point,
  // that point must lie on the line of [c,d]).
  if (o1 == 0 && o2 == 0 && (!(a == b) || o3 == 0)) {
    // count shared points
    Vec2 shared[4];
    int count = 0;
    for (Vec2 p : {c, d})
      if (in_segment_box(a, b, p)) shared[count++] = p;
    for (Vec2 p : {a, b})
      if (in_segment_box(c, d, p)) shared[count++] = p;
    if (count == 0) return SegmentContact::None;
    if (where) *where = shared[0];
    for (int i = 1; i < count; ++i)
      if (!(shared[i] == shared[0])) return SegmentContact::Overlap;
    return SegmentContact::Touch;
  }
  const Vec2 ends[4] = {c, d, a, b};
  const int signs[4] = {o1, o2, o3, o4};
  for (int k = 0; k < 4; ++k) {
    const bool on = k < 2 ? in_segment_box(a, b, ends[k]) : in_segment_box(c, d, ends[k]);
    if (signs[k] == 0 && on) {
      if (where) *where = ends[k];
      return SegmentContact::Touch;
    }
  }
  return SegmentContact::None;
}

/// Parameter s in [0,1] along [a,b] where the segment [a,b] meets [c,d]
/// first, if it does (collinear overlap: the first shared point).
std::optional<double> segment_hit(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// Squared distance from p to the closed segment [a, b].
double distance2_to_segment(Vec2 p, Vec2 a, Vec2 b);

/// The point of the closed triangle (a, b, c) nearest to p, as barycentric
/// weights w of a, b, c, and its squared distance to p (Ericson, Real-Time
/// Collision Detection §5.1.5). A degenerate triangle gives its nearest vertex.
double closest_point_on_triangle(Vec2 p, Vec2 a, Vec2 b, Vec2 c, double w[3]);

/// p lies inside the polygon by the even-odd rule (crossings of a ray towards
/// +x; points on the boundary may go either way). O(n).
bool point_in_polygon(Vec2 p, std::span<const Vec2> polygon);
/// The same for the polygon points[index[0]], points[index[1]], ...
bool point_in_polygon(Vec2 p, std::span<const Vec2> points, std::span<const int> index);

}  // namespace surf2d
