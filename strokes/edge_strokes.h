#pragma once
// Edge strokes (dissertation §8.1.1): from a thick stroke to the image edge
// it covers, as a chain of the edge network that chapter 7's fitting takes.
//
//   1. the stroke's mask is thinned to a one-pixel skeleton (Zhang-Suen, by
//      cornsweet's link_edges, which links it into chains; spurs shorter
//      than half the stroke's width pruned). OpenCV's ximgproc::thinning is
//      the same algorithm but is not used: libopencv_ximgproc loads about
//      100 more libraries (imgcodecs, dnn, GDAL, ...), 45 MiB resident, into
//      every surf2d process;
//   2. the skeleton is snapped to the strongest gradient inside the stroke,
//      as an active contour is moved along the gradient: in each of
//      `iterations` (3) rounds every point moves along its normal (offsets
//      of 0.5 px, as far as the stroke reaches), the offsets chosen together
//      by dynamic programming (Amini et al.'s active contour): the largest
//      sum of gradient magnitude minus `smoothness` x the squared difference
//      of neighbouring offsets, neighbours at most 0.5 px apart, so the chain
//      follows one edge instead of jumping between the edges a thick stroke
//      covers; sub-pixel by a parabola; then resampled at 1 px;
//   3. free ends where the step across the chain is below `min_contrast`
//      are trimmed (the stroke ran on past the edge); a chain whose median
//      step is below it lies over no edge: it is dropped with a warning;
//   4. where the chain comes within `junction_distance` of an edge of an
//      earlier stroke it is split, and so is the earlier edge: both end at
//      one point of the earlier edge, a junction (an overlap becomes one
//      junction, a crossing four chains meeting there).
//
// The gradient is that of L*, a* and b* after a Gaussian of 1 px, the
// largest of the three per pixel (as cornsweet's detector takes it); the
// step is measured in the same units (CIELAB), `contrast_reach` px to each
// side of the chain.
#include <cstdint>
#include <string>
#include <vector>

#include "cornsweet/color.h"
#include "cornsweet/edges.h"
#include "core/errors.h"
#include "strokes/stroke_set.h"

namespace surf2d::strokes {

struct EdgeStrokeOptions {
  int iterations = 3;
  double min_contrast = 3;      ///< CIELAB units; cornsweet's detector's low threshold
  double contrast_reach = 3;    ///< px to each side where the step is measured
  double junction_distance = 1.5;
  /// The contour's stiffness: the penalty per px^2 of offset difference
  /// between neighbouring points, against the gradient normalised to 1.
  double smoothness = 1.0;
};

/// The smoothed L*, a*, b* planes and the gradient magnitude (largest of the
/// three), per pixel, computed inside `box` (photo pixels; empty: the whole
/// photo) and a 12-pixel margin, 0 elsewhere: the values there equal those
/// of the whole photo's. O(pixels of the box).
struct EdgeField {
  cornsweet::Plane L, a, b;
  cornsweet::Plane gradient;
};
EdgeField edge_field(const cornsweet::LinearImage& image, const Box2& box = {});
/// The bounding box of the edge strokes of a set (empty: none).
Box2 edge_stroke_box(const StrokeSet& set);

/// The skeleton chains of one stroke (steps 1), in photo pixels; chains of
/// one stroke meeting at a junction share its index in `junctions`.
cornsweet::EdgeNetwork stroke_skeleton(const Stroke& stroke, int width, int height);

/// A stroke's pixels as a bitmap over its bounding box.
struct StrokeMask {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  std::vector<std::uint8_t> on;
  explicit StrokeMask(const Stroke& stroke, int image_width);
  bool inside(int x, int y) const {
    return x >= x0 && y >= y0 && x < x0 + width && y < y0 + height && on[std::size_t(y - y0) * width + (x - x0)];
  }
};

/// Step 2 on one chain: the moved points, resampled at 1 px (open chains
/// keep their first and last point as ends; closed ones stay closed).
std::vector<Vec2> snap_chain(const cornsweet::Chain& chain, const EdgeField& field, const StrokeMask& mask,
                             const EdgeStrokeOptions& options);

/// The polyline resampled at `spacing` along its length (ends kept; a closed
/// one is sampled around the loop, its first point kept).
std::vector<Vec2> resample(const std::vector<Vec2>& points, bool closed, double spacing = 1.0);

/// The step across the chain at each point (CIELAB units, the largest channel).
std::vector<double> chain_contrast(const std::vector<Vec2>& points, bool closed, const EdgeField& field,
                                   double reach);

struct EdgeStrokeResult {
  cornsweet::EdgeNetwork network;  ///< every edge stroke's chains, split at junctions
  std::vector<int> chain_stroke;   ///< per chain of `network`: its stroke's index in the set
  /// Per edge stroke (by stroke index; empty for other roles): the skeleton
  /// before snapping, for --debug pictures.
  std::vector<cornsweet::EdgeNetwork> skeletons;
  Warnings warnings;
};

/// Steps 1-4 for every edge stroke of `set`, in the set's order:
/// join_edge_strokes() of every edge stroke's snap_edge_stroke().
EdgeStrokeResult edge_network(const StrokeSet& set, const EdgeField& field, const EdgeStrokeOptions& options = {});

/// Steps 1-3 of one edge stroke: they depend on the stroke, the field and
/// the options only (not on the other strokes), so a caller that keeps them
/// per stroke (the viewer's Cornsweet mode, strokes/incremental.h) redoes
/// only a new stroke's. O(stroke pixels).
struct SnappedStroke {
  cornsweet::EdgeNetwork skeleton;          ///< before snapping
  std::vector<std::vector<Vec2>> lines;     ///< the snapped, trimmed chains
  std::vector<bool> closed;                 ///< per line
  /// Why no line came out (empty when some did): "too short to follow an
  /// edge ..." or "lies over no edge ..."; join_edge_strokes() prefixes the
  /// file and the stroke's number.
  std::string problem;
};
SnappedStroke snap_edge_stroke(const Stroke& stroke, int width, int height, const EdgeField& field,
                               const EdgeStrokeOptions& options = {});

/// Step 4 and the network: the snapped strokes (`snapped[i]` of stroke i of
/// `set`; entries of other roles are ignored) split against the earlier
/// strokes' edges, in the set's order. O(lines x earlier lines' points).
EdgeStrokeResult join_edge_strokes(const StrokeSet& set, const std::vector<const SnappedStroke*>& snapped,
                                   const EdgeStrokeOptions& options = {});

}  // namespace surf2d::strokes
