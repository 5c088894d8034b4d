// Colour-space conversions: sRGB transfer (IEC 61966-2-1), linear sRGB <->
// CIE XYZ (D65, the standard sRGB primaries) <-> CIELAB.
#include "core/color.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace surf2d {
namespace {

// sRGB primaries -> XYZ (D65), the 7-digit matrix of IEC 61966-2-1 / Lindbloom.
constexpr double kRgbToXyz[3][3] = {
    {0.4124564, 0.3575761, 0.1804375},
    {0.2126729, 0.7151522, 0.0721750},
    {0.0193339, 0.1191920, 0.9503041},
};

struct Matrix3 {
  double m[3][3];
};

// The exact (double precision) inverse of kRgbToXyz, so that round trips do
// not suffer from a rounded published inverse.
Matrix3 invert(const double a[3][3]) {
  Matrix3 r{};
  const double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
  const double c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
  const double c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
  const double det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
  r.m[0][0] = c00 / det;
  r.m[1][0] = c01 / det;
  r.m[2][0] = c02 / det;
  r.m[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det;
  r.m[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det;
  r.m[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det;
  r.m[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det;
  r.m[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det;
  r.m[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det;
  return r;
}

const Matrix3& xyz_to_rgb() {
  static const Matrix3 inv = invert(kRgbToXyz);
  return inv;
}

// Reference white: XYZ of linear RGB (1, 1, 1), so white maps to a = b = 0.
constexpr double kWhite[3] = {
    kRgbToXyz[0][0] + kRgbToXyz[0][1] + kRgbToXyz[0][2],
    kRgbToXyz[1][0] + kRgbToXyz[1][1] + kRgbToXyz[1][2],
    kRgbToXyz[2][0] + kRgbToXyz[2][1] + kRgbToXyz[2][2],
};

constexpr double kDelta = 6.0 / 29.0;

double lab_f(double t) {
  return t > kDelta * kDelta * kDelta ? std::cbrt(t) : t / (3 * kDelta * kDelta) + 4.0 / 29.0;
}
double lab_finv(double t) {
  return t > kDelta ? t * t * t : 3 * kDelta * kDelta * (t - 4.0 / 29.0);
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::string to_string(ColorSpace s) {
  switch (s) {
    case ColorSpace::Lab: return "lab";
    case ColorSpace::SRGB: return "srgb";
    case ColorSpace::Linear: return "linear";
  }
  return "lab";
}

std::optional<ColorSpace> parse_color_space(std::string_view s) {
  std::string lower(s);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "lab") return ColorSpace::Lab;
  if (lower == "srgb") return ColorSpace::SRGB;
  if (lower == "linear") return ColorSpace::Linear;
  return std::nullopt;
}

double srgb_to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double linear_to_srgb(double c) {
  // Threshold 0.04045 / 12.92 (not the rounded 0.0031308) so that
  // srgb -> linear -> srgb takes the same branch both ways.
  return c <= 0.04045 / 12.92 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

std::array<double, 3> linear_to_lab(const std::array<double, 3>& rgb) {
  double xyz[3];
  for (int i = 0; i < 3; ++i)
    xyz[i] = kRgbToXyz[i][0] * rgb[0] + kRgbToXyz[i][1] * rgb[1] + kRgbToXyz[i][2] * rgb[2];
  const double fx = lab_f(xyz[0] / kWhite[0]);
  const double fy = lab_f(xyz[1] / kWhite[1]);
  const double fz = lab_f(xyz[2] / kWhite[2]);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

std::array<double, 3> lab_to_linear(const std::array<double, 3>& lab) {
  const double fy = (lab[0] + 16) / 116;
  const double fx = fy + lab[1] / 500;
  const double fz = fy - lab[2] / 200;
  const double xyz[3] = {kWhite[0] * lab_finv(fx), kWhite[1] * lab_finv(fy), kWhite[2] * lab_finv(fz)};
  const Matrix3& m = xyz_to_rgb();
  std::array<double, 3> rgb{};
  for (int i = 0; i < 3; ++i) rgb[i] = m.m[i][0] * xyz[0] + m.m[i][1] * xyz[1] + m.m[i][2] * xyz[2];
  return rgb;
}

std::array<double, 3> srgb_to_working(const Color3& srgb, ColorSpace space) {
  const std::array<double, 3> s = {srgb[0], srgb[1], srgb[2]};
  if (space == ColorSpace::SRGB) return s;
  const std::array<double, 3> lin = {srgb_to_linear(s[0]), srgb_to_linear(s[1]), srgb_to_linear(s[2])};
  if (space == ColorSpace::Linear) return lin;
  return linear_to_lab(lin);
}

std::array<double, 3> working_to_srgb(const std::array<double, 3>& c, ColorSpace space) {
  if (space == ColorSpace::SRGB) return c;
  const std::array<double, 3> lin = space == ColorSpace::Linear ? c : lab_to_linear(c);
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
