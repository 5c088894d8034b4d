#include "gradmesh/render.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "core/memory_limit.h"
#include "core/parallel.h"
#include "edits/applied_edits.h"
#include "gradmesh/folds.h"
#include "gradmesh/rasterize.h"
#include "subdivide/refiner.h"
#include "subdivide/tessellate.h"

namespace surf2d {
namespace {

// Faces after `levels` steps, estimated: the ternary step makes ~9 faces of
// a quad (n^2 / 16 * 9 in general, at least n + 1), a binary or Catmull-Clark
// step n quads of an n-gon, and every later step 4 of a quad.
double predicted_faces(const Mesh& mesh, Scheme scheme, int levels) {
  if (levels == 0) return mesh.num_faces();
  double f1 = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int n = mesh.face_size(f);
    f1 += scheme == Scheme::Ternary ? std::max(n + 1.0, 9.0 * n * n / 16.0) : n;
  }
  return f1 * std::pow(4.0, levels - 1);
}

}  // namespace

namespace {

// The longest control edge in output pixels.
double longest_edge_pixels(const Mesh& mesh, const View& view, int width, int height) {
  validate_view(view);
  validate_size(width, height);
  const double sx = width / (view.x1 - view.x0), sy = height / (view.y1 - view.y0);
  double longest = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto fv = mesh.face(f);
    for (size_t k = 0; k < fv.size(); ++k) {
      const Vec2 a = mesh.positions[fv[k]], b = mesh.positions[fv[(k + 1) % fv.size()]];
      const double dx = (b.x - a.x) * sx, dy = (b.y - a.y) * sy;
      const double len = std::sqrt(dx * dx + dy * dy);
      if (std::isfinite(len)) longest = std::max(longest, len);
    }
  }
  return longest;
}

// Per-level factor of refined edge lengths (ternary: 3 for level 1, then 2).
double level_factor(Scheme scheme, int level) { return (scheme == Scheme::Ternary && level == 1) ? 3.0 : 2.0; }

}  // namespace

int visible_levels(const Mesh& mesh, Scheme scheme, const View& view, int width, int height) {
  double len = longest_edge_pixels(mesh, view, width, height);
  int levels = 0;
  while (levels < 16 && len > 1.0) len /= level_factor(scheme, ++levels);
  return levels;
}

int auto_levels(const Mesh& mesh, Scheme scheme, const View& view, int width, int height) {
  const double longest = longest_edge_pixels(mesh, view, width, height);
  int levels = 0;
  double len = longest;
  while (levels < kMaxAutoLevels && (levels < kMinAutoLevels || len > kTargetEdgePixels)) {
    ++levels;
    len /= level_factor(scheme, levels);
  }
  const double cap = std::max(static_cast<double>(width) * height, static_cast<double>(1 << 20));
  while (levels > kMinAutoLevels && predicted_faces(mesh, scheme, levels) > cap) --levels;
  return levels;
}

int adaptive_base_level(Scheme scheme, int deepest_edit) {
  return std::max(scheme == Scheme::CatmullClark ? 1 : 2, deepest_edit);
}

RenderPlan plan_render(const Mesh& mesh, const Edits& edits, const RenderOptions& o) {
  if (mesh.num_faces() == 0) throw ArgumentError("render: the mesh has no faces");
  if (o.refine.levels < 0 && o.refine.levels != kAutoLevels)
    throw ArgumentError("render: levels must be >= 0, not " + std::to_string(o.refine.levels));
  check_threads(o.refine.threads, "RenderOptions::refine.threads");
  RenderPlan plan;
  plan.view = o.view ? *o.view : default_view(mesh);
  const ImageSize size = resolve_size(plan.view, o.width, o.height);
  plan.width = size.width, plan.height = size.height;
  // Corner colours (face-varying) stay uniform: the adaptive tessellation
  // (subdivide/tessellate.h) carries one colour per vertex.
  plan.adaptive = o.adaptive && o.refine.limit && o.refine.levels == kAutoLevels && !mesh.has_corner_colors();
  if (plan.adaptive) {
    if (!(o.adaptive_tolerance > 0) || !std::isfinite(o.adaptive_tolerance))
      throw ArgumentError("render: adaptive_tolerance must be a positive number of pixels");
    plan.levels = adaptive_base_level(o.refine.scheme, 0);
  } else {
    plan.levels = o.refine.levels != kAutoLevels ? o.refine.levels
                                                 : auto_levels(mesh, o.refine.scheme, plan.view, plan.width, plan.height);
  }
  plan.edits_deeper = edits.max_level() > plan.levels;
  plan.levels = std::max(plan.levels, edits.max_level());
  plan.space = o.space ? *o.space : mesh.space;
  return plan;
}

