// Composition against values computed by hand for flat cases: luminance
// (Eq. 5.2), rgb (Eq. 5.3), multiply and screen layers, layers in order.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstring>
#include <vector>

#include "core/color.h"
#include "gradmesh/image.h"
#include "shading/scene.h"
#include "shading/compose.h"
#include "util.h"

namespace surf2d::shading {
namespace {

std::array<float, 3> by_hand_luminance(Color3 c, double s) {
  // sRGB -> linear -> CIELAB, L + s, back (core/color.h's formulas).
  std::array<double, 3> lin{srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2])};
  std::array<double, 3> lab = linear_to_lab(lin);
  lab[0] += s;
  lin = lab_to_linear(lab);
  return {static_cast<float>(std::clamp(linear_to_srgb(lin[0]), 0.0, 1.0)),
          static_cast<float>(std::clamp(linear_to_srgb(lin[1]), 0.0, 1.0)),
          static_cast<float>(std::clamp(linear_to_srgb(lin[2]), 0.0, 1.0))};
}

TEST(Compose, LuminanceKeepsAandB) {
  const Color3 c{0.7f, 0.4f, 0.2f};
  for (double s : {-30.0, -5.0, 0.0, 4.0}) {
    const auto fast = add_luminance_lab(srgb_to_lab({c[0], c[1], c[2]}), s);
    const auto ref = by_hand_luminance(c, s);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(fast[k], ref[k], 2e-6) << s;
    const auto plain = add_luminance({c[0], c[1], c[2]}, s);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(plain[k], ref[k], 1e-7) << s;
    if (std::fabs(s) > 10) continue;  // L - 30 leaves the sRGB gamut (clamped per channel): a, b change
    const auto lab0 = srgb_to_working(c, ColorSpace::Lab);
    const auto lab1 = srgb_to_working({ref[0], ref[1], ref[2]}, ColorSpace::Lab);
    EXPECT_NEAR(lab1[0], lab0[0] + s, 1e-4);
    EXPECT_NEAR(lab1[1], lab0[1], 1e-3);
    EXPECT_NEAR(lab1[2], lab0[2], 1e-3);
  }
}

TEST(Compose, BatchedLuminanceIsTheScalarOneBitForBit) {
  // add_luminance_lab_n() (two pixels per SSE2 step) against add_luminance_lab()
  // (core/color.h's lab_to_linear), on colours over the whole gamut, heights of
  // both signs and sizes (the both branches of f^-1, out of gamut, odd counts).
  unsigned seed = 7;
  auto rnd = [&] { return (seed = seed * 1103515245u + 12345u) / 4294967296.0; };
  for (int n : {0, 1, 2, 3, 17, 20000}) {
    std::vector<float> lab, s, out(3 * n + 3, -7.0f);
    for (int k = 0; k < n; ++k) {
      const auto l = srgb_to_lab({static_cast<float>(rnd()), static_cast<float>(rnd()), static_cast<float>(rnd())});
      lab.insert(lab.end(), l.begin(), l.end());
      s.push_back(static_cast<float>((rnd() - 0.5) * (k % 3 == 0 ? 200 : 20)));
    }
    add_luminance_lab_n(lab.data(), s.data(), out.data(), n);
    for (int k = 0; k < n; ++k) {
      const auto ref = add_luminance_lab({lab[3 * k], lab[3 * k + 1], lab[3 * k + 2]}, s[k]);
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(std::memcmp(&out[3 * k + c], &ref[c], sizeof(float)), 0) << "n " << n << " pixel " << k << " channel " << c;
    }
    for (int c = 0; c < 3; ++c) EXPECT_EQ(out[3 * n + c], -7.0f);  // nothing written past n
  }
}

