#pragma once
// Writing a VectorSurface as SVG 2 mesh gradients that Inkscape opens, renders
// and edits (its <meshgradient> dialect, ../shared/reference/formats.md).
//
// Layout of the file:
//  * the page: width / height in CSS px and a viewBox of the mesh rectangle
//    (VectorPage, as the PDF and PostScript writers use), so the same -W
//    gives the same picture in every viewer;
//  * one <meshgradient> per face of the patch level: the face's a x b
//    sub-patches form a grid, written as b rows of a patches with Inkscape's
//    shared-edge omission (absolute C sides, corner colours as stop-color in
//    style, the interior tensor points in Inkscape's tensor attribute: the
//    patches are tensor-product patches, not Coons patches); the skirt
//    patches under the outline as single-patch meshes;
//  * each mesh fills a rectangle around its patches (a mesh gradient paints
//    nothing outside its patches: no anti-aliased shape edges meet inside
//    the surface, so there are no seams), all inside one group clipped by
//    the surface's outline (an exact Bezier path, anti-aliased by viewers);
//  * optionally (embed_raster) a PNG of the same page under the meshes, for
//    renderers without mesh gradients (browsers, librsvg, resvg).
// Coordinates are written in the shortest form that reads back to the same
// double (std::to_chars), so shared corners stay bit-identical; colours are
// 8-bit #rrggbb (the form Inkscape writes; at most 1/510 per channel off).
#include <filesystem>
#include <string>
#include <vector>

#include "interchange/vector_export.h"
#include "interchange/vector_surface.h"

namespace surf2d {

struct SvgExportOptions {
  /// PNG bytes of the page (same size and view) to embed under the meshes.
  std::vector<unsigned char> raster_png;
  /// Width (page pixels) of the skirt patches under the outline; 0: none.
  double skirt_px = 1.5;
  bool clip_to_outline = true;
};

/// The SVG text. Deterministic. O(patches).
std::string format_svg(const VectorSurface& surface, const VectorPage& page, const SvgExportOptions& options = {});
/// format_svg() then an atomic write; IoError naming the path on failure.
void write_svg(const VectorSurface& surface, const VectorPage& page, const std::filesystem::path& path,
               const SvgExportOptions& options = {});

}  // namespace surf2d
