#pragma once
// Private: fast per-pixel working space -> sRGB conversion, numerically tied
// to halfedge/colour.h (its tables are built from the library functions):
//   SRGB:   clamp to [0,1];
//   Linear: clamp to [0,1], then linear_to_srgb via a table indexed by sqrt(x)
//           (4096 intervals, linear interpolation; error < 1e-6);
//   Lab:    CIELAB -> linear sRGB with the library's matrix and white point
//           (recovered from lab_to_linear), clamp, then as Linear.
// Agreement with working_to_srgb() + clamping is tested to 1e-5.
#include <array>
#include <cmath>

#include "halfedge/colour.h"

namespace surf2d::detail {

class SrgbEncoder {
 public:
  explicit SrgbEncoder(ColorSpace space);
  ColorSpace space() const { return space_; }

  void encode(const float in[3], float out[3]) const {
    switch (space_) {
      case ColorSpace::SRGB: return encode_as<ColorSpace::SRGB>(in, out);
      case ColorSpace::Linear: return encode_as<ColorSpace::Linear>(in, out);
      case ColorSpace::Lab: return encode_as<ColorSpace::Lab>(in, out);
    }
  }

  /// encode() for a space known at compile time (callers hoist the switch
  /// out of their pixel loops); requires S == space().
  template <ColorSpace S>
  void encode_as(const float in[3], float out[3]) const {
    switch (S) {
      case ColorSpace::SRGB:
        for (int k = 0; k < 3; ++k) out[k] = clamp01(in[k]);
        return;
      case ColorSpace::Linear:
        for (int k = 0; k < 3; ++k) out[k] = transfer(clamp01(in[k]));
        return;
      case ColorSpace::Lab: {
        const float fy = (in[0] + 16.0f) * (1.0f / 116.0f);
        const float f[3] = {fy + in[1] * (1.0f / 500.0f), fy, fy - in[2] * (1.0f / 200.0f)};
        float q[3];
        for (int k = 0; k < 3; ++k)
          q[k] = f[k] > kDelta ? f[k] * f[k] * f[k] : kLinearSlope * (f[k] - 4.0f / 29.0f);
        for (int k = 0; k < 3; ++k)
          out[k] = transfer(clamp01(n_[k][0] * q[0] + n_[k][1] * q[1] + n_[k][2] * q[2]));
        return;
      }
    }
  }

 private:
  static constexpr int kTable = 4096;
  static constexpr float kDelta = 6.0f / 29.0f;
  static constexpr float kLinearSlope = 3.0f * (6.0f / 29.0f) * (6.0f / 29.0f);

  static float clamp01(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }  // NaN -> 0
  float transfer(float linear) const {
    const float x = std::sqrt(linear) * kTable;
    const int i = static_cast<int>(x);
    const float f = x - static_cast<float>(i);
    return table_[i] + f * (table_[i + 1] - table_[i]);
  }

  ColorSpace space_;
  float n_[3][3] = {};  ///< linear rgb = n_ * (finv(fx), finv(fy), finv(fz))
  std::array<float, kTable + 2> table_{};
};

}  // namespace surf2d::detail
