#include "shading/compose.h"

#include <algorithm>

#include "halfedge/colour.h"

namespace surf2d::shading {

std::array<float, 3> add_luminance(const std::array<float, 3>& srgb, double s) {
  std::array<double, 3> lab = srgb_to_working(Color3{srgb[0], srgb[1], srgb[2]}, ColorSpace::Lab);
  lab[0] += s;
  const std::array<double, 3> out = working_to_srgb(lab, ColorSpace::Lab);
  return {static_cast<float>(std::clamp(out[0], 0.0, 1.0)), static_cast<float>(std::clamp(out[1], 0.0, 1.0)),
          static_cast<float>(std::clamp(out[2], 0.0, 1.0))};
}

double luminance_of(const Color3& srgb) { return srgb_to_working(srgb, ColorSpace::Lab)[0]; }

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
