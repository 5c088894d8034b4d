#pragma once
// The rule types (which scheme, which corner rule) and the Catmull-Clark
// rules as pure functions of a neighbourhood (OpenSubdiv Sdc style): no mesh
// type, no storage. Creases follow DeRose, Kass & Truong 1998
// as formalised by OpenSubdiv's Sdc::Crease: uniform sharpness decrement,
// edge rule blended by fractional sharpness, vertex rule chosen by the number
// of sharp incident edges (and the vertex's own corner sharpness) and
// blended when it changes between levels.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace surf2d {

/// The subdivision scheme: the special first step(s), then Catmull-Clark.
enum class Scheme {
  Ternary,       ///< one ternary step (dissertation §6.3.1), then Catmull-Clark
  Binary,        ///< the two-step binary alternative (§6.3.2), then Catmull-Clark
  CatmullClark,  ///< Catmull-Clark from the first step
};
std::string to_string(Scheme s);                         ///< "ternary" | "binary" | "catmull-clark"
std::optional<Scheme> parse_scheme(std::string_view s);  ///< inverse of to_string (also catmull_clark, catmullclark)

/// Rule for valence-2 boundary vertices (corners) in Catmull-Clark steps.
enum class CornerRule {
  Sharp,   ///< the corner stays put (infinitely sharp vertex): the boundary interpolates it
  Smooth,  ///< the corner is smoothed like any boundary vertex (B-spline boundary curve)
};

enum class VertexRule : std::uint8_t {
  Smooth = 0,  ///< 0 or 1 sharp incident edges (1 = dart): Eq. 6.1
  Crease = 1,  ///< exactly 2 sharp incident edges: 3/4 v + 1/8 (e0 + e1)
  Corner = 2,  ///< 3 or more sharp incident edges, a corner sharpness > 0, or a sharp corner: v
};

/// Rule for a vertex with `sharp_edges` incident edges of sharpness > 0.
inline VertexRule rule_from_sharp_count(int sharp_edges) {
  return sharp_edges < 2 ? VertexRule::Smooth : sharp_edges == 2 ? VertexRule::Crease : VertexRule::Corner;
}

/// Smooth vertex-point mask (Eq. 6.1) for valence n: weight of the vertex,
/// of each of the n edge neighbours and of each of the n new face points.
struct SmoothVertexMask {
  double vertex, edge, face;
};
inline SmoothVertexMask smooth_vertex_mask(int n) {
  const double inv = 1.0 / (static_cast<double>(n) * n);
  return {(n - 2.0) / n, inv, inv};
}

/// Crease vertex-point mask: 3/4 for the vertex, 1/8 for each crease neighbour
/// (the cubic B-spline refinement rule, not a limit mask).
inline constexpr double kCreaseVertexWeight = 0.75;
inline constexpr double kCreaseNeighbourWeight = 0.125;

/// Fraction of the sharp (midpoint) rule in the edge point of an edge of
/// sharpness s: 0 for s = 0, s for 0 < s < 1, 1 for s >= 1 (and boundaries).
/// Edge point = t * midpoint + (1 - t) * (v0 + v1 + f0 + f1) / 4.
inline double edge_sharp_fraction(double s) { return s >= 1.0 ? 1.0 : (s > 0.0 ? s : 0.0); }

/// Vertex-rule classification at one level, with the blend of DeRose et al.:
/// vertex point = alpha * mask(parent) + (1 - alpha) * mask(child).
struct VertexClass {
  VertexRule parent = VertexRule::Smooth;  ///< rule from this level's sharpness
  VertexRule child = VertexRule::Smooth;   ///< rule from the decremented (next level's) sharpness
  double alpha = 1.0;                      ///< weight of the parent rule; 1 when parent == child
  int crease[2] = {-1, -1};                ///< local indices (into the edge list) of the two crease edges
};

/// Classifies a vertex from the sharpness of its incident edges (boundary
/// edges = +inf) and its own corner sharpness (OpenSubdiv's vertex
/// sharpness, Sdc::Crease::DetermineVertexVertexRule): a vertex of corner
/// sharpness > 0 takes the Corner rule at this level, and at the next one when
/// it is > 1. `sharp_corner` forces Corner at both (CornerRule::Sharp on a
/// valence-2 boundary vertex). When the rule changes, alpha is the mean
/// sharpness of the features (edges, and the vertex itself) that are sharp now
/// and smooth at the next level (0 < s <= 1), as in
/// Sdc::Crease::ComputeFractionalWeightAtVertex.
VertexClass classify_vertex(std::span<const double> incident_sharpness, bool sharp_corner,
                            double vertex_sharpness = 0.0);

/// Full vertex-point weights for a vertex of valence n with the given
/// classification: `vertex` weight, per-neighbour weights (size n) and
/// per-new-face-point weights (size n faces). Used by tests and table
/// builders; the evaluator inlines the same arithmetic.
void vertex_point_weights(const VertexClass& cls, int n_edges, int n_faces, double& vertex,
                          std::span<double> edge_neighbours, std::span<double> face_points);

/// Limit masks. Smooth, in terms of the vertex, its n edge neighbours and the
/// centroids of its n faces (valid for any face sizes, derived by one
/// Catmull-Clark step followed by the quad mask):
///   L = (n(n-1) v + 2 sum e + 4 sum c) / (n(n+5)).
/// On quads this is (n^2 v + 4 sum e + sum d) / (n(n+5)) with d the diagonals.
struct SmoothLimitMask {
  double vertex, edge, centroid;
};
inline SmoothLimitMask smooth_limit_mask(int n) {
  const double den = static_cast<double>(n) * (n + 5);
  return {n * (n - 1.0) / den, 2.0 / den, 4.0 / den};
}
/// Quad form: vertex n^2, edge neighbour 4, diagonal 1, over n(n+5).
struct QuadLimitMask {
  double vertex, edge, diagonal;
};
inline QuadLimitMask smooth_limit_mask_quads(int n) {
  const double den = static_cast<double>(n) * (n + 5);
  return {static_cast<double>(n) * n / den, 4.0 / den, 1.0 / den};
}
/// Crease limit mask (cubic B-spline curve limit): (e0 + 4 v + e1) / 6.
inline constexpr double kCreaseLimitVertex = 4.0 / 6.0;
inline constexpr double kCreaseLimitNeighbour = 1.0 / 6.0;

}  // namespace surf2d
