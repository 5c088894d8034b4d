// Colour-space conversions in double precision (constants: color_constants.h).
#include "core/color.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/color_constants.h"
#include "core/enum_names.h"

namespace surf2d {
namespace {

using namespace color;

constexpr EnumName<ColorSpace> kSpaceNames[] = {
    {ColorSpace::Lab, "lab"}, {ColorSpace::SRGB, "srgb"}, {ColorSpace::Linear, "linear"}};

Color3d apply(const Matrix3& a, const Color3d& v) {
  Color3d r{};
  for (int i = 0; i < 3; ++i) r[i] = a.m[i][0] * v[0] + a.m[i][1] * v[1] + a.m[i][2] * v[2];
  return r;
}

double lab_finv(double t) {
  return t > kLabDelta ? t * t * t : 3 * kLabDelta * kLabDelta * (t - kLabLinearOffset);
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

double lab_f(double t) {
  return t > kLabDelta * kLabDelta * kLabDelta ? std::cbrt(t) : t / (3 * kLabDelta * kLabDelta) + kLabLinearOffset;
}

std::string to_string(ColorSpace s) { return std::string(enum_name(kSpaceNames, s)); }

std::optional<ColorSpace> parse_color_space(std::string_view s) { return parse_enum_name(kSpaceNames, s, true); }

double srgb_to_linear(double c) {
  return c <= kSrgbDecodeThreshold ? c / kSrgbSlope : std::pow((c + kSrgbOffset) / kSrgbScale, kSrgbGamma);
}

double linear_to_srgb(double c) {
  return c <= kSrgbEncodeThreshold ? c * kSrgbSlope : kSrgbScale * std::pow(c, 1.0 / kSrgbGamma) - kSrgbOffset;
}

Color3d linear_to_xyz(const Color3d& rgb) { return apply(kLinearToXyz, rgb); }
Color3d xyz_to_linear(const Color3d& xyz) { return apply(kXyzToLinear, xyz); }
double luminance(const Color3d& rgb) { return linear_to_xyz(rgb)[1]; }

Color3d xyz_to_lab(const Color3d& xyz) {
  const double fx = lab_f(xyz[0] / kWhite[0]);
  const double fy = lab_f(xyz[1] / kWhite[1]);
  const double fz = lab_f(xyz[2] / kWhite[2]);
  return {kLabLScale * fy - kLabLOffset, kLabAScale * (fx - fy), kLabBScale * (fy - fz)};
}

Color3d lab_to_xyz(const Color3d& lab) {
  const double fy = (lab[0] + kLabLOffset) / kLabLScale;
  const double fx = fy + lab[1] / kLabAScale;
  const double fz = fy - lab[2] / kLabBScale;
  return {kWhite[0] * lab_finv(fx), kWhite[1] * lab_finv(fy), kWhite[2] * lab_finv(fz)};
}

Color3d linear_to_lab(const Color3d& rgb) { return xyz_to_lab(linear_to_xyz(rgb)); }
Color3d lab_to_linear(const Color3d& lab) { return xyz_to_linear(lab_to_xyz(lab)); }

Color3d xyz_to_xyy(const Color3d& xyz) {
  const double sum = xyz[0] + xyz[1] + xyz[2];
  if (sum == 0) {
    const double w = kWhite[0] + kWhite[1] + kWhite[2];
    return {kWhite[0] / w, kWhite[1] / w, 0.0};
  }
  return {xyz[0] / sum, xyz[1] / sum, xyz[1]};
}

Color3d xyy_to_xyz(const Color3d& xyy) {
  if (xyy[1] == 0) return {0.0, 0.0, 0.0};
  const double s = xyy[2] / xyy[1];
  return {s * xyy[0], xyy[2], s * (1 - xyy[0] - xyy[1])};
}

Color3d srgb_to_working(const Color3& srgb, ColorSpace space) {
  const Color3d s = {srgb[0], srgb[1], srgb[2]};
  if (space == ColorSpace::SRGB) return s;
  const Color3d lin = {srgb_to_linear(s[0]), srgb_to_linear(s[1]), srgb_to_linear(s[2])};
  if (space == ColorSpace::Linear) return lin;
  return linear_to_lab(lin);
}

Color3d working_to_srgb(const Color3d& c, ColorSpace space) {
  if (space == ColorSpace::SRGB) return c;
  const Color3d lin = space == ColorSpace::Linear ? c : lab_to_linear(c);
  return {linear_to_srgb(lin[0]), linear_to_srgb(lin[1]), linear_to_srgb(lin[2])};
}

std::optional<Color3> parse_hex_color(std::string_view s) {
  if (s.empty() || s[0] != '#') return std::nullopt;
  s.remove_prefix(1);
  if (s.size() != 6 && s.size() != 3) return std::nullopt;
  int d[6];
  for (size_t i = 0; i < s.size(); ++i) {
    d[i] = hex_digit(s[i]);
    if (d[i] < 0) return std::nullopt;
  }
  Color3 c{};
  for (int i = 0; i < 3; ++i) {
    const int k = s.size() == 6 ? d[2 * i] * 16 + d[2 * i + 1] : d[i] * 17;
    c[i] = static_cast<float>(k / 255.0);
  }
  return c;
}

std::string to_hex_color(const Color3& c) {
  static const char* digits = "0123456789abcdef";
  std::string out = "#";
  for (float v : c) {
    const double clamped = std::isnan(v) ? 0.0 : std::clamp(static_cast<double>(v), 0.0, 1.0);
    const int k = static_cast<int>(std::lround(clamped * 255));
    out += digits[k / 16];
    out += digits[k % 16];
  }
  return out;
}

}  // namespace surf2d
