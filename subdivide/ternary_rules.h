#pragma once
// Geometry and colour rules of the ternary first step (§6.3.1), as tables
// from level 0 to level 1 (numbering of refine_ternary.h).
//
// Geometry: vertex points stay; the edge point of edge (P0, P3) next to P0 is
//   P1 = (1 - d1) P0 + d1 (P0 + P3) / 2,  d1 = weight(P0 -> P3);
// the face point of corner V with edge midpoints E1 (towards the next corner)
// and E2 (towards the previous corner) and face centroid C is
//   F = (1-d1)(1-d2) V + d1(1-d2) E1 + (1-d1) d2 E2 + d1 d2 C,
// d1 = weight(V -> next corner), d2 = weight(V -> previous corner). (Eq. 6.3
// as printed swaps the E1/E2 coefficients; this reading makes F complete the
// cell spanned by the two edge points on a straight grid: F = (d1/2, d2/2).)
// Colour: every new point copies its control vertex's colour.
#include "subdivide/level.h"
#include "subdivide/stencils.h"
#include "subdivide/weights.h"

namespace surf2d {

/// The two tables of a special first step.
struct SpecialTables {
  StencilTable position;
  StencilTable color;
};

/// Bilinear weights of V, E1, E2, C in a face point.
struct BilinearWeights {
  double v, e1, e2, c;
};
inline BilinearWeights face_point_weights(double d1, double d2) {
  return {(1 - d1) * (1 - d2), d1 * (1 - d2), (1 - d1) * d2, d1 * d2};
}

/// Weight of the near end in an edge point: 1 - d/2 (the far end gets d/2).
inline double edge_point_near_weight(double d) { return 1.0 - 0.5 * d; }

/// Tables of the ternary step of `level0` (with adjacency). Rows: V + 2E + C.
/// O(corners * face size).
SpecialTables build_ternary_tables(const Level& level0, const ControlWeights& weights);

}  // namespace surf2d
