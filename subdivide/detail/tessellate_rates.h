#pragma once
// Private: the rates of tessellate_limit() (tessellate_rates.cpp), shared with
// tessellate.cpp.
#include <vector>

#include "subdivide/level.h"
#include "subdivide/patches.h"
#include "subdivide/tessellate.h"

namespace surf2d::detail {

/// Throws ArgumentError for bad tessellation options / a level that
/// tessellate_limit() cannot take (no adjacency, a face that is not a quad,
/// width outside 2..kMaxPatchWidth).
void check_tessellate_options(const TessellateOptions& options);
void check_tessellate_level(const Level& level, int width);

/// Per vertex: the largest finite sharpness of the vertex and its edges
/// (0 when none). O(vertices + edges).
std::vector<double> vertex_finite_sharpness(const Level& level);
/// Steps before the limit masks of face f's corners hold: ceil of the
/// largest finite sharpness of its corners and their edges, from
/// vertex_finite_sharpness(). O(4).
int semi_sharp_depth(const Level& level, int f, const std::vector<double>& vertex_sharpness);
/// True when face f has an edge on the boundary.
bool has_boundary_edge(const Level& level, int f);

/// The grid rates of every face (from its patch in `patches`, its semi-sharp
/// depth, then the rate step between neighbours): what tessellation_rates()
/// returns.
std::vector<GridRate> face_rates(const Level& level, const BezierPatches& patches, const TessellateOptions& options);

}  // namespace surf2d::detail
