#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/color_constants.h"
#include "core/color_glsl.h"
#include "core/srgb_encoder.h"

using namespace surf2d;

TEST(Color, TransferRoundTrip) {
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

TEST(Color, TransferIsMonotone) {
  double prev = -1;
  for (int i = 0; i <= 100000; ++i) {
    const double v = srgb_to_linear(i / 100000.0);
    EXPECT_GT(v, prev);
    prev = v;
  }
}

TEST(Color, KnownLabValues) {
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

TEST(Color, WorkingSpaceRoundTrips) {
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

TEST(Color, LabIsPerceptuallyOrdered) {
  // L increases with grey level.
  double prev = -1;
  for (int i = 0; i <= 255; ++i) {
    const float g = static_cast<float>(i / 255.0);
    const double L = srgb_to_working({g, g, g}, ColorSpace::Lab)[0];
    EXPECT_GT(L, prev);
    prev = L;
  }
}

TEST(Color, SpaceNames) {
  for (ColorSpace s : {ColorSpace::Lab, ColorSpace::SRGB, ColorSpace::Linear})
    EXPECT_EQ(parse_color_space(to_string(s)), s);
  EXPECT_EQ(parse_color_space("LAB"), ColorSpace::Lab);
  EXPECT_EQ(parse_color_space("sRGB"), ColorSpace::SRGB);
  EXPECT_FALSE(parse_color_space("rgb"));
  EXPECT_FALSE(parse_color_space(""));
}

TEST(Color, HexParse) {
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

TEST(Color, HexFormatRoundTrip) {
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

// ---- XYZ, xyY, luminance -------------------------------------------------------

TEST(Color, XyzOfPrimariesAndWhite) {
  // D65 white: Y = 1 to the matrix's 7 digits (its Y row sums to 1.0000001)
  // and the standard chromaticity (0.3127, 0.3290).
  const Color3d white = linear_to_xyz({1, 1, 1});
  EXPECT_NEAR(white[1], 1.0, 2e-7);
  const Color3d w = xyz_to_xyy(white);
  EXPECT_NEAR(w[0], 0.3127, 1e-4);
  EXPECT_NEAR(w[1], 0.3290, 1e-4);
  EXPECT_EQ(w[2], white[1]);
  // sRGB primaries' chromaticities (IEC 61966-2-1).
  const double want[3][2] = {{0.64, 0.33}, {0.30, 0.60}, {0.15, 0.06}};
  for (int p = 0; p < 3; ++p) {
    Color3d rgb{0, 0, 0};
    rgb[p] = 1;
    const Color3d xyy = xyz_to_xyy(linear_to_xyz(rgb));
    EXPECT_NEAR(xyy[0], want[p][0], 1e-3) << p;
    EXPECT_NEAR(xyy[1], want[p][1], 1e-3) << p;
  }
  // Luminance is the Y row: Rec. 709 weights.
  EXPECT_NEAR(luminance({1, 0, 0}), 0.2126, 1e-4);
  EXPECT_NEAR(luminance({0, 1, 0}), 0.7152, 1e-4);
  EXPECT_NEAR(luminance({0, 0, 1}), 0.0722, 1e-4);
  EXPECT_DOUBLE_EQ(luminance({0.3, 0.5, 0.7}), linear_to_xyz({0.3, 0.5, 0.7})[1]);
}

TEST(Color, XyzXyyAndLabRoundTrips) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-0.05, 1.05);
  for (int i = 0; i < 5000; ++i) {
    const Color3d lin = {d(rng), d(rng), d(rng)};
    const Color3d xyz = linear_to_xyz(lin);
    const Color3d back = xyz_to_linear(xyz);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], lin[k], 1e-12);
    const Color3d lab = xyz_to_lab(xyz);
    // linear_to_lab is the composition (the same bits).
    EXPECT_EQ(lab, linear_to_lab(lin));
    const Color3d xyz2 = lab_to_xyz(lab);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(xyz2[k], xyz[k], 1e-12);
    if (xyz[0] + xyz[1] + xyz[2] > 1e-3 && xyz[1] > 1e-3) {
      const Color3d xyz3 = xyy_to_xyz(xyz_to_xyy(xyz));
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(xyz3[k], xyz[k], 1e-12);
    }
  }
  // Black: the white point's chromaticity, Y = 0, and back to black.
  const Color3d black = xyz_to_xyy({0, 0, 0});
  EXPECT_EQ(black[2], 0.0);
  EXPECT_NEAR(black[0], 0.3127, 1e-4);
  EXPECT_EQ(xyy_to_xyz(black), (Color3d{0, 0, 0}));
  EXPECT_EQ(xyy_to_xyz({0.3, 0.0, 0.5}), (Color3d{0, 0, 0}));
}

TEST(Color, ScalingLuminanceKeepsChromaticity) {
  // Chapter 7 modulates Y and keeps x, y: scaling XYZ scales only Y of xyY.
  const Color3d xyz = linear_to_xyz({0.2, 0.4, 0.1});
  const Color3d a = xyz_to_xyy(xyz), b = xyz_to_xyy({2 * xyz[0], 2 * xyz[1], 2 * xyz[2]});
  EXPECT_NEAR(a[0], b[0], 1e-15);
  EXPECT_NEAR(a[1], b[1], 1e-15);
  EXPECT_NEAR(b[2], 2 * a[2], 1e-15);
}

TEST(Color, ConstantsAreConsistent) {
  using namespace color;
  // The inverse matrix is an inverse; white is the matrix's row sums with Y = 1.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += kXyzToLinear.m[i][k] * kLinearToXyz.m[k][j];
      EXPECT_NEAR(s, i == j ? 1.0 : 0.0, 1e-15);
    }
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(kWhite[i], kLinearToXyz.m[i][0] + kLinearToXyz.m[i][1] + kLinearToXyz.m[i][2]) << i;
  EXPECT_NEAR(kWhite[1], 1.0, 2e-7);  // the matrix's 7 digits
  // The transfer curve is continuous at its threshold.
  EXPECT_NEAR(kSrgbDecodeThreshold / kSrgbSlope,
              std::pow((kSrgbDecodeThreshold + kSrgbOffset) / kSrgbScale, kSrgbGamma), 1e-7);
}

