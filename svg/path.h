#pragma once
// SVG path geometry as chains of cubic Bézier segments.
//
// Every path command becomes cubics: lines (L, H, V, Z) get control points at
// 1/3 and 2/3 of the line, quadratics (Q, T) are degree-elevated exactly, and
// elliptical arcs (A) are approximated per SVG 2's implementation notes
// (endpoint to centre parameterisation, out-of-range radii scaled up) by one
// cubic per at most `arc_segment_degrees` of sweep with handles of length
// 4/3 tan(Δ/4). For Δ <= 90° the distance of the cubic from the true
// ellipse is at most kArcRelativeError times the larger radius (the unit
// circle's error, 2.7e-4 at 90°, stretched by the ellipse's axes); halving the
// segment angle divides it by about 64. The end points and end tangents of
// every arc segment are exact. Each segment remembers the command it came
// from, so consumers can tell lines and corners from smooth joins.
#include <string>
#include <string_view>
#include <vector>

#include "core/types.h"
#include "svg/transform.h"

namespace surf2d::svg {

/// Bound of the distance between an arc and its cubic approximation, relative
/// to the larger radius, for segments of at most 90° (measured: 2.7253e-4).
inline constexpr double kArcRelativeError = 2.73e-4;

/// The command a segment came from.
enum class SegmentSource : unsigned char {
  Line,       ///< L, l, H, h, V, v (and the implicit lines after M)
  Close,      ///< the closing line of Z / z (absent when the path is already at its start)
  Cubic,      ///< C, c, S, s
  Quadratic,  ///< Q, q, T, t (degree-elevated)
  Arc,        ///< A, a (one of the cubics approximating the arc)
};

struct Cubic {
  Vec2 p0, p1, p2, p3;
  SegmentSource source = SegmentSource::Cubic;
  /// The index of the path command (0-based, counting every command letter
  /// and every implicit repetition) this segment came from; arcs give several
  /// segments the same index.
  int command = 0;
  friend bool operator==(const Cubic&, const Cubic&) = default;
};

/// A cubic whose control points lie on the line p0-p3 at 1/3 and 2/3.
Cubic line_cubic(Vec2 a, Vec2 b, SegmentSource source = SegmentSource::Line);

/// Position and first / second derivative of a cubic at t in [0, 1].
Vec2 evaluate(const Cubic& c, double t);
Vec2 derivative(const Cubic& c, double t);
Vec2 second_derivative(const Cubic& c, double t);

/// A subpath: segments joined end to start.
struct Subpath {
  Vec2 start;                   ///< the moveto point
  std::vector<Cubic> segments;  ///< segments[k].p3 == segments[k+1].p0
  bool closed = false;          ///< ended by Z (the last segment ends at `start`)
  Vec2 end() const { return segments.empty() ? start : segments.back().p3; }
};

struct Path {
  std::vector<Subpath> subpaths;
  bool empty() const;  ///< no segment in any subpath
  int segment_count() const;
};

struct PathOptions {
  /// Current point before the first command (mesh-gradient stop paths
  /// continue from the previous corner).
  Vec2 start{0, 0};
  /// Allow the data to begin with a command other than M/m (SVG 2 mesh
  /// gradient stop paths: "c 25,-25 75,25 100,0"). The first subpath then
  /// starts at `start`.
  bool implicit_start = false;
  /// Largest sweep per arc segment, in (0, 90].
  double arc_segment_degrees = 90;
};

/// Parses path data (the `d` attribute): every command of SVG 1.1/2 (M, L,
/// H, V, C, S, Q, T, A, Z, absolute and relative, implicit repetitions, M
/// followed by implicit L, compact numbers "1.5.5", compact arc flags
/// "a1 1 0 1010 10"). S and T reflect the previous control point only after
/// C/S (resp. Q/T), as specified. A zero-length arc is omitted, an arc with a
/// zero radius is a line, negative radii are used as absolute values.
/// Subpaths without segments (a lone moveto) are kept (`segments` empty).
/// Strict: unlike a browser, which draws up to the first error, anything
/// malformed throws SyntaxError naming the character position and what was
/// expected (an empty or all-blank `d` gives an empty Path).
Path parse_path_data(std::string_view d, const PathOptions& options = {});

/// The cubics of the arc from `from` to `to` with radii (rx, ry), x-axis
/// rotation in degrees, large-arc and sweep flags (SVG 2 §9.5 and its
/// implementation notes). Empty when from == to; a line when a radius is 0.
std::vector<Cubic> arc_to_cubics(Vec2 from, double rx, double ry, double x_axis_rotation, bool large_arc,
                                 bool sweep, Vec2 to, double segment_degrees = 90);

/// Geometry of the basic shapes, as SVG 2 §10 defines their equivalent
/// paths (rect: clockwise from (x + rx, y), corners as quarter arcs with rx,
/// ry already resolved and clamped by the caller; ellipse: clockwise from
/// (cx + rx, cy) in four quarter arcs).
Path rect_path(double x, double y, double width, double height, double rx, double ry);
Path ellipse_path(double cx, double cy, double rx, double ry);
Path polyline_path(const std::vector<Vec2>& points, bool closed);

/// Every point transformed (exact for cubics: they are affine invariant).
Path transformed(const Path& path, const Transform& t);
Subpath transformed(const Subpath& sub, const Transform& t);

/// Exact bounding box of the curves (derivative roots), empty for an empty path.
Box2 bounds(const Path& path);
/// The signed area enclosed by the subpath closed by a straight
/// line from its end to its start (exact: Gauss-Legendre on the polynomial
/// integrand). > 0 when counter-clockwise in a y-up frame (clockwise on a
/// y-down screen).
double signed_area(const Subpath& sub);
/// Points along the subpath, the curve within `tolerance` of the polyline
/// (adaptive subdivision on the control polygon's flatness). Starts with the
/// start point; a closed subpath ends with it again.
std::vector<Vec2> flatten(const Subpath& sub, double tolerance);

/// Path data with absolute M / C / Z only (shortest round-trip numbers), for
/// writing and debugging.
std::string to_path_data(const Path& path);

/// Parses a list of numbers (polygon/polyline `points`, viewBox): separated
/// by white space and/or commas. Throws SyntaxError.
std::vector<double> parse_number_list(std::string_view text);

}  // namespace surf2d::svg
