// The shading drawing format: layers, regions, colours, composition, the
// §5.4 defaults, round trips, and refusals naming the element.
#include <gtest/gtest.h>

#include <cmath>

#include "core/color.h"
#include "util.h"

namespace surf2d::shading {
namespace {

using test::drawing;
using test::error_of;

const char* kSquare = R"("points": [[100,100],[300,100],[300,300],[100,300]])";

TEST(ShadingDrawing, PlainFormWithRegionsAndDefaults) {
  const ShadingDrawing d = drawing(std::string(R"({"domain": [0, 0, 400, 300], "background": "#102030",
    "curves": [{"name": "box", "closed": true, )") + kSquare + R"(},
               {"name": "line", "points": [[50, 20], [350, 20]], "composition": "rgb", "color": "red"}],
    "regions": [{"name": "inside", "fill": "rgb(255, 128, 0) ", "opacity": 0.5, "boundary": "box"}]})");
  ASSERT_EQ(d.layers.size(), 1u);
  const Layer& l = d.layers[0];
  EXPECT_EQ(l.background.value(), (Color3{0x10 / 255.f, 0x20 / 255.f, 0x30 / 255.f}));
  ASSERT_EQ(l.regions.size(), 1u);
  EXPECT_EQ(l.regions[0].boundary, (Loop{CurveRef{0, false}}));
  EXPECT_NEAR(l.regions[0].fill[1], 128 / 255.f, 1e-6);
  EXPECT_DOUBLE_EQ(l.regions[0].opacity, 0.5);
  // §5.4: e = 3 % of the image diagonal (500 here), h = 20, the bevel shape.
  const offset::SideAttributes& a = l.curves.curves[0].attributes[0][2];
  EXPECT_DOUBLE_EQ(a.extent, 15);
  EXPECT_DOUBLE_EQ(a.height, 20);
  EXPECT_DOUBLE_EQ(a.alpha2, 1.0);
  EXPECT_DOUBLE_EQ(a.beta2, 0.15);
  EXPECT_DOUBLE_EQ(a.alpha3, 0.0);
  EXPECT_DOUBLE_EQ(a.beta3, 0.4);
  EXPECT_EQ(l.curves.curves[1].composition[0], offset::Composition::Rgb);
  EXPECT_EQ(l.curves.curves[1].attributes[1][0].color, (Color3{1, 0, 0}));
  // Without the chapter-5 defaults (surf2d offset's reading): 0 and 0.
  ReadOptions o;
  o.chapter5_defaults = false;
  const ShadingDrawing z = parse_drawing(std::string(R"({"curves": [{"closed": true, )") + kSquare + "}]}", "t", o);
  EXPECT_DOUBLE_EQ(z.layers[0].curves.curves[0].attributes[0][0].extent, 0);
  EXPECT_DOUBLE_EQ(z.layers[0].curves.curves[0].attributes[0][0].height, 0);
}

TEST(ShadingDrawing, LayersAndLoopsOfOpenCurves) {
  const ShadingDrawing d = drawing(R"({"domain": [0, 0, 100, 100], "defaults": {"height": -10},
    "layers": [
      {"name": "base", "curves": [[[10,10],[90,10]], {"name": "b", "points": [[90,90],[90,10]]}, [[90,90],[10,90],[10,10]]],
       "regions": [{"fill": "#808080", "boundary": [0, "b", 2]}]},
      {"name": "shade", "blend": "multiply", "background": "white", "opacity": 0.75, "composition": "rgb",
       "curves": [{"closed": true, "points": [[20,20],[80,20],[50,70]], "height": 0.5}]}]})");
  ASSERT_EQ(d.layers.size(), 2u);
  EXPECT_EQ(d.layers[0].background.value(), (Color3{1, 1, 1}));  // the page
  EXPECT_EQ(d.layers[1].blend, Blend::Multiply);
  EXPECT_DOUBLE_EQ(d.layers[1].opacity, 0.75);
  // The loop 0 -> b -> 2: b runs (90,90) -> (90,10), so it is reversed.
  EXPECT_EQ(d.layers[0].regions[0].boundary, (Loop{{0, false}, {1, true}, {2, false}}));
  EXPECT_DOUBLE_EQ(d.layers[0].curves.curves[0].attributes[0][0].height, -10);  // top-level defaults
  EXPECT_EQ(d.layers[1].curves.curves[0].composition[1], offset::Composition::Rgb);
  EXPECT_DOUBLE_EQ(d.layers[1].curves.curves[0].attributes[0][0].height, 0.5);
}

TEST(ShadingDrawing, RoundTrip) {
  const ShadingDrawing d = drawing(R"({"domain": [0, 0, 100, 100],
    "layers": [{"curves": [{"name": "o", "role": "outline", "closed": true, "points": [{"x":5,"y":5,"corner":true},{"x":95,"y":5,"corner":true},{"x":95,"y":95,"corner":true},{"x":5,"y":95,"corner":true}]},
                           {"points": [[20,50], {"x": 50, "y": 40, "corner": true, "color": "#00ff00"}, [80,50]], "kind": "slope"}],
                "regions": [{"name": "r", "fill": "#123456", "boundary": "o"}]},
               {"blend": "screen", "background": "black"}]})");
  const std::string once = to_json(d);
  const ShadingDrawing e = parse_drawing(once, "again");
  EXPECT_EQ(to_json(e), once);
  EXPECT_EQ(e.layers[0].roles[0], CurveRole::Outline);
  EXPECT_EQ(e.layers[1].blend, Blend::Screen);
  EXPECT_EQ(e.layers[0].curves.curves[1].attributes[0][1].color, (Color3{0, 1, 0}));
}

