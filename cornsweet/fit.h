#pragma once
// B-spline fitting of edge chains (dissertation §7.3.2): control points Q_i
// are edge pixels of high Medioni–Yasumoto curvature and displacement, spaced
// 10 to 20 edge pixels apart; corners (triple knots, C0) where the cubic
// B-spline stays more than 1 pixel from the edge.
//
// The corner test, as settled here. The dissertation tags the Q_i whose curve
// point lies furthest (> 1 px) from the edge, repeatedly. At the spacing of
// 10-20 pixels that also tags smooth arcs: the uniform cubic B-spline lies
// inside an arc of radius r by about s^2 / (6 r), more than a pixel for
// r < 66 px at s = 20. A corner's displacement shrinks linearly with the
// spacing (|Q_{i-1} - 2 Q_i + Q_{i+1}| / 6), an arc's quadratically. So a
// Q_i that fails the 1-pixel test is tagged only when the same measure taken
// with the edge pixels at half the spacing, doubled, still fails it;
// otherwise the gaps on both sides are halved (down to min_spacing / 2) and
// the test repeats; a point whose deviation stays an arc's at that spacing is
// not a corner. Corners of about 35 degrees and more are found at the default
// spacing; arcs are followed with denser control points. Finally the
// control points (corners and ends excepted) are moved along the normal so
// that the spline passes through the chain at their Greville points (a few
// Jacobi steps of Q_i += ((D_i - C(t_i)) . N_i) N_i), which removes the
// approximating spline's shrinkage.
//
// Control points are the chain's pixels after a light smoothing along the
// chain (a Gaussian of 1 px). On raw pixel positions the Medioni–Yasumoto
// measures, taken between neighbouring pixels, are highest at the pixels
// noise and rounding push furthest out, so the spline would be pulled to
// them; the smoothing moves a circle of radius r inwards by about 1/(2r) px
// and a right-angled corner by under half a pixel.
#include <vector>

#include "cornsweet/edges.h"
#include "offset/curve.h"

namespace surf2d::cornsweet {

struct FitOptions {
  double curvature = 0.4;     ///< Medioni–Yasumoto curvature threshold
  double displacement = 0.2;  ///< Medioni–Yasumoto displacement threshold (pixels)
  int min_spacing = 10;       ///< edge pixels between control points, at least
  int max_spacing = 20;       ///< ... and at most
  double corner_tolerance = 1.0;  ///< pixels (the 1-pixel test)
  /// The chain is smoothed along itself by a Gaussian of this many pixels
  /// before the measures are taken and the control points placed (0: none;
  /// ends stay where they are). See below.
  double smoothing = 1.0;
  /// Jacobi iterations moving the control points along the curve's normal so
  /// that the spline passes through the chain at their Greville points (0:
  /// control points stay on the chain; the spline then lies about s^2 / (6 r)
  /// inside arcs).
  int adjust_iterations = 4;
};


/// The chain with every point (ends excepted) replaced by the Gaussian-
/// weighted mean of its neighbours along the chain (sigma in chain steps;
/// near the ends of open chains the window shrinks symmetrically).
Chain smooth_chain(const Chain& chain, double sigma);

/// Medioni–Yasumoto measures at point i of a pixel chain (neighbours i-1,
/// i+1; wrapping for closed chains; 0 at the ends of open ones).
double my_curvature(const std::vector<Vec2>& p, int i, bool closed);
double my_displacement(const std::vector<Vec2>& p, int i, bool closed);

/// A fitted curve: the B-spline of offset/curve.h (open uniform, or uniform
/// periodic when closed; corners are triple knots) plus, per control point,
/// the index of its edge pixel in the chain.
struct FittedCurve {
  offset::Curve curve;
  std::vector<int> chain_index;
  int chain = -1;  ///< index in the EdgeNetwork
  bool junction[2] = {false, false};  ///< the first / last point is a junction (from the chain)
};

/// Fits one chain. Open chains keep their end points (so chains meeting at a
/// junction still meet). Chains too short for the spacing get their end
/// points only (a line), or for closed chains at least three points.
/// O(n) for a chain of n pixels (plus O(n) per corner round).
FittedCurve fit_chain(const Chain& chain, const FitOptions& options = {});

/// Rounds the control points to multiples of 1/256 pixel. Smoothing and the
/// adjustment leave straight edges collinear only up to rounding (x =
/// 119.49999999999994, 119.5, ...); CGAL's segment Delaunay graph, under
/// Solution 1, has been seen to divide by zero (SIGFPE) on such nearly
/// collinear polygons, and never on exactly collinear ones.
void snap_points(FittedCurve& fc);

/// The adjustment of FitOptions::adjust_iterations on a fitted curve whose
/// control points sit on `chain` (the smoothed chain; corners and ends stay).
void adjust_to_chain(FittedCurve& fc, const Chain& chain, int iterations);

/// Distance from p to the chain's polyline between chain indices a and b
/// (inclusive, wrapping for closed chains).
double distance_to_chain(const Chain& chain, Vec2 p, int a, int b);

}  // namespace surf2d::cornsweet
