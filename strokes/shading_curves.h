#pragma once
// Snapped strokes as shading curves (dissertation §8.1.2, Fig. 8.2): the
// edges an artist picked with edge strokes (their fitted B-splines, corners
// and junctions as chapter 7 fits them) written as a shading drawing
// (chapter 5, shading/drawing.h) over the photo, for the shading tools:
// `surf2d view CURVES.json` edits their profiles (extent, height, shape,
// colour), `surf2d shade CURVES.json --over PHOTO -o OUT` applies them.
//
// Each curve keeps the Cornsweet drawing's geometry (control points a
// quarter pixel inside the photo) and, per side and control point, the sign
// the pipeline decided (+1 on the brighter side): its height is sign x
// `height` (L* units), its extent `extent` (0: the §5.4 default, 3 % of the
// photo's diagonal); free ends that fade in the Cornsweet drawing fade here
// too (extent and height 0). The profile's shape is the §5.4 bevel. Barrier
// strokes are not carried over (the shading drawing has no pixel masks).
// `shade --over` applies chapter 7's wrong-side correction and fill against
// these curves (strokes/shade_photo.h), not against the edge chains they
// were fitted to, which the drawing does not carry (docs/strokes.md).
#include "shading/drawing.h"
#include "strokes/strokes.h"

namespace surf2d::strokes {

struct ShadingCurveOptions {
  double height = 20;  ///< L* at the curve on the brighter side (the darker side gets -height)
  double extent = 0;   ///< pixels; 0: 3 % of the photo's diagonal
};

/// The curves of a stroke-driven result (enhance() or Pipeline::run() with
/// lambda > 0) as a one-layer shading drawing over [0, width] x [0, height].
/// Throws InputError when the result has no curves (no stroke found an edge)
/// or no Cornsweet drawing (lambda 0: the sides' signs were not decided).
shading::ShadingDrawing shading_curves(const Result& result, int width, int height,
                                       const ShadingCurveOptions& options = {});

}  // namespace surf2d::strokes
