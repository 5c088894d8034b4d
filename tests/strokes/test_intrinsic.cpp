// Intrinsic recomposition (§8.2.2) against values computed by hand on flat
// synthetic inputs: R S' per linear channel, S' the drawing (replace) or S
// with the drawing's heights added in L* (add), unchanged where the drawing
// adds nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/color.h"
#include "shading/drawing.h"
#include "shading/scene.h"
#include "strokes/intrinsic.h"

using namespace surf2d;

namespace {

photo::Photo flat(int w, int h, int channels, std::initializer_list<int> codes, const std::string& source) {
  photo::Photo p = photo::make_photo(w, h, channels, 8);
  p.source = source;
  for (std::size_t i = 0; i < p.pixel_count(); ++i) {
    int c = 0;
    for (int v : codes) p.samples[i * channels + c++] = v / 255.0f;
  }
  return p;
}

// a 40 x 30 page filled #808080 and one vertical shading curve at x = 20 (height 20 L*, extent 6)
const char* kDrawing = R"({"domain": [0, 0, 40, 30],
 "curves": [{"name": "page", "role": "outline", "closed": true,
             "points": [{"x": 0, "y": 0, "corner": true}, {"x": 40, "y": 0, "corner": true},
                        {"x": 40, "y": 30, "corner": true}, {"x": 0, "y": 30, "corner": true}]},
            {"name": "line", "closed": false, "ends": "sharp", "extent": 6, "height": 20,
             "points": [[20, 0], [20, 15], [20, 30]]}],
 "regions": [{"name": "paper", "fill": "#808080", "boundary": "page"}]})";

int code(double linear) { return static_cast<int>(std::lround(linear_to_srgb(linear) * 255)); }

double lstar(double Y) { return Y > 216.0 / 24389.0 ? 116 * std::cbrt(Y) - 16 : Y * 24389.0 / 27.0; }

}  // namespace

TEST(Intrinsic, ReplaceIsReflectanceTimesTheRenderedDrawing) {
  const photo::Photo R = flat(40, 30, 3, {200, 100, 50}, "r.png"), S = flat(40, 30, 1, {150}, "s.png");
  const auto res = strokes::recompose(R, S, shading::parse_drawing(kDrawing, "d.json"), strokes::IntrinsicMode::Replace);
  const double g = srgb_to_linear(128 / 255.0);
  const int want[3] = {code(srgb_to_linear(200 / 255.0) * g), code(srgb_to_linear(100 / 255.0) * g),
                       code(srgb_to_linear(50 / 255.0) * g)};
  EXPECT_EQ(want[0], 99);  // by hand: 0.5776 x 0.2159 = 0.1247 -> 0.389 -> 99
  for (int y = 0; y < 30; ++y)
    for (int x : {0, 5, 10, 30, 39})  // away from the curve: the page's grey
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(std::lround(res.image.pixel(x, y)[c] * 255), want[c]) << x << "," << y << "," << c;
  // at the curve the drawing is lighter, so is the image
  EXPECT_GT(res.image.pixel(19, 15)[0], res.image.pixel(5, 15)[0]);
}

TEST(Intrinsic, AddKeepsTheShadingWhereTheDrawingAddsNothingAndAddsLStarAtTheCurve) {
  const photo::Photo R = flat(40, 30, 3, {200, 100, 50}, "r.png"), S = flat(40, 30, 1, {150}, "s.png");
  const auto res = strokes::recompose(R, S, shading::parse_drawing(kDrawing, "d.json"), strokes::IntrinsicMode::Add);
  const double s = srgb_to_linear(150 / 255.0);
  for (int y = 0; y < 30; ++y)
    for (int x : {0, 5, 10, 30, 39}) {
      EXPECT_NEAR(res.shading.pixel(x, y)[0] * 255, 150, 1e-3);
      EXPECT_EQ(std::lround(res.image.pixel(x, y)[0] * 255), code(srgb_to_linear(200 / 255.0) * s));
    }
  // next to the curve, L* of S' is L* of S plus (about) the curve's height
  const double Ls = lstar(s), Lnew = lstar(srgb_to_linear(res.shading.pixel(19, 15)[0]));
  EXPECT_GT(Lnew - Ls, 10);
  EXPECT_LT(Lnew - Ls, 20 + 0.5);
  EXPECT_EQ(res.lightness_cut, 0);
  // and the image is R S' channel by channel
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(res.image.pixel(19, 15)[c],
                linear_to_srgb(srgb_to_linear(R.pixel(19, 15)[c]) * srgb_to_linear(res.shading.pixel(19, 15)[c])), 1e-4);
}

