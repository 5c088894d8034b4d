#include "shading/raster.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "gradmesh/raster_height.h"
#include "gradmesh/rasterize.h"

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
                               int threads) {
  SurfaceRaster out;
  out.window = window;
  out.channels = mesh.channels;
  if (window.empty()) return out;
  const double px = (view.x1 - view.x0) / width, py = (view.y1 - view.y0) / height;
  RasterOptions ro;
  ro.view = {view.x0 + window.c0 * px, view.y0 + window.r0 * py, view.x0 + (window.c0 + window.width) * px,
             view.y0 + (window.r0 + window.height) * py};
  ro.width = window.width;
  ro.height = window.height;
  ro.threads = threads;
  // A surface's window is mostly one tile: fewer triangles cut by tile edges
  // (the bits do not depend on the tile size; 2 % less time than 64 here).
  ro.tile_size = 128;
  RasterMesh rm;
  rm.positions = mesh.positions;
  rm.values = mesh.values.data();
  rm.channels = mesh.channels;
  rm.stride = mesh.channels;
  rm.face_offsets = mesh.face_offsets;
  rm.face_vertices = mesh.face_vertices;
  // The tiles straight into the window's arrays, every pixel written (what
  // rasterize_channels() stores: values and coverage where drawn, 0
  // elsewhere), so the arrays are not zero-filled first.
  const int n = mesh.channels;
  const size_t pixels = static_cast<size_t>(window.width) * window.height;
  out.values.resize(pixels * n);
  out.coverage.resize(pixels);
  // A window of one tile and one channel (the heights S of small refined
  // surfaces): the one-tile height path, the same bits (gradmesh/raster_height.h).
  if (n == 1 && rasterize_height_tile(rm, ro, out.values.data(), out.coverage.data())) return out;
  rasterize_channel_tiles(rm, ro, [&](const ChannelTile& t) {
    for (int r = 0; r < t.h; ++r) {
      const size_t row = static_cast<size_t>(t.y0 + r) * window.width + t.x0;
      float* cov = out.coverage.data() + row;
      float* val = out.values.data() + row * n;
      const float* tc = t.coverage + static_cast<size_t>(r) * t.coverage_stride;
      const std::uint8_t* drawn = t.drawn + static_cast<size_t>(r) * t.w;
      const float* tv = t.values + static_cast<size_t>(r) * t.w * n;
      if (n == 1) {
        for (int c = 0; c < t.w; ++c) {
          const bool on = drawn[c] != 0 && tc[c] > 0;
          cov[c] = on ? tc[c] : 0.0f;
          val[c] = on ? tv[c] : 0.0f;
        }
        continue;
      }
      for (int c = 0; c < t.w; ++c) {
        const bool on = drawn[c] != 0 && tc[c] > 0;
        cov[c] = on ? tc[c] : 0.0f;
        for (int k = 0; k < n; ++k) val[c * n + k] = on ? tv[c * n + k] : 0.0f;
      }
    }
  });
  return out;
}

}  // namespace surf2d::shading
