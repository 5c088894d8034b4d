#pragma once
// SVG 2 mesh gradients (<meshgradient>, as Inkscape writes and reads them)
// into gradient meshes.
//
// Each shape filled with a mesh gradient (fill="url(#m)" or style="fill:
// url(#m)") gives one mesh, in paint order. The gradient's rows, patches and
// stops are read as Inkscape reads them: stop k of a patch is side k (0 top,
// 1 right, 2 bottom, 3 left, clockwise) with its path ("l dx,dy", "L x,y",
// "c x1,y1 x2,y2 x3,y3" or "C ..." from the side's start), and its
// stop-color / stop-opacity (attributes, style, style sheets) belong to
// corner k, the start of side k; sides and corners shared with the patch
// above or to the left are omitted (first row: 4 / 3 stops, later rows 3 /
// 2); a side ending on a known corner does not move it. x, y (the first
// corner), gradientUnits (userSpaceOnUse or objectBoundingBox),
// gradientTransform, href / xlink:href chains (rows from the first gradient
// in the chain that has them, every attribute from the nearest one that
// sets it), type (coons or bicubic: both become one smooth surface whose
// level-1 colours follow the patches: bilinear, or bicubic with Inkscape's
// slopes, interchange/bicubic_slopes.h),
// Inkscape's tensor="dx,dy dx,dy dx,dy dx,dy" (the interior control points,
// relative to the corners), the shape's transform, and its outline as the
// clip.
//
// How the geometry is mapped (docs/interchange.md, "SVG import"):
//  * every distinct patch corner is a control vertex with its colour;
//    corners at the same position are merged (a patch that collapses to
//    three corners becomes a triangle; two corners or fewer: dropped, with a
//    warning);
//  * the handle of a side at corner a towards corner b gives the directional
//    weight d_ab = 2 (h - a).(b - a) / |b - a|^2 (clamped to [0, 2]): the
//    ternary step puts its edge point at d_ab / 2 along the side, where the
//    handle's own component along the side lies; straight sides with handles
//    at thirds give the default 2/3;
//  * what weights cannot express (handles off the side's direction, tensor
//    points) becomes multi-resolution position edits at level 1 that move
//    the ternary edge and face points onto the patch's Bezier control
//    points, so each quad's level-1 control net is the patch's 4 x 4 net;
//  * the limit surface is a smooth (C1) B-spline of those nets, not the
//    Coons patches themselves: the largest distance between a side and the
//    limit boundary or patch edge is reported (side_error).
// Colours: Inkscape interpolates bilinearly in sRGB, C0 across patches; the
// mesh interpolates the corner colours exactly (Condition 1) and smoothly,
// in the sRGB working space by default (closest to Inkscape).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "edits/edits.h"
#include "core/color.h"
#include "core/errors.h"
#include "halfedge/mesh.h"
#include "core/types.h"
#include "svg/document.h"
#include "svg/path.h"

namespace surf2d {

struct SvgMeshOptions {
  ColorSpace space = ColorSpace::SRGB;  ///< working space of the imported meshes
  /// Level-1 position edits for off-axis handles and tensor points (see above).
  bool fit_handles = true;
  /// With fit_handles: level-1 colour offsets that give the ternary edge and
  /// face points the colour Inkscape's patch has at their parameters
  /// (bilinear in sRGB between the corners), so the colour's slopes at the
  /// corners follow the patches instead of starting flat.
  bool fit_colors = true;
};

struct ImportedMesh {
  std::string gradient;   ///< the meshgradient's id
  std::string shape;      ///< the shape that uses it, `<rect id="r"> (line 12)`
  Mesh mesh;              ///< document user units (the SVG page's), y down
  Edits edits;            ///< level-1 position edits (fit_handles), ternary numbering
  svg::Path clip;         ///< the shape's outline in document units (what Inkscape clips the mesh to)
  int patches = 0;        ///< patches read
  /// Largest distance (document units) between a patch side and the mesh's
  /// limit surface at the same parameter, sampled on the boundary sides.
  double side_error = 0;
};

struct SvgMeshImport {
  std::vector<ImportedMesh> meshes;  ///< in paint order
  Box2 page;                         ///< the SVG page (viewBox) in document units
  double width = 0, height = 0;      ///< the page size in CSS px
  Warnings warnings;                 ///< the SVG reader's and the importer's, naming elements
};

/// Imports every shape filled with a mesh gradient. Throws ParseError
/// ("FILE:LINE: <meshpatch>: what, what to do") for malformed gradients:
/// rows of different lengths, wrong stop counts, paths that are not one l, L,
/// c or C segment, bad tensor, x, y or transform values, href cycles,
/// unknown gradientUnits; InputError when no shape uses a mesh gradient.
SvgMeshImport import_svg_meshes(const svg::Document& document, const SvgMeshOptions& options = {});
/// read_svg() then import_svg_meshes().
SvgMeshImport read_svg_meshes(const std::filesystem::path& path, const SvgMeshOptions& options = {});

}  // namespace surf2d
