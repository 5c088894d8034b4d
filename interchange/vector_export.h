#pragma once
// Writing a VectorSurface as PDF (one page, ShadingType 7 patch meshes) and
// as PostScript / EPS (LanguageLevel 3 shfill with the same patch data).
//
// The page is a rectangle of mesh coordinates (y down, as `surf2d render`):
// by default the view `surf2d render` shows (the control bounding box plus
// 5 %), so that rendering the page at W x H pixels in any viewer gives the
// same picture as `surf2d render -W W -H H`. Mesh units are CSS pixels
// (1 unit = 0.75 pt), as in SVG.
//
// The patches are limited to the surface's outline (an exact Bezier path, the
// same points as the patch edges): in PDF by a soft mask, whose edges every
// viewer we test anti-aliases, in PostScript by a clip path. Narrow "skirt"
// patches under the outline (skirt_patches()) give the anti-aliased edge
// pixels their colour. The patches themselves are never stroked.
#include <filesystem>
#include <optional>
#include <string>

#include "gradmesh/view.h"
#include "interchange/vector_surface.h"

namespace surf2d {

struct VectorPage {
  View view;                ///< mesh rectangle shown
  double width_pt = 0;      ///< page size in PostScript points
  double height_pt = 0;
};

/// Points per mesh unit (mesh units are CSS px).
inline constexpr double kPointsPerUnit = 0.75;

/// The page for `view`: width_px x height_px CSS pixels when given (a missing
/// one follows the view's aspect, as resolve_size() does), otherwise the
/// view's own size in units, or 800 px wide when that is below 16 or above
/// 16384 units. Validates the view (ArgumentError).
VectorPage make_page(const View& view, std::optional<int> width_px = {}, std::optional<int> height_px = {});

struct PdfOptions {
  /// Coordinates: a global grid (patch_stream.h) whose step is at most
  /// grid_px page pixels (rounded down to a power of two, and at least
  /// 2^-30 of the drawing), coded per shading in coord_bits (16, 24 or 32)
  /// relative to the shading's window. 1/64 px: positions within 1/128 px.
  double grid_px = 1.0 / 64;
  int coord_bits = 16;      ///< BitsPerCoordinate
  int color_bits = 16;     ///< BitsPerComponent (8 or 16)
  /// zlib level 0..9 (0: no /FlateDecode). Patch data barely compresses
  /// beyond level 1 (10k-face grid: level 2 is 2 % smaller and 30 % slower).
  int compression = 1;
  long long patches_per_shading = 1 << 14;  ///< at most; shadings are compressed in parallel
  /// Edge-sharing flags (patch_stream.h): ~17 % smaller files, but faint
  /// banding lines along patch edges in poppler.
  bool share_edges = false;
  bool clip_to_outline = true;
  /// PDF: the outline as a soft mask (anti-aliased by poppler, MuPDF and
  /// Ghostscript alike) instead of a clip path. PostScript always clips.
  bool soft_mask = true;
  /// Width (page pixels) of the skirt patches under the outline (skirt_patches()); 0: none.
  double skirt_px = 1.5;
  int threads = 0;  ///< 0: all cores, 1: serial, K: K threads (core/parallel.h); same bits
};

/// The PDF bytes. Deterministic (no dates). O(patches).
std::string format_pdf(const VectorSurface& surface, const VectorPage& page, const PdfOptions& options = {});
/// format_pdf() then an atomic write; IoError naming the path on failure.
void write_pdf(const VectorSurface& surface, const VectorPage& page, const std::filesystem::path& path,
               const PdfOptions& options = {});

/// PostScript (eps = false: a one-page DSC document with setpagedevice) or
/// EPS (eps = true: EPSF-3.0 with a BoundingBox, no page device changes).
/// The patch data is Flate-compressed and ASCII85-encoded.
std::string format_ps(const VectorSurface& surface, const VectorPage& page, bool eps, const PdfOptions& options = {});
void write_ps(const VectorSurface& surface, const VectorPage& page, const std::filesystem::path& path, bool eps,
              const PdfOptions& options = {});

}  // namespace surf2d
