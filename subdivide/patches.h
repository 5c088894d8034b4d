#pragma once
// Bicubic Bezier patches of the Catmull-Clark limit surface, one per quad face
// of a level (any level after a Catmull-Clark step, or any all-quad level on
// which only Catmull-Clark steps follow).
//
// Where the limit surface over a face is a polynomial, the patch IS that
// surface: a face whose corners are all "regular" is a uniform bicubic
// B-spline patch of its 4x4 control points (Catmull-Clark reproduces
// B-splines), and the B-spline-to-Bezier conversion is exact. Regular corners
// (PatchCorner):
//   smooth  interior vertex of valence 4, no sharp incident edge;
//   crease  exactly two infinitely sharp incident edges (boundary edges
//           count), the face on a side of the crease that has exactly two
//           faces (a valence-3 boundary vertex, a straight crease line);
//   corner  a fixed vertex (CornerRule::Sharp on a valence-2 boundary vertex,
//           an infinite corner sharpness, or three or more sharp edges) with
//           the face alone between two sharp edges.
// A vertex of corner sharpness > 0 anywhere else (inside, on a crease or a
// boundary beside a smooth edge of the face) and a semi-sharp corner are
// irregular: the face is not a regular patch.
// With creases the missing 4x4 control points are the linear extrapolations
// ("phantom points" 2 b - i) that reproduce the crease rules, so the same
// formulas below stay exact.
//
// The Bezier points of face f (corners v_0..v_3, u along v_0 -> v_1,
// v along v_0 -> v_3; b[r][c] is the point at u = c/3, v = r/3):
//   interior b11 at corner v (neighbours a = next, b = previous corner of f,
//     d = opposite corner):  (n v + 2 a + 2 b + d) / (n + 5),
//     n = valence of v if v is a smooth (or dart) interior vertex, else 4;
//   edge b10 on edge (v, a) next to v: (2 v + a) / 3 if the edge is sharp,
//     else the mean of the interior points of the two faces at v;
//   corner b00 = the exact limit point of v (limit.h).
// On regular faces these are exactly the B-spline patch's Bezier points. At
// extraordinary vertices, darts, irregular creases and corners they are
// Loop and Schaefer's approximation of Catmull-Clark by bicubic patches
// (ACM TOG 27(1), 2008): corners and the tangent directions at the corners are
// right, the patch deviates from the limit surface by a small amount that
// shrinks by about half per level (measure it with sample_limit()).
//
// Every shared edge is computed from data of that edge alone (limit points of
// its ends, and the interior points beside it, summed commutatively), so the
// two faces of an edge get bit-identical boundary curves: the patches form a
// watertight surface in floating point, not only in exact arithmetic.
//
// Channels: the values are interleaved (vertex i's `width` doubles at
// values + i * stride); position and colour channels are treated alike, which
// is right after the special first steps (every later step is Catmull-Clark).
//
// Reuse: feature-adaptive rendering can take the exact patches as they are
// and refine only near the faces that are not exact (sample_limit() does the
// local refinement).
#include <cstdint>
#include <span>
#include <vector>

#include "core/fill_vector.h"
#include "subdivide/level.h"
#include "subdivide/refine.h"

