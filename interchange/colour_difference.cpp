#include "interchange/colour_difference.h"

#include <algorithm>
#include <cmath>

#include "halfedge/colour.h"

namespace surf2d {
namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double rad) { return rad * (180.0 / kPi); }
double rad(double deg) { return deg * (kPi / 180.0); }

}  // namespace

double delta_e76(const Lab& a, const Lab& b) {
  const double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  return std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

double delta_e2000(const Lab& x, const Lab& y) {
  const double L1 = x[0], a1 = x[1], b1 = x[2];
  const double L2 = y[0], a2 = y[1], b2 = y[2];
  const double C1 = std::hypot(a1, b1), C2 = std::hypot(a2, b2);
  const double Cm = 0.5 * (C1 + C2);
  const double Cm7 = std::pow(Cm, 7.0);
  const double G = 0.5 * (1.0 - std::sqrt(Cm7 / (Cm7 + 6103515625.0)));  // 25^7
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
  const double RC = 2 * std::sqrt(Cmp7 / (Cmp7 + 6103515625.0));
  const double l50 = (Lmp - 50) * (Lmp - 50);
  const double SL = 1 + 0.015 * l50 / std::sqrt(20 + l50);
  const double SC = 1 + 0.045 * Cmp;
  const double SH = 1 + 0.015 * Cmp * T;
  const double RT = -std::sin(rad(2 * dtheta)) * RC;
  const double tl = dLp / SL, tc = dCp / SC, th = dHp / SH;
  return std::sqrt(std::max(0.0, tl * tl + tc * tc + th * th + RT * tc * th));
}

Lab srgb_to_lab(const std::array<double, 3>& s) {
  std::array<double, 3> lin;
  for (int i = 0; i < 3; ++i) lin[i] = srgb_to_linear(std::clamp(s[i], 0.0, 1.0));
  return linear_to_lab(lin);
}

}  // namespace surf2d
