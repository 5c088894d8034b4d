// Luminance clipping avoidance (§5.3.1): regions near white and near black
// with large heights never clip; the profile is scaled as a whole.
#include <gtest/gtest.h>

#include <cmath>

#include "shading/compose.h"
#include "util.h"

namespace surf2d::shading {
namespace {

std::string drawing_with(const std::string& fill, double height, const std::string& composition = "luminance") {
  return R"({"domain": [0, 0, 200, 200], "composition": ")" + composition + R"(",
    "curves": [{"name": "page", "role": "outline", "closed": true, "points": [{"x":0,"y":0,"corner":true},{"x":200,"y":0,"corner":true},{"x":200,"y":200,"corner":true},{"x":0,"y":200,"corner":true}]},
               {"name": "c", "left": {"extent": 40, "height": )" + std::to_string(height) + R"(}, "right": {"enabled": false},
                "points": [[10,80],[70,80],[130,80],[190,80]], "color": "#ff0000"}],
    "regions": [{"fill": ")" + fill + R"(", "boundary": "page"}]})";
}

TEST(Clipping, NearWhiteAndNearBlackNeverClipAndScaleTheProfile) {
  const auto ref = test::scene(test::drawing(drawing_with("#808080", 40)), 0, 0, 200, 200, 3);
  for (const auto& [fill, h] : {std::pair{"#f8f8f8", 40.0}, std::pair{"#fdfcfb", 80.0}, std::pair{"#080808", -40.0},
                                std::pair{"#030405", -90.0}}) {
    const auto s = test::scene(test::drawing(drawing_with(fill, h)), 0, 0, 200, 200, 3);
    const Color3 c = s->drawing().layers[0].regions[0].fill;
    const double L = luminance_of(c);
    const double bound = h > 0 ? 100 - L : -L;
    double extreme = 0;
    for (int r = 0; r < 200; ++r)
      for (int col = 0; col < 200; ++col) {
        const double S = test::depth_at(*s, 0, col, r);
        EXPECT_LE(L + S, 100 + 1e-3) << fill;
        EXPECT_GE(L + S, -1e-3) << fill;
        if (std::fabs(S) > std::fabs(extreme)) extreme = S;
      }
    // Scaled, not clipped: the peak reaches the bound...
    EXPECT_NEAR(extreme, bound, 0.02 * std::fabs(bound) + 0.01) << fill;
    EXPECT_GT(s->stats().heights_reduced, 0);
    // ... and the profile keeps its shape (the unclipped one times bound / h).
    for (int r = 80; r < 122; ++r) {
      const double a = test::depth_at(*s, 0, 100, r), b = test::depth_at(*ref, 0, 100, r) * bound / 40.0;
      EXPECT_NEAR(a, b, 1e-3 * std::fabs(bound) + 1e-4) << fill << " row " << r;
    }
    // The picture: L + S composed, within the gamut.
    const Image& img = s->render();
    const auto p = img.at(100, 80);
    EXPECT_NEAR(luminance_of({p[0], p[1], p[2]}), L + test::depth_at(*s, 0, 100, 80), 0.2) << fill;
  }
}

TEST(Clipping, RgbHeightsStayInUnitInterval) {
  const auto s = test::scene(test::drawing(drawing_with("#808080", 20, "rgb")), 0, 0, 200, 200, 3);
  double peak = 0;
  for (float v : s->rgb_depth(0)) {
    EXPECT_GE(v, -1e-6);
    EXPECT_LE(v, 1 + 1e-6);
    peak = std::max(peak, static_cast<double>(v));
  }
  EXPECT_NEAR(peak, 1.0, 0.02);
  // Full red at the curve (S = 1): R = C.
  const auto p = s->render().at(100, 80);
  EXPECT_NEAR(p[0], 1.0, 0.02);
  EXPECT_NEAR(p[1], 0.0, 0.02);
}

}  // namespace
}  // namespace surf2d::shading