TEST(Compose, LuminanceFromColourTermsIsTheScalarOneBitForBit) {
  // add_luminance_terms_n() (per-colour a / 500 and b / 200, pixels naming
  // their colour) against add_luminance_lab() of each pixel's own colour, on
  // colours over the whole gamut, heights of both signs, runs and single
  // pixels of a colour, odd counts.
  unsigned seed = 11;
  auto rnd = [&] { return (seed = seed * 1103515245u + 12345u) / 4294967296.0; };
  std::vector<LabTerms> terms;
  for (int c = 0; c < 40; ++c)
    terms.push_back(lab_terms(srgb_to_lab({static_cast<float>(rnd()), static_cast<float>(rnd()), static_cast<float>(rnd())})));
  terms.push_back(lab_terms(srgb_to_lab({0, 0, 0})));
  terms.push_back(lab_terms(srgb_to_lab({1, 1, 1})));
  for (int n : {0, 1, 2, 3, 4, 5, 7, 17, 20000}) {
    std::vector<int> ids;
    std::vector<float> s, out(3 * n + 3, -7.0f);
    int id = 0;
    for (int k = 0; k < n; ++k) {
      if (rnd() < 0.3) id = static_cast<int>(rnd() * terms.size()) % static_cast<int>(terms.size());
      ids.push_back(id);
      s.push_back(static_cast<float>((rnd() - 0.5) * (k % 3 == 0 ? 200 : 20)));
    }
    // (the public function takes 4 pixels per AVX2 step where the CPU has
    // them; the SSE2 kernel is checked on its own too)
    for (const auto fn : {&add_luminance_terms_n, &detail::add_luminance_terms_n_sse2}) {
      std::fill(out.begin(), out.end(), -7.0f);
      fn(terms.data(), ids.data(), s.data(), out.data(), n);
      for (int k = 0; k < n; ++k) {
        const auto ref = add_luminance_lab(terms[ids[k]].lab, s[k]);
        for (int c = 0; c < 3; ++c)
          EXPECT_EQ(std::memcmp(&out[3 * k + c], &ref[c], sizeof(float)), 0)
              << "n " << n << " pixel " << k << " channel " << c << (fn == &add_luminance_terms_n ? "" : " (SSE2)");
      }
      for (int c = 0; c < 3; ++c) EXPECT_EQ(out[3 * n + c], -7.0f);  // nothing written past n
    }
  }
}

TEST(Compose, RgbBlendMultiplyScreen) {
  // R = S C + (1 - S) I with S = 0.25, C = red, I = grey 0.5.
  const auto r = blend_rgb({0.5f, 0.5f, 0.5f}, 0.25, {0.25, 0, 0});
  EXPECT_FLOAT_EQ(r[0], 0.25f + 0.75f * 0.5f);
  EXPECT_FLOAT_EQ(r[1], 0.375f);
  EXPECT_FLOAT_EQ(blend_channel(Blend::Multiply, 0.8f, 0.5f), 0.4f);
  EXPECT_FLOAT_EQ(blend_channel(Blend::Screen, 0.8f, 0.5f), 1 - 0.2f * 0.5f);
  EXPECT_FLOAT_EQ(blend_channel(Blend::Normal, 0.8f, 0.5f), 0.5f);
  // W3C source-over with a blend: opaque backdrop, half-transparent source.
  float dst[4] = {0.8f, 0.6f, 0.4f, 1};
  composite(dst, {0.5f, 0.5f, 0.5f}, 0.5f, Blend::Multiply);
  EXPECT_FLOAT_EQ(dst[0], 0.5f * 0.4f + 0.5f * 0.8f);
  EXPECT_FLOAT_EQ(dst[3], 1);
  // Over a transparent backdrop a blend mode is plain "over".
  float empty[4] = {0, 0, 0, 0};
  composite(empty, {0.3f, 0.2f, 0.1f}, 0.5f, Blend::Screen);
  EXPECT_FLOAT_EQ(empty[0], 0.3f);
  EXPECT_FLOAT_EQ(empty[3], 0.5f);
}

TEST(Compose, LayersInOrderOnFlatRegions) {
  // Page grey 0.5; a multiply layer (white background, a 0.5-grey square),
  // then a screen layer (black background, a 0.25-grey square overlapping).
  const auto s = test::scene(test::drawing(R"({"domain": [0, 0, 100, 100], "layers": [
      {"background": "#808080"},
      {"blend": "multiply", "background": "white",
       "curves": [{"role": "outline", "closed": true, "points": [{"x":10,"y":10,"corner":true},{"x":60,"y":10,"corner":true},{"x":60,"y":60,"corner":true},{"x":10,"y":60,"corner":true}]}],
       "regions": [{"fill": [0.5, 0.5, 0.5], "boundary": 0}]},
      {"blend": "screen", "background": "black", "opacity": 0.5,
       "curves": [{"role": "outline", "closed": true, "points": [{"x":40,"y":40,"corner":true},{"x":90,"y":40,"corner":true},{"x":90,"y":90,"corner":true},{"x":40,"y":90,"corner":true}]}],
       "regions": [{"fill": [0.25, 0.25, 0.25], "boundary": 0}]}]})"),
                             0, 0, 100, 100);
  const Image& img = s->render();
  const float g = 0x80 / 255.f;
  auto expect = [&](int c, int r, float v) {
    const auto p = img.at(c, r);
    EXPECT_NEAR(p[0], v, 1e-5) << c << "," << r;
    EXPECT_NEAR(p[3], 1, 1e-6);
  };
  expect(5, 5, g);                                   // page only (white multiply, black screen: neutral)
  expect(20, 20, g * 0.5f);                          // multiplied
  const float screened = 1 - (1 - g) * (1 - 0.25f);  // screen of the page with 0.25
  expect(80, 80, 0.5f * screened + 0.5f * g);        // at opacity 0.5
  const float both = g * 0.5f;
  expect(50, 50, 0.5f * (1 - (1 - both) * 0.75f) + 0.5f * both);  // multiply then screen
}

