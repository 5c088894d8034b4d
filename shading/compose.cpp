#include "shading/compose.h"

#include <algorithm>
#include <cmath>

#include "core/color.h"

namespace surf2d::shading {

std::array<float, 3> add_luminance(const std::array<float, 3>& srgb, double s) {
  std::array<double, 3> lab = srgb_to_working(Color3{srgb[0], srgb[1], srgb[2]}, ColorSpace::Lab);
  lab[0] += s;
  const std::array<double, 3> out = working_to_srgb(lab, ColorSpace::Lab);
  return {static_cast<float>(std::clamp(out[0], 0.0, 1.0)), static_cast<float>(std::clamp(out[1], 0.0, 1.0)),
          static_cast<float>(std::clamp(out[2], 0.0, 1.0))};
}

double luminance_of(const Color3& srgb) { return srgb_to_working(srgb, ColorSpace::Lab)[0]; }

namespace {

/// linear -> sRGB-encoded through u = sqrt(x): f(u) = srgb(u^2) is smooth
/// enough on [0, 1] for linear interpolation in 4096 steps.
struct SrgbTable {
  static constexpr int kSize = 4096;
  float v[kSize + 2];
  SrgbTable() {
    for (int i = 0; i <= kSize + 1; ++i) {
      const double u = std::min(1.0, static_cast<double>(i) / kSize);
      v[i] = static_cast<float>(linear_to_srgb(u * u));
    }
  }
  float operator()(double x) const {
    if (!(x > 0)) return 0;
    if (x >= 1) return 1;
    const double t = std::sqrt(x) * kSize;
    const int i = static_cast<int>(t);
    const double f = t - i;
    return static_cast<float>(v[i] + f * (v[i + 1] - v[i]));
  }
};

const SrgbTable& srgb_table() {
  static const SrgbTable t;
  return t;
}

}  // namespace

std::array<float, 3> srgb_to_lab(const std::array<float, 3>& srgb) {
  const auto lab = srgb_to_working(Color3{srgb[0], srgb[1], srgb[2]}, ColorSpace::Lab);
  return {static_cast<float>(lab[0]), static_cast<float>(lab[1]), static_cast<float>(lab[2])};
}

std::array<float, 3> add_luminance_lab(const std::array<float, 3>& lab, double s) {
  const std::array<double, 3> lin = lab_to_linear({lab[0] + s, lab[1], lab[2]});
  const SrgbTable& t = srgb_table();
  return {t(lin[0]), t(lin[1]), t(lin[2])};
}

std::array<float, 3> blend_rgb(const std::array<float, 3>& srgb, double s, const std::array<double, 3>& sc) {
  std::array<float, 3> out;
  for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(std::clamp(sc[k] + (1 - s) * srgb[k], 0.0, 1.0));
  return out;
}

float blend_channel(Blend mode, float cb, float cs) {
  switch (mode) {
    case Blend::Normal: return cs;
    case Blend::Multiply: return cb * cs;
    case Blend::Screen: return cb + cs - cb * cs;
  }
  return cs;
}

void composite(float* dst, const std::array<float, 3>& src, float as, Blend mode) {
  if (as <= 0) return;
  const float ab = dst[3];
  const float ao = as + ab * (1 - as);
  for (int k = 0; k < 3; ++k) {
    const float cs = (1 - ab) * src[k] + ab * blend_channel(mode, dst[k], src[k]);
    const float co = as * cs + (1 - as) * ab * dst[k];
    dst[k] = ao > 0 ? co / ao : 0;
  }
  dst[3] = ao;
}

}  // namespace surf2d::shading
