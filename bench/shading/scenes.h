#pragma once
// Synthetic shading drawings of the sizes of the dissertation's Table 5.1
// (control points, surfaces, resolution), built from seeded random blobs:
// closed curves shading both sides, a region per blob over a page region.
#include <cmath>
#include <random>
#include <string>

#include "shading/drawing.h"

namespace surf2d::bench {

struct SceneSpec {
  std::string name;
  int width = 800, height = 1000;  ///< page and resolution
  int columns = 7, rows = 12;      ///< blobs on a grid
  int points = 10;                 ///< control points per blob
  unsigned seed = 1;
};

/// A shading drawing of columns * rows closed blobs (points control points
/// each, both sides enabled: 2 surfaces per blob), each a region with its
/// own colour, over a page region. Extents 12..24 inside, 8..14 outside,
/// heights of both signs.
/// The drawing of make_scene() as the drawing format's JSON.
inline std::string make_scene_json(const SceneSpec& s) {
  std::mt19937 rng(s.seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::string curves = "{\"name\": \"page\", \"role\": \"outline\", \"closed\": true, \"points\": [";
  auto pt = [](double x, double y, bool corner) {
    return "{\"x\": " + std::to_string(x) + ", \"y\": " + std::to_string(y) + (corner ? ", \"corner\": true}" : "}");
  };
  curves += pt(0, 0, true) + "," + pt(s.width, 0, true) + "," + pt(s.width, s.height, true) + "," + pt(0, s.height, true) + "]}";
  std::string regions = "{\"name\": \"page\", \"fill\": \"#8a9aa8\", \"boundary\": \"page\"}";
  const double cw = static_cast<double>(s.width) / s.columns, ch = static_cast<double>(s.height) / s.rows;
  int k = 0;
  for (int r = 0; r < s.rows; ++r)
    for (int c = 0; c < s.columns; ++c, ++k) {
      const double cx = (c + 0.5) * cw, cy = (r + 0.5) * ch;
      const double R = 0.36 * std::min(cw, ch);
      std::string pts;
      for (int i = 0; i < s.points; ++i) {
        const double a = 2 * M_PI * i / s.points;
        const double rr = R * (0.8 + 0.35 * u(rng));
        pts += (i ? ", " : "") + std::string("[") + std::to_string(cx + rr * std::cos(a) * 1.1) + ", " +
               std::to_string(cy + rr * std::sin(a)) + "]";
      }
      char attrs[512];
      std::snprintf(attrs, sizeof attrs,
                    "\"left\": {\"extent\": %.2f, \"height\": %.2f}, \"right\": {\"extent\": %.2f, \"height\": %.2f}",
                    12 + 12 * u(rng), (u(rng) < 0.5 ? -1 : 1) * (10 + 20 * u(rng)), 8 + 6 * u(rng),
                    (u(rng) < 0.5 ? -1 : 1) * (5 + 10 * u(rng)));
      curves += ", {\"name\": \"b" + std::to_string(k) + "\", \"closed\": true, " + attrs + ", \"points\": [" + pts + "]}";
      char fill[64];
      std::snprintf(fill, sizeof fill, "#%02x%02x%02x", 60 + static_cast<int>(150 * u(rng)),
                    60 + static_cast<int>(150 * u(rng)), 60 + static_cast<int>(150 * u(rng)));
      regions += ", {\"fill\": \"" + std::string(fill) + "\", \"boundary\": \"b" + std::to_string(k) + "\"}";
    }
  const std::string json = "{\"domain\": [0, 0, " + std::to_string(s.width) + ", " + std::to_string(s.height) +
                           "], \"curves\": [" + curves + "], \"regions\": [" + regions + "]}";
  return json;
}

inline shading::ShadingDrawing make_scene(const SceneSpec& s) { return shading::parse_drawing(make_scene_json(s), s.name); }

}  // namespace surf2d::bench
