#pragma once
// The last Catmull-Clark step of refine() (subdivide/refine.cpp), written
// straight into RefinedMesh's std::vector outputs in their index order.
//
// Why a kernel of its own: the outputs are std::vector (the API type), whose
// resize() value-initialises; sizing the 6.4 M-vertex output of the issue-14
// bench up front wrote 255 MB of zeros that were evicted from the cache
// before the real values came (the first pass of apply_catmark_split() is
// the face points at the end of the array), a third of refine()'s time. This
// kernel computes the face points into a scratch buffer first, then fills the
// outputs in ascending blocks (core/fill_vector.h: fill_in_blocks): vertex
// points, edge points, then the face points copied from the scratch, so every
// block is initialised and written while it is in cache.
//
// The arithmetic per value is that of apply_catmark() (subdivide/evaluate.h:
// the same operations in the same order, IEEE doubles, no contraction), so
// the outputs are bit-identical to apply_catmark_split(); serial == parallel.
#include <array>
#include <vector>

#include "core/types.h"
#include "subdivide/level.h"
#include "subdivide/stencils.h"

namespace surf2d::detail {

/// One Catmull-Clark step from `parent` (with adjacency) and its table, from
/// `src` (num_vertices rows of 5 doubles: x, y, 3 colour channels) into
/// `positions` and `colors` (resized to V + E + F). `scratch` holds at least
/// 5 * num_faces() doubles (overwritten). O(corners).
void catmark_step_into(const Level& parent, const CatmarkTable& table, const double* src, double* scratch,
                       std::vector<Vec2>& positions, std::vector<std::array<double, 3>>& colors, int threads);

}  // namespace surf2d::detail
