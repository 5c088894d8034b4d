#pragma once
// Internal (not installed): what the local per-pixel stages keep between runs
// of strokes::Pipeline (incremental.h declares it, incremental_stages.cpp
// fills it, incremental.cpp holds one per pipeline).
#include <cstdint>
#include <vector>

#include "strokes/incremental.h"

namespace surf2d::strokes::detail {

namespace cs = cornsweet;

struct LocalState {
  bool valid = false;
  cs::DepthImage raw;                          // D, owner, coverage as rendered (before the finish)
  cs::SurfaceMesh mesh;                        // the tessellation rendered
  std::vector<cs::CornsweetSurface> surfaces;  // its surfaces
  std::vector<std::uint8_t> flags;             // per pixel: finish_depth_rect's bits, 8 barrier wall
  long long positive = 0, negative = 0;        // the faces' triangle orientations
  /// The kept surfaces' curve numbers -> this run's (-1: the curve is gone):
  /// curves keep their chain when an earlier stroke goes (Pipeline::run_stages).
  std::vector<int> curve_map;
};

}  // namespace surf2d::strokes::detail