RenderPlan plan_render(const Mesh& mesh, const RenderOptions& o) { return plan_render(mesh, Edits{}, o); }

Image render_refined(const RefinedMesh& refined, const View& view, int width, int height, int threads,
                     Warnings* warnings) {
  RasterOptions ro;
  ro.view = view, ro.width = width, ro.height = height, ro.threads = threads;
  Image img = rasterize(refined, ro);
  if (warnings) {
    const std::vector<int> folds = detect_folds(refined);
    if (!folds.empty()) warnings->push_back(fold_warning(refined, folds));
  }
  return img;
}

namespace {

// The tessellation budget when the caller sets no on_tessellation_size (a
// library user, the SVG layers): the tessellation and what the rasteriser
// builds from it, ~70 bytes a vertex and ~80 a face (the figures of
// apps/memory_guard.cpp's tessellation_bytes(), measured against peaks in
// tests/apps/memory_test.cpp), held against core/memory_limit.h's limit
// before anything is allocated.
void refuse_beyond_memory_limit(long long vertices, long long faces) {
  const double bytes = 70.0 * static_cast<double>(vertices) + 80.0 * static_cast<double>(faces);
  const double limit = memory_limit();
  if (bytes <= limit) return;
  throw InputError("the adaptive tessellation for this view and size would have " + std::to_string(vertices) +
                   " vertices and " + std::to_string(faces) + " faces, about " + format_bytes(bytes) +
                   " of memory, more than the limit of " + format_bytes(limit) + memory_limit_source() +
                   "; render a smaller image (--width/--height) or a smaller --view, or move the control points or "
                   "handles that lie far outside the picture");
}

}  // namespace

TessellateOptions tessellate_options(const RenderPlan& plan, const RenderOptions& o) {
  TessellateOptions to;
  to.corner_rule = o.refine.corner_rule;
  to.x0 = plan.view.x0, to.y0 = plan.view.y0;
  to.sx = plan.width / (plan.view.x1 - plan.view.x0), to.sy = plan.height / (plan.view.y1 - plan.view.y0);
  to.width = plan.width, to.height = plan.height;
  to.boundary_tolerance = o.adaptive_tolerance;
  // Faces with a boundary edge: the outline (their boundary edges) within
  // the outline tolerance, the rest of the face as an interior face (a
  // straight boundary no longer makes its whole ring of faces fine).
  to.boundary_outline_only = true;
  // Interior faces: only colours move. Fine at 10x the outline tolerance,
  // or up to 40x where the colour it moves (slope x deviation) stays within
  // the colour tolerance (TessellateOptions::interior_by_value).
  to.interior_by_value = true;
  to.interior_fallback_tolerance = 10 * o.adaptive_tolerance;
  to.position_tolerance = 40 * o.adaptive_tolerance;
  // About one 8-bit sRGB step in the working space (a bound on the worst
  // point of a face; the mean error is far below it: every example renders
  // at >= 59 dB PSNR against uniform --levels 8, bench/README.md). A quarter
  // step (0.1 Lab) cost 1.5x the rasteriser's time for 1-3 dB.
  to.value_tolerance = plan.space == ColorSpace::Lab ? 0.4 : plan.space == ColorSpace::SRGB ? 4e-3 : 1e-3;
  to.min_spacing = 1.0;
  // Neighbouring rates differ by at most 1: with the coarser colour
  // tolerance, rate jumps of 2 and more made strip slivers fold (the flower
  // at 256-400 px with --interpolate-positions: 16 folded faces reported).
  to.max_rate_step = 1;
  // Near extraordinary vertices a patch stands for the surface once it is
  // within 2x the outline tolerance of the limit (boundary faces: 1x).
  to.limit_tolerance = 2 * o.adaptive_tolerance;
  to.threads = o.refine.threads;
  to.on_size = o.on_tessellation_size;
  if (!to.on_size) to.on_size = refuse_beyond_memory_limit;
  return to;
}

