#pragma once
// Shading curves on a photograph (dissertation §8.1.2, Fig. 8.2): a shading
// drawing (chapter 5, shading/) whose units are the photo's pixels, its
// luminance heights added to the photo: per pixel the heights S of every
// layer's luminance surfaces are summed (L* units) and the photo's CIELAB
// lightness raised by them at fixed chromaticity (linear RGB scaled by one
// factor, so hue and saturation stay): L*' = L* + S, Y' = Y(L*'), k = Y' / Y.
// Where k would push a channel past its top (or L*' leaves [0, 100]) it is
// limited there, and the limited pixels are counted; pixels with S = 0 keep
// their samples bit for bit, alpha is never touched. The drawing's regions
// and backgrounds are not painted (the photo is the picture; they are made
// mid grey, L* 50, for the scene's clipping avoidance, so heights of up to
// +-50 pass it), and surfaces composed in rgb are not applied (warned).
#include "core/errors.h"
#include "photo/photo.h"
#include "shading/drawing.h"
#include "shading/scene.h"

namespace surf2d::strokes {

struct ShadeOverResult {
  photo::Photo image;
  long long limited = 0;  ///< pixels whose gain was limited to stay in range
  Warnings warnings;
};

ShadeOverResult shade_over(const photo::Photo& photo, shading::ShadingDrawing drawing,
                           const shading::SceneOptions& options = {});

/// Makes every layer's background and region fills mid grey (L* 50, opaque):
/// for callers that use only the drawing's heights (shade_over(), intrinsic
/// `add`), so that the scene's clipping avoidance, which works against the
/// drawing's own colours, lets heights of either sign through (up to 50).
void neutral_ground(shading::ShadingDrawing& drawing);

}  // namespace surf2d::strokes
