#pragma once
// Stroke-driven artistic image processing (dissertation chapter 8): the
// Cornsweet pipeline of chapter 7 (cornsweet/) driven by the artist's
// strokes (stroke_set.h) instead of an edge detector.
//
//   photo -> linearize -> edge strokes -> chains (edge_strokes.h: thinning,
//   snapping, junctions) -> curves (cornsweet's fitting, §7.3.2, corners as
//   triple knots) -> signs on the channel's plane -> drawing + barrier
//   strokes (Solution 1's case iii: the boundary of their pixels) -> control
//   meshes -> textureness with the texture strokes added before scaling ->
//   heights (λ, σ, w global) -> NURBS surfaces -> D -> wrong side, fill,
//   anti-aliasing -> D = 0 on barrier pixels -> the channel (channels.h).
//
// Texture strokes, as settled here: the raw textureness R (before its
// quantile scaling to [1, 1.2]) gets strength x (q99 - q1) added under a
// stroke, where q1, q99 are the quantiles of R *without* the strokes, so
// that the scaling, and T everywhere off the strokes, are what they would
// be without them. A stroke of strength 1 puts T at its top, 1.2, under it
// (z_{i,1} = s log10(1 + λ) T_{M_i} is raised by 1.2 / T where M_i lies
// under the stroke); -1 puts it at its bottom, 1.
#include <vector>

#include "cornsweet/cornsweet.h"
#include "core/errors.h"
#include "photo/photo.h"
#include "strokes/channels.h"
#include "strokes/edge_strokes.h"
#include "strokes/stroke_set.h"

namespace surf2d::strokes {

struct Options {
  /// fit, texture, surface (λ = lambda, σ = extent, w = weight), apply,
  /// threads: as for the automatic pipeline. edges / link are unused.
  cornsweet::Options cornsweet;
  EdgeStrokeOptions edges;
  Channel channel = Channel::Luminance;
};

struct Result {
  /// Every intermediate, as cornsweet::enhance() keeps them; `edges` is the
  /// mask of the snapped chains, `texture` T with the texture strokes.
  cornsweet::Result r;
  /// Per chain of r.network: the index of its edge stroke in the set.
  std::vector<int> chain_stroke;
  /// Per stroke of the set: its skeleton before snapping (edge strokes).
  std::vector<cornsweet::EdgeNetwork> skeletons;
  /// The union of the barrier strokes' pixels (0/1 per pixel).
  std::vector<std::uint8_t> barrier;
  long long barrier_zeroed = 0;  ///< pixels of barrier strokes whose D was set to 0
};

/// The barrier pixels' boundary as segments (pixel edges between a barrier
/// pixel and a non-barrier one inside the photo; none along its border),
/// collinear runs merged: what Solution 1's rays stop at. The horizontal
/// ones row by row from the top (left to right), then the vertical ones
/// column by column from the left (top to bottom). O(pixels), one pass in
/// memory order per direction; none at all for a mask without a barrier
/// pixel.
std::vector<std::pair<Vec2, Vec2>> barrier_segments(const std::vector<std::uint8_t>& mask, int width, int height);

/// Runs the pipeline on an upright photo. Throws ArgumentError for bad
/// options, InputError when the strokes are not the photo's size or the
/// channel does not exist in the photo (chroma of a grey photo).
Result enhance(const photo::Photo& input, const StrokeSet& strokes, const Options& options = {});

/// The same with chapter 7's detected edges instead of edge strokes (no
/// barriers, no texture strokes, white halos): the channels of chapter 8 on
/// the automatic pipeline. `options.cornsweet.edges` / `link` apply.
Result enhance_detected(const photo::Photo& input, const Options& options = {});

}  // namespace surf2d::strokes
