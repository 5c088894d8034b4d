#pragma once
// The two-step binary alternative (§6.3.2) as tables. Level 1 is the linear
// binary split of level 0; level 2 is a quad split of level 1 with the special
// rules below (numbering of refine_quad.h at both steps).
//
// Step 1 (positions and colours alike): vertex points stay, edge points are
// midpoints, face points are centroids.
// Step 2, with V an original vertex, M an edge-vertex (midpoint of original
// edge e), C a face-vertex (centroid of original face f):
//  - vertex-vertex = V; edge-vertex = M (its colour is already the average of
//    e's two ends); face-vertex = the Catmull-Clark vertex rule (Eq. 6.1, with
//    centroid face points) for geometry and colour;
//  - edge point on the half V-M of e: (1 - d) V + d M, d = weight(V -> e);
//    colour of V;
//  - edge point on M-C: (1 - t) M + t C with t the mean of the weights of e's
//    two ends towards their other edge in f (this puts it in line with the two
//    face points beside it); colour of M;
//  - face point of the level-1 quad (V, E1, C, E2) of corner V of f: the
//    bilinear rule of the ternary step (ternary_rules.h); colour of V.
// Weights above 1 can fold the result (allowed, as in the dissertation).
#include "subdivide/level.h"
#include "subdivide/stencils.h"
#include "subdivide/ternary_rules.h"
#include "subdivide/weights.h"

namespace surf2d {

/// Step 1: linear binary split of `level0` (with adjacency). Rows V + E + F.
SpecialTables build_binary_split_tables(const Level& level0);

/// Step 2: the special rules, from level 1 (= refine_quad(level0)) to level 2.
/// Rows V1 + E1 + F1 of level 1. O(corners of level 0 * face size).
SpecialTables build_binary_special_tables(const Level& level0, const Level& level1, const ControlWeights& weights);

}  // namespace surf2d
