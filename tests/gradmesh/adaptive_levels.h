#pragma once
// Shared by the adaptive rendering tests (test_adaptive*.cpp): a refined
// level with adjacency and its xy + colour values, and a screen map with
// tight tolerances.
#include <vector>

#include "subdivide/refiner.h"
#include "subdivide/tessellate.h"

namespace surf2d::adaptive_test {

// Level 2 of a mesh by the ternary scheme, with adjacency, and its xy + colour values.
struct LevelValues {
  Level level;
  std::vector<double> values;  // 5 per vertex
};
inline LevelValues level_values(const Mesh& m, int levels) {
  RefineOptions ro;
  ro.levels = levels;
  Refiner r(m, ro);
  LevelValues lv;
  lv.level = r.level_with_adjacency(levels);
  const std::vector<double> xy = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, levels);
  const std::vector<double> rgb = r.evaluate(Channel::Color, Refiner::control_colors(m), 3, levels);
  for (int v = 0; v < lv.level.num_vertices; ++v) {
    lv.values.insert(lv.values.end(), {xy[2 * v], xy[2 * v + 1]});
    lv.values.insert(lv.values.end(), {rgb[3 * v], rgb[3 * v + 1], rgb[3 * v + 2]});
  }
  return lv;
}

inline TessellateOptions screen(double scale) {
  TessellateOptions o;
  o.sx = o.sy = scale;
  o.position_tolerance = o.boundary_tolerance = 0.05;
  o.value_tolerance = 0.5;  // Lab units
  return o;
}

}  // namespace surf2d::adaptive_test
