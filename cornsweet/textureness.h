#pragma once
// Textureness (Bae et al. 2006; dissertation §7.3.3): the cross-bilateral
// filter of |Laplacian of I| guided by I, here I = L = log10(1 + Y), with
// sigma_s = 4 px and sigma_r = 0.5 (in L units: log10(1 + Y) spans 0..2),
// scaled to [1, 1.2]. High where the image has fine detail that masks added
// contrast (visual masking), without bleeding across edges.
//
// The filter is a bilateral grid (Paris & Durand 2006; Chen et al. 2007):
// trilinear splatting into cells of sigma_s x sigma_s x sigma_r, a [1 4 6 4 1]
// blur per axis, trilinear slicing. O(pixels + cells). OpenCV's exact
// jointBilateralFilter and its adaptive-manifold approximation took 3.3 s and
// 1.4 s on a 1.2 MP photograph; the grid takes a few tens of ms, within about
// 10 % (RMS, relative) of the exact filter (tests/cornsweet).
#include "cornsweet/raster.h"

namespace surf2d::cornsweet {

struct TextureOptions {
  double sigma_s = 4;    ///< spatial sigma, pixels
  double sigma_r = 0.5;  ///< range sigma, in units of the guide
  double low = 1, high = 1.2;  ///< the output range
  /// The raw textureness between these quantiles maps linearly to [low,
  /// high] (clamped): a min-max scaling would hand the whole range to a few
  /// outliers.
  double quantile_low = 0.01, quantile_high = 0.99;
};

/// Cross-bilateral filter of `src` guided by `guide` (same size), by the grid.
Plane cross_bilateral(const Plane& guide, const Plane& src, double sigma_s, double sigma_r, int threads = 0);
/// The exact filter (window of 3 sigma_s), for tests. O(pixels sigma_s^2).
Plane cross_bilateral_exact(const Plane& guide, const Plane& src, double sigma_s, double sigma_r);

/// Textureness of the log-luminance plane L, scaled to [low, high]:
/// scale_textureness(textureness_raw(L), texture_scale(raw)).
/// `threads` (here and above): core/parallel.h; the same planes for any.
Plane textureness(const Plane& L, const TextureOptions& options = {}, int threads = 0);

/// The stages of textureness(), for callers that change the raw measure
/// before it is scaled (chapter 8's texture strokes, strokes/): the filtered
/// |Laplacian| of L; the linear map of its quantiles onto [low, high] (raw
/// value `low` maps to options.low, `low + span` to options.high); the map
/// applied in place (clamped).
struct TextureScale {
  float low = 0, span = 1;
};
Plane textureness_raw(const Plane& L, const TextureOptions& options = {}, int threads = 0);
TextureScale texture_scale(const Plane& raw, const TextureOptions& options = {});
void scale_textureness(Plane& raw, const TextureScale& scale, const TextureOptions& options = {},
                       int threads = 0);

}  // namespace surf2d::cornsweet
