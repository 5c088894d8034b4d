#pragma once
// Cubic B-spline curves of the drawing (dissertation §2.1, §4.1.2): open
// curves are open-uniform (clamped, through their end points), closed curves
// uniform periodic. A control point tagged as a corner gets a triple knot: the
// curve passes through it and is only C0 there. A curve with triple knots is
// exactly a chain of clamped uniform B-splines ("pieces") between consecutive
// corners / end points (the basis functions left of a triple knot do not see
// the knots right of it), which is how it is stored and evaluated. A piece with
// k+1 < 4 control points has degree k (a line for two points).
#include <vector>

#include "core/types.h"
#include "distance/segment.h"

namespace surf2d::offset {

/// One B-spline curve of the drawing.
struct Curve {
  std::vector<Vec2> points;   ///< control points Q_i
  std::vector<bool> corner;   ///< corner tag per control point (same size as points)
  bool closed = false;
};

/// A run of control points between two consecutive corners or end points,
/// evaluated as one clamped B-spline. Indices are into Curve::points; for a
/// closed curve they may wrap around (first > last means wrap).
struct Piece {
  int first = 0;   ///< index of its first control point
  int count = 0;   ///< number of control points (>= 2), first..first+count-1 modulo n
  bool periodic = false;  ///< closed curve without corners: uniform periodic, count == n
};

/// The pieces of `curve` in order along it. A closed curve without corners is
/// one periodic piece. Throws ArgumentError for fewer than 2 control points
/// (3 for a closed curve) or a corner-tag vector of the wrong size.
std::vector<Piece> pieces(const Curve& curve);

/// Evaluation of one piece at its local parameter t in [0, 1].
struct CurvePoint {
  Vec2 position;
  Vec2 derivative;  ///< dC/dt (t in [0, 1] over the piece)
};
/// O(degree^2). t is clamped to [0, 1].
CurvePoint evaluate(const Curve& curve, const Piece& piece, double t);

/// Per control point Q_i: the curve parameter and curve point associated with
/// it (Greville abscissa; Q_i itself at corners and end points) and the unit
/// normal N_i, consistently oriented to the left of the direction of travel
/// (rotate the tangent by +90°). At a corner N_i is the normalised sum of the
/// two one-sided normals (the corner ray direction of Solution 1), and
/// `corner_normals` holds both one-sided normals.
struct PointFrame {
  int piece = 0;        ///< piece index the point belongs to (the later one at a corner)
  double t = 0;         ///< its parameter in that piece
  Vec2 on_curve;        ///< the associated curve point
  Vec2 tangent;         ///< unit tangent (average at corners)
  Vec2 normal;          ///< unit left normal N_i
  bool is_corner = false;   ///< tagged corner, or end point of an open curve
  Vec2 normal_in, normal_out;  ///< one-sided normals (equal to `normal` unless a corner)
};
/// One frame per control point. Where the left normal from the Greville point
/// would not lie left of both legs of the control polygon at Q_i by at least
/// half the margin of the legs' bisector (sharp turns, unequal legs), the
/// bisector (the normalised sum of the legs' unit left normals) is used, so rays from Q_i along +-N_i always start into
/// the correct side and the quads next to each leg are never twisted. O(n).
std::vector<PointFrame> frames(const Curve& curve);

/// A sampled polyline of the curve (or of its control polygon) labelled
/// (curve, piece); `index` is the position along the curve (for the control
/// polygon: the index of the segment's first control point).
using Segment = distance::Segment;
/// The curve sampled with `per_span` points per knot span, as segments
/// labelled (curve_id, piece). O(n * per_span).
std::vector<Segment> sample(const Curve& curve, int curve_id, int per_span = 8);
/// The control polygon Q_0..Q_{n-1} (closed for closed curves) as segments,
/// labelled with the piece they belong to. These are the sites of the
/// Voronoi partition and distance transform: the control meshes are built on
/// the control polygon, so this is what must not overlap.
std::vector<Segment> control_polygon(const Curve& curve, int curve_id);

/// Unit vector, or {0,0} for the zero vector.
inline Vec2 normalized(Vec2 v) {
  const double n = norm(v);
  return n > 0 ? Vec2{v.x / n, v.y / n} : Vec2{};
}
/// Rotation by +90°.
inline Vec2 perp(Vec2 v) { return {-v.y, v.x}; }

}  // namespace surf2d::offset