namespace {

// The last step of render() and render_png(): rasterise the surface's mesh
// into the caller's kind of picture.
using RasterStep = std::function<void(const RasterMesh&, ColorSpace, const RasterOptions&)>;

// The adaptive tessellation's vertex budget: one vertex an output pixel (at
// least 2^18), plus 16 a level face (a face off the view still gets 3 x 3
// points). Past it the grids resolve what no pixel shows, and the uniform
// automatic levels (auto_levels(): at most max(pixels, 2^20) faces) cost no
// more: a face reaching far outside the view (a handle at 3e7 planned 195M
// vertices at 120 x 120 px), the fan of slivers a huge n-gon becomes (a
// 300-gon at 800 px planned ~1M vertices: 2.5 s, 197 MB, where the uniform
// levels take 0.2 s, 26 MB). The flower at 4096 px plans ~160k.
long long adaptive_vertex_budget(const RenderPlan& plan, int level_faces) {
  const double pixels = std::max(static_cast<double>(plan.width) * plan.height, static_cast<double>(1 << 18));
  return static_cast<long long>(pixels) + 16LL * level_faces;
}

// The adaptive path of render(): the one-shot evaluation with edits to the
// base level (unprojected values), then tessellate_limit() and rasterize().
// False (nothing rasterised) when the tessellation is over its budget
// (adaptive_vertex_budget()).
bool render_adaptive(const Mesh& m, const Mesh& original, const Edits& edits, const RenderOptions& o,
                     const RenderPlan& plan, Warnings* warnings, const RasterStep& raster) {
  RefineOptions ro = o.refine;
  ro.levels = plan.levels;
  ro.limit = false;
  RefinedMesh base;
  Level level;
  try {
    Refiner r(m, ro);
    level = r.level_with_adjacency(plan.levels);  // a copy: refine() consumes the refiner's faces
    const AppliedEdits layer(m, edits, r, /*strict=*/warnings == nullptr);
    if (warnings) warnings->insert(warnings->end(), layer.problems().begin(), layer.problems().end());
    base = refine(std::move(r), m, &layer);
  } catch (const ArgumentError& e) {
    if (!plan.edits_deeper) throw;
    throw InputError(edits.deepest_text() + " needs " + std::to_string(plan.levels) +
                     " refinement levels: " + e.what() + " (remove the deepest edits from \"edits\")");
  }
  constexpr int W = 5;
  const int nv = base.num_vertices();
  std::vector<double> values(static_cast<size_t>(nv) * W);
  for (int v = 0; v < nv; ++v) {
    double* x = values.data() + static_cast<size_t>(v) * W;
    x[0] = base.positions[v].x, x[1] = base.positions[v].y;
    x[2] = base.colors[v][0], x[3] = base.colors[v][1], x[4] = base.colors[v][2];
  }
  base = RefinedMesh{};
  TessellateOptions to = tessellate_options(plan, o);
  to.max_vertices = adaptive_vertex_budget(plan, level.num_faces());
  LimitTessellation t = tessellate_limit(level, values.data(), W, to);
  values = {};
  if (t.over_budget) {
    if (warnings)
      warnings->push_back("the adaptive tessellation would have " + std::to_string(t.planned_vertices) +
                          " vertices for " + std::to_string(plan.width) + "x" + std::to_string(plan.height) +
                          " pixels (more than " + std::to_string(to.max_vertices) +
                          ": a face reaches far outside the view, or is far finer than the pixels); rendered by "
                          "uniform refinement to the automatic levels instead (as --uniform)");
    return false;
  }
  RasterMesh rm;
  rm.positions = t.positions;
  rm.values = t.values.data();
  rm.channels = 3;
  rm.stride = 3;
  rm.face_offsets = t.face_offsets;
  rm.face_vertices = t.face_vertices;
  RasterOptions rs;
  rs.view = plan.view, rs.width = plan.width, rs.height = plan.height, rs.threads = ro.threads;
  raster(rm, plan.space, rs);
  if (warnings) {
    const std::vector<int> folds = detect_folds(t.positions, t.face_offsets, t.face_vertices);
    if (!folds.empty()) {
      RefinedMesh shown;  // the tessellation, for the message
      shown.level = plan.levels;
      shown.positions = std::move(t.positions);
      shown.face_offsets = std::move(t.face_offsets);
      shown.face_vertices = std::move(t.face_vertices);
      warnings->push_back(fold_warning(shown, folds, &original, 5, ro.scheme));
    }
  }
  return true;
}

// render() and render_png(): everything up to the rasteriser, then `raster`
// (inside the render's thread scope).
void render_with(const Mesh& mesh, const Edits& edits, const RenderOptions& o, Warnings* warnings,
                 const RasterStep& raster) {
  RenderPlan plan = plan_render(mesh, edits, o);
  RefineOptions ro = o.refine;
  ro.levels = plan.levels;
  RasterOptions rs;
  rs.view = plan.view, rs.width = plan.width, rs.height = plan.height, rs.threads = ro.threads;
  auto work = [&] {
    Mesh copy;
    if (plan.space != mesh.space) {
      copy = mesh;
      copy.space = plan.space;
    }
    const Mesh& m = plan.space != mesh.space ? copy : mesh;
    if (plan.adaptive) {
      if (render_adaptive(m, mesh, edits, o, plan, warnings, raster)) return;
      // Over the tessellation's budget: the uniform automatic levels.
      const int levels = auto_levels(mesh, o.refine.scheme, plan.view, plan.width, plan.height);
      plan.adaptive = false;
      plan.edits_deeper = edits.max_level() > levels;
      plan.levels = ro.levels = std::max(levels, edits.max_level());
    }
    RefinedMesh refined;
    try {
      refined = refine(m, edits, ro, warnings);
    } catch (const ArgumentError& e) {
      // Too large: name the edit that asked for the depth.
      if (!plan.edits_deeper) throw;
      throw InputError(edits.deepest_text() + " needs " + std::to_string(plan.levels) +
                       " refinement levels: " + e.what() + " (remove the deepest edits from \"edits\")");
    }
    if (refined.colors.size() != refined.positions.size())
      throw ArgumentError("render: the refined mesh has " + std::to_string(refined.positions.size()) +
                          " positions but " + std::to_string(refined.colors.size()) + " colours");
    std::vector<Vec2> seam_positions;  // (corner colours: one raster vertex per colour value)
    raster(raster_mesh_with_seams(refined, seam_positions), refined.space, rs);
    if (warnings) {
      const std::vector<int> folds = detect_folds(refined);
      if (!folds.empty()) warnings->push_back(fold_warning(refined, folds, &mesh, 5, ro.scheme));
    }
  };
  with_threads(ro.threads, work);
}

}  // namespace

