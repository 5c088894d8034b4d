#pragma once
// The gradient-mesh primitive: control mesh (with its multi-resolution edits)
// -> refine -> rasterise -> Image.
#include <functional>
#include <optional>

#include "core/color.h"
#include "core/errors.h"
#include "edits/edits.h"
#include "gradmesh/image.h"
#include "gradmesh/png.h"
#include "gradmesh/view.h"
#include "halfedge/mesh.h"
#include "subdivide/refine.h"
#include "subdivide/tessellate.h"

namespace surf2d {

/// Hard cap of automatically chosen refinement levels.
inline constexpr int kMaxAutoLevels = 8;
/// Fewest automatically chosen refinement levels.
inline constexpr int kMinAutoLevels = 3;
/// Target length of a refined edge in output pixels.
inline constexpr double kTargetEdgePixels = 2.0;

/// RenderOptions::refine.levels value that lets render() choose (auto_levels()).
inline constexpr int kAutoLevels = -1;

struct RenderOptions {
  /// How to refine (scheme, corner rule, limit projection, threads). levels:
  /// kAutoLevels (the default) for auto_levels(), else >= 0; limit: true by
  /// default (the picture of the limit surface), false draws the finest
  /// level's values as they are. refine.threads (0: all cores, 1: serial, K:
  /// K threads; core/parallel.h) is the whole render's: render() refines and
  /// rasterises with it, and the picture is the same for every value.
  RefineOptions refine{.levels = kAutoLevels, .limit = true};
  std::optional<View> view;             ///< unset: default_view(mesh)
  std::optional<int> width, height;     ///< a missing one follows the view's aspect (view.h)
  std::optional<ColorSpace> space;      ///< overrides mesh.space (the working colour space)
  /// With refine.levels == kAutoLevels and refine.limit (the defaults):
  /// true renders adaptively (refine uniformly only to adaptive_base_level(),
  /// then tessellate the limit surface per face for the output resolution,
  /// subdivide/tessellate.h); false refines uniformly to auto_levels().
  /// Explicit levels always refine uniformly, and so do meshes with corner
  /// colours (face-varying colours; the tessellation has one colour per vertex).
  bool adaptive = true;
  /// Adaptive rendering: largest deviation of the tessellation from the
  /// limit surface's outline, in output pixels, held along the boundary
  /// edges only (TessellateOptions::boundary_outline_only; the interior,
  /// that of faces with a boundary edge included, tolerates 10x
  /// that in position, up to 40x where the colour it moves stays within
  /// the colour tolerance; colour is held to about one 8-bit step; no
  /// grid finer than 1 pixel is made for either).
  double adaptive_tolerance = 0.05;
  /// Adaptive rendering: called with the tessellation's vertex and face
  /// counts before it is allocated (TessellateOptions::on_size), e.g. for a
  /// memory guard, which may throw from it.
  std::function<void(long long vertices, long long faces)> on_tessellation_size;
};

/// The level adaptive rendering refines to uniformly before tessellating:
/// the first all-quad level after the scheme's special steps (ternary 2,
/// binary 2, catmull-clark 1), or the deepest edit's level when deeper.
int adaptive_base_level(Scheme scheme, int deepest_edit);

/// Refinement levels such that refined edges span at most ~kTargetEdgePixels
/// output pixels: the longest control edge (in pixels of this view and size)
/// divided by the per-level factor (ternary: 3 for level 1 then 2; binary and
/// Catmull-Clark: 2 per level), at least kMinAutoLevels and at most
/// kMaxAutoLevels; lowered (never below kMinAutoLevels) when the estimated
/// refined face count would exceed max(width * height, 2^20).
int auto_levels(const Mesh& mesh, Scheme scheme, const View& view, int width, int height);

/// The fewest uniform levels whose refined edges are at most one output
/// pixel long (the longest control edge in pixels divided by the per-level
/// factors, as in auto_levels(), without its caps; at most 16).
/// Levels beyond it do not change the picture visibly (the limit projection
/// puts the vertices on the surface) but cost about 4x time and memory each:
/// `surf2d render --levels` warns.
int visible_levels(const Mesh& mesh, Scheme scheme, const View& view, int width, int height);

/// Everything render() decides before refining, for the CLI to report.
struct RenderPlan {
  View view;
  int width = 0, height = 0;
  int levels = 0;             ///< uniform levels (adaptive: the base level, adaptive_base_level())
  bool adaptive = false;      ///< the limit surface is tessellated adaptively from level `levels`
  bool edits_deeper = false;  ///< levels were raised to reach the deepest edit
  ColorSpace space = ColorSpace::Lab;
};
/// Resolves view, size (validated), levels and colour space from `options`;
/// the levels reach at least the deepest edit (edits.max_level()). Adaptive
/// when options.adaptive, options.refine.limit and automatic levels. Throws
/// ArgumentError for a mesh without faces, levels < 0 other than
/// kAutoLevels, bad view/size.
RenderPlan plan_render(const Mesh& mesh, const Edits& edits, const RenderOptions& options);
RenderPlan plan_render(const Mesh& mesh, const RenderOptions& options);  ///< without edits

/// The tessellation options of an adaptive plan (screen map, tolerances from
/// options.adaptive_tolerance and the working space, threads): what render()
/// passes to tessellate_limit().
TessellateOptions tessellate_options(const RenderPlan& plan, const RenderOptions& options);

/// Renders a validated control mesh with its multi-resolution edits:
/// plan_render(); adaptive plans: the one-shot evaluation with edits to the
/// base level, tessellate_limit() (closed-form patches, local refinement
/// near extraordinary vertices, darts, irregular creases and semi-sharp
/// edges), folds detected on the tessellation, rasterize(); uniform plans:
/// the one-shot evaluation with the edit layer (refine(mesh,
/// edits, ...) of edits/applied_edits.h), detect_folds() (a warning line per
/// fold set is appended to *warnings when given), rasterize(). Edits that
/// cannot be applied are warnings (or, with warnings == nullptr, an
/// InputError naming the first one); when the refinement the deepest edit
/// needs is too large, throws InputError naming that edit. Deterministic;
/// serial and parallel results are identical.
Image render(const Mesh& mesh, const Edits& edits, const RenderOptions& options, Warnings* warnings = nullptr);
/// render() of a mesh without edits.
Image render(const Mesh& mesh, const RenderOptions& options, Warnings* warnings = nullptr);

/// render() into `out`, for callers that render again and again (a viewer,
/// a batch, an animation): an image of the output's size is kept and
/// overwritten (every pixel is written; its memory is reused, so no fresh
/// pages are mapped and cleared per call), any other is replaced. The same
/// bits as render(), the same throws (on a throw `out` may be partly written).
void render_into(const Mesh& mesh, const Edits& edits, const RenderOptions& options, Image& out,
                 Warnings* warnings = nullptr);

/// render() straight to a PNG file's bytes (8 or 16 bits per sample,
/// compression 0..kMaxPngCompression, png.h): byte for byte
/// encode_png(render(...), bit_depth, compression), without the float image:
/// the rasteriser's tiles go into the PNG's scanlines (4 or 8 bytes a pixel
/// instead of 16 + 4 or 8). Throws as render(), and ArgumentError for a bad
/// depth or level.
std::vector<unsigned char> render_png(const Mesh& mesh, const Edits& edits, const RenderOptions& options,
                                      int bit_depth = 8, int compression = kDefaultPngCompression,
                                      Warnings* warnings = nullptr);
std::vector<unsigned char> render_png(const Mesh& mesh, const RenderOptions& options, int bit_depth = 8,
                                      int compression = kDefaultPngCompression, Warnings* warnings = nullptr);

/// The same, on an already-refined mesh (no refinement, folds still reported).
Image render_refined(const RefinedMesh& refined, const View& view, int width, int height,
                     int threads = 0, Warnings* warnings = nullptr);

}  // namespace surf2d