// ---- the float path (rasteriser) --------------------------------------------------

std::array<double, 3> clamped_srgb(const std::array<double, 3>& working, ColorSpace space) {
  std::array<double, 3> s = working_to_srgb(working, space);
  for (double& v : s) v = std::clamp(v, 0.0, 1.0);
  return s;
}

TEST(SrgbEncoder, MatchesTheDoubleFunctions) {
  std::mt19937 rng(1);
  for (ColorSpace space : {ColorSpace::SRGB, ColorSpace::Linear, ColorSpace::Lab}) {
    const SrgbEncoder enc(space);
    std::uniform_real_distribution<double> u(-0.1, 1.1), L(-5, 105), ab(-120, 120);
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
      std::array<double, 3> w = space == ColorSpace::Lab ? std::array<double, 3>{L(rng), ab(rng), ab(rng)}
                                                         : std::array<double, 3>{u(rng), u(rng), u(rng)};
      // Exact lattice points too: 0 and 1.
      if (i == 0) w = {0, 0, 0};
      if (i == 1 && space != ColorSpace::Lab) w = {1, 1, 1};
      if (i == 1 && space == ColorSpace::Lab) w = {100, 0, 0};
      const float in[3] = {static_cast<float>(w[0]), static_cast<float>(w[1]), static_cast<float>(w[2])};
      float out[3];
      enc.encode(in, out);
      // The library converting the same (float-rounded) input, with clamping.
      const auto ref = clamped_srgb({in[0], in[1], in[2]}, space);
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(out[k] - ref[k]));
    }
    EXPECT_LT(worst, 1e-5) << to_string(space);
  }
}

