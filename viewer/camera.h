#pragma once
// The viewer's camera: the mesh rectangle (gradmesh View, y down) shown in a
// framebuffer of width x height pixels, kept at the framebuffer's aspect so
// pixels are square. Screen coordinates are framebuffer pixels, origin at the
// top-left corner, y down (the same mapping as gradmesh/view.h).
#include <algorithm>
#include <cmath>

#include "core/types.h"
#include "gradmesh/view.h"

namespace surf2d::viewer {

struct Camera {
  View view;
  int width = 1, height = 1;

  double units_per_pixel() const { return (view.x1 - view.x0) / width; }
  /// Screen pixel (continuous) -> mesh point.
  Vec2 to_mesh(Vec2 s) const {
    return {view.x0 + s.x * (view.x1 - view.x0) / width, view.y0 + s.y * (view.y1 - view.y0) / height};
  }
  /// Mesh point -> screen pixel (continuous).
  Vec2 to_screen(Vec2 p) const {
    return {(p.x - view.x0) * width / (view.x1 - view.x0), (p.y - view.y0) * height / (view.y1 - view.y0)};
  }
  /// Shows `content` whole, centred, at the framebuffer's aspect.
  void fit(const View& content) {
    const double cx = 0.5 * (content.x0 + content.x1), cy = 0.5 * (content.y0 + content.y1);
    const double upp = std::max((content.x1 - content.x0) / width, (content.y1 - content.y0) / height);
    set(cx, cy, upp);
  }
  /// Changes the framebuffer size, keeping the centre and the scale.
  void resize(int w, int h) {
    const double cx = 0.5 * (view.x0 + view.x1), cy = 0.5 * (view.y0 + view.y1), upp = units_per_pixel();
    width = std::max(1, w);
    height = std::max(1, h);
    set(cx, cy, upp);
  }
  /// Zooms by `factor` (> 1: in) keeping the mesh point under screen pixel `s` fixed.
  void zoom_about(Vec2 s, double factor) {
    if (!(factor > 0) || !std::isfinite(factor)) return;
    const Vec2 p = to_mesh(s);
    const double upp = std::clamp(units_per_pixel() / factor, 1e-9, 1e9);
    view.x0 = p.x - s.x * upp;
    view.y0 = p.y - s.y * upp;
    view.x1 = view.x0 + width * upp;
    view.y1 = view.y0 + height * upp;
  }
  /// Moves the picture by `d` screen pixels (drag).
  void pan(Vec2 d) {
    const double ux = d.x * (view.x1 - view.x0) / width, uy = d.y * (view.y1 - view.y0) / height;
    view.x0 -= ux;
    view.x1 -= ux;
    view.y0 -= uy;
    view.y1 -= uy;
  }

 private:
  void set(double cx, double cy, double upp) {
    if (!(upp > 0) || !std::isfinite(upp)) upp = 1;
    view.x0 = cx - 0.5 * width * upp;
    view.x1 = cx + 0.5 * width * upp;
    view.y0 = cy - 0.5 * height * upp;
    view.y1 = cy + 0.5 * height * upp;
  }
};

}  // namespace surf2d::viewer
