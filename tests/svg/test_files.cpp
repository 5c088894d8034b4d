// Files written by other programs: a drawing saved by Inkscape (every shape
// turned into its own path syntax, transforms baked into layers) must give
// the same geometry as the hand-written original; an Illustrator-style export
// (class style sheet, <switch>, private data) reads with its colours.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/color.h"
#include "svg/document.h"

namespace surf2d::svg {
namespace {

const std::string kData = std::string(SURF2D_SOURCE_DIR) + "/tests/svg/data/";

const Shape& by_id(const Document& d, const std::string& id) {
  for (const Shape& s : d.shapes)
    if (s.id == id) return s;
  throw std::runtime_error("no shape " + id);
}

double distance_to_polyline(Vec2 q, const std::vector<Vec2>& pts) {
  double best = INFINITY;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2 a = pts[i], d = pts[i + 1] - a;
    const double len2 = dot(d, d);
    const double t = len2 > 0 ? std::clamp(dot(q - a, d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, norm(q - (a + t * d)));
  }
  return best;
}

/// The larger of the two directed distances between the outlines.
double outline_distance(const Path& a, const Path& b) {
  double worst = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const Path& x = pass == 0 ? a : b;
    const Path& y = pass == 0 ? b : a;
    std::vector<Vec2> target;
    for (const auto& s : y.subpaths) {
      auto f = flatten(s, 1e-4);
      target.insert(target.end(), f.begin(), f.end());
    }
    for (const auto& s : x.subpaths)
      for (Vec2 p : flatten(s, 1e-3)) worst = std::max(worst, distance_to_polyline(p, target));
  }
  return worst;
}

TEST(Files, InkscapeSavedDrawingHasTheSameGeometry) {
  const Document src = read_svg(kData + "inkscape_source.svg");
  const Document ink = read_svg(kData + "inkscape_saved.svg");
  EXPECT_TRUE(src.warnings.empty()) << src.warnings.at(0);
  EXPECT_TRUE(ink.warnings.empty()) << ink.warnings.at(0);
  EXPECT_DOUBLE_EQ(ink.page.x1, 200);
  EXPECT_DOUBLE_EQ(ink.page.y1, 100);
  EXPECT_NEAR(ink.width, 200 / 25.4 * 96, 1e-9);
  ASSERT_EQ(src.shapes.size(), 5u);
  ASSERT_EQ(ink.shapes.size(), 5u);
  // Layers.
  int layers = 0;
  for (const Group& g : ink.groups) layers += g.layer;
  EXPECT_EQ(layers, 2);
  EXPECT_EQ(ink.groups.at(ink.shapes.back().group).label, "Shading");
  // Inkscape baked a transform M into each layer: ink = M_ink * (src layer)^-1 * src.
  for (const Shape& s : src.shapes) {
    const Shape& t = by_id(ink, s.id);
    const Transform m = ink.groups.at(t.group).transform * src.groups.at(s.group).transform.inverse();
    const Path mapped = transformed(s.path, m);
    // Inkscape writes 5-8 significant digits and its own corner handles.
    EXPECT_LT(outline_distance(mapped, t.path), 0.02) << s.id;
    EXPECT_EQ(s.style.fill.color, t.style.fill.color) << s.id;
  }
  const Shape& wave = by_id(ink, "wave");
  ASSERT_NE(wave.attribute("data-surf2d"), nullptr);
  EXPECT_EQ(*wave.attribute("data-surf2d"), R"({"extent": 6, "height": -15})");
  EXPECT_NEAR(by_id(ink, "box").document_stroke_width(), 0.264583 * 1.5, 1e-5);
}

TEST(Files, IllustratorStyleExport) {
  const Document d = read_svg(kData + "illustrator_style.svg");
  EXPECT_TRUE(d.warnings.empty()) << d.warnings.at(0);
  ASSERT_EQ(d.shapes.size(), 3u);  // the <switch> picks the <g>; i:pgf is private data
  EXPECT_EQ(to_hex_color(d.shapes[0].style.fill.color), "#e5b13a");
  EXPECT_EQ(to_hex_color(d.shapes[1].style.fill.color), "#3a6be5");
  EXPECT_EQ(d.shapes[1].style.stroke.kind, Paint::Kind::Color);
  EXPECT_DOUBLE_EQ(d.shapes[2].style.opacity, 0.5);
  // The circle written with c/s: centre (200, 90), radius 50.
  const Box2 b = bounds(d.shapes[1].path);
  EXPECT_NEAR(b.x0, 150, 0.01);
  EXPECT_NEAR(b.x1, 250, 0.01);
  EXPECT_NEAR(b.y0, 40, 0.01);
  EXPECT_NEAR(b.y1, 140, 0.01);
  EXPECT_DOUBLE_EQ(d.page.x1, 300);
}

}  // namespace
}  // namespace surf2d::svg