TEST(Intrinsic, AddBrightensAndDarkensWithADrawingWithoutRegions) {
  // only curves: the drawing's own ground (white, with no region) must not
  // stop a brightening curve (it left no headroom before)
  const char* curves_only = R"({"domain": [0, 0, 40, 30],
   "curves": [{"name": "up", "closed": false, "ends": "sharp", "extent": 6, "height": 20,
               "points": [[12, 0], [12, 15], [12, 30]]},
              {"name": "down", "closed": false, "ends": "sharp", "extent": 6, "height": -20,
               "points": [[30, 0], [30, 15], [30, 30]]}]})";
  const photo::Photo R = flat(40, 30, 3, {200, 100, 50}, "r.png"), S = flat(40, 30, 1, {150}, "s.png");
  const auto res = strokes::recompose(R, S, shading::parse_drawing(curves_only, "d.json"), strokes::IntrinsicMode::Add);
  const double Ls = lstar(srgb_to_linear(150 / 255.0));
  const double up = lstar(srgb_to_linear(res.shading.pixel(11, 15)[0])) - Ls;
  const double down = lstar(srgb_to_linear(res.shading.pixel(29, 15)[0])) - Ls;
  EXPECT_GT(up, 10);
  EXPECT_LT(up, 20 + 0.5);
  EXPECT_LT(down, -10);
  EXPECT_GT(down, -20 - 0.5);
  EXPECT_EQ(res.lightness_cut, 0);
  // far from both curves: S unchanged
  EXPECT_NEAR(res.shading.pixel(0, 15)[0] * 255, 150, 1e-3);
  EXPECT_NEAR(res.shading.pixel(21, 15)[0] * 255, 150, 1e-3);
}

TEST(Intrinsic, ImagesOfDifferentSizesAreRefusedNamingBoth) {
  const photo::Photo R = flat(40, 30, 3, {200, 100, 50}, "r.png"), S = flat(41, 30, 1, {150}, "s.png");
  try {
    strokes::recompose(R, S, shading::parse_drawing(kDrawing, "d.json"), strokes::IntrinsicMode::Add);
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("s.png"), std::string::npos) << m;
    EXPECT_NE(m.find("r.png"), std::string::npos) << m;
    EXPECT_NE(m.find("41 x 30"), std::string::npos) << m;
  }
}

TEST(Intrinsic, AddCorrectsTheSidesAsShadeOverDoes) {
  // a one-sided curve at x = 20.4: its surface's anti-aliased edge covers
  // 40 % of column 20 across the curve, its rounded ends leave the end rows
  // bare next to it; add corrects both (chapter 7's zeroing and fill)
  const char* one_sided = R"({"domain": [0, 0, 40, 30],
   "curves": [{"name": "up", "closed": false, "ends": "sharp", "extent": 6, "height": 20,
               "right": {"enabled": false}, "points": [[20.4, 0], [20.4, 15], [20.4, 30]]}]})";
  const photo::Photo R = flat(40, 30, 3, {200, 100, 50}, "r.png"), S = flat(40, 30, 1, {150}, "s.png");
  const auto res = strokes::recompose(R, S, shading::parse_drawing(one_sided, "d.json"), strokes::IntrinsicMode::Add);
  const auto raw =
      strokes::recompose(R, S, shading::parse_drawing(one_sided, "d.json"), strokes::IntrinsicMode::Add, false, false);
  const double s = srgb_to_linear(150 / 255.0), Ls = lstar(s);
  const int want = code(srgb_to_linear(200 / 255.0) * s);
  int across_raw = 0, bare_raw = 0;
  for (int y = 0; y < 30; ++y) {
    for (int x = 20; x < 40; ++x) {  // across the curve: R S, as without the drawing
      ASSERT_NEAR(res.shading.pixel(x, y)[0] * 255, 150, 1e-3) << x << "," << y;
      ASSERT_EQ(std::lround(res.image.pixel(x, y)[0] * 255), want) << x << "," << y;
      across_raw += std::abs(raw.shading.pixel(x, y)[0] * 255 - 150) > 1e-3;
    }
    // next to the curve on its side: lighter in every row
    EXPECT_GT(lstar(srgb_to_linear(res.shading.pixel(19, y)[0])) - Ls, 0.5) << y;
    bare_raw += !(lstar(srgb_to_linear(raw.shading.pixel(19, y)[0])) - Ls > 0.5);
  }
  EXPECT_GT(across_raw, 20);  // as rendered, both happen
  EXPECT_GT(bare_raw, 0);
  EXPECT_GT(res.sides.wrong_side, 20);
  EXPECT_GT(res.sides.filled, 0);
  EXPECT_EQ(raw.sides.wrong_side + raw.sides.filled, 0);
}

