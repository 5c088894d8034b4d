#include <gtest/gtest.h>

#include <random>

#include "core/color.h"

using namespace surf2d;

TEST(Colour, TransferRoundTrip) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 10000; ++i) {
    const double c = u(rng);
    EXPECT_NEAR(linear_to_srgb(srgb_to_linear(c)), c, 1e-12);
  }
  for (double c : {0.0, 0.04045, 0.0404500001, 0.04, 1.0}) EXPECT_NEAR(linear_to_srgb(srgb_to_linear(c)), c, 1e-12);
  EXPECT_DOUBLE_EQ(srgb_to_linear(1.0), 1.0);
  EXPECT_DOUBLE_EQ(srgb_to_linear(0.0), 0.0);
  EXPECT_NEAR(srgb_to_linear(0.5), 0.21404114048223255, 1e-12);
}

TEST(Colour, TransferIsMonotone) {
  double prev = -1;
  for (int i = 0; i <= 100000; ++i) {
    const double v = srgb_to_linear(i / 100000.0);
    EXPECT_GT(v, prev);
    prev = v;
  }
}

TEST(Colour, KnownLabValues) {
  const auto white = srgb_to_working({1, 1, 1}, ColorSpace::Lab);
  EXPECT_NEAR(white[0], 100, 1e-9);
  EXPECT_NEAR(white[1], 0, 1e-9);
  EXPECT_NEAR(white[2], 0, 1e-9);
  const auto black = srgb_to_working({0, 0, 0}, ColorSpace::Lab);
  EXPECT_NEAR(black[0], 0, 1e-12);
  EXPECT_NEAR(black[1], 0, 1e-12);
  EXPECT_NEAR(black[2], 0, 1e-12);
  const auto red = srgb_to_working({1, 0, 0}, ColorSpace::Lab);
  EXPECT_NEAR(red[0], 53.24, 0.01);
  EXPECT_NEAR(red[1], 80.09, 0.01);
  EXPECT_NEAR(red[2], 67.20, 0.01);
  const auto green = srgb_to_working({0, 1, 0}, ColorSpace::Lab);
  EXPECT_NEAR(green[0], 87.73, 0.01);
  EXPECT_NEAR(green[1], -86.18, 0.01);
  EXPECT_NEAR(green[2], 83.18, 0.01);
  const auto blue = srgb_to_working({0, 0, 1}, ColorSpace::Lab);
  EXPECT_NEAR(blue[0], 32.30, 0.01);
  EXPECT_NEAR(blue[1], 79.19, 0.01);
  EXPECT_NEAR(blue[2], -107.86, 0.01);
  // Grey: a = b = 0 and L from Y alone.
  const auto grey = srgb_to_working({0.5f, 0.5f, 0.5f}, ColorSpace::Lab);
  EXPECT_NEAR(grey[1], 0, 1e-9);
  EXPECT_NEAR(grey[2], 0, 1e-9);
  EXPECT_NEAR(grey[0], 53.389, 0.01);
}

TEST(Colour, WorkingSpaceRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0, 1);
  for (ColorSpace space : {ColorSpace::Lab, ColorSpace::SRGB, ColorSpace::Linear}) {
    for (int i = 0; i < 5000; ++i) {
      const Color3 c = {u(rng), u(rng), u(rng)};
      const auto w = srgb_to_working(c, space);
      const auto back = working_to_srgb(w, space);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], c[k], 1e-12) << to_string(space);
    }
  }
  // Linear <-> Lab directly, including slightly out-of-gamut values (no clamping).
  std::uniform_real_distribution<double> d(-0.1, 1.1);
  for (int i = 0; i < 5000; ++i) {
    const std::array<double, 3> lin = {d(rng), d(rng), d(rng)};
    const auto back = lab_to_linear(linear_to_lab(lin));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], lin[k], 1e-12);
  }
}

TEST(Colour, LabIsPerceptuallyOrdered) {
  // L increases with grey level.
  double prev = -1;
  for (int i = 0; i <= 255; ++i) {
    const float g = static_cast<float>(i / 255.0);
    const double L = srgb_to_working({g, g, g}, ColorSpace::Lab)[0];
    EXPECT_GT(L, prev);
    prev = L;
  }
}

TEST(Colour, SpaceNames) {
  for (ColorSpace s : {ColorSpace::Lab, ColorSpace::SRGB, ColorSpace::Linear})
    EXPECT_EQ(parse_color_space(to_string(s)), s);
  EXPECT_EQ(parse_color_space("LAB"), ColorSpace::Lab);
  EXPECT_EQ(parse_color_space("sRGB"), ColorSpace::SRGB);
  EXPECT_FALSE(parse_color_space("rgb"));
  EXPECT_FALSE(parse_color_space(""));
}

TEST(Colour, HexParse) {
  auto c = parse_hex_color("#ff8000");
  ASSERT_TRUE(c);
  EXPECT_EQ((*c)[0], 1.0f);
  EXPECT_EQ((*c)[1], static_cast<float>(128 / 255.0));
  EXPECT_EQ((*c)[2], 0.0f);
  c = parse_hex_color("#FfA");
  ASSERT_TRUE(c);
  EXPECT_EQ((*c)[0], 1.0f);
  EXPECT_EQ((*c)[1], 1.0f);
  EXPECT_EQ((*c)[2], static_cast<float>(170 / 255.0));
  for (const char* bad : {"", "#", "ff8000", "#ff800", "#ff80000", "#gg0000", "#12345z", " #ff8000", "#ff8000 ", "#-12"})
    EXPECT_FALSE(parse_hex_color(bad)) << bad;
}

TEST(Colour, HexFormatRoundTrip) {
  for (int r = 0; r < 256; r += 5)
    for (int g = 0; g < 256; g += 17) {
      const Color3 c = {static_cast<float>(r / 255.0), static_cast<float>(g / 255.0), static_cast<float>(200 / 255.0)};
      const std::string hex = to_hex_color(c);
      ASSERT_EQ(hex.size(), 7u);
      const auto back = parse_hex_color(hex);
      ASSERT_TRUE(back);
      EXPECT_EQ(*back, c) << hex;
    }
  EXPECT_EQ(to_hex_color({1, 0, 0.5f}), "#ff0080");
  EXPECT_EQ(to_hex_color({2, -1, 0}), "#ff0000");  // clamped
}
