// Shading curves over a photograph (§8.1.2) on flat synthetic photos: pixels
// the drawing does not reach keep their samples bit for bit; next to a curve
// of height h the lightness rises by about h at the chromaticity of the
// pixel; the range is kept (limited pixels counted). Sides (chapter 7's
// correction, shade_photo.h): a one-sided surface changes no pixel across its
// curve and leaves no pixel next to it on its side unpainted; a two-sided
// jump keeps its anti-aliasing.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/color.h"
#include "cornsweet/apply.h"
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


namespace {

// A straight shading curve from (x0, 0) to (x1, 40) over the 60 x 40 photo,
// extent 8; `left` / `right`: the side's height, or nullopt for disabled.
std::string line_drawing(double x0, double x1, std::optional<double> left, std::optional<double> right) {
  auto side = [](std::optional<double> h) {
    return h ? "{\"height\": " + std::to_string(*h) + "}" : std::string("{\"enabled\": false}");
  };
  const double xm = (x0 + x1) / 2;
  return "{\"domain\": [0, 0, 60, 40], \"curves\": [{\"name\": \"line\", \"closed\": false, \"ends\": \"sharp\", "
         "\"extent\": 8, \"left\": " + side(left) + ", \"right\": " + side(right) + ", \"points\": [[" +
         std::to_string(x0) + ", 0], [" + std::to_string(xm) + ", 20], [" + std::to_string(x1) + ", 40]]}]}";
}

// Which side of the line (x0, 0) -> (x1, 40) the centre of pixel (x, y) is on:
// > 0 the drawing format's left, < 0 its right (y down).
double side_of(double x0, double x1, int x, int y) {
  const double ax = x1 - x0, ay = 40, px = x + 0.5 - x0, py = y + 0.5;
  return ax * py - ay * px;
}

bool same_pixel(const photo::Photo& a, const photo::Photo& b, int x, int y) {
  for (int c = 0; c < a.channels; ++c)
    if (a.pixel(x, y)[c] != b.pixel(x, y)[c]) return false;
  return true;
}

}  // namespace

TEST(ShadeOverSides, OneSidedSurfaceChangesNoPixelAcrossItsCurve) {
  const photo::Photo p = flat(3, {120, 90, 60});
  // vertical at x = 30.3 (column 30 is 30 % covered by the left surface's
  // anti-aliased edge) or 29.7 (column 29 30 % by the right one's), and
  // slanted; the left side, then the right side
  for (const auto& [xl, x1] : {std::pair{30.3, 30.3}, std::pair{10.2, 50.7}})
    for (bool left : {true, false}) {
      const double x0 = xl == x1 && !left ? 29.7 : xl, x1_ = xl == x1 && !left ? 29.7 : x1;
      const std::string d = line_drawing(x0, x1_, left ? std::optional(20.0) : std::nullopt,
                                         left ? std::nullopt : std::optional(-20.0));
      const auto r = strokes::shade_over(p, shading::parse_drawing(d, "d.json"));
      const auto raw = strokes::shade_over(p, shading::parse_drawing(d, "d.json"), {}, false);
      long long across = 0, across_raw = 0, beside = 0;
      for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 60; ++x) {
          const double s = side_of(x0, x1_, x, y);
          if (left ? s < 0 : s > 0) {
            across += !same_pixel(r.image, p, x, y);
            across_raw += !same_pixel(raw.image, p, x, y);
          } else {
            beside += !same_pixel(r.image, p, x, y);
          }
        }
      SCOPED_TRACE(d);
      EXPECT_EQ(across, 0);
      EXPECT_GT(across_raw, 20);  // as rendered, the edge crosses the curve
      EXPECT_GT(beside, 100);
      EXPECT_GT(r.sides.wrong_side, 20);
      EXPECT_EQ(raw.sides.wrong_side, 0);
    }
}