TEST(Compose, LuminanceAndRgbSurfacesInTheScene) {
  // A flat grey page and a straight curve with a plateau: near the curve
  // (inside the plateau) S = h exactly, so the pixel is the formula's value.
  const std::string base = R"({"domain": [0, 0, 200, 100],
    "curves": [{"role": "outline", "closed": true, "points": [{"x":0,"y":0,"corner":true},{"x":200,"y":0,"corner":true},{"x":200,"y":100,"corner":true},{"x":0,"y":100,"corner":true}]},
               {"points": [[10,50],[100,50],[190,50]], "left": {"extent": 40, "height": H, "beta2": 0.4, "beta3": 0.8,
                "composition": "COMP", "color": "#00ff00"}, "right": {"enabled": false}}],
    "regions": [{"fill": "#804020", "boundary": 0}]})";
  auto with = [&](const std::string& h, const std::string& comp) {
    std::string t = base;
    t.replace(t.find("H"), 1, h);
    t.replace(t.find("COMP"), 4, comp);
    return t;
  };
  const Color3 I{0x80 / 255.f, 0x40 / 255.f, 0x20 / 255.f};
  {
    const auto s = test::scene(test::drawing(with("15", "luminance")), 0, 0, 200, 100, 3);
    const auto p = s->render().at(100, 50);
    const auto ref = by_hand_luminance(I, 15);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], ref[k], 2e-4);
  }
  {
    const auto s = test::scene(test::drawing(with("0.6", "rgb")), 0, 0, 200, 100, 3);
    const auto p = s->render().at(100, 50);
    EXPECT_NEAR(p[0], 0.4 * I[0], 2e-4);
    EXPECT_NEAR(p[1], 0.6 + 0.4 * I[1], 2e-4);
    EXPECT_NEAR(p[2], 0.4 * I[2], 2e-4);
  }
}

TEST(Compose, FirstLayerPixelsAreTheirOwnColourOverNothingBitForBit) {
  // One layer (no rgb surface): every pixel of the picture is composite() of
  // its own colour over a transparent backdrop, its colour I or, where
  // |S| >= 1e-3, add_luminance_lab(srgb_to_lab(I), S): opaque pixels, a
  // half-transparent region, anti-aliased region
  // edges, shaded and unshaded pixels, uncovered ones (no background).
  const auto s = test::scene(test::drawing(R"({"domain": [0, 0, 120, 90], "background": "none",
    "curves": [{"name": "a", "closed": true, "points": [[15,20],[50,12],[55,45],[25,55]],
                "left": {"extent": 12, "height": 20}, "right": {"extent": 8, "height": -15}},
               {"name": "b", "closed": true, "points": [[72,40],[108,45],[104,80],[75,78]],
                "left": {"extent": 10, "height": -25}, "right": {"enabled": false}}],
    "regions": [{"fill": "#a05030", "boundary": "a"}, {"fill": "#3080c0", "boundary": "b", "opacity": 0.5}]})"),
                             0, 0, 120, 90);
  const Image& pic = s->render();
  const FlatImage& I = s->flat(0);
  int shaded = 0, translucent = 0, empty = 0;
  for (int r = 0; r < s->height(); ++r)
    for (int c = 0; c < s->width(); ++c) {
      const size_t i = static_cast<size_t>(r) * s->width() + c;
      const float a = I.alpha[i] * 1.0f, S = test::depth_at(*s, 0, c, r);
      std::array<float, 3> col{I.rgb[3 * i], I.rgb[3 * i + 1], I.rgb[3 * i + 2]};
      if (a > 0 && std::fabs(S) >= 1e-3f) {
        col = add_luminance_lab(srgb_to_lab(col), S);
        ++shaded;
      }
      float ref[4] = {0, 0, 0, 0};
      if (a >= 1) ref[0] = col[0], ref[1] = col[1], ref[2] = col[2], ref[3] = 1;
      else composite(ref, col, a, Blend::Normal);
      translucent += a > 0 && a < 1;
      empty += !(a > 0);
      const float* p = pic.pixel(c, r);
      EXPECT_EQ(std::memcmp(p, ref, sizeof ref), 0) << "pixel " << c << ", " << r;
    }
  EXPECT_GT(shaded, 500);
  EXPECT_GT(translucent, 500);
  EXPECT_GT(empty, 500);
}

}  // namespace
}  // namespace surf2d::shading
