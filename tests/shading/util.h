#pragma once
// Helpers of the shading tests: drawings from JSON text, rendering, S along
// scan lines.
#include <gtest/gtest.h>

#include <string>

#include "shading/drawing.h"
#include "shading/scene.h"

namespace surf2d::shading::test {

inline ShadingDrawing drawing(const std::string& json) { return parse_drawing(json, "t.json"); }

/// The InputError / ParseError message of parse_drawing(text) ("no error" if none).
inline std::string error_of(const std::string& json) {
  try {
    parse_drawing(json, "t.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

/// A scene of `d` over the view (x0, y0)-(x1, y1) at one pixel per unit.
inline std::unique_ptr<Scene> scene(ShadingDrawing d, double x0, double y0, double x1, double y1, int levels = 2,
                                    bool adaptive = true) {
  SceneOptions o;
  o.levels = levels;
  o.adaptive_levels = adaptive;
  auto s = std::make_unique<Scene>(std::move(d), o);
  s->set_view({x0, y0, x1, y1}, static_cast<int>(x1 - x0), static_cast<int>(y1 - y0));
  s->render();
  return s;
}

inline float depth_at(const Scene& s, int layer, int col, int row) {
  return s.depth(layer)[static_cast<size_t>(row) * s.width() + col];
}

}  // namespace surf2d::shading::test
