#pragma once
// The numbers that define surf2d's colour spaces, once. The double-precision
// functions (core/color.h), the float encoder of the rasteriser
// (core/srgb_encoder.h) and the viewer's shaders (core/color_glsl.h, which
// prints these values into GLSL) all take them from here.
//
//   sRGB transfer (IEC 61966-2-1): linear = s / 12.92 for s <= 0.04045,
//     else ((s + 0.055) / 1.055)^2.4; the inverse switches at 0.04045 / 12.92
//     (not the rounded 0.0031308) so both directions take the same branch.
//   linear sRGB -> CIE XYZ (D65): the 7-digit matrix of IEC 61966-2-1 /
//     Lindbloom; XYZ -> linear sRGB is its exact double-precision inverse.
//   CIELAB: reference white = XYZ of linear (1, 1, 1) (so white has a = b = 0),
//     L = 116 f(Y/Yn) - 16, a = 500 (f(X/Xn) - f(Y/Yn)), b = 200 (f(Y/Yn) - f(Z/Zn)),
//     f(t) = t^(1/3) above (6/29)^3, else t / (3 (6/29)^2) + 4/29.
namespace surf2d::color {

inline constexpr double kSrgbDecodeThreshold = 0.04045;  ///< encoded value where the transfer curve changes
inline constexpr double kSrgbSlope = 12.92;              ///< slope of the linear segment
inline constexpr double kSrgbEncodeThreshold = kSrgbDecodeThreshold / kSrgbSlope;
inline constexpr double kSrgbOffset = 0.055;
inline constexpr double kSrgbScale = 1.055;
inline constexpr double kSrgbGamma = 2.4;

struct Matrix3 {
  double m[3][3];
};

inline constexpr Matrix3 kLinearToXyz = {{
    {0.4124564, 0.3575761, 0.1804375},
    {0.2126729, 0.7151522, 0.0721750},
    {0.0193339, 0.1191920, 0.9503041},
}};

/// The exact (double precision) inverse of a 3x3 matrix by cofactors, so
/// that round trips do not suffer from a rounded published inverse.
constexpr Matrix3 inverse(const Matrix3& m) {
  const auto& a = m.m;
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

inline constexpr Matrix3 kXyzToLinear = inverse(kLinearToXyz);

/// D65 reference white in XYZ: the row sums of kLinearToXyz (Y = 1).
inline constexpr double kWhite[3] = {
    kLinearToXyz.m[0][0] + kLinearToXyz.m[0][1] + kLinearToXyz.m[0][2],
    kLinearToXyz.m[1][0] + kLinearToXyz.m[1][1] + kLinearToXyz.m[1][2],
    kLinearToXyz.m[2][0] + kLinearToXyz.m[2][1] + kLinearToXyz.m[2][2],
};

inline constexpr double kLabDelta = 6.0 / 29.0;  ///< f switches from linear to cube root at kLabDelta^3
inline constexpr double kLabLinearOffset = 4.0 / 29.0;  ///< f(t) = t / (3 kLabDelta^2) + kLabLinearOffset below it
inline constexpr double kLabLScale = 116, kLabLOffset = 16, kLabAScale = 500, kLabBScale = 200;

}  // namespace surf2d::color
