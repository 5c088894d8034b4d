#include "interchange/colour_difference.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/color.h"
#include "core/color_constants.h"

namespace surf2d {
namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double rad) { return rad * (180.0 / kPi); }
double rad(double deg) { return deg * (kPi / 180.0); }

// CIEDE2000's last step, shared by both implementations: the differences in
// lightness, chroma and hue (dLp, dCp, dHp) weighted by SL, SC, SH at the
// means (Lmp, Cmp; Cmp7 = Cmp^7), with the rotation term of T and dtheta.
double ciede2000_weighted(double dLp, double dCp, double dHp, double Lmp, double Cmp, double Cmp7, double T,
                          double dtheta) {
  const double RC = 2 * std::sqrt(Cmp7 / (Cmp7 + 6103515625.0));
  const double l50 = (Lmp - 50) * (Lmp - 50);
  const double SL = 1 + 0.015 * l50 / std::sqrt(20 + l50);
  const double SC = 1 + 0.045 * Cmp;
  const double SH = 1 + 0.015 * Cmp * T;
  const double RT = -std::sin(rad(2 * dtheta)) * RC;
  const double tl = dLp / SL, tc = dCp / SC, th = dHp / SH;
  return std::sqrt(std::max(0.0, tl * tl + tc * tc + th * th + RT * tc * th));
}

}  // namespace