TEST(ShadeOverSides, NoUnpaintedPixelNextToTheCurveOnTheSurfaceSide) {
  const photo::Photo p = flat(3, {120, 90, 60});
  for (bool left : {true, false}) {
    const double xc = left ? 30.3 : 29.7;
    const std::string d =
        line_drawing(xc, xc, left ? std::optional(20.0) : std::nullopt, left ? std::nullopt : std::optional(-20.0));
    const auto r = strokes::shade_over(p, shading::parse_drawing(d, "d.json"));
    const auto raw = strokes::shade_over(p, shading::parse_drawing(d, "d.json"), {}, false);
    // the pixels whose centres are 0.8 px from the curve on its side
    const int x = left ? 29 : 30;
    const double L0 = lstar_of(p.pixel(x, 0));
    int unpainted = 0, unpainted_raw = 0;
    for (int y = 0; y < 40; ++y) {
      const double dl = lstar_of(r.image.pixel(x, y)) - L0, dl_raw = lstar_of(raw.image.pixel(x, y)) - L0;
      unpainted += left ? !(dl > 0.5) : !(dl < -0.5);
      unpainted_raw += left ? !(dl_raw > 0.5) : !(dl_raw < -0.5);
    }
    EXPECT_EQ(unpainted, 0) << (left ? "left" : "right");
    EXPECT_GT(unpainted_raw, 0);  // the surface's rounded ends leave the end rows bare
    EXPECT_GT(r.sides.filled, 0);
  }
}

TEST(ShadeOverSides, TwoSidedJumpKeepsItsAntiAliasingAndTheOtherPixelsTheirBits) {
  const photo::Photo p = flat(3, {120, 90, 60});
  const std::string d = line_drawing(30.3, 30.3, 20.0, -20.0);
  const auto r = strokes::shade_over(p, shading::parse_drawing(d, "d.json"));
  const auto raw = strokes::shade_over(p, shading::parse_drawing(d, "d.json"), {}, false);
  // away from the curve's ends (the surfaces' rounded ends reach 6 rows in)
  // nothing needs a correction: the same bits
  for (int y = 7; y < 33; ++y)
    for (int x = 0; x < 60; ++x) ASSERT_TRUE(same_pixel(r.image, raw.image, x, y)) << x << "," << y;
  // column 30 straddles the curve: 30 % of it is the left side's +20, 70 %
  // the right side's -20 (both about their full height 0.2 px from the curve)
  const double L0 = lstar_of(p.pixel(30, 20));
  EXPECT_NEAR(lstar_of(r.image.pixel(30, 20)) - L0, 0.3 * 20 - 0.7 * 20, 0.5);
  // and the end rows are painted on both sides next to the curve
  for (int y : {0, 39}) {
    EXPECT_GT(lstar_of(r.image.pixel(29, y)) - L0, 0.5) << y;
    EXPECT_LT(lstar_of(r.image.pixel(30, y)) - L0, -0.5) << y;
  }
}

TEST(ShadeOverSides, SerialAndParallelGiveTheSameBits) {
  const photo::Photo p = flat(3, {120, 90, 60});
  const std::string d = line_drawing(10.2, 50.7, 20.0, std::nullopt);
  shading::SceneOptions one, two;
  one.threads = 1, two.threads = 2;
  const auto a = strokes::shade_over(p, shading::parse_drawing(d, "d.json"), one);
  const auto b = strokes::shade_over(p, shading::parse_drawing(d, "d.json"), two);
  EXPECT_EQ(a.image.samples, b.image.samples);
  EXPECT_EQ(a.sides.wrong_side, b.sides.wrong_side);
  EXPECT_EQ(a.sides.filled, b.sides.filled);
}

