#pragma once
// From the edge network to the curves of the drawing: every chain fitted
// (fit.h, in parallel), then made valid for Solution 1. offset/ refuses
// crossing curves, and fitting two edges that run a pixel or two apart can
// make their B-splines (or control polygons) cross. Such crossings are
// removed locally: first by halving the control-point spacing around them
// (twice), then by making the curve there the polyline through its edge
// pixels (all of them control points, tagged as corners: distinct chains'
// pixel polylines never cross), and only as a last resort by dropping the
// shorter curve of a pair. The counts are reported.
#include <vector>

#include "cornsweet/edges.h"
#include "cornsweet/fit.h"
#include "core/errors.h"
#include "offset/drawing.h"

namespace surf2d::cornsweet {

struct CurveSet {
  std::vector<FittedCurve> curves;  ///< one per kept chain (FittedCurve::chain names it)
  int densified = 0;                ///< crossing repairs by denser control points
  int polylines = 0;                ///< ... by the pixel polyline
  int dropped = 0;                  ///< curves dropped: their crossings could not be removed
};

/// Fits every chain of `network` and removes crossings as described above.
/// O(total chain length) plus O(s log s) per repair round (s sampled segments).
CurveSet fit_network(const EdgeNetwork& network, const FitOptions& options = {}, bool parallel = true);

/// A drawing of the curves (boundary curves, both sides, default attributes)
/// over the image domain [0, width] x [0, height].
offset::Drawing curves_drawing(const std::vector<FittedCurve>& curves, int width, int height);

}  // namespace surf2d::cornsweet
