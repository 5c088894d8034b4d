#include "shading/raster.h"

#include <algorithm>
#include <cmath>

#include "gradmesh/rasterize.h"
#include "subdivide/refine.h"

namespace surf2d::shading {

Window window_of(const Box2& box, const View& view, int width, int height) {
  if (box.empty()) return {};
  const double sx = width / (view.x1 - view.x0), sy = height / (view.y1 - view.y0);
  const int c0 = std::max(0, static_cast<int>(std::floor((box.x0 - view.x0) * sx)));
  const int c1 = std::min(width, static_cast<int>(std::floor((box.x1 - view.x0) * sx)) + 1);
  const int r0 = std::max(0, static_cast<int>(std::floor((box.y0 - view.y0) * sy)));
  const int r1 = std::min(height, static_cast<int>(std::floor((box.y1 - view.y0) * sy)) + 1);
  if (c0 >= c1 || r0 >= r1) return {};
  return {c0, r0, c1 - c0, r1 - r0};
}

Window join(const Window& a, const Window& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  const int c0 = std::min(a.c0, b.c0), r0 = std::min(a.r0, b.r0);
  const int c1 = std::max(a.c0 + a.width, b.c0 + b.width), r1 = std::max(a.r0 + a.height, b.r0 + b.height);
  return {c0, r0, c1 - c0, r1 - r0};
}

SurfaceRaster rasterize_window(const ValueMesh& mesh, const Window& window, const View& view, int width, int height,
                               bool serial) {
  SurfaceRaster out;
  out.window = window;
  out.channels = mesh.channels;
  if (window.empty()) return out;
  const size_t n = static_cast<size_t>(window.width) * window.height;
  out.values.assign(n * mesh.channels, 0.0f);
  out.coverage.assign(n, 0.0f);
  const double px = (view.x1 - view.x0) / width, py = (view.y1 - view.y0) / height;
  RasterOptions ro;
  ro.view = {view.x0 + window.c0 * px, view.y0 + window.r0 * py, view.x0 + (window.c0 + window.width) * px,
             view.y0 + (window.r0 + window.height) * py};
  ro.width = window.width;
  ro.height = window.height;
  ro.serial = serial;
  // The colour rasteriser interpolates three channels; values are mapped to
  // [0, 1] per channel (its sRGB working space is the identity) and back.
  RefinedMesh rm;
  rm.space = ColorSpace::SRGB;
  rm.positions.assign(mesh.positions.begin(), mesh.positions.end());
  rm.face_offsets.assign(mesh.face_offsets.begin(), mesh.face_offsets.end());
  rm.face_vertices.assign(mesh.face_vertices.begin(), mesh.face_vertices.end());
  const int nv = static_cast<int>(mesh.positions.size());
  for (int c0 = 0; c0 < mesh.channels; c0 += 3) {
    double lo[3] = {0, 0, 0}, span[3] = {1, 1, 1};
    for (int k = 0; k < 3 && c0 + k < mesh.channels; ++k) {
      double a = INFINITY, b = -INFINITY;
      for (int v = 0; v < nv; ++v) {
        const double x = mesh.values[static_cast<size_t>(v) * mesh.channels + c0 + k];
        a = std::min(a, x);
        b = std::max(b, x);
      }
      lo[k] = a;
      span[k] = b > a ? b - a : 1;
    }
    rm.colors.assign(nv, {0, 0, 0});
    for (int v = 0; v < nv; ++v)
      for (int k = 0; k < 3 && c0 + k < mesh.channels; ++k)
        rm.colors[v][k] = (mesh.values[static_cast<size_t>(v) * mesh.channels + c0 + k] - lo[k]) / span[k];
    const Image img = rasterize(rm, ro);
    for (size_t i = 0; i < n; ++i) {
      const float* p = img.pixels.data() + i * 4;
      out.coverage[i] = p[3];
      if (p[3] <= 0) continue;
      for (int k = 0; k < 3 && c0 + k < mesh.channels; ++k)
        out.values[i * mesh.channels + c0 + k] = static_cast<float>(lo[k] + p[k] * span[k]);
    }
  }
  return out;
}

}  // namespace surf2d::shading
