#pragma once
// The limit surface of a gradient mesh as tensor-product Bezier patches with
// bilinear corner colours: the form PDF (ShadingType 7), PostScript (shfill),
// SVG 2 mesh gradients and Cairo's mesh patterns take.
//
// How it is built (docs/interchange.md):
//  1. The mesh is refined (with its multi-resolution edits) to a patch level L:
//     the first all-quad level after the special steps, deep enough for every
//     edit and for semi-sharp creases to have become smooth or sharp.
//  2. Each face of level L becomes a bicubic patch in position and colour
//     (subdivide/patches.h): exact where the limit surface is a B-spline,
//     Loop-Schaefer approximations near extraordinary vertices and irregular
//     creases, whose colour errors are measured against the exact limit at
//     the same image points (sample_limit, 5 x 5 points per face, Newton's
//     method to find them on the patch). While they exceed half the colour
//     tolerance (or a patch folds), L goes one level deeper.
//  3. Inside a PDF patch colour is interpolated bilinearly between the corner
//     colours (sRGB). Each face is split uniformly into a x b sub-patches
//     (exact Bezier sub-patches, de Casteljau) until the bilinear colour is
//     within the colour tolerance (CIEDE2000) of the bicubic colour at the
//     centre and edge midpoints of every sub-patch. Split counts are shared
//     along quad strips (chords of the quad mesh), so neighbouring faces split
//     their common edge alike and no T-junction appears.
//  4. Every edge of level L is split once, in one direction, and both faces
//     copy those points (and the colours at them): shared patch edges are
//     bit-identical, so viewers show no seams.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/fill_vector.h"
#include "edits/edits.h"
#include "core/errors.h"
#include "halfedge/mesh.h"
#include "core/types.h"
#include "subdivide/refine.h"

