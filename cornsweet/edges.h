#pragma once
// Boundary edges (dissertation §7.3.1) and their linking into pixel chains
// that meet at junctions.
//
// The dissertation used Hoiem et al.'s learned occlusion-boundary detector
// (MATLAB, ~5 minutes an image), which is not available (nor is a trained
// model for OpenCV contrib's structured-forest detector in Debian). What is
// used here is the best fast detector Debian ships: OpenCV's Canny with
// hysteresis on CIELAB after an edge-preserving smoothing (OpenCV contrib's
// fast global smoother, a WLS approximation, guided by the Lab image: it
// flattens texture but keeps region boundaries), the gradient of each pixel
// taken from the channel (L*, a*, b*) where it is largest, as OpenCV's own
// colour Canny does; then thinning, linking and pruning. It finds strong
// boundaries of lightness or colour, not occlusion boundaries as such:
// texture with strong contrast (text, stripes) is found as well, and faint
// boundaries are not. Its parameters are exposed, and the user's own edges
// (a binary image, or SVG paths) can replace it (cornsweet.h).
#include <vector>

#include "cornsweet/raster.h"
#include "core/types.h"

namespace surf2d::cornsweet {

struct EdgeOptions {
  /// Edge-preserving smoothing before the gradient: the fast global smoother's
  /// lambda (0: none) and its colour sigma in L* units.
  double smooth_lambda = 24;
  double smooth_sigma = 12;
  /// Canny hysteresis thresholds, as steps in CIELAB units (a step edge of
  /// that contrast in L*, a* or b*, after smoothing, reaches the threshold).
  double low = 3, high = 8;
  /// Chains shorter than this (pixels along the chain) are dropped unless
  /// both ends are junctions.
  int min_length = 40;
};

/// One-pixel-wide edge mask of the lightness plane `lstar` (L* in [0, 100]),
/// and, when given, the colour-opponent planes a* and b*. O(pixels). Throws
/// ArgumentError for an empty plane, planes of different sizes or bad options.
Mask detect_edges(const Plane& lstar, const EdgeOptions& options = {}, const Plane* a = nullptr,
                  const Plane* b = nullptr);

/// A chain of 8-connected edge pixels. `points` are the pixel centres in
/// order; an end at a junction is followed (or preceded) by the junction's
/// position itself, so chains meeting there share that end point exactly.
struct Chain {
  std::vector<Vec2> points;
  bool closed = false;         ///< a loop (no ends)
  int junction[2] = {-1, -1};  ///< junction index at the first / last point, or -1 (a free end)
  double length() const;       ///< along the points
};

struct EdgeNetwork {
  int width = 0, height = 0;
  std::vector<Chain> chains;
  std::vector<Vec2> junctions;  ///< positions (centroids of junction pixel clusters)
};

struct LinkOptions {
  int min_length = 40;  ///< see EdgeOptions::min_length
  /// Chains between two junctions shorter than this collapse (the two
  /// junctions become one).
  double bridge_length = 3;
};

/// Links a binary edge mask (any width; it is thinned first) into chains.
/// Pixels with three or more neighbours form junctions (8-connected clusters
/// of them are one junction); spurs shorter than min_length are pruned and a
/// junction left with two chains joins them into one. A loop that meets the
/// rest only at one junction is split in two at its middle (a junction of
/// degree 2), so every open chain has two distinct ends. O(pixels).
EdgeNetwork link_edges(const Mask& edges, const LinkOptions& options = {});

/// The mask of the chains' pixels (junction positions rounded).
Mask rasterize_chains(const EdgeNetwork& network);

}  // namespace surf2d::cornsweet
