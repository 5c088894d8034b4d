#pragma once
// Applying level-to-level tables to interleaved primvar buffers: vertex i's
// `width` doubles start at buffer + i * stride. Every output row is summed in
// a fixed order, so serial and TBB-parallel results are bit-identical.
// `threads` follows core/parallel.h: 0 all cores, 1 serial, K an arena of K.
#include <span>
#include <vector>

#include "subdivide/level.h"
#include "subdivide/stencils.h"

namespace surf2d {

/// Rows per TBB task.
inline constexpr int kEvalGrain = 4096;

/// dst[r] = sum_j w_rj src[i_rj] for every row r of `table`. O(entries * width).
void apply_stencils(const StencilTable& table, const double* src, int src_stride, double* dst, int dst_stride,
                    int width, int threads);

/// One Catmull-Clark step from `parent` (with adjacency) to its quad split:
/// face points, then edge points (which read the new face points), then
/// vertex points. dst holds V + E + F rows. O(corners * width).
void apply_catmark(const Level& parent, const CatmarkTable& table, const double* src, int src_stride, double* dst,
                   int dst_stride, int width, int threads);

/// apply_catmark() for width 5 (xy + 3 colour channels, rows of `src_stride`
/// doubles) with the children written to two packed buffers: xy into
/// dst_xy (2 per vertex), the colour channels into dst_rgb (3 per vertex).
/// Bit-identical to apply_catmark() on each part, in one pass over the
/// topology (refine()'s finest level goes straight into its output arrays).
void apply_catmark_split(const Level& parent, const CatmarkTable& table, const double* src, int src_stride,
                         double* dst_xy, double* dst_rgb, int threads);

// Local (subset) variants, for incremental updates after edits. They run the
// same per-row arithmetic as the full kernels, so every row they write is
// bit-identical to the full kernel's row on the same input.

/// Only the rows `rows` of `table` (any order, no duplicates); other rows of
/// dst are left untouched. O(entries of those rows * width).
void apply_stencil_rows(const StencilTable& table, std::span<const int> rows, const double* src, int src_stride,
                        double* dst, int dst_stride, int width, int threads);

/// Only the children `children` (sorted, unique ids of the quad split: vertex
/// points [0, V), edge points V + e, face points V + E + f) of one
/// Catmull-Clark step. The listed face points are computed first; listed edge
/// and vertex points read the new face points from dst, so `children` must
/// contain every face point they read (catmark_complete()). O(sum of the
/// listed children's masks * width).
void apply_catmark_subset(const Level& parent, const CatmarkTable& table, std::span<const int> children,
                          const double* src, int src_stride, double* dst, int dst_stride, int width, int threads);

/// Appends to `out` (then sorted, unique) the children of the Catmull-Clark
/// step of `parent` whose value reads a parent vertex of `changed`: the face
/// points of the faces incident to changed vertices, the edge points of those
/// faces' edges and the vertex points of their vertices (semi-sharp, crease
/// and corner rules read no further). O(sum of the changed vertices' face
/// 1-ring sizes).
void catmark_dependents(const Level& parent, std::span<const int> changed, std::vector<int>& out);

/// Adds (sorted, unique) to a sorted unique child set of a Catmull-Clark step
/// the face points its edge and vertex points read, so apply_catmark_subset()
/// may evaluate it.
void catmark_complete(const Level& parent, std::vector<int>& children);

}  // namespace surf2d
