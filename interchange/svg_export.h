#pragma once
// Writing a VectorSurface as SVG 2 mesh gradients that Inkscape opens, renders
// and edits (its <meshgradient> dialect, ../shared/reference/formats.md).
//
// Layout of the file:
//  * the page: width / height in CSS px and a viewBox of the mesh rectangle
//    (VectorPage, as the PDF and PostScript writers use), so the same -W
//    gives the same picture in every viewer;
//  * one <meshgradient> per grid of patches (svg_mesh_grids()): faces of the
//    patch level that form a rectangular block of the quad mesh are one
//    grid of their sub-patches, written as rows of patches with Inkscape's
//    shared-edge omission (absolute C sides, corner colours as stop-color in
//    style, the interior tensor points in Inkscape's tensor attribute: the
//    patches are tensor-product patches, not Coons patches); the skirt
//    patches under the outline as one row per outline loop;
//  * each mesh fills a rectangle around its patches (a mesh gradient paints
//    nothing outside its patches: no anti-aliased shape edges meet inside
//    the surface, so there are no seams), all inside one group clipped by
//    the surface's outline (an exact Bezier path, anti-aliased by viewers);
//  * optionally (embed_raster) a PNG of the same page under the meshes, for
//    renderers without mesh gradients (browsers, librsvg, resvg).
// Coordinates are written with the fewest decimals that keep every point
// within 1/512 page pixel (or, on request, in the shortest form that reads
// back to the same double); the text is a function of the double, so shared
// corners and sides stay identical; colours are 8-bit #rrggbb (the form
// Inkscape writes; at most 1/510 per channel off).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "interchange/vector_export.h"
#include "interchange/vector_surface.h"

namespace surf2d {

/// One <meshgradient>: cols x rows patches, row-major. Cell (i, j) is patch
/// `patch[j * cols + i]` of the surface turned by `turn` quarter turns: the
/// patch's corner (m + turn) % 4 is the cell's corner m (0 top-left, then
/// along the top side, as the SVG stops go). Neighbouring cells share a
/// side: the same points, bit for bit.
struct SvgMeshGrid {
  int cols = 0, rows = 0;
  std::vector<long long> patch;
  std::vector<std::uint8_t> turn;
};

/// The surface's patches as grids, each patch in exactly one: faces of the
/// patch level are grown greedily (seeds in face order, one row or column
/// at a time in turn on each side) into rectangular blocks of the quad mesh
/// (each face's neighbours across its sides where the block says; faces
/// turned to fit), and a block of faces is the grid of their sub-patches.
/// A regular quad mesh without holes is one grid. Deterministic.
/// O(faces * block perimeter).
std::vector<SvgMeshGrid> svg_mesh_grids(const VectorSurface& surface);

inline constexpr int kSvgAutoDecimals = -1;
inline constexpr int kSvgExactDecimals = -2;

/// The surface's patches in the order and orientation the SVG writes them:
/// grid after grid, row-major, each patch turned as its cell says (corner
/// colours with it). What Cairo's mesh pattern gets from Inkscape, for
/// comparisons with Cairo's own rasteriser. O(patches).
TensorPatches svg_ordered_patches(const VectorSurface& surface, const std::vector<SvgMeshGrid>& grids);

struct SvgExportOptions {
  /// PNG bytes of the page (same size and view) to embed under the meshes.
  std::vector<unsigned char> raster_png;
  /// Width (page pixels) of the skirt patches under the outline; 0: none.
  double skirt_px = 1.5;
  bool clip_to_outline = true;
  /// Decimals of the patch and outline coordinates (mesh units):
  /// kSvgAutoDecimals: the fewest that keep every point within 1/512 page
  /// pixel; kSvgExactDecimals: the shortest text that reads back to the same
  /// double; N >= 0: N decimals. Equal points are always the same text, so
  /// shared patch edges stay identical.
  int decimals = kSvgAutoDecimals;
};

/// The SVG text. Deterministic. O(patches).
std::string format_svg(const VectorSurface& surface, const VectorPage& page, const SvgExportOptions& options = {});
/// format_svg() then an atomic write; IoError naming the path on failure.
void write_svg(const VectorSurface& surface, const VectorPage& page, const std::filesystem::path& path,
               const SvgExportOptions& options = {});

}  // namespace surf2d