double delta_e76(const Lab& a, const Lab& b) {
  const double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  return std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

double delta_e2000(const Lab& x, const Lab& y) {
  // Sharma, Wu & Dalal (2005), Eqs. 1-15, with the hue angles handled as unit
  // vectors: the mean hue's cosines come from multiple-angle identities and
  // sin(dh/2) from the vectors' dot and cross products, so one atan2 (for
  // the rotation term) is the only inverse trigonometric call.
  const double L1 = x[0], a1 = x[1], b1 = x[2];
  const double L2 = y[0], a2 = y[1], b2 = y[2];
  const double C1 = std::sqrt(a1 * a1 + b1 * b1), C2 = std::sqrt(a2 * a2 + b2 * b2);
  const double Cm = 0.5 * (C1 + C2);
  const double Cm2 = Cm * Cm, Cm7 = Cm2 * Cm2 * Cm2 * Cm;
  const double G = 0.5 * (1.0 - std::sqrt(Cm7 / (Cm7 + 6103515625.0)));  // 25^7
  const double a1p = (1.0 + G) * a1, a2p = (1.0 + G) * a2;
  const double C1p = std::sqrt(a1p * a1p + b1 * b1), C2p = std::sqrt(a2p * a2p + b2 * b2);
  const double dLp = L2 - L1, dCp = C2p - C1p;
  const double Lmp = 0.5 * (L1 + L2), Cmp = 0.5 * (C1p + C2p);
  // Unit hue vectors (h' = atan2(b, a')); a zero chroma has hue 0 by convention.
  double u1x = 1, u1y = 0, u2x = 1, u2y = 0;
  if (C1p > 0) { u1x = a1p / C1p; u1y = b1 / C1p; }
  if (C2p > 0) { u2x = a2p / C2p; u2y = b2 / C2p; }
  double dHp = 0;
  double mx, my;  // unit vector of the mean hue
  if (C1p * C2p != 0) {
    // dh' in (-180, 180]: sin(dh/2) from cos dh (dot) and sin dh (cross),
    // by whichever half-angle formula is accurate there.
    const double cosd = std::clamp(u1x * u2x + u1y * u2y, -1.0, 1.0);
    const double crs = u1x * u2y - u1y * u2x;
    double sh;
    if (cosd > 0) {
      sh = crs / std::sqrt(2 * (1 + cosd));
    } else {
      sh = std::sqrt(std::max(0.0, 0.5 * (1 - cosd)));
      if (crs < 0) sh = -sh;
    }
    dHp = 2.0 * std::sqrt(C1p * C2p) * sh;
    // Mean hue: the bisector of the shorter arc (Sharma's rule |h1 - h2| <= 180
    // -> (h1 + h2) / 2, else (h1 + h2 + 360) / 2 (mod 360) is that bisector).
    double sx = u1x + u2x, sy = u1y + u2y;
    double n = std::sqrt(sx * sx + sy * sy);
    if (n < 1e-12) {
      // Opposite hues: Sharma's formula picks (h1 + h2 +- 360) / 2; compute it directly.
      double h1 = std::atan2(u1y, u1x), h2 = std::atan2(u2y, u2x);
      if (h1 < 0) h1 += 2 * kPi;
      if (h2 < 0) h2 += 2 * kPi;
      double hm = 0.5 * (h1 + h2);
      if (std::fabs(h1 - h2) > kPi) hm += hm < kPi ? kPi : -kPi;
      sx = std::cos(hm);
      sy = std::sin(hm);
      n = 1;
    }
    mx = sx / n;
    my = sy / n;
  } else {
    // One chroma is zero: the mean hue is the other hue (h1 + h2 with h = 0).
    mx = u1x * u2x - u1y * u2y;  // angle addition: h1 + h2
    my = u1y * u2x + u1x * u2y;
  }
  // T = 1 - 0.17 cos(h - 30) + 0.24 cos(2h) + 0.32 cos(3h + 6) - 0.20 cos(4h - 63).
  const double c1 = mx, s1 = my;
  const double c2 = c1 * c1 - s1 * s1, s2 = 2 * s1 * c1;
  const double c3 = c2 * c1 - s2 * s1, s3 = s2 * c1 + c2 * s1;
  const double c4 = c2 * c2 - s2 * s2, s4 = 2 * s2 * c2;
  constexpr double cos30 = 0.86602540378443865, sin30 = 0.5;
  constexpr double cos6 = 0.99452189536827329, sin6 = 0.10452846326765347;
  constexpr double cos63 = 0.45399049973954679, sin63 = 0.89100652418836787;
  const double T = 1 - 0.17 * (c1 * cos30 + s1 * sin30) + 0.24 * c2 + 0.32 * (c3 * cos6 - s3 * sin6) -
                   0.20 * (c4 * cos63 + s4 * sin63);
  double hmp = deg(std::atan2(my, mx));
  if (hmp < 0) hmp += 360;
  const double q = (hmp - 275) / 25;
  const double dtheta = 30 * std::exp(-q * q);
  const double Cmp2 = Cmp * Cmp, Cmp7 = Cmp2 * Cmp2 * Cmp2 * Cmp;
  return ciede2000_weighted(dLp, dCp, dHp, Lmp, Cmp, Cmp7, T, dtheta);
}

double delta_e2000_reference(const Lab& x, const Lab& y) {
  const double L1 = x[0], a1 = x[1], b1 = x[2];
  const double L2 = y[0], a2 = y[1], b2 = y[2];
  const double C1 = std::hypot(a1, b1), C2 = std::hypot(a2, b2);
  const double Cm = 0.5 * (C1 + C2);
  const double Cm7 = std::pow(Cm, 7.0);
  const double G = 0.5 * (1.0 - std::sqrt(Cm7 / (Cm7 + 6103515625.0)));
  const double a1p = (1.0 + G) * a1, a2p = (1.0 + G) * a2;
  const double C1p = std::hypot(a1p, b1), C2p = std::hypot(a2p, b2);
  auto hue = [](double b, double ap) {
    if (b == 0 && ap == 0) return 0.0;
    double h = deg(std::atan2(b, ap));
    return h < 0 ? h + 360.0 : h;
  };
  const double h1p = hue(b1, a1p), h2p = hue(b2, a2p);
  const double dLp = L2 - L1;
  const double dCp = C2p - C1p;
  double dhp = 0;
  if (C1p * C2p != 0) {
    dhp = h2p - h1p;
    if (dhp > 180) dhp -= 360;
    else if (dhp < -180) dhp += 360;
  }
  const double dHp = 2.0 * std::sqrt(C1p * C2p) * std::sin(rad(0.5 * dhp));
  const double Lmp = 0.5 * (L1 + L2);
  const double Cmp = 0.5 * (C1p + C2p);
  double hmp = h1p + h2p;
  if (C1p * C2p != 0) {
    if (std::fabs(h1p - h2p) <= 180) hmp *= 0.5;
    else if (h1p + h2p < 360) hmp = 0.5 * (hmp + 360);
    else hmp = 0.5 * (hmp - 360);
  }
  const double T = 1 - 0.17 * std::cos(rad(hmp - 30)) + 0.24 * std::cos(rad(2 * hmp)) +
                   0.32 * std::cos(rad(3 * hmp + 6)) - 0.20 * std::cos(rad(4 * hmp - 63));
  const double dtheta = 30 * std::exp(-((hmp - 275) / 25) * ((hmp - 275) / 25));
  const double Cmp7 = std::pow(Cmp, 7.0);
  return ciede2000_weighted(dLp, dCp, dHp, Lmp, Cmp, Cmp7, T, dtheta);
}

namespace {

// sRGB decoding by table: 4096 intervals with linear interpolation, whose
// error (|f''| h^2 / 8 < 3e-8 for f(c) = ((c + 0.055) / 1.055)^2.4) is far below
// what a colour difference can show (< 1e-4 in CIEDE2000). The linear ->
// XYZ / white matrix is recovered from halfedge/colour.h's linear_to_lab
// (Lab of the unit primaries), so both conversions use the same constants.
struct FastLab {
  static constexpr int kN = 4096;
  double table[kN + 2];
  double m[3][3];  // row: X/Xn, Y/Yn, Z/Zn; column: linear R, G, B
  FastLab() {
    for (int i = 0; i <= kN; ++i) table[i] = srgb_to_linear(static_cast<double>(i) / kN);
    table[kN + 1] = table[kN];
    for (int c = 0; c < 3; ++c) {
      std::array<double, 3> e{0, 0, 0};
      e[c] = 1;
      const Lab lab = linear_to_lab(e);
      const double fy = (lab[0] + 16) / 116, fx = fy + lab[1] / 500, fz = fy - lab[2] / 200;
      m[0][c] = finv(fx);
      m[1][c] = finv(fy);
      m[2][c] = finv(fz);
    }
  }
  static double finv(double t) {
    constexpr double d = 6.0 / 29.0;
    return t > d ? t * t * t : 3 * d * d * (t - 4.0 / 29.0);
  }
  static double cbrt_fast(double x) {
    // Bit-level first guess, then two Halley steps (relative error < 1e-13).
    std::uint64_t i;
    std::memcpy(&i, &x, 8);
    i = i / 3 + 0x2a9f7893782da1ceULL;
    double y;
    std::memcpy(&y, &i, 8);
    for (int k = 0; k < 2; ++k) {
      const double y3 = y * y * y;
      y = y * (y3 + 2 * x) / (2 * y3 + x);
    }
    return y;
  }
  static double f(double t) {
    constexpr double d = 6.0 / 29.0;
    return t > d * d * d ? cbrt_fast(t) : t / (3 * d * d) + 4.0 / 29.0;
  }
  double decode(double c) const {
    const double x = std::clamp(c, 0.0, 1.0) * kN;
    const int i = static_cast<int>(x);
    const double t = x - i;
    return table[i] + t * (table[i + 1] - table[i]);
  }
  Lab operator()(const std::array<double, 3>& s) const {
    const double r = decode(s[0]), g = decode(s[1]), b = decode(s[2]);
    const double fx = f(m[0][0] * r + m[0][1] * g + m[0][2] * b);
    const double fy = f(m[1][0] * r + m[1][1] * g + m[1][2] * b);
    const double fz = f(m[2][0] * r + m[2][1] * g + m[2][2] * b);
    return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
  }
};
const FastLab& fast_lab() {
  static const FastLab t;
  return t;
}

}  // namespace

Lab srgb_to_lab(const std::array<double, 3>& s) { return fast_lab()(s); }

namespace {

using color::kSrgbEncodeThreshold;
using color::kSrgbGamma;
using color::kSrgbOffset;
using color::kSrgbScale;

struct FastEncode {
  static constexpr int kN = 512;
  static constexpr int kMinExp = -8;  // frexp exponent of kSrgbEncodeThreshold (0.0031308)
  double g[kN + 1], dg[kN + 1];       // m^(1/2.4) at m = 0.5 + i / (2 kN), and its derivative per interval
  double scale[10];                   // 2^(e / 2.4), e = kMinExp .. 1
  FastEncode() {
    for (int i = 0; i <= kN; ++i) {
      const double m = 0.5 + 0.5 * i / kN;
      g[i] = std::pow(m, 1.0 / kSrgbGamma);
      dg[i] = g[i] / (kSrgbGamma * m) * (0.5 / kN);
    }
    for (int k = 0; k < 10; ++k) scale[k] = kSrgbScale * std::pow(2.0, (kMinExp + k) / kSrgbGamma);
  }
  double operator()(double c) const {
    if (!(c > kSrgbEncodeThreshold) || !(c <= 1.0)) return linear_to_srgb(c);
    // frexp by bits (c is a positive normal double here): m in [0.5, 1), e in [kMinExp, 1].
    std::uint64_t bits;
    std::memcpy(&bits, &c, 8);
    const int e = static_cast<int>((bits >> 52) & 0x7ff) - 1022;
    bits = (bits & 0x000fffffffffffffULL) | 0x3fe0000000000000ULL;
    double m;
    std::memcpy(&m, &bits, 8);
    const double x = (m - 0.5) * (2.0 * kN);
    const int i = std::min(static_cast<int>(x), kN - 1);
    const double t = x - i, t2 = t * t, t3 = t2 * t;
    const double root = (2 * t3 - 3 * t2 + 1) * g[i] + (t3 - 2 * t2 + t) * dg[i] + (3 * t2 - 2 * t3) * g[i + 1] +
                        (t3 - t2) * dg[i + 1];
    return root * scale[e - kMinExp] - kSrgbOffset;
  }
};

}  // namespace

double linear_to_srgb_fast(double c) {
  static const FastEncode table;
  return table(c);
}

}  // namespace surf2d
