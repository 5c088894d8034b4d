#pragma once
// Shade and light drawn on intrinsic images (dissertation §8.2.2, Fig. 8.5):
// a photograph decomposed into reflectance R and shading S (as the MIT
// Intrinsic Images data set provides them, I = R S) is recomposed with a
// shading changed by shading curves (chapter 5, shading/):
//
//   replace  S' = the shading drawing rendered over the image (its regions,
//            background and shading curves; drawing units are pixels, the
//            view [0, W] x [0, H]), per channel in linear light;
//   add      S' = S with the drawing's height images added in CIELAB
//            lightness: L*(S') = L*(S) + sum of the luminance layers' S
//            (clamped to [0, 100], the one place a value can be cut; the
//            shading's colour is kept: each channel scales by Y(S') / Y(S)),
//            whose heights get shade_over()'s side correction (chapter 7's
//            wrong-side zeroing and fill per curve side, shade_photo.h;
//            `correct_sides` false: as rendered). Replace gets no
//            correction, by §8.2.2 / Fig. 8.5: S' is the drawing's picture
//            as chapter 5 renders it (the figure's middle column), used as
//            it is. The correction keeps an underlying picture untouched on
//            a curve's wrong side (§8.1.2: "adjusted, when it should have
//            been left untouched"); in replace nothing of S is kept, and the
//            picture's regions are bounded by the same curves and
//            anti-aliased by the same exact coverage as its surfaces, so
//            zeroing a surface's coverage across its curve (or filling past
//            its end) would only make S' differ from the drawing;
//
// and I' = R S' per linear channel. Samples are sRGB-encoded unless
// `linear` (files that hold linear light, as the MIT set's 16-bit PNGs do).
// R and S must have the same size; the output has R's layout (alpha kept).
#include "core/errors.h"
#include "photo/photo.h"
#include "shading/drawing.h"
#include "strokes/shade_photo.h"

namespace surf2d::strokes {

enum class IntrinsicMode { Replace, Add };

struct IntrinsicResult {
  photo::Photo image;    ///< R S'
  photo::Photo shading;  ///< S' (R's layout without alpha: 1 or 3 channels)
  Warnings warnings;
  int lightness_cut = 0;  ///< add: pixels whose L* left [0, 100] and were cut
  SideStats sides;        ///< add: what the side correction changed
};

/// Throws InputError when the sizes differ (naming both sources).
IntrinsicResult recompose(const photo::Photo& reflectance, const photo::Photo& shading, shading::ShadingDrawing drawing,
                          IntrinsicMode mode, bool linear = false, bool correct_sides = true);

}  // namespace surf2d::strokes
