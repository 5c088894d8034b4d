#pragma once
// Fitting the control polygon of a subdivision curve (shading/curve_geometry.h)
// to a curve given as cubic Bézier segments (an SVG path piece). Least
// squares on samples by arc length, two rounds of parameter correction
// (Newton projection of the samples onto the fitted curve), and control
// points added until the fitted curve stays within `tolerance` of the target
// (checked both ways on dense samples) and, at `levels` subdivision steps,
// its polyline's chords stay within `chord_tolerance` of the curve.
#include <vector>

#include "core/types.h"
#include "svg/path.h"

namespace surf2d::shading {

struct FitOptions {
  double tolerance = 1e-3;        ///< largest distance target <-> fitted curve
  double chord_tolerance = 0;     ///< largest chord sagitta at `levels` (0: no check)
  int levels = 2;
  int max_points = 4096;          ///< the fit stops here (error reported)
};

struct FitResult {
  /// Open: P_0 .. P_n with P_0 and P_n the target's end points; closed:
  /// the periodic control points (at least 3).
  std::vector<Vec2> points;
  double error = 0;  ///< the measured distance bound
  bool converged = true;
};

/// Open fit (the ends are fixed points, as tagged corners and curve ends
/// are), or periodic when `closed` (the segments form a loop without
/// corners). A straight target gives two points.
FitResult fit_subdivision_curve(const std::vector<svg::Cubic>& segments, bool closed, const FitOptions& options);

/// The limit curve of an open (phantom ends) or periodic control polygon at
/// parameter u in [0, n] (open, n = points - 1) or [0, n) (periodic, n = points).
Vec2 subdivision_curve_point(const std::vector<Vec2>& points, bool closed, double u);

}  // namespace surf2d::shading
