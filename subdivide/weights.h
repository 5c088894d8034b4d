#pragma once
// Directional colour weights of the control mesh gathered onto level-0
// topology (one lookup per halfedge, so the table builders never touch the
// Mesh's std::map).
#include <vector>

#include "halfedge/mesh.h"
#include "subdivide/level.h"

namespace surf2d {

struct ControlWeights {
  std::vector<double> corner_next;  ///< per corner c: weight(v_c, v_{c+1}) — towards the edge leaving c
  std::vector<double> corner_prev;  ///< per corner c: weight(v_c, v_{c-1}) — towards the edge entering c
  std::vector<double> edge_end;     ///< per edge e, 2e + k: weight of edge_verts[2e+k] towards e
};

/// Gathers mesh.weight(from, to) for every halfedge of `level0` (the control
/// mesh's topology with adjacency). O(corners log weights).
ControlWeights gather_weights(const Mesh& mesh, const Level& level0);

}  // namespace surf2d
