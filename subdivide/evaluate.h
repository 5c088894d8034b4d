#pragma once
// Applying level-to-level tables to interleaved primvar buffers: vertex i's
// `width` doubles start at buffer + i * stride. Every output row is summed in
// a fixed order, so serial and TBB-parallel results are bit-identical.
#include "subdivide/level.h"
#include "subdivide/stencils.h"

namespace surf2d {

/// Rows per TBB task.
inline constexpr int kEvalGrain = 4096;

/// dst[r] = sum_j w_rj src[i_rj] for every row r of `table`. O(entries * width).
void apply_stencils(const StencilTable& table, const double* src, int src_stride, double* dst, int dst_stride,
                    int width, bool serial);

/// One Catmull-Clark step from `parent` (with adjacency) to its quad split:
/// face points, then edge points (which read the new face points), then
/// vertex points. dst holds V + E + F rows. O(corners * width).
void apply_catmark(const Level& parent, const CatmarkTable& table, const double* src, int src_stride, double* dst,
                   int dst_stride, int width, bool serial);

}  // namespace surf2d
