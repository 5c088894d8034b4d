// Shading curves over a photograph (§8.1.2) on flat synthetic photos: pixels
// the drawing does not reach keep their samples bit for bit; next to a curve
// of height h the lightness rises by about h at the chromaticity of the
// pixel; the range is kept (limited pixels counted).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/color.h"
#include "shading/drawing.h"
#include "strokes/shade_photo.h"

using namespace surf2d;

namespace {

const char* kDrawing = R"({"domain": [0, 0, 60, 40],
 "curves": [{"name": "line", "closed": false, "ends": "sharp", "extent": 8, "height": 20,
             "points": [[30, 0], [30, 20], [30, 40]]}]})";

photo::Photo flat(int channels, std::initializer_list<int> codes) {
  photo::Photo p = photo::make_photo(60, 40, channels, 8);
  for (std::size_t i = 0; i < p.pixel_count(); ++i) {
    int c = 0;
    for (int v : codes) p.samples[i * channels + c++] = v / 255.0f;
  }
  return p;
}

double lstar_of(const float* s) {
  return linear_to_lab({srgb_to_linear(s[0]), srgb_to_linear(s[1]), srgb_to_linear(s[2])})[0];
}

}  // namespace

TEST(ShadeOver, UnreachedPixelsKeepTheirBitsAndTheCurveRaisesLightnessAtFixedChromaticity) {
  const photo::Photo p = flat(3, {120, 90, 60});
  const auto r = strokes::shade_over(p, shading::parse_drawing(kDrawing, "d.json"));
  EXPECT_EQ(r.limited, 0);
  for (int y = 0; y < 40; ++y)
    for (int x : {0, 5, 15, 45, 55, 59})
      for (int c = 0; c < 3; ++c) ASSERT_EQ(r.image.pixel(x, y)[c], p.pixel(x, y)[c]) << x << "," << y;
  // next to the curve (both sides enabled): L* up by about the height, 20
  const double L0 = lstar_of(p.pixel(29, 20));
  for (int x : {29, 30}) {
    const float* q = r.image.pixel(x, 20);
    EXPECT_NEAR(lstar_of(q) - L0, 20, 3) << x;
    // chromaticity: the linear channels keep their ratios
    const double g = srgb_to_linear(q[1]) / srgb_to_linear(q[0]), b = srgb_to_linear(q[2]) / srgb_to_linear(q[0]);
    EXPECT_NEAR(g, srgb_to_linear(90 / 255.0) / srgb_to_linear(120 / 255.0), 1e-4);
    EXPECT_NEAR(b, srgb_to_linear(60 / 255.0) / srgb_to_linear(120 / 255.0), 1e-4);
  }
}

TEST(ShadeOver, NearWhiteIsLimitedAtTheTopAndCounted) {
  const photo::Photo p = flat(1, {250});
  const auto r = strokes::shade_over(p, shading::parse_drawing(kDrawing, "d.json"));
  EXPECT_GT(r.limited, 0);
  for (float v : r.image.samples) ASSERT_LE(v, 1.0f);
  EXPECT_GT(r.image.pixel(30, 20)[0], p.pixel(30, 20)[0]);
}