namespace surf2d {

struct VectorExportOptions {
  /// Largest colour error, CIEDE2000, between a patch's bilinear colours and
  /// the limit surface's colour at the same surface point.
  double tolerance = 1.0;
  /// Patch level; unset: the smallest level that meets the tolerances (at
  /// most max_extra_levels beyond the first possible one).
  std::optional<int> level;
  int max_extra_levels = 5;
  /// Refused (ArgumentError naming the count) when more patches would be needed.
  long long max_patches = 20'000'000;
  /// Minimax corner colours: each sub-patch corner gets the surface's colour
  /// plus half the mean bilinear residual at the centres of the sub-patches
  /// around it, which spreads the interpolation error between corners and
  /// centres (about half the largest error for a smooth colour, so fewer
  /// patches). Corners are then checked against the tolerance like every
  /// other point. false: corners take the surface's colour exactly.
  bool minimax_corners = true;
  /// Per-face patch levels: a regular face of level L - 1 (four regular
  /// interior corners) whose bilinear colour meets the tolerance is written
  /// as one patch, the same surface as its four children of level L (which
  /// stay where they are needed). Its sides are split only on the fine side
  /// (T-junctions on one cubic; the split points there take the coarse side's
  /// colour, so the colour is continuous). Needs minimax_corners and no
  /// corner colours; false: every face of level L is written.
  bool adaptive_levels = true;
  int threads = 0;  ///< 0: all cores, 1: serial, K: K threads (core/parallel.h); same bits
};

/// What the export achieved; printed by the CLI.
struct VectorExportReport {
  int level = 0;                 ///< refinement level the patches come from
  int faces = 0;                 ///< faces of that level
  int exact_faces = 0;           ///< faces whose bicubic patch is the limit surface
  int approximate_faces = 0;     ///< faces approximated (extraordinary vertices, irregular creases, darts)
  /// Faces of level - 1 written as one patch each in place of their four
  /// children (VectorExportOptions::adaptive_levels); 4 * coarse_faces of the
  /// `faces` write no patch of their own.
  int coarse_faces = 0;
  long long underlay_patches = 0;  ///< VectorSurface::underlay's, written besides `patches`
  long long patches = 0;         ///< tensor patches written
  int max_split = 1;             ///< largest split count of a face side
  double tolerance = 1.0;        ///< colour tolerance asked for
  /// Largest colour error found (CIEDE2000): bilinear against bicubic at the
  /// checked points, plus the approximation error on approximated faces.
  double color_error = 0;
  /// Approximated faces: the colour error of the bicubic patch against the
  /// limit surface at the same image points (5 x 5 exact samples per face).
  double approximation_color_error = 0;
  /// Approximated faces: largest distance between patch and limit surface at
  /// the same parameters (a parameterisation difference, invisible in a
  /// picture; the outline is exact), mesh units.
  double parameter_deviation = 0;
  int folded_faces = 0;                   ///< approximated faces whose patch folds where the surface does not
  bool met = true;                        ///< colour error within the tolerance, no folds
  /// One line: level, faces, patches, the bounds met (or not).
  std::string summary() const;
};

/// Tensor-product patches. Patch p has 16 control points (r, c), r along
/// corner 0 -> 3 and c along corner 0 -> 1, and sRGB colours (in [0,1]) at its
/// corners 0 (0,0), 1 (0,3), 2 (3,3), 3 (3,0).
struct TensorPatches {
  /// (FillVector, core/fill_vector.h: sized without a zero fill, then written in full.)
  FillVector<double> xy;   ///< 32 per patch: point (r, c) at 2 (4 r + c)
  FillVector<float> rgb;   ///< 12 per patch: corner k at 3 k
  long long size() const { return static_cast<long long>(xy.size() / 32); }
  Vec2 point(long long p, int r, int c) const {
    const double* q = xy.data() + 32 * p + 2 * (4 * r + c);
    return {q[0], q[1]};
  }
};

/// How the patches of one face of the patch level are laid out: a x b
/// sub-patches (a along the face's u = corner 0 -> 1, b along v = corner
/// 0 -> 3), row j (v) after row j - 1, rows alternately left to right and
/// right to left (consecutive patches share an edge). With adaptive levels a
/// coarse face (VectorExportReport::coarse_faces) is carried by its child at
/// the parent's corner 0 (a = b = 1, its corners 0..3 the parent's corners,
/// same orientation) and its other three children have a = b = 0.
struct FacePatchLayout {
  long long first = 0;
  int a = 1, b = 1;
  /// Index of sub-patch (i, j), 0 <= i < a, 0 <= j < b. Its corner 0 is at
  /// the face's (u, v) = (i / a, j / b), corner 1 towards increasing u.
  long long index(int i, int j) const { return first + static_cast<long long>(j) * a + (j % 2 == 0 ? i : a - 1 - i); }
};

struct VectorSurface {
  TensorPatches patches;
  /// Painted first, under `patches` (adaptive levels): each coarse patch
  /// with T-junction sides, extended a little beyond them. Viewers approximate each patch side
  /// by chords at their own parameters: the coarse side's longer chords (and
  /// the fine split points rounded to the writer's grid) leave slivers that
  /// the fine sides' chords do not cover; the extended patch (the same
  /// polynomial, its own sides far from the slivers) fills them. Hidden
  /// everywhere else.
  TensorPatches underlay;
  /// Per face of the patch level (report.level), in face order.
  std::vector<FacePatchLayout> faces;
  /// Per face of the patch level, per side s (from corner s to s + 1): the
  /// face across that side and its side there, as 4 * face + side; -1 on the
  /// boundary, across colour seams (corner colours: the two sides' colours
  /// differ there, their positions are the same bits) and on every side of a
  /// coarse face and of its children (adaptive levels). Faces are consistently
  /// oriented, so the two sides run in opposite directions; their patch points
  /// are the same bits.
  std::vector<std::array<int, 4>> neighbors;
  /// Boundary loops of the surface, each a closed chain of cubic Beziers:
  /// p0 c c p1 c c p2 ... p0 (3 n + 1 points), the same bits as the patch
  /// edges on the boundary. Orientation follows the mesh's faces.
  std::vector<std::vector<Vec2>> outline;
  /// sRGB colour (in [0,1]) at every on-curve point of each outline loop
  /// (loop k has outline[k].size() / 3 + 1 colours, the last equal to the first).
  std::vector<std::vector<Color3>> outline_colors;
  Box2 bounds;                 ///< of every control point
  ColorSpace space = ColorSpace::Lab;
  VectorExportReport report;
};

/// The patch that covers face f's point (u, v) of the patch level (also
/// inside a coarse face: f's parent's patch) and its parameters (s, t) there.
/// O(1).
struct PatchAt {
  long long patch = 0;
  double s = 0, t = 0;
};
PatchAt patch_at(const VectorSurface& surface, int f, double u, double v);

/// Patches just outside the outline ("skirts"), `width` mesh units wide, in
/// the colour of the outline, sharing its points bit for bit. Painted under
/// the surface and clipped by the outline, they give viewers that
/// anti-alias the clip but not the shading (MuPDF) colour for every pixel the
/// clip partly covers. O(outline points).
TensorPatches skirt_patches(const VectorSurface& surface, double width);

/// The first level whose faces can all be patches (build_vector_surface()'s
/// starting level): the first all-quad level after the special steps of
/// `scheme` (one more for n-gons, except binary), with every finite crease or
/// corner sharpness resolved and every edit applied. O(faces + sharp elements).
int first_patch_level(const Mesh& control, const Edits& edits, Scheme scheme);

/// Builds the patches of a validated control mesh with its edits. `refine`
/// gives the scheme, corner rule, interpolate_positions (levels and limit are
/// ignored) and the working space is control.space. Edits that cannot be
/// applied and a requested level that is too shallow are reported in
/// *warnings (or thrown as InputError when warnings is null). Throws
/// ArgumentError for tolerances <= 0 or when max_patches would be exceeded.
/// Deterministic; serial == parallel bit for bit.
VectorSurface build_vector_surface(const Mesh& control, const Edits& edits, const RefineOptions& refine,
                                   const VectorExportOptions& options, Warnings* warnings = nullptr);

}  // namespace surf2d
