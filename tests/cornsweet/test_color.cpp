// The xyY output (§7.3.4): Y_o = 10^(D + log10(Y + 1)) - 1 with chromaticity
// kept, exactly k * RGB_linear; untouched pixels and alpha stay bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cornsweet/color.h"
#include "core/color.h"
#include "core/errors.h"
#include "tests/cornsweet/synthetic.h"

using namespace surf2d;
using namespace surf2d::cornsweet;

TEST(Color, LuminanceOfWhiteBlackAndGrey) {
  const photo::Photo p = test::synthetic(3, 1, [](double x, double) { return x < 1 ? 1.0 : x < 2 ? 0.0 : 0.5; });
  const LinearImage lin = linearize(p);
  EXPECT_NEAR(lin.Y.at(0, 0), 100, 1e-3);
  EXPECT_NEAR(lin.lstar.at(0, 0), 100, 1e-3);
  EXPECT_EQ(lin.Y.at(1, 0), 0);
  EXPECT_NEAR(lin.L.at(2, 0), std::log10(1 + 100 * srgb_to_linear(128 / 255.0)), 1e-5);
  EXPECT_NEAR(lin.y_max, 100, 1e-3);
  EXPECT_EQ(lin.y_min, 0);
}

TEST(Color, GainKeepsChromaticityAsAnExplicitXyYRoundTrip) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.05, 0.95), d(-0.3, 0.3);
  photo::Photo p = photo::make_photo(64, 1, 3, 16);
  for (float& s : p.samples) s = static_cast<float>(u(rng));
  Plane D(64, 1);
  for (float& v : D.v) v = static_cast<float>(d(rng));
  const LinearImage lin = linearize(p);
  const photo::Photo out = apply_log_gain(p, lin, D);
  // sRGB <-> XYZ (D65)
  const double M[3][3] = {{0.4124564, 0.3575761, 0.1804375}, {0.2126729, 0.7151522, 0.0721750}, {0.0193339, 0.1191920, 0.9503041}};
  for (int x = 0; x < 64; ++x) {
    double rgb[3], xyz[3] = {0, 0, 0};
    for (int c = 0; c < 3; ++c) rgb[c] = srgb_to_linear(photo::to_code(p.pixel(x, 0)[c], 16) / 65535.0);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) xyz[r] += M[r][c] * rgb[c];
    const double sum = xyz[0] + xyz[1] + xyz[2], cx = xyz[0] / sum, cy = xyz[1] / sum;
    const double Y = 100 * xyz[1], Yo = std::pow(10.0, D.at(x, 0) + std::log10(Y + 1)) - 1;
    const double Xo = cx * Yo / cy / 100, Zo = (1 - cx - cy) * Yo / cy / 100, Yo1 = Yo / 100;
    // back to linear RGB (inverse of M)
    const double Mi[3][3] = {{3.2404542, -1.5371385, -0.4985314}, {-0.9692660, 1.8760108, 0.0415560}, {0.0556434, -0.2040259, 1.0572252}};
    for (int c = 0; c < 3; ++c) {
      const double lin_c = Mi[c][0] * Xo + Mi[c][1] * Yo1 + Mi[c][2] * Zo;
      const double expect = linear_to_srgb(std::clamp(lin_c, 0.0, 1.0));
      EXPECT_NEAR(out.pixel(x, 0)[c], expect, 2e-4) << x << "," << c;
    }
  }
}

TEST(Color, ZeroDepthKeepsSamplesAndAlphaIsNeverTouched) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> code(0, 255);
  photo::Photo p = photo::make_photo(40, 30, 4, 8);
  for (float& s : p.samples) s = code(rng) / 255.0f;
  Plane D(40, 30);
  for (int x = 20; x < 40; ++x)
    for (int y = 0; y < 30; ++y) D.at(x, y) = 0.2f;
  const photo::Photo out = apply_log_gain(p, linearize(p), D);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      EXPECT_EQ(out.pixel(x, y)[3], p.pixel(x, y)[3]);
      if (x < 20)
        for (int c = 0; c < 3; ++c) EXPECT_EQ(out.pixel(x, y)[c], p.pixel(x, y)[c]);
    }
}

TEST(Color, InPlaceGainEqualsTheCopyingOneAndRefusesAWrongSize) {
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> code(0, 255);
  std::uniform_real_distribution<double> d(-0.3, 0.3);
  photo::Photo p = photo::make_photo(150, 130, 4, 8);  // > 16384 pixels: the parallel pieces
  for (float& s : p.samples) s = code(rng) / 255.0f;
  Plane D(150, 130);
  for (std::size_t i = 0; i < D.v.size(); ++i) D.v[i] = i % 3 == 0 ? 0.0f : static_cast<float>(d(rng));
  const LinearImage lin = linearize(p);
  const photo::Photo out = apply_log_gain(p, lin, D);
  for (int threads : {1, 2}) {
    photo::Photo io = p;
    apply_log_gain_in_place(io, lin, D, threads);
    EXPECT_EQ(io.samples, out.samples) << threads;
  }
  EXPECT_NE(out.samples, p.samples);
  photo::Photo small = photo::make_photo(10, 10, 4, 8);
  EXPECT_THROW(apply_log_gain_in_place(small, lin, D), ArgumentError);
}

TEST(Color, GreyImagesStayGrey) {
  const photo::Photo p = test::synthetic(10, 1, [](double x, double) { return 0.05 + 0.09 * x; }, 1);
  Plane D(10, 1, 0.1f);
  const photo::Photo out = apply_log_gain(p, linearize(p), D);
  ASSERT_EQ(out.channels, 1);
  for (int x = 0; x < 10; ++x) EXPECT_GT(out.pixel(x, 0)[0], p.pixel(x, 0)[0]);
}

TEST(Color, EncodeTableMatchesTheTransferFunction) {
  for (int i = 0; i <= 1000; ++i) {
    const double v = i / 1000.0;
    EXPECT_NEAR(srgb_encode(static_cast<float>(v)), linear_to_srgb(v), 2e-6);
    EXPECT_NEAR(srgb_decode(static_cast<float>(v)), srgb_to_linear(v), 2e-6);
  }
}
