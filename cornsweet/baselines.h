#pragma once
// The baselines Cornsweet surfaces are compared with (dissertation §7.2,
// §7.4), all on the same log-luminance plane L = log10(1 + Y) and all applied
// through the same output (apply_log_gain(): chromaticity kept, xyY), so
// that they compare fairly. Each returns D = L_out - L.
//
// - Unsharp mask (Eq. 7.2): L' = (1 + lambda) L - lambda G_sigma * C with C = L,
//   i.e. D = lambda (L - G_sigma * L).
// - Trentacoste et al. 2012: the unsharp mask of an edge-aware smoothed
//   ("segmented") image C, D = lambda (C - G_sigma * C), so that texture is not
//   sharpened (the dissertation: "the unsharp mask will typically not produce
//   additional sharpening"; Eq. 7.2 with that C read literally would add
//   lambda (L - C), the texture, as well). C is OpenCV contrib's fast global
//   smoother (a WLS approximation, as Trentacoste et al. used Farbman et al.'s
//   WLS), guided by L*.
// - The fast local Laplacian filter (Paris et al. 2011, Aubry et al. 2014):
//   the Laplacian pyramid of the output is, per coefficient, that of the
//   image remapped around the coefficient's Gaussian-pyramid value g by
//   r_g(i) = i + lambda (i - g) exp(-(i - g)^2 / (2 sigma_r^2)) (Aubry et al.'s
//   smooth detail remapping: detail up to sigma_r amplified by 1 + lambda,
//   edges left alone); the remapping is sampled at K values of g and
//   interpolated. What a photographer's "clarity" slider does today.
#include "cornsweet/raster.h"

namespace surf2d::cornsweet {

/// D of the unsharp mask with Gaussian sigma (pixels).
Plane unsharp_mask(const Plane& L, double sigma, double lambda);

struct TrentacosteOptions {
  double smooth_lambda = 400;  ///< fast global smoother lambda
  double smooth_sigma = 8;     ///< its colour sigma, in L* units
};
/// D of Trentacoste et al.'s countershading; `lstar` guides the smoothing.
Plane trentacoste(const Plane& L, const Plane& lstar, double sigma, double lambda, const TrentacosteOptions& options = {});
/// The edge-aware smoothed image C it uses.
Plane trentacoste_base(const Plane& L, const Plane& lstar, const TrentacosteOptions& options = {});

struct LocalLaplacianOptions {
  double sigma_r = 0.1;  ///< detail / edge threshold in L units (0.1: a luminance ratio of about 1.26)
  int samples = 12;      ///< K, the remapping's samples of g over L's range
  int levels = 0;        ///< pyramid levels; 0: as many as the image allows
};
/// D of the fast local Laplacian filter.
Plane local_laplacian(const Plane& L, double lambda, const LocalLaplacianOptions& options = {});
/// The direct (slow) algorithm of Paris et al.: each output coefficient from
/// the pyramid of the whole image remapped around it. O(N^2); for tests on
/// small images.
Plane local_laplacian_reference(const Plane& L, double lambda, const LocalLaplacianOptions& options = {});

}  // namespace surf2d::cornsweet
