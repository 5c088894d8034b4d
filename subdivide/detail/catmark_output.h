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
#include "core/fill_vector.h"
#include "subdivide/level.h"
#include "subdivide/refine_quad.h"
#include "subdivide/stencils.h"

namespace surf2d::detail {

/// One Catmull-Clark step from `parent` (with adjacency) and its table, from
/// `src` (num_vertices rows of 5 doubles: x, y, 3 colour channels) into
/// `positions` and `colors` (resized to V + E + F). `scratch` holds at least
/// 5 * num_faces() doubles (overwritten). O(corners).
void catmark_step_into(const Level& parent, const CatmarkTable& table, const double* src, double* scratch,
                       std::vector<Vec2>& positions, std::vector<std::array<double, 3>>& colors, int threads);

// ---------------------------------------------------------------------------
// The fused last two quad splits of a one-shot refine() (refine(control,
// options), no edits, no limit): the finest Catmull-Clark step, from level
// L = the quad split of `grandparent` G to L's own split, without L's
// topology. L is never built: its faces, edges and vertex neighbourhoods
// follow from G's (refine_quad.h's numbering: L's vertex points [0, V), edge
// points V + e, face points V + E + f; L's edges 2e, 2e + 1 (the halves of G's
// edge e) and 2E + c (one per G corner c); L's face c per G corner c), so the
// step reads G's arrays (a quarter of L's size) and a small table instead of
// L's adjacency and CatmarkTable (about 280 MB on the 316 x 316 grid of
// surf2d_bench at 3 levels). Every list is enumerated in the order in which
// refine_quad() + build_catmark_table() would store it, and the arithmetic is
// catmark_step_into()'s (shared code), so the output is bit-identical to
// building L and running the per-level step (tested:
// Refine.FusedLastStepMatchesPerLevelEvaluationBitForBit).

/// The table of the fused step: what build_catmark_table(L) would hold, in
/// terms of G.
struct FusedCatmarkTable {
  /// Per G edge e: the sharp fraction of both halves (L edges 2e and 2e+1).
  /// L's inner edges (2E + c) have sharpness 0: fraction 0.
  FillVectorNoHint<double> half_t;
  /// Per G edge e, L.edge_faces of its halves: [4e + 2 side + slot] is the L
  /// face (= G corner) of half `side` (0: at edge_verts[2e]) in the slot-th
  /// face of e (ascending face order), -1 on a boundary's missing side.
  FillVectorNoHint<int> half_faces;
  /// CSR with G.vert_face_offsets: the L faces at each G vertex's vertex
  /// point (the corners of G at it, ascending).
  FillVectorNoHint<int> vert_corners;
  /// Per L vertex point and edge point ([0, V + E)): -1 for the plain smooth
  /// rule, else an index into classes (L's face points are always smooth).
  FillVectorNoHint<int> rule_index;
  std::vector<VertexClass> classes;  ///< crease[] hold L vertex ids
};

/// The table of the fused step of G's split (sharpness passed to L by
/// `update`; G must have adjacency). O(G corners).
FusedCatmarkTable build_fused_catmark_table(const Level& grandparent, SharpnessUpdate update, CornerRule corner_rule);

/// Faces of L's split (the finest level), one quad per L corner, as
/// refine_quad(L) makes them: face_offsets 0, 4, 8, ... and face_verts.
/// O(G corners).
void fused_child_faces(const Level& grandparent, std::vector<int>& face_offsets, std::vector<int>& face_verts);

/// catmark_step_into() for the fused step: `src` holds L's values (rows of 5
/// doubles, V + E + F of G's counts), `scratch` at least 5 * G's corners
/// doubles; outputs resized to L's V + E + F. Bit-identical to
/// catmark_step_into(L, build_catmark_table(L), ...).
void fused_catmark_step_into(const Level& grandparent, const FusedCatmarkTable& table, const double* src,
                             double* scratch, std::vector<Vec2>& positions, std::vector<std::array<double, 3>>& colors,
                             int threads);

}  // namespace surf2d::detail
