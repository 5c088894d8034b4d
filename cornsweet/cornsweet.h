#pragma once
// Selective contrast enhancement with Cornsweet surfaces (dissertation §7.3):
// the whole pipeline, with every intermediate kept for measures, plots and
// --debug, and the time of every stage.
//
//   photo -> linearize (color.h) -> edges (edges.h; or the user's) -> chains
//   -> curves (fit.h, curves.h) -> signs -> drawing -> control meshes
//   (Solution 1, offset/) -> heights (textureness.h, surfaces.h) -> NURBS
//   surfaces -> tessellation -> D (render_depth) -> wrong side, fill,
//   anti-aliasing, guard (apply.h) -> output in xyY (color.h)
//
// The stages are the free functions of those headers; enhance() runs them in
// order. To recompute one edge's part (chapter 8), call them directly on the
// kept intermediates.
#include <array>
#include <chrono>
#include <string>
#include <vector>

#include "cornsweet/apply.h"
#include "cornsweet/color.h"
#include "cornsweet/curves.h"
#include "cornsweet/edges.h"
#include "cornsweet/fit.h"
#include "cornsweet/surfaces.h"
#include "cornsweet/textureness.h"
#include "core/errors.h"
#include "photo/photo.h"

namespace surf2d::cornsweet {

struct Options {
  EdgeOptions edges;
  LinkOptions link;
  FitOptions fit;
  TextureOptions texture;
  SurfaceOptions surface;
  ApplyOptions apply;
  int threads = 0;  ///< every stage's: 0 all cores, 1 serial, K threads (core/parallel.h); the same output for any
};

/// Edges given by the user instead of the detector: a binary edge image (any
/// width; thinned), or chains (e.g. from SVG paths), in image coordinates.
struct UserEdges {
  const Mask* mask = nullptr;
  const EdgeNetwork* chains = nullptr;
};

/// Wall-clock milliseconds per stage (and, in `cpu`, the process's CPU
/// milliseconds, all threads: on a loaded machine the wall clock says little).
struct StageTimes {
  double linearize = 0, edges = 0, link = 0, fit = 0, textureness = 0, signs = 0, solution1 = 0, heights = 0,
         tessellate = 0, render = 0, finish = 0, output = 0;
  std::array<double, 12> cpu{};  ///< per stage, in the order of list()
  double total() const {
    return linearize + edges + link + fit + textureness + signs + solution1 + heights + tessellate + render + finish +
           output;
  }
  double total_cpu() const;
  /// "name ms" pairs in pipeline order.
  std::vector<std::pair<std::string, double>> list() const;
};

/// The clock of the stages: lap(i) returns the wall milliseconds since the
/// last lap (or construction) and adds the process CPU milliseconds to
/// (*cpu)[i].
class StageClock {
 public:
  explicit StageClock(std::array<double, 12>* cpu);
  double lap(int index);

 private:
  std::array<double, 12>* cpu_;
  std::chrono::steady_clock::time_point t_;
  double c_;
};

struct Result {
  photo::Photo output;
  LinearImage image;
  Mask edges;               ///< the edge image (detected or given), one pixel wide
  EdgeNetwork network;
  CurveSet curves;
  offset::Drawing drawing;
  offset::OffsetResult meshes;
  Plane texture;            ///< T, in [1, 1.2]
  std::vector<CornsweetSurface> surfaces;
  DepthImage depth;         ///< D after finish_depth()
  ApplyStats stats;
  StageTimes times;
  Warnings warnings;
};

/// Enhances an upright photo (apply_orientation() first). Alpha is passed
/// through untouched. Throws ArgumentError for bad options.
Result enhance(const photo::Photo& input, const Options& options = {}, const UserEdges& user = {});

}  // namespace surf2d::cornsweet