TEST(ShadingDrawing, BadInputNamesTheElement) {
  struct Case {
    std::string json, expect;
  };
  const Case cases[] = {
      {R"({"curves": [[[0,0],[10,0],[10,10]]], "regions": [{"fill": "#fff", "boundary": 0}]})",
       "$.regions[0]: boundary: curves[0] is an open curve; a region needs a closed curve"},
      {R"({"curves": [[[0,0],[10,0]], [[10,0],[10,10]]], "regions": [{"fill": "#fff", "boundary": [0, 1]}]})",
       "curves[1] ends at (10, 10) but the next piece curves[0] starts at (0, 0)"},
      {R"({"curves": [{"role": "outline", "closed": true, "points": [[0,0],[10,0],[20,0]]}], "regions": [{"fill": "#fff", "boundary": 0}]})",
       "$.regions[0]: boundary encloses no area"},
      {R"({"curves": [[[0,0],[10,0]]], "regions": [{"fill": "#fff", "boundary": "nope"}]})",
       "$.regions[0].boundary: no curve named 'nope' in this layer"},
      {R"({"curves": [[[0,0],[10,0]]], "regions": [{"boundary": 0}]})", "$.regions[0]: missing \"fill\""},
      {R"({"curves": [[[0,0],[10,0]]], "regions": [{"fill": "blurple", "boundary": 0}]})",
       "$.regions[0].fill: 'blurple' is not a colour"},
      {R"({"curves": [[[0,0],[10,0]]], "regions": [{"fill": "#fff", "boundary": 3}]})", "curve index 3 out of range"},
      {R"({"layers": [{"blend": "overlay"}]})", "$.layers[0].blend: expected \"normal\", \"multiply\" or \"screen\""},
      {R"({"layers": [{"curves": [[[0,0],[10,10]], [[0,10],[10,0]]]}]})", "cross at (5, 5)"},
      {R"({"curves": [[[0,0],[10,0]]], "layers": []})", "$.curves: with \"layers\", give curves inside a layer"},
      {R"({"composition": "cmyk", "curves": [[[0,0],[10,0]]]})", "$.composition: expected \"luminance\""},
      {R"({"curves": [{"points": [[0,0],[10,0]], "left": {"color": [1, 2, 0]}}]})", "$.curves[0].left.color[1]: must be in [0, 1]"},
      {R"({"curves": [{"points": [[0,0],[10,0]], "role": "decor"}]})", "$.curves[0].role: expected \"curve\""},
      {R"({"curves": [[[0,0],[10,0]]], "regions": [{"fill": "#fff", "boundary": 0, "opacity": 2}]})",
       "$.regions[0].opacity: must be in [0, 1]"},
      {R"({"profile": "cornsweet", "curves": [[[0,0],[10,0]]]})", "$.profile: shading drawings use the 4-row profile"},
      {R"({"curves": [[[0,0],[10,0]]], "curves": []})", "duplicate key"},
      {R"({"layers": [{"background": "none"}]})", "the drawing is empty"},
      {R"({"curves": [[[0,0],[1e300,0]]]})", "too far from the origin"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.json);
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.json << "\n  -> " << e;
    EXPECT_EQ(e.find("t.json"), 0u) << e;
  }
}

TEST(ShadingDrawing, OutlinesMayCrossShadingCurvesMayNot) {
  // An outline crossing a shading curve is fine (it is not meshed).
  EXPECT_NO_THROW(drawing(R"({"curves": [{"role": "outline", "closed": true, "points": [{"x":0,"y":0,"corner":true},{"x":20,"y":0,"corner":true},{"x":20,"y":20,"corner":true},{"x":0,"y":20,"corner":true}]},
                                         [[10,-5],[10,25]]],
                              "regions": [{"fill": "#fff", "boundary": 0}]})"));
  EXPECT_NE(error_of(R"({"curves": [{"closed": true, "points": [[0,0],[20,0],[20,20],[0,20]]}, [[10,-5],[10,25]]]})")
                .find("cross"),
            std::string::npos);
}

}  // namespace
}  // namespace surf2d::shading
