#pragma once
// The curves as the shading surfaces draw them. A surface's edge along its
// curve is the limit of Catmull-Clark's boundary rules applied to the
// control polygon: cubic B-spline subdivision (vertex (a + 6 v + b) / 8,
// edge midpoints), with the corner rule (the point stays) at tagged corners
// and at the end points of open curves. Each run between such fixed points
// is therefore the uniform cubic B-spline of its control points extended by
// the phantom points 2 Q_0 - Q_1 and 2 Q_n - Q_{n-1} (a run of two points is
// a line); a closed curve without corners is the periodic uniform B-spline.
// Regions are filled inside these same curves, at the same subdivision
// level, so flat colours and surfaces meet without gaps or overlaps.
#include <vector>

#include "core/types.h"
#include "offset/curve.h"

namespace surf2d::shading {

/// True at the points the boundary rules keep fixed: tagged corners and the
/// end points of open curves.
bool is_fixed_point(const offset::Curve& curve, int i);

/// The points after `levels` subdivision steps, pushed to the limit
/// ((a + 4 v + b) / 6 away from fixed points): the positions the surfaces'
/// boundary vertices get at that level. 2^levels segments per control
/// polygon edge; an open curve starts and ends at its end points, a closed
/// curve's polyline is not repeated at the end. O(n 2^levels).
std::vector<Vec2> limit_polyline(const offset::Curve& curve, int levels);

/// The smallest level >= min_levels (at most max_levels) whose polyline is
/// within `tolerance` of the limit curve (estimated from second differences
/// of the polyline: the chord's sagitta).
int levels_for_tolerance(const offset::Curve& curve, double tolerance, int min_levels, int max_levels = 10);

/// A point of the limit curve and its tangent, at the parameter of control
/// point i (the Greville point of the uniform B-spline, where the limit mask
/// (1, 4, 1) / 6 applies).
Vec2 limit_point(const offset::Curve& curve, int i);

}  // namespace surf2d::shading