TEST(FinishDepth, AnySurfacesByTheirSidesZeroTheWrongSideAndFillByHand) {
  // chapter 7's finish for surfaces given by their (curve, side) pairs: a
  // 6 x 4 image, one curve down x = 3 (its left, side 0, is x < 3), surface 0
  // on that left side. D = 1 + x y on the left, pixel (2, 1) unpainted;
  // surface 0 also paints columns 3 and 5 (across the curve).
  namespace cs = cornsweet;
  const int W = 6, H = 4;
  cs::DepthImage raw, out;
  raw.D = out.D = cs::Plane(W, H);
  raw.owner.assign(W * H, -1), out.owner.assign(W * H, -1);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < 3; ++x) raw.D.at(x, y) = 1.0f + x * y, raw.owner[y * W + x] = 0;
    raw.D.at(3, y) = 0.5f, raw.owner[y * W + 3] = 0;
    raw.D.at(5, y) = 0.25f, raw.owner[y * W + 5] = 0;
  }
  raw.D.at(2, 1) = 0, raw.owner[1 * W + 2] = -1;
  const cs::SideMap sides = cs::side_map(std::vector<cs::SideLine>{{{{3, 0}, {3, 4}}, false}}, W, H);
  EXPECT_EQ(sides.side[1 * W + 2], 0);
  EXPECT_EQ(sides.side[1 * W + 3], 1);
  cs::ApplyOptions ao;
  ao.antialias = false, ao.guard = false;
  const cs::PixelRect all{0, 0, W, H};
  std::vector<std::uint8_t> flags(W * H);
  const cs::ApplyStats st =
      cs::finish_depth_rect(raw, out, sides, cs::SurfaceSides{{{0, 0}}}, nullptr, nullptr, ao, all, &flags);
  EXPECT_EQ(st.wrong_side, 8);  // columns 3 and 5
  EXPECT_EQ(st.filled, 1);
  for (int y = 0; y < H; ++y) {
    EXPECT_EQ(out.D.at(3, y), 0.0f);
    EXPECT_EQ(out.D.at(5, y), 0.0f);
    EXPECT_EQ(out.owner[y * W + 3], -1);
  }
  // (2, 1): along the row its painted neighbour (1, 1) = 2; along the column
  // (2, 0) = 1 and (2, 2) = 5 at 1 px each: 3; the mean of the two: 2.5
  EXPECT_FLOAT_EQ(out.D.at(2, 1), 2.5f);
  EXPECT_EQ(flags[1 * W + 2], 2);
  EXPECT_EQ(out.D.at(1, 2), 3.0f);  // painted pixels keep their bits
  // bad inputs: unsorted or out-of-range sides, a stage without its input
  EXPECT_THROW(cs::finish_depth_rect(raw, out, sides, cs::SurfaceSides{{{0, 1}, {0, 0}}}, nullptr, nullptr, ao, all),
               ArgumentError);
  EXPECT_THROW(cs::finish_depth_rect(raw, out, sides, cs::SurfaceSides{{{0, 2}}}, nullptr, nullptr, ao, all),
               ArgumentError);
  ao.antialias = true;
  EXPECT_THROW(cs::finish_depth_rect(raw, out, sides, cs::SurfaceSides{{{0, 0}}}, nullptr, nullptr, ao, all),
               ArgumentError);
}

TEST(FinishDepth, SideMapOfAWindowIsTheWholeMapThere) {
  // shade_over() maps only the surfaces' window: within 1.5 px of a curve
  // (where distance/'s EDT is exact) the same curve, side and distance as the
  // whole image's map; beyond, both are within its sqrt(2) px bound (an open
  // arc and a closed ring)
  namespace cs = cornsweet;
  std::vector<cs::SideLine> lines(2);
  for (int k = 0; k <= 40; ++k) {
    const double a = M_PI * k / 40;
    lines[0].points.push_back({60 + 35 * std::cos(a), 50 + 30 * std::sin(a)});
  }
  for (int k = 0; k < 30; ++k) {
    const double a = 2 * M_PI * k / 30;
    lines[1].points.push_back({70 + 12 * std::cos(a), 45 + 9 * std::sin(a)});
  }
  lines[1].closed = true;
  const int W = 130, H = 100;
  const cs::SideMap all = cs::side_map(lines, W, H, 1);
  const cs::PixelRect r{20, 10, 111, 87};
  const cs::SideMap part = cs::side_map(lines, W, H, 2, &r);
  int beyond_end = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::size_t i = std::size_t(y) * W + x;
      if (x < r.x0 || x >= r.x1 || y < r.y0 || y >= r.y1) {
        ASSERT_EQ(part.curve[i], -1) << x << "," << y;
        continue;
      }
      if (all.distance.v[i] <= 1.5) {  // the EDT's exact zone (its seeds): the same everything
        ASSERT_EQ(part.curve[i], all.curve[i]) << x << "," << y;
        ASSERT_EQ(part.side[i], all.side[i]) << x << "," << y;
        ASSERT_NEAR(part.distance.v[i], all.distance.v[i], 1e-5) << x << "," << y;
      } else {  // beyond: both within the EDT's sqrt(2) px bound of the true distance
        ASSERT_GE(part.curve[i], 0) << x << "," << y;
        ASSERT_NEAR(part.distance.v[i], all.distance.v[i], std::sqrt(2.0)) << x << "," << y;
      }
      beyond_end += all.curve[i] == 0 && all.side[i] < 0 && all.distance.v[i] > 1;
    }
  // below the arc's ends (y > 50, x beyond 25 .. 95) nearest is an end point: no side
  EXPECT_GT(beyond_end, 100);
  // inside the arc (60, 75) and outside below it (60, 90): the arc's, opposite sides
  const std::size_t in = std::size_t(75) * W + 60, out = std::size_t(90) * W + 60;
  ASSERT_EQ(all.curve[in], 0);
  ASSERT_EQ(all.curve[out], 0);
  ASSERT_GE(all.side[in], 0);
  EXPECT_EQ(all.side[out], 1 - all.side[in]);
}
