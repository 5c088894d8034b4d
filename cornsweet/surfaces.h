#pragma once
// Cornsweet surfaces (dissertation §7.3.3): from fitted curves to control
// meshes (Solution 1 of offset/, the 3-row `cornsweet` profile) and their
// luminance coordinates, then NURBS surfaces — cubic B-splines along the
// curve (its knots: corners are triple knots), rational quadratic across with
// weights (1, w, 1) on (P_{i,1}, P_{i,2}, P_{i,3}) — tessellated for the
// rasteriser. Each stage is a free function with explicit inputs, so that a
// caller can recompute one curve's part (chapter 8's strokes).
//
// Luminance coordinates, as settled here:
// - sign s (per control point and side): +1 on the side whose mean L =
//   log10(1 + Y) over a band of `sign_band` pixels along the normal is the
//   higher, -1 on the other. It is decided before Solution 1 (whose junction
//   rule needs it: meshes of one sign merge, opposite signs fade to 0) from
//   the band next to the edge, not from M_i, whose extent is only known after.
// - z'_{i,1} = s log10(1 + lambda) T_{M_i} (Eq. 7.3); M_i = the pixels along
//   the column's ray from the edge out to `neighbourhood` (40 %) of its extent.
// - clipping avoidance in the log domain, against the output format's range
//   [0, 100] (or, optionally, the image's own [Y_min, Y_max]) and, per pixel,
//   the highest luminance its chromaticity allows without a channel reaching
//   the top code (and the lowest without a non-zero one reaching code 0): z
//   is limited so that the
//   profile z p(f) stays within the headroom at every sample of the ray (the
//   dissertation tests the maximum over M_i against the edge's value only;
//   the profile falls off, so sampling the whole ray with p is both safe
//   further out and less restrictive).
// - the threshold step on the gains g = 10^z in both directions of the list:
//   neighbouring gains differ by at most t (13 % by default), with magnitudes
//   only reduced and sign changes passing through 0 (see threshold_heights()).
// - z = 0 where offset/ zeroed a junction (opposite orientations) and at free
//   curve ends (fading ends, Fig. 4.20); ends on the image border keep their
//   height (the edge goes on beyond the frame).
// - the photo border is no shape (border.cpp, issue 15): the drawing's domain
//   is the photo grown by a margin, and curves that leave the photo go on
//   beyond its border, straight along their end tangent, so that their
//   profiles reach the border as in the middle of the edge (no unprofiled
//   wedge between a curve's end ray and the border, no profile squeezed
//   against the frame). The render clips to the photo.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "cornsweet/color.h"
#include "cornsweet/curves.h"
#include "cornsweet/raster.h"
#include "offset/drawing.h"
#include "offset/offset.h"

