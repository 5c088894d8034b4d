#pragma once
// Topology of the quad split: the Catmull-Clark split, also used for the
// linear binary steps of Scheme::Binary. Weight-independent.
#include "subdivide/level.h"

namespace surf2d {

/// How a split passes crease sharpness from a parent edge to its pieces (and
/// corner sharpness from a vertex to its vertex point).
enum class SharpnessUpdate {
  Inherit,    ///< pieces keep the parent's sharpness (the special first steps)
  Decrement,  ///< pieces get max(s - 1, 0) (Catmull-Clark steps; +inf stays +inf)
};

/// Child sharpness of a piece of a parent edge with sharpness s.
inline double child_sharpness(double s, SharpnessUpdate u) {
  return u == SharpnessUpdate::Inherit ? s : (s > 1.0 ? s - 1.0 : 0.0);
}

/// Quad split of `parent` (which must have adjacency).
/// Child vertices: vertex v -> v; edge e -> V + e; face f -> V + E + f.
/// Child face c, one per parent corner c = face_offsets[f] + i, is the quad
/// (v_i, EP(e_i), FP(f), EP(e_{i-1})) where e_i joins corners i and i+1.
/// With `adjacency` the child's edges are derived directly (no search):
/// child edges 2e and 2e+1 are the halves of parent edge e at edge_verts[2e]
/// and edge_verts[2e+1]; child edge 2E + c joins EP(e_c) and FP(f); their
/// sharpness follows `update`. Corner sharpness (vert_sharpness, with or
/// without adjacency) passes from vertex v to its vertex point v by `update`
/// too; edge and face points get 0. O(parent corners).
Level refine_quad(const Level& parent, bool adjacency, SharpnessUpdate update);
/// The same; with adjacency and `neighbours` non-null, also fills
/// *neighbours with what build_catmark_table() of the child would compute
/// (CatmarkTable::neighbours: the other end of each child vert_edges entry),
/// for build_catmark_table(child, rule, neighbours) without the lookups.
Level refine_quad(const Level& parent, bool adjacency, SharpnessUpdate update, FillVectorNoHint<int>* neighbours);

/// The 4 children of a quad in the split's numbering (its corner vertices v,
/// edge points e, face point fp, as child vertex ids): child k is
/// (v_k, e_k, fp, e_{k-1}), written to q[4k .. 4k + 3].
inline void split_quad_into(const int v[4], const int e[4], int fp, int* q) {
  q[0] = v[0], q[1] = e[0], q[2] = fp, q[3] = e[3];
  q[4] = v[1], q[5] = e[1], q[6] = fp, q[7] = e[0];
  q[8] = v[2], q[9] = e[2], q[10] = fp, q[11] = e[1];
  q[12] = v[3], q[13] = e[3], q[14] = fp, q[15] = e[2];
}

/// Child-vertex count of a quad split: V + E + F.
inline long long quad_child_vertices(long long V, long long E, long long F) { return V + E + F; }

}  // namespace surf2d
