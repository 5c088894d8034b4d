#pragma once
// The features every distance structure is built from: straight segments of
// sampled curves, each tagged with its curve and curve piece (a run of the
// curve between two tagged corners / end points, dissertation §4.2.3). A
// "label" everywhere in distance/ is an index into the segment vector the
// structure was built from.
#include <vector>

#include "core/types.h"

namespace surf2d::distance {

/// One straight feature. a == b is allowed (a point feature).
struct Segment {
  Vec2 a, b;
  int curve = 0;   ///< curve id (any int; pieces are identified by (curve, piece))
  int piece = 0;   ///< piece id within the curve
  int index = 0;   ///< free for the caller (e.g. position along the curve)
};

/// Closest point of segment s to p, as parameter t in [0,1] along a -> b and the point.
struct ClosestPoint {
  double t = 0;
  Vec2 point;
};
/// O(1). For a == b returns t = 0, point = a.
ClosestPoint closest_point(const Segment& s, Vec2 p);
/// Exact Euclidean distance from p to segment s. O(1).
double segment_distance(const Segment& s, Vec2 p);
/// +1 if p is strictly left of the directed line a -> b, -1 if right, 0 on it
/// (or a == b). The "left" side is where the normal rotate(b - a, +90°) points.
int segment_side(const Segment& s, Vec2 p);

/// The polyline p[0..n-1] (closed: also p[n-1] -> p[0]) as segments with the
/// given curve / piece ids and index = position. Throws ArgumentError for n < 2.
std::vector<Segment> polyline_segments(const std::vector<Vec2>& p, bool closed, int curve, int piece);

/// Throws InputError naming the first segment with a non-finite coordinate.
void validate_segments(const std::vector<Segment>& segments);

/// Liang–Barsky clip of the segment p -> q to box b, in place. Returns false
/// (p, q untouched) when the segment misses the box. *cut_p / *cut_q, when
/// given, say whether that end was moved onto the box's boundary; an end not
/// moved is returned bit for bit. O(1).
bool clip_to_box(const Box2& b, Vec2& p, Vec2& q, bool* cut_p = nullptr, bool* cut_q = nullptr);

/// Brute-force nearest segment: index of the segment closest to p (smallest
/// index on ties), -1 for an empty vector. O(n). Reference for tests.
int nearest_segment_brute_force(const std::vector<Segment>& segments, Vec2 p);

}  // namespace surf2d::distance
