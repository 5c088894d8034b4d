#pragma once
// Scene's per-layer state (internal: shared by scene.cpp, which builds and
// updates it, and scene_compose.cpp, which composes the layers' rows).
#include <vector>

#include "core/errors.h"
#include "offset/drawing.h"
#include "offset/offset.h"
#include "shading/raster.h"
#include "shading/regions.h"
#include "shading/scene.h"
#include "shading/surface.h"

namespace surf2d::shading {

struct Scene::LayerState {
  bool mesh_dirty = true, outline_dirty = true, flat_dirty = true;
  offset::OffsetResult result;
  offset::Drawing meshed;        ///< the layer's shading curves (role Curve)
  std::vector<int> mesh_index;   ///< meshed curve k is drawing curve mesh_index[k]
  std::vector<Surface> surfaces;
  std::vector<int> surface_mesh;  ///< surfaces[k] is result.meshes[surface_mesh[k]]
  std::vector<char> surface_dirty;
  std::vector<int> surface_reduced;
  std::vector<SurfaceRaster> rasters;
  std::vector<int> levels;
  std::vector<RegionOutline> outlines;
  RegionIndex region_index;
  FlatImage flat;
  std::vector<float> s_lum, s_rgb, s_col;
  bool rgb_zero = true;  ///< s_rgb and s_col are all zero (no rgb surface summed since they were)
  Window dirty;
  Warnings warnings;
  std::vector<int> speculated_levels;  ///< the curve levels speculate_flat() used (empty: none)
};

}  // namespace surf2d::shading
