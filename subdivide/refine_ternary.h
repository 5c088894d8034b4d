#pragma once
// Topology of the ternary first step (§6.3.1, Fig. 6.9(d)): each n-gon becomes
// a centre n-gon of its n face points surrounded by 2n quads; each edge
// becomes three edges. Weight-independent.
#include "subdivide/level.h"

namespace surf2d {

/// Ternary split of `parent` (which must have adjacency). Child vertices:
/// vertex v -> v; edge e -> V + 2e (near edge_verts[2e]) and V + 2e + 1 (near
/// edge_verts[2e+1]); corner c -> V + 2E + c (the face point of that corner).
/// Child faces of parent face f with corners b .. b+n-1: face f + 2b is the
/// centre n-gon (FP(b), ..., FP(b+n-1)); face f + 2b + 1 + 2i is the corner
/// quad (v_i, EP(e_i at v_i), FP(b+i), EP(e_{i-1} at v_i)); face
/// f + 2b + 2 + 2i is the edge quad (EP(e_i at v_i), EP(e_i at v_{i+1}),
/// FP(b+i+1), FP(b+i)). The three pieces of a parent edge keep its sharpness
/// (SharpnessUpdate::Inherit); new interior edges are smooth; vertex points
/// keep their vertex's corner sharpness. O(corners).
Level refine_ternary(const Level& parent, bool adjacency);

/// Child vertex id of the edge point of parent edge e next to its end v.
inline int ternary_edge_point(const Level& P, int e, int v) {
  return P.num_vertices + 2 * e + (P.edge_verts[2 * e] == v ? 0 : 1);
}

}  // namespace surf2d
