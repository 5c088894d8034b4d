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
//
// Sides (§8.1.2 "as with Cornsweet surfaces", chapter 7's §7.3.4, the code
// of cornsweet/apply.h): S is corrected per layer before it is applied. A
// side map of the layer's shading curves (their limit polylines, the edges
// the surfaces are drawn to) gives each pixel its nearest curve and the side
// of it its centre lies on. A pixel painted only by surfaces of other curve
// sides (a one-sided surface's anti-aliased edge across its curve, a mesh
// reaching past its curve) is zeroed, where its nearest curve is one of the
// surface's or lies within 2 px; an unpainted pixel within 3 px of a curve
// side that has a surface is filled bilinearly from the nearest pixels that
// side's surfaces painted along its row and column (up to 8 px away). Where
// a surface of the pixel's own side paints it, it keeps the sum of every
// surface's coverage-weighted S (the exact anti-aliasing of a two-sided
// jump). Chapter 7's anti-aliasing band is not applied (the surfaces'
// coverage already anti-aliases; the band would spread S across the curve
// again), nor its clipping guard (the range is kept per pixel, above).
#include <vector>

#include "core/errors.h"
#include "photo/photo.h"
#include "shading/drawing.h"
#include "shading/scene.h"

namespace surf2d::strokes {

/// What the side correction changed (all layers).
struct SideStats {
  long long wrong_side = 0;  ///< pixels zeroed: painted only by surfaces of another curve side
  long long filled = 0;      ///< unpainted pixels next to a curve side with a surface, filled
};

struct ShadeOverResult {
  photo::Photo image;
  long long limited = 0;  ///< pixels whose gain was limited to stay in range
  SideStats sides;
  Warnings warnings;
};

/// `correct_sides` false: the heights as rendered (no wrong-side zeroing, no fill).
ShadeOverResult shade_over(const photo::Photo& photo, shading::ShadingDrawing drawing,
                           const shading::SceneOptions& options = {}, bool correct_sides = true);

/// The luminance heights S of every layer of a rendered scene whose view is
/// [0, width] x [0, height] at width x height pixels (one pixel a drawing
/// unit), with the side correction above (`correct` false: scene.depth(l) as
/// it is). Pixels the correction leaves alone keep scene.depth(l)'s bits.
/// Costs per layer one EDT of the surfaces' bounding window (grown by 18 px)
/// and one more rasterisation of its luminance surfaces (their coverage, to
/// know which surfaces paint a pixel).
/// Throws ArgumentError for another view.
std::vector<std::vector<float>> side_corrected_heights(const shading::Scene& scene, bool correct = true,
                                                       SideStats* stats = nullptr);

/// shade_over() in steps, for a caller that keeps the scene (the viewer's
/// shading mode over a photo, viewer/shading_session.h): prepare_over()
/// makes the drawing's ground neutral (neutral_ground()) and returns the
/// rgb warning; the scene of that drawing, its view [0, W] x [0, H] at the
/// photo's W x H pixels, once rendered, goes to apply_over(), which gives
/// shade_over()'s image, counts and side stats (no warnings). Throws
/// ArgumentError for a scene of another size.
Warnings prepare_over(shading::ShadingDrawing& drawing);
ShadeOverResult apply_over(const photo::Photo& photo, const shading::Scene& scene, bool correct_sides = true);

/// Makes every layer's background and region fills mid grey (L* 50, opaque):
/// for callers that use only the drawing's heights (shade_over(), intrinsic
/// `add`), so that the scene's clipping avoidance, which works against the
/// drawing's own colours, lets heights of either sign through (up to 50).
void neutral_ground(shading::ShadingDrawing& drawing);

}  // namespace surf2d::strokes
