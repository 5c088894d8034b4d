#pragma once
// Vector outputs shared by `surf2d convert` and `surf2d render`: the limit
// surface as tensor-product patches in PDF, PostScript, EPS (and SVG mesh
// gradients), with the colour tolerance the patches meet.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "apps/common.h"
#include "apps/diagnostics.h"
#include "apps/memory_guard.h"
#include "apps/view_fit.h"
#include "edits/mesh_file.h"
#include "gradmesh/view.h"
#include "gradmesh/png.h"
#include "interchange/layers.h"
#include "interchange/svg_export.h"
#include "interchange/vector_export.h"
#include "interchange/vector_surface.h"

namespace surf2d::app {

enum class VectorFormat { None, Pdf, Ps, Eps, Svg };

/// The vector format named by a file's extension (case-insensitive).
inline VectorFormat vector_format_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".pdf") return VectorFormat::Pdf;
  if (ext == ".ps") return VectorFormat::Ps;
  if (ext == ".eps") return VectorFormat::Eps;
  if (ext == ".svg") return VectorFormat::Svg;
  return VectorFormat::None;
}

struct VectorArgs {
  double tolerance = 1.0;
  int patch_level = -1;
  bool verbose = false;
  bool embed_raster = false;
  bool quiet = false;  ///< -q: no progress display and no patch report
};

/// --tolerance, --patch-level (and -v when `with_verbose`).
inline void add_vector_options(CLI::App& sub, VectorArgs& a, bool with_verbose) {
  sub.add_option("--tolerance", a.tolerance,
                 "vector output: largest colour error (CIEDE2000) of the bilinear patch colours against the "
                 "surface")
      ->check(CLI::Range(1e-3, 100.0))
      ->capture_default_str();
  sub.add_option("--patch-level", a.patch_level,
                 "vector output: refinement level the patches come from (default: the first that meets the "
                 "tolerances)")
      ->check(CLI::Range(0, 12));
  sub.add_flag("--embed-raster", a.embed_raster,
               "SVG output: also embed a PNG of the page under the mesh gradients, for renderers without mesh "
               "gradients (browsers, librsvg, resvg)");
  sub.add_flag("-q,--quiet", a.quiet,
               "no progress display and, for vector output, no patch report on stderr (warnings and errors still "
               "shown)");
  if (with_verbose) sub.add_flag("-v,--verbose", a.verbose, "print the patch report");
}

/// Writes the mesh's limit surface as a vector file; prints the report line
/// (always, on stderr, as "surf2d: OUT: ...") and a warning when the
/// tolerance was not met.
inline void write_vector_output(const MeshWithEdits& file, const RefineOptions& refine, const VectorArgs& args,
                                const std::string& input, const std::string& output, VectorFormat format,
                                std::optional<View> view, std::optional<int> width, std::optional<int> height) {
  VectorExportOptions vo;
  vo.tolerance = args.tolerance;
  if (args.patch_level >= 0) vo.level = args.patch_level;
  vo.threads = refine.threads;
  // Per-face patch levels for PDF / PS / EPS; SVG keeps one level (its
  // <meshgradient> grids follow the faces of one level).
  vo.adaptive_levels = format != VectorFormat::Svg;
  {
    // The patches come from the refinement to the patch level (at least the
    // first one; deeper levels are tried only while patches are too coarse,
    // each guarded by the refiner's own budget): refuse what cannot fit with
    // the estimate and what to do, as `render` does.
    const int first = first_patch_level(file.mesh, file.edits, refine.scheme);
    RefineOptions at = refine;
    at.levels = std::max(first, args.patch_level);
    at.limit = true;
    MemoryEstimate e;
    e.add("the program", baseline_bytes()).add("the mesh", mesh_bytes(file.mesh));
    const long long faces = add_refinement(e, file.mesh, at);
    e.add("the patches of its " + std::to_string(faces) + " faces", kVectorBytesPerPatchFace * static_cast<double>(faces));
    Blame blame;
    if (at.levels == first)  // (no lower --patch-level to suggest)
      blame.hint = "level " + std::to_string(first) + " is the first level whose faces can all be patches (" +
                   to_string(refine.scheme) + " scheme); " +
                   (refine.scheme == Scheme::Ternary ? "--scheme catmull-clark or binary refines less, or "
                                                     : std::string()) +
                   "split the mesh into smaller ones";
    else
      blame.hint = "use a lower --patch-level (the first whose faces can all be patches is " +
                   std::to_string(first) + ")";
    guard_memory(e, "building the patches of " + output, blame);
  }
  Warnings warnings;
  const VectorSurface surface = build_vector_surface(file.mesh, file.edits, refine, vo, &warnings);
  warn_all(warnings, input);
  const VectorPage page = make_page(view ? *view : default_view(file.mesh), width, height);
  PdfOptions po;
  po.threads = refine.threads;
  switch (format) {
    case VectorFormat::Pdf: write_pdf(surface, page, output, po); break;
    case VectorFormat::Ps: write_ps(surface, page, output, false, po); break;
    case VectorFormat::Eps: write_ps(surface, page, output, true, po); break;
    case VectorFormat::Svg: {
      SvgExportOptions so;
      if (args.embed_raster) {
        LayeredPicture picture;
        picture.layers.push_back(Layer{input, file, std::nullopt});
        RenderOptions ro;
        ro.view = page.view;
        ro.width = std::max(1, static_cast<int>(std::lround(page.width_pt / kPointsPerUnit)));
        ro.height = std::max(1, static_cast<int>(std::lround(page.height_pt / kPointsPerUnit)));
        ro.refine = refine;
        ro.refine.levels = kAutoLevels;
        ro.refine.limit = true;
        ro.space = file.mesh.space;
        Warnings rw;
        so.raster_png = encode_png(render_layers(picture, ro, &rw));
        warn_all(rw, input);
      }
      write_svg(surface, page, output, so);
      break;
    }
    case VectorFormat::None: throw ArgumentError("internal: no vector format for '" + output + "'");
  }
  if (!surface.report.met)
    warn(output + ": " + surface.report.summary() + "; raise --tolerance or set --patch-level");
  else if (!args.quiet)
    std::cerr << "surf2d: " << output << ": " << surface.report.summary() << "\n";
}

/// The page of a vector output and the file: an SVG input's page (when no
/// --view, -W or -H says otherwise) or the view `surf2d render` shows by
/// default, letterboxed as render does when -W and -H are both given; then
/// write_vector_output(). `refine` (--scheme, --space, ...) applies to `file`.
inline void write_vector_page(MeshWithEdits& file, RefineArgs refine, const VectorArgs& args,
                              const std::optional<SourcePage>& source_page, std::optional<View> view,
                              std::optional<int> width, std::optional<int> height, const std::string& input,
                              const std::string& output, VectorFormat format) {
  const View picture = source_page ? View{source_page->x0, source_page->y0, source_page->x1, source_page->y1}
                                   : default_view(file.mesh);
  if (source_page && !view && !width && !height) width = static_cast<int>(std::lround(source_page->width_px));
  RenderOptions fit;
  fit.view = view;
  fit.width = width;
  fit.height = height;
  fit_view_to_size(fit, picture, input_name(input));
  const RefineOptions options = refine_options(refine, file.mesh);
  write_vector_output(file, options, args, input_name(input), output, format, fit.view ? *fit.view : picture, width,
                      height);
}

}  // namespace surf2d::app