TEST(Intrinsic, ReplaceUsesTheDrawingAsChapter5RendersItWithoutTheSideCorrection) {
  // §8.2.2 / Fig. 8.5: the shading image becomes the drawing's picture (the
  // middle column), which is then used as it is. The picture's regions and
  // surfaces are bounded by the same curves and anti-aliased by the same
  // exact coverage, so there is no picture underneath to keep untouched and
  // no wrong side: a one-sided curve at x = 20.4 (left side raised by 20 L*)
  // covers 40 % of column 20, and replace keeps those 40 % of the height
  // there (add zeroes them: AddCorrectsTheSidesAsShadeOverDoes).
  const char* one_sided = R"({"domain": [0, 0, 40, 30],
   "curves": [{"name": "page", "role": "outline", "closed": true,
               "points": [{"x": 0, "y": 0, "corner": true}, {"x": 40, "y": 0, "corner": true},
                          {"x": 40, "y": 30, "corner": true}, {"x": 0, "y": 30, "corner": true}]},
              {"name": "up", "closed": false, "ends": "sharp", "extent": 6, "height": 20,
               "right": {"enabled": false}, "points": [[20.4, 0], [20.4, 15], [20.4, 30]]}],
   "regions": [{"name": "paper", "fill": "#808080", "boundary": "page"}]})";
  const photo::Photo R = flat(40, 30, 3, {255, 255, 255}, "r.png"), S = flat(40, 30, 1, {150}, "s.png");
  const auto res =
      strokes::recompose(R, S, shading::parse_drawing(one_sided, "d.json"), strokes::IntrinsicMode::Replace);
  shading::Scene scene(shading::parse_drawing(one_sided, "d.json"));
  scene.set_view(View{0, 0, 40, 30}, 40, 30);
  const Image& picture = scene.render();
  const double page = lstar(srgb_to_linear(128 / 255.0));  // 53.59 by hand
  EXPECT_NEAR(page, 53.59, 0.01);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      // S' is the picture, every pixel (the opaque page: no S shows through)
      const float* p = picture.pixel(x, y);
      ASSERT_FLOAT_EQ(p[3], 1.0f) << x << "," << y;
      ASSERT_NEAR(res.shading.pixel(x, y)[1], p[1], 1e-6) << x << "," << y;
    }
  for (int y = 8; y < 22; ++y) {  // away from the curve's ends
    // across the curve: 40 % of the height at the curve (20 L*, reduced by at
    // most the profile's fall over the 0.4 px the coverage reaches): 6.8..8 L*
    const double across = lstar(srgb_to_linear(res.shading.pixel(20, y)[1])) - page;
    EXPECT_GT(across, 0.4 * 20 * 0.85) << y;
    EXPECT_LT(across, 0.4 * 20 + 0.1) << y;
    // beyond column 20: the page as it is
    EXPECT_NEAR(lstar(srgb_to_linear(res.shading.pixel(21, y)[1])), page, 0.05) << y;
  }
  EXPECT_EQ(res.sides.wrong_side + res.sides.filled, 0);  // nothing corrected
}
