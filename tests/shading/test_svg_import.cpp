// SVG input for shading: regions from filled closed shapes, curves from
// data-surf2d, fitted curves within the tolerance of the paths, corners only
// at C0 joints, inside/outside sides, layers from Inkscape layers, a file
// saved by Inkscape, and refusals naming the element.
#include <gtest/gtest.h>

#include <cmath>

#include "shading/curve_geometry.h"
#include "shading/regions.h"
#include "shading/svg_import.h"
#include "svg/document.h"

namespace surf2d::shading {
namespace {

ShadingDrawing import(const std::string& body, Warnings* w = nullptr, const std::string& root = R"(width="400" height="300")") {
  const std::string text = "<svg xmlns=\"http://www.w3.org/2000/svg\" " + root + ">\n" + body + "\n</svg>\n";
  const svg::Document doc = svg::parse_svg(text, "t.svg");
  Warnings local;
  ShadingDrawing d = from_svg(doc, {}, w ? *w : local);
  return d;
}

std::string error_of(const std::string& body) {
  try {
    import(body);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

/// Largest distance from the imported curve (the subdivision curve the
/// surfaces follow) to the SVG path, sampled densely.
double deviation(const offset::Curve& curve, const svg::Path& path) {
  std::vector<Vec2> target;
  for (const auto& sp : path.subpaths) {
    auto f = svg::flatten(sp, 1e-4);
    target.insert(target.end(), f.begin(), f.end());
    if (sp.closed) target.push_back(sp.start);
  }
  double worst = 0;
  for (Vec2 p : limit_polyline(curve, 6)) {
    double best = INFINITY;
    for (size_t i = 0; i + 1 < target.size(); ++i) {
      const Vec2 a = target[i], d = target[i + 1] - a;
      const double t = dot(d, d) > 0 ? std::clamp(dot(p - a, d) / dot(d, d), 0.0, 1.0) : 0.0;
      best = std::min(best, norm(p - (a + t * d)));
    }
    worst = std::max(worst, best);
  }
  return worst;
}

TEST(SvgImport, RegionsCurvesAndFittedGeometry) {
  const std::string body = R"(<rect width="400" height="300" fill="#dfe8f0"/>
<ellipse id="body" cx="200" cy="160" rx="150" ry="100" fill="#e8a040"
   data-surf2d='{"inside": {"extent": 40, "height": -25}, "outside": {"enabled": false}}'/>
<path id="smile" d="M 130 180 Q 200 230 270 180" fill="none" data-surf2d='{"extent": 15, "height": 15}'/>
<path id="leaf" d="M 50 250 C 60 200 100 200 110 250 L 80 280 Z" fill="green"/>)";
  Warnings w;
  const ShadingDrawing d = import(body, &w);
  ASSERT_EQ(d.layers.size(), 1u);
  const Layer& l = d.layers[0];
  EXPECT_DOUBLE_EQ(d.domain.x1, 400);
  ASSERT_EQ(l.regions.size(), 3u);  // rect, ellipse, leaf; the smile has no fill
  ASSERT_EQ(l.curves.curves.size(), 4u);
  EXPECT_EQ(l.roles[0], CurveRole::Outline);
  EXPECT_EQ(l.roles[1], CurveRole::Curve);
  EXPECT_EQ(l.roles[2], CurveRole::Curve);
  EXPECT_EQ(l.roles[3], CurveRole::Outline);
  // The ellipse is drawn clockwise on screen, so its inside is the left side.
  const offset::DrawingCurve& body_curve = l.curves.curves[1];
  EXPECT_EQ(body_curve.name, "body");
  EXPECT_TRUE(body_curve.enabled[0]);
  EXPECT_FALSE(body_curve.enabled[1]);
  EXPECT_DOUBLE_EQ(body_curve.attributes[0][0].extent, 40);
  EXPECT_DOUBLE_EQ(body_curve.attributes[0][0].height, -25);
  // Defaults of §5.4 for what data-surf2d does not give: e = 3 % of the page diagonal.
  EXPECT_DOUBLE_EQ(l.curves.curves[2].attributes[0][0].extent, 15);
  EXPECT_DOUBLE_EQ(l.curves.curves[2].attributes[0][0].alpha2, 1.0);
  // Fitted within 1e-4 of the page diagonal (0.05): the ellipse has no corner.
  const svg::Document doc = svg::parse_svg(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"400\" height=\"300\">" + body + "</svg>", "t.svg");
  const double tol = 1e-4 * 500;
  EXPECT_LT(deviation(body_curve.curve, doc.shapes[1].path), tol * 1.05);
  EXPECT_LT(deviation(l.curves.curves[2].curve, doc.shapes[2].path), tol * 1.05);
  EXPECT_LT(deviation(l.curves.curves[3].curve, doc.shapes[3].path), tol * 1.05);
  for (bool c : body_curve.curve.corner) EXPECT_FALSE(c);
  // The leaf: C0 joints at (110, 250), (80, 280) and the start (50, 250).
  int corners = 0;
  for (bool c : l.curves.curves[3].curve.corner) corners += c;
  EXPECT_EQ(corners, 3);
  EXPECT_TRUE(l.curves.curves[3].curve.closed);
  EXPECT_TRUE(w.empty()) << w.at(0);
}

TEST(SvgImport, SmoothJointsAreNotCorners) {
  // A circle of four arcs (G1 joints) and an S curve of two Béziers (C1).
  const ShadingDrawing d = import(R"(<circle cx="200" cy="150" r="80" fill="red"/>
<path d="M 50 50 C 80 20 110 20 140 50 S 200 80 230 50" fill="none" data-surf2d="{}"/>)");
  for (const auto& c : d.layers[0].curves.curves)
    for (bool k : c.curve.corner) EXPECT_FALSE(k) << c.name;
}

TEST(SvgImport, LayersFromInkscapeLayers) {
  const ShadingDrawing d = import(R"(<g inkscape:groupmode="layer" inkscape:label="Base" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape">
  <rect width="400" height="300" fill="#808080"/></g>
<g inkscape:groupmode="layer" inkscape:label="Shadow" style="mix-blend-mode:multiply" opacity="0.8"
   xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" data-surf2d='{"background": "white"}'>
  <circle cx="100" cy="100" r="50" fill="#ffffff" data-surf2d='{"inside": {"height": -30, "extent": 30}, "outside": {"enabled": false}}'/></g>)");
  ASSERT_EQ(d.layers.size(), 2u);
  EXPECT_EQ(d.layers[0].name, "Base");
  EXPECT_EQ(d.layers[1].name, "Shadow");
  EXPECT_EQ(d.layers[1].blend, Blend::Multiply);
  EXPECT_DOUBLE_EQ(d.layers[1].opacity, 0.8);
  EXPECT_EQ(d.layers[1].background.value(), (Color3{1, 1, 1}));
  // The layer's opacity is the layer's, not repeated in its regions.
  EXPECT_DOUBLE_EQ(d.layers[1].regions[0].opacity, 1.0);
}

TEST(SvgImport, RefusalsNameTheElement) {
  EXPECT_NE(error_of(R"(<path id="p" d="M0 0 L 10 10" data-surf2d="{extent: 3}"/>)")
                .find("t.svg:2: <path id=\"p\">: data-surf2d is not valid JSON"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<path id="p" d="M0 0 L 10 10" data-surf2d='{"extent": -3}'/>)").find("<path id=\"p\">"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<path id="p" d="M0 0 L 10 10" data-surf2d='{"bogus": 1}'/>)").find("unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<path id="p" d="M0 0 L 10 10" data-surf2d='{"points": []}'/>)").find("comes from the SVG geometry"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<path id="p" d="M0 0 L 10 10" data-surf2d='{"inside": {}}'/>)").find("needs a closed path"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<path id="p" d="M0 0 L 10 10" data-surf2d-role="decor"/>)").find("data-surf2d-role 'decor'"),
            std::string::npos);
  // Two shading curves crossing.
  EXPECT_NE(error_of(R"(<path d="M0 0 L 100 100" data-surf2d="{}"/><path d="M0 100 L 100 0" data-surf2d="{}"/>)")
                .find("cross"),
            std::string::npos);
  // Overlapping region outlines are fine (they are not meshed).
  EXPECT_EQ(error_of(R"(<rect width="100" height="100" fill="red"/><rect x="50" y="50" width="100" height="100" fill="blue"/>)"),
            "no error");
}