namespace surf2d::cornsweet {

struct SurfaceOptions {
  double lambda = 1;                  ///< enhancement magnitude
  double extent = HUGE_VAL;           ///< sigma: profile extent in pixels (inf: as far as the shapes allow)
  double threshold_extent = 15;       ///< Solution 1 step 3, pixels
  double weight = 0.8;                ///< NURBS weight w of P_{i,2}
  double threshold_height = 0.13;     ///< t: largest gain difference between neighbouring control points
  double neighbourhood = 0.4;         ///< M_i reaches this fraction of the extent
  double sign_band = 6;               ///< pixels of the band deciding the sign s
  bool use_textureness = true;        ///< false: T = 1
  bool avoid_clipping = true;
  /// The luminance range the output must stay in: false (default) the
  /// format's, [0, 100] (with each pixel's channel limits); true the input
  /// image's own [Y_min, Y_max] (the dissertation's literal reading, which
  /// cannot enhance an image whose two regions are its extremes).
  bool image_range = false;
  /// The margin around the photo, in pixels, into which curves that leave
  /// the photo are extended and rays may reach (the drawing's domain is the
  /// photo grown by it): < 0 (default) automatic, border_margin(); 0 none
  /// (profiles end at the photo border, curves at their last edge pixel).
  double border_margin = -1;
};

/// The margin make_drawing() uses: border_margin if >= 0, else the extent
/// limited to kAutoMarginFraction of the photo's larger side (rounded up to
/// a whole pixel). Throws ArgumentError for a non-finite margin.
inline constexpr double kAutoMarginFraction = 0.25;
double border_margin(const SurfaceOptions& options, int width, int height);

/// The outward unit tangent of end `end` (0 first, 1 last point) of a fitted
/// curve if that end leaves the photo: no junction, within kBorderReach px
/// of the border (edge detectors lose the last pixels there), its direction
/// (the least-squares line of its control points in the last 32 px, up to a
/// corner, clamped a quarter pixel inside the photo as make_drawing() does
/// them) pointing out through that border at least 10 degrees steeply. make_drawing() extends the curve
/// there, side_map() the chain.
inline constexpr double kBorderReach = 4.5;
std::optional<Vec2> leaving_tangent(const FittedCurve& curve, int end, int width, int height);
/// Where q + s t (s >= 0, t a unit vector, q on the photo) leaves the
/// width x height photo, clamped onto its border.
Vec2 photo_exit(Vec2 q, Vec2 t, int width, int height);
/// p clamped a quarter pixel inside the width x height photo (a multiple of
/// the 1/256 px snapping): where make_drawing() puts fitted points.
Vec2 on_photo(Vec2 p, int width, int height);

/// Whether an open curve's end point q lies on the photo's border (within
/// 1.5 px of it): such ends keep their height, and go on beyond the border.
bool on_photo_border(Vec2 q, int width, int height);

/// Per control point and side: the sign s (+1, -1) of the profile, decided
/// from the band next to the curve (see above). [curve][side][point].
using Signs = std::vector<std::array<std::vector<int>, 2>>;
Signs decide_signs(const std::vector<FittedCurve>& curves, const Plane& L, const SurfaceOptions& options,
                   int threads = 0);

/// The drawing Solution 1 works on: the curves over the photo grown by
/// border_margin(), both sides enabled, extent sigma, height = sign, NURBS
/// weight w, free ends faded (not those on the image border or at
/// junctions), and ends on the border extended beyond it
/// (extend_border_ends()).
offset::Drawing make_drawing(const std::vector<FittedCurve>& curves, const Signs& signs, int width, int height,
                             const SurfaceOptions& options);

/// Extends every end of a curve of `drawing` (made by make_drawing(), curve
/// c from curves[c]) that leaves the photo (leaving_tangent()): control
/// points are appended along the tangent, about every kExtensionSpacing px,
/// out to a quarter pixel inside the drawing's domain, with the end's
/// attributes but the extent limited to the distance to the extension's end
/// (so that its end ray leaves no step in D); each point snapped to 1/256 px
/// like the fitted ones. An extension that would cross another curve is
/// halved until it does not (at most twice, then dropped). Returns per curve
/// end (2 c first point, 2 c + 1 last) whether it was extended. O(ends) plus
/// one crossing test of the drawing per round (one round unless extensions
/// cross).
inline constexpr double kExtensionSpacing = 16;
std::vector<std::uint8_t> extend_border_ends(offset::Drawing& drawing, const std::vector<FittedCurve>& curves, int width, int height);

/// Solution 1 (exact Voronoi cells) with step 3 threshold and no
/// high-curvature columns. Throws what offset::make_control_meshes throws.
offset::OffsetResult control_meshes(const offset::Drawing& drawing, const SurfaceOptions& options, int threads = 0);

/// One Cornsweet surface: a control mesh's columns with their final heights.
struct CornsweetSurface {
  std::vector<offset::MeshColumn> columns;
  bool closed = false;
  std::vector<double> z;        ///< z_{i,1} per column (log10 gain at the curve)
  std::vector<double> weight;   ///< w per column
  /// Diagnostics per column: mean textureness over M_i, the clipping bound on
  /// |z| (inf: none), z before the threshold step.
  std::vector<double> texture, bound, z_raw;
};

/// What the clipping test needs of the image: log-domain headroom (up: how
/// far D may rise) and footroom (down: how far it may fall) per pixel, exact
/// and as the minimum over each pixel's 3 x 3 neighbourhood (for the bounds,
/// which sample the surfaces' rays, not every pixel).
struct Headroom {
  Plane up, down;              ///< 3 x 3 minima
  Plane up_pixel, down_pixel;  ///< per pixel
};
Headroom headroom(const LinearImage& image, bool image_range = false, int threads = 0);

/// Heights of every mesh of `meshes` (Eq. 7.3 with clipping avoidance and the
/// threshold step). `T` may be empty (T = 1).
std::vector<CornsweetSurface> make_surfaces(const offset::OffsetResult& meshes, const Plane& T,
                                            const Headroom& room, const SurfaceOptions& options, int threads = 0);

/// The threshold step on one list of heights (log10 gains) in place:
/// u = 10^z - 1 gets |u_i - u_{i-1}| <= t (about; 2t across a sign change)
/// by the largest such sequence with |u| never increased and signs kept or
/// zeroed. `closed`: the list is a loop.
void threshold_heights(std::vector<double>& z, double t, bool closed);

/// The profile across the curve, at NURBS parameter v in [0, 1]: the
/// fraction f of the way from P_{i,1} to P_{i,3} in the image plane and the
/// height fraction p of z_{i,1}, for weight w.
struct ProfilePoint {
  double f, p;
};
ProfilePoint profile(double v, double w);
/// p as a function of f (inverse of profile()), for w. O(log) after a table.
double profile_at(double f, double w);

/// A triangle mesh of all surfaces for the rasteriser: per vertex its image
/// position, its height D and its surface index.
struct SurfaceMesh {
  std::vector<Vec2> positions;
  std::vector<double> values;     ///< 2 per vertex: D, surface index
  std::vector<int> face_offsets;  ///< CSR (quads and triangles)
  std::vector<int> face_vertices;
  /// Per face: how it sits in its surface's grid of samples, what decides
  /// the rasteriser's outline of it (which edges no other face shares): bit
  /// e (0..3) set when edge e (vertex e -> e+1) is on the outline, bit 4 + e
  /// when vertex e and e+1 are one vertex. With the face's positions and D,
  /// all that its pixels depend on (strokes/incremental.h compares faces by it).
  std::vector<std::uint8_t> face_outline;
};
/// Samples each surface about every `step` pixels along and across.
/// O(samples). The stage functions here take `threads` as
/// cornsweet::Options::threads (core/parallel.h); the result is the same for any.
inline constexpr double kTessellationStep = 1.5;  ///< enhance()'s step, in pixels
SurfaceMesh tessellate(const std::vector<CornsweetSurface>& surfaces, double step = kTessellationStep, int threads = 0);

/// Position and height of surface s at parameter (piece, u in [0, 1], v).
struct SurfacePoint {
  Vec2 xy;
  double z;
};
/// The surface's pieces: column ranges between tagged columns (corners,
/// junctions, ends): first column and count, wrapping for closed surfaces.
struct SurfacePiece {
  int first = 0, count = 0;
  bool periodic = false;
};
std::vector<SurfacePiece> surface_pieces(const CornsweetSurface& s);
SurfacePoint evaluate_surface(const CornsweetSurface& s, const SurfacePiece& piece, double u, double v);

}  // namespace surf2d::cornsweet