namespace surf2d {

/// How a face corner enters its patch.
enum class PatchCorner : std::uint8_t {
  Smooth,     ///< regular interior vertex (valence 4, no sharp edges)
  Crease,     ///< regular crease / boundary vertex (two faces on this side)
  Corner,     ///< fixed vertex with the face alone between two sharp edges
  Irregular,  ///< anything else: extraordinary, dart, irregular crease or corner, semi-sharp edge
};

/// Classifies the corner of face f at its local corner i (0..3). Requires a
/// level with adjacency whose face f is a quad. O(valence).
PatchCorner classify_patch_corner(const Level& level, int f, int i, CornerRule corner_rule);

/// True when the limit surface over quad face f is exactly its bicubic patch:
/// all four corners are regular (not PatchCorner::Irregular). O(valence).
bool is_exact_patch(const Level& level, int f, CornerRule corner_rule);

/// Per vertex of a level, what classify_patch_corner() reads from all of its
/// edges: the number of sharp edges (bits 0-1, 3 for 3 or more) and whether
/// one is semi-sharp (bit 2). O(vertices + edges) to build; with it the
/// classifications below cost O(1) a corner (the ones above O(valence): a
/// valence-n vertex costs O(n^2) over its faces).
struct PatchCornerTable {
  std::vector<std::uint8_t> sharp;
};
PatchCornerTable patch_corner_table(const Level& level);
/// The same results as the functions above, from the table of `level`.
PatchCorner classify_patch_corner(const Level& level, int f, int i, CornerRule corner_rule, const PatchCornerTable& table);
bool is_exact_patch(const Level& level, int f, CornerRule corner_rule, const PatchCornerTable& table);

/// Most channels per control point build_patches() accepts.
inline constexpr int kMaxPatchWidth = 64;

/// The Bezier patches of every face of a level.
struct BezierPatches {
  int width = 0;                     ///< channels per control point
  /// face f, point (r, c), channel k at ((16 f + 4 r + c) * width + k); sized without a zero fill
  /// (core/fill_vector.h), every point written by build_patches()
  FillVector<double> points;
  std::vector<std::uint8_t> exact;   ///< per face: 1 when the patch is the limit surface

  int num_faces() const { return static_cast<int>(exact.size()); }
  const double* point(int f, int r, int c) const { return points.data() + (16 * static_cast<size_t>(f) + 4 * r + c) * width; }
  double* point(int f, int r, int c) { return points.data() + (16 * static_cast<size_t>(f) + 4 * r + c) * width; }
};

/// Patches of every face of `level` (with adjacency, every face a quad) from
/// the level's vertex values. Sharpness must be 0 or +inf everywhere for the
/// regular faces to be exact (semi-sharp edges make their faces inexact:
/// refine ceil(s) more levels first). Throws ArgumentError for a level
/// without adjacency, a face that is not a quad, or width outside 1..kMaxPatchWidth.
/// O(corners * width); parallel over faces (serial == parallel, bit for bit).
BezierPatches build_patches(const Level& level, CornerRule corner_rule, const double* values, int stride, int width,
                            int threads = 0);

/// The patches of the faces `faces` only (any order): patch i (and exact[i])
/// is face faces[i]'s, bit-identical to build_patches()'s; only those faces'
/// corners are pushed to the limit. Serial. Throws as build_patches(), and
/// ArgumentError for a face out of range. O(vertices + faces.size() * 16 * width).
BezierPatches build_patches(const Level& level, CornerRule corner_rule, const double* values, int stride, int width,
                            std::span<const int> faces);

/// Evaluates patch f at (u, v) in [0,1]^2 into out[0..width). O(16 width).
void evaluate_patch(const BezierPatches& patches, int f, double u, double v, double* out);

/// Exact limit values at the (2^m + 1)^2 parameter points (i / 2^m, j / 2^m)
/// of each face in `faces` (quads of `level`, with adjacency): the faces and
/// two rings of neighbours are copied into a small level, refined m times by
/// Catmull-Clark and pushed to the limit, so the values do not depend on
/// anything outside that neighbourhood. The parameterisation is the one of
/// the patches (face corner 0 at (0,0), u towards corner 1, v towards corner
/// 3; children of a face map to its quarters). Result: for face faces[t],
/// grid point (row j = v index, column i = u index), channel k at
/// ((t * g + j) * g + i) * width + k with g = 2^m + 1. Sharpness must be 0 or
/// +inf (as for build_patches). Throws ArgumentError for m outside 0..6 or a
/// face that is not a quad. O(faces * 4^m * width) plus the neighbourhood.
std::vector<double> sample_limit(const Level& level, CornerRule corner_rule, const double* values, int stride,
                                 int width, std::span<const int> faces, int m);

}  // namespace surf2d
