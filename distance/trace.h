#pragma once
// Particle tracing on the distance surface (dissertation §4.2.4, Solution 2;
// Appendix A.2): from a point next to a curve, go uphill along the gradient to
// the medial axis, then along the medial axis uphill, until the distance
// reaches the extent, a local maximum, or the domain edge.
#include <limits>
#include <vector>

#include "core/types.h"
#include "distance/distance_field.h"
#include "distance/query.h"
#include "distance/voronoi.h"

namespace surf2d::distance {

enum class TraceStop {
  extent,         ///< distance reached the extent (the last point has distance == extent, up to step)
  local_maximum,  ///< stationary point of the distance surface (a peak of the medial axis)
  domain,         ///< left the field's bounds / the domain box (last point on its edge or last inside)
  max_steps,      ///< step budget exhausted (should not happen with sane options)
};

struct TraceOptions {
  double extent = std::numeric_limits<double>::infinity();  ///< stop at this distance (world units)
  double step = 0;      ///< continuous tracing step (world units); 0: 0.5 pixel / 1e-3 domain size
  int max_steps = 100000;
};

struct Trace {
  std::vector<Vec2> path;   ///< start, ..., end
  TraceStop stop = TraceStop::max_steps;
  double end_distance = 0;  ///< distance at path.back()
  int medial_index = -1;    ///< index in path of the first point on the medial axis, -1 if never reached
};

/// Appendix A.2.1 (discrete): hill-climb over pixels. Starts at the pixel
/// containing `start` (clamped into the grid); each step moves to the
/// 8-neighbour with the largest stored distance if it is strictly larger;
/// ties are broken by the smallest distance to the ray start + t * dir (dir
/// should be N_i). Stops when the value >= extent, at a local maximum or
/// at the grid border. The path holds pixel centres. O(path length).
Trace trace_discrete(const DistanceField& field, Vec2 start, Vec2 dir, const TraceOptions& options = {});

/// Continuous gradient ascent on any DistanceQuery, using exact gradients of
/// the labelled segments: straight along the gradient until the nearest
/// segment changes to one whose gradient opposes (the medial axis, located
/// by bisection), then along the ridge in the uphill bisector direction of
/// the two gradients, re-projected onto the ridge each step. Local maximum:
/// the two gradients are (nearly) opposite. O(path length / step).
Trace trace_gradient(const DistanceQuery& field, Vec2 start, const TraceOptions& options = {});

/// Appendix A.2.2 (Voronoi): from `start` (just off the curve on the wanted
/// side) along `dir` to the first medial-axis crossing (exact ray/edge
/// intersection, not the midpoint approximation of A.2.2), then along the
/// medial-axis edges, at each Voronoi vertex taking the incident medial edge
/// that leads to the highest radius if it is higher; stops at a stationary
/// vertex, an edge leaving the domain, or where the distance reaches extent.
Trace trace_voronoi(const VoronoiDiagram& diagram, Vec2 start, Vec2 dir, const TraceOptions& options = {});

}  // namespace surf2d::distance
