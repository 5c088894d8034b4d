#pragma once
// Limit positions and colours of a level's vertices under Catmull-Clark steps
// (with the boundary/crease rules of rules.h). The mask of each vertex is
// the corner mask v for a vertex of corner sharpness > 0, else chosen by its
// number of sharp (s > 0) incident edges: smooth -> smooth
// limit mask, crease -> (e0 + 4 v + e1) / 6, corner -> v, dart (one sharp
// edge) on quads -> the left eigenvector of its local subdivision matrix
// (computed by power iteration). This is exact when every sharpness at the
// level (edges and corners) is 0 or +inf and darts touch only quads;
// Refiner::limit() first
// refines the level until that holds.
#include <span>
#include <vector>

#include "subdivide/level.h"
#include "subdivide/rules.h"
#include "subdivide/stencils.h"

namespace surf2d {

/// True if an interior dart (one sharp incident edge) touches a non-quad
/// face; its exact limit mask needs one more Catmull-Clark step first.
bool has_nonquad_dart(const Level& level);

/// True if some edge or vertex (corner sharpness) of the level has finite
/// positive sharpness.
bool has_semi_sharp_features(const Level& level);
/// Largest finite sharpness of an edge or a vertex at the level (0 if none).
double max_finite_sharpness(const Level& level);

/// The limit mask of vertex v as merged (index, weight) pairs of level vertices.
void limit_row(const Level& level, int v, CornerRule corner_rule, RowBuilder& row);

/// dst[v] = limit of vertex v for every vertex of the level (with adjacency).
/// O(corners * face size * width).
void apply_limit(const Level& level, CornerRule corner_rule, const double* src, int src_stride, double* dst,
                 int dst_stride, int width, int threads);

/// apply_limit() for the vertices `verts` only (any order, unique); other
/// rows of dst are untouched. Same per-vertex arithmetic as apply_limit(), so
/// the rows are bit-identical. O(sum of their face 1-ring sizes * width).
void apply_limit_subset(const Level& level, CornerRule corner_rule, std::span<const int> verts, const double* src,
                        int src_stride, double* dst, int dst_stride, int width, int threads);

/// Appends to `out` (then sorted, unique) the vertices whose limit mask reads
/// a vertex of `changed`: the vertices of the faces incident to them (smooth,
/// crease, corner and quad dart masks read only the face 1-ring).
void limit_dependents(const Level& level, std::span<const int> changed, std::vector<int>& out);

}  // namespace surf2d