TEST(SvgImport, InkscapeSavedFileKeepsItsShadingCurves) {
  // Saved by Inkscape: its own path syntax (relative arcs), layers, a
  // rotated layer, entity-escaped data-surf2d (tests/shading/data/README.md).
  Warnings w;
  const ShadingDrawing d =
      read_svg_drawing(std::string(SURF2D_SOURCE_DIR) + "/tests/shading/data/inkscape_cartoon.svg", {}, w);
  ASSERT_EQ(d.layers.size(), 2u);
  EXPECT_EQ(d.layers[0].name, "Background");
  EXPECT_EQ(d.layers[1].name, "Figure");
  const Layer& fig = d.layers[1];
  EXPECT_EQ(fig.regions.size(), 3u);  // body, eye, pupil (the smile has no fill)
  ASSERT_EQ(fig.curves.curves.size(), 4u);
  EXPECT_EQ(fig.roles[0], CurveRole::Curve);
  EXPECT_EQ(fig.roles[2], CurveRole::Outline);  // the pupil: a region only
  const offset::DrawingCurve& body = fig.curves.curves[0];
  EXPECT_EQ(body.name, "body");
  EXPECT_TRUE(body.enabled[0]);
  EXPECT_FALSE(body.enabled[1]);
  EXPECT_DOUBLE_EQ(body.attributes[0][3].height, -25);
  EXPECT_EQ(fig.curves.curves[3].ends, offset::EndStyle::Fade);
  // The rotation by 5 degrees about (300, 230) is applied: the body's
  // rightmost point (470, 230) moved to (300 + 170 cos 5, 230 + 170 sin 5).
  double best = INFINITY;
  const Vec2 want{300 + 170 * std::cos(5 * 3.14159265358979 / 180), 230 + 170 * std::sin(5 * 3.14159265358979 / 180)};
  for (Vec2 p : limit_polyline(body.curve, 6)) best = std::min(best, norm(p - want));
  EXPECT_LT(best, 0.1);
  for (const auto& m : w) EXPECT_EQ(m.find("error"), std::string::npos) << m;
}

TEST(SvgImport, SelfCrossingShadingCurveIsRefusedByName) {
  // The svg tests' Inkscape file closes a wavy path with a straight line
  // that crosses it: as a shading curve that is refused, naming the curve.
  Warnings w;
  try {
    read_svg_drawing(std::string(SURF2D_SOURCE_DIR) + "/tests/svg/data/inkscape_saved.svg", {}, w);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'wave' crosses or touches itself"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace surf2d::shading