void render_into(const Mesh& mesh, const Edits& edits, const RenderOptions& o, Image& out, Warnings* warnings) {
  render_with(mesh, edits, o, warnings, [&](const RasterMesh& m, ColorSpace space, const RasterOptions& rs) {
    rasterize_into(m, space, rs, out);
  });
}

Image render(const Mesh& mesh, const Edits& edits, const RenderOptions& o, Warnings* warnings) {
  Image img;
  render_into(mesh, edits, o, img, warnings);
  return img;
}

std::vector<unsigned char> render_png(const Mesh& mesh, const Edits& edits, const RenderOptions& o, int bit_depth,
                                      int compression, Warnings* warnings) {
  if (bit_depth != 8 && bit_depth != 16)
    throw ArgumentError("render_png: bit depth must be 8 or 16, not " + std::to_string(bit_depth));
  if (compression < 0 || compression > kMaxPngCompression)
    throw ArgumentError("render_png: compression must be in 0.." + std::to_string(kMaxPngCompression) + ", not " +
                        std::to_string(compression));
  PngScanlines rows;
  render_with(mesh, edits, o, warnings, [&](const RasterMesh& m, ColorSpace space, const RasterOptions& rs) {
    rows = rasterize_scanlines(m, space, rs, bit_depth);
  });
  std::vector<unsigned char> png;
  with_threads(o.refine.threads, [&] { png = encode_png(std::move(rows), compression); });
  return png;
}

Image render(const Mesh& mesh, const RenderOptions& o, Warnings* warnings) { return render(mesh, Edits{}, o, warnings); }

std::vector<unsigned char> render_png(const Mesh& mesh, const RenderOptions& o, int bit_depth, int compression,
                                      Warnings* warnings) {
  return render_png(mesh, Edits{}, o, bit_depth, compression, warnings);
}

}  // namespace surf2d
