#pragma once
// Surfaces to pixels: one surface (a refined mesh with N values per vertex)
// rasterised over the pixel window of the image that covers it, with exact
// coverage anti-aliasing (gradmesh/rasterize.h, rasterize_channels()). Surfaces are rasterised one
// by one, so their coverages add up exactly where two meet along a curve
// (the two sides of a boundary curve: a jump of S, anti-aliased).
#include <span>
#include <vector>

#include "core/fill_vector.h"
#include "core/types.h"
#include "gradmesh/view.h"

namespace surf2d::shading {

/// A pixel window of a W x H image: columns [c0, c0 + width), rows [r0, r0 + height).
struct Window {
  int c0 = 0, r0 = 0, width = 0, height = 0;
  bool empty() const { return width <= 0 || height <= 0; }
  friend bool operator==(const Window&, const Window&) = default;
};
/// The pixels of the view that `box` (mesh coordinates) touches, clipped to the image.
Window window_of(const Box2& box, const View& view, int width, int height);
/// The union of two windows (the smallest window holding both).
Window join(const Window& a, const Window& b);

struct SurfaceRaster {
  Window window;
  int channels = 0;
  FillVector<float> values;    ///< window pixels * channels (0 where coverage is 0)
  FillVector<float> coverage;  ///< window pixels, in [0, 1]
};

/// A polygon mesh to rasterise: positions, `channels` values per vertex
/// (values[v * channels + c]) and CSR faces.
struct ValueMesh {
  std::span<const Vec2> positions;
  std::span<const double> values;
  int channels = 0;
  std::span<const int> face_offsets, face_vertices;
};

/// Rasterises `mesh` over `window` of the view's W x H pixel grid with
/// `threads` (core/parallel.h; 1, the default, for callers that rasterise
/// many surfaces side by side).
SurfaceRaster rasterize_window(const ValueMesh& mesh, const Window& window, const View& view, int width, int height,
                               int threads = 1);

}  // namespace surf2d::shading