TEST(SrgbEncoder, RowsGiveTheSameBitsAsSinglePixels) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.2f, 1.2f), L(-5, 105), ab(-130, 130);
  for (ColorSpace space : {ColorSpace::SRGB, ColorSpace::Linear, ColorSpace::Lab}) {
    const SrgbEncoder enc(space);
    for (int n : {1, 3, 4, 5, 17, 64}) {
      std::vector<float> in(3 * n), row(3 * n), one(3 * n);
      for (int i = 0; i < 3 * n; ++i) in[i] = space == ColorSpace::Lab ? (i % 3 == 0 ? L(rng) : ab(rng)) : u(rng);
      in[0] = std::nanf("");  // NaN encodes as 0 on both paths
      switch (space) {
        case ColorSpace::SRGB: enc.encode_n<ColorSpace::SRGB>(in.data(), row.data(), n); break;
        case ColorSpace::Linear: enc.encode_n<ColorSpace::Linear>(in.data(), row.data(), n); break;
        case ColorSpace::Lab: enc.encode_n<ColorSpace::Lab>(in.data(), row.data(), n); break;
      }
      for (int p = 0; p < n; ++p) enc.encode(in.data() + 3 * p, one.data() + 3 * p);
      EXPECT_EQ(0, std::memcmp(row.data(), one.data(), row.size() * sizeof(float))) << to_string(space) << " n " << n;
      for (float v : row) {
        EXPECT_GE(v, 0.0f);
        EXPECT_LE(v, 1.0f);
      }
    }
  }
}

// ---- GLSL (viewer) ------------------------------------------------------------------

// A value printed into the GLSL text for `name`.
double glsl_constant(const std::string& glsl, const std::string& name) {
  const std::string key = "const float " + name + " = ";
  const size_t at = glsl.find(key);
  if (at == std::string::npos) return std::nan("");
  return std::stod(glsl.substr(at + key.size()));
}

TEST(ColorGlsl, PrintsTheCoreConstantsAsFloats) {
  using namespace color;
  const std::string g = color_glsl();
  // Each printed literal reads back as exactly the float of the constant.
  EXPECT_EQ(static_cast<float>(glsl_constant(g, "kSrgbEncodeThreshold")), static_cast<float>(kSrgbEncodeThreshold));
  EXPECT_EQ(static_cast<float>(glsl_constant(g, "kSrgbSlope")), static_cast<float>(kSrgbSlope));
  EXPECT_EQ(static_cast<float>(glsl_constant(g, "kSrgbScale")), static_cast<float>(kSrgbScale));
  EXPECT_EQ(static_cast<float>(glsl_constant(g, "kSrgbOffset")), static_cast<float>(kSrgbOffset));
  EXPECT_EQ(static_cast<float>(glsl_constant(g, "kSrgbInvGamma")), static_cast<float>(1.0 / kSrgbGamma));
  EXPECT_EQ(static_cast<float>(glsl_constant(g, "kLabDelta")), static_cast<float>(kLabDelta));
  EXPECT_EQ(static_cast<float>(glsl_constant(g, "kLabLScale")), 116.0f);
  // The functions the viewer's shader calls are defined.
  for (const char* fn : {"float srgb_encode(float c)", "vec3 lab_to_linear(vec3 lab)",
                         "vec3 working_to_srgb(vec3 c, int space)"})
    EXPECT_NE(g.find(fn), std::string::npos) << fn;
  // The matrix is the float path's: XYZ -> linear with the white folded in,
  // column major. Its first column is (row 0..2, col 0).
  const size_t m = g.find("const mat3 kLabToLinear = mat3(");
  ASSERT_NE(m, std::string::npos);
  const double first = std::stod(g.substr(m + std::string("const mat3 kLabToLinear = mat3(").size()));
  EXPECT_EQ(static_cast<float>(first), static_cast<float>(kXyzToLinear.m[0][0] * kWhite[0]));
}

TEST(ColorGlsl, InsertsAfterTheVersionLine) {
  const std::string s = with_color_glsl("#version 330 core\nvoid main() {}\n");
  EXPECT_EQ(s.rfind("#version 330 core\n", 0), 0u);
  EXPECT_NE(s.find("srgb_encode"), std::string::npos);
  EXPECT_EQ(s.substr(s.size() - 15), "void main() {}\n");
  EXPECT_EQ(with_color_glsl("#version 330 core").rfind("#version 330 core\n", 0), 0u);
}
