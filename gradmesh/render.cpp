#include "gradmesh/render.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/parallel.h"
#include "gradmesh/folds.h"
#include "gradmesh/rasterize.h"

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

int auto_levels(const Mesh& mesh, Scheme scheme, const View& view, int width, int height) {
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
  int levels = 0;
  double len = longest;
  while (levels < kMaxAutoLevels && (levels < kMinAutoLevels || len > kTargetEdgePixels)) {
    ++levels;
    len /= (scheme == Scheme::Ternary && levels == 1) ? 3.0 : 2.0;
  }
  const double cap = std::max(static_cast<double>(width) * height, static_cast<double>(1 << 20));
  while (levels > kMinAutoLevels && predicted_faces(mesh, scheme, levels) > cap) --levels;
  return levels;
}

RenderPlan plan_render(const Mesh& mesh, const RenderOptions& o) {
  if (mesh.num_faces() == 0) throw ArgumentError("render: the mesh has no faces");
  if (o.levels && *o.levels < 0)
    throw ArgumentError("render: levels must be >= 0, not " + std::to_string(*o.levels));
  check_threads(o.threads, "render");
  RenderPlan plan;
  plan.view = o.view ? *o.view : default_view(mesh);
  const ImageSize size = resolve_size(plan.view, o.width, o.height);
  plan.width = size.width, plan.height = size.height;
  plan.levels = o.levels ? *o.levels : auto_levels(mesh, o.scheme, plan.view, plan.width, plan.height);
  plan.space = o.space ? *o.space : mesh.space;
  return plan;
}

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

Image render(const Mesh& mesh, const RenderOptions& o, Warnings* warnings) {
  const RenderPlan plan = plan_render(mesh, o);
  RefineOptions ro;
  ro.scheme = o.scheme;
  ro.levels = plan.levels;
  ro.corner_rule = o.corner_rule;
  ro.limit = true;
  ro.interpolate_positions = o.interpolate_positions;
  ro.threads = o.threads;
  RasterOptions rs;
  rs.view = plan.view, rs.width = plan.width, rs.height = plan.height, rs.threads = o.threads;
  Image img;
  with_threads(o.threads, [&] {
    RefinedMesh refined;
    if (plan.space != mesh.space) {
      Mesh copy = mesh;
      copy.space = plan.space;
      refined = refine(copy, ro);
    } else {
      refined = refine(mesh, ro);
    }
    img = rasterize(refined, rs);
    if (warnings) {
      const std::vector<int> folds = detect_folds(refined);
      if (!folds.empty()) warnings->push_back(fold_warning(refined, folds, &mesh, 5, o.scheme));
    }
  });
  return img;
}

}  // namespace surf2d
