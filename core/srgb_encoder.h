#pragma once
// The float path of core/color.h, for per-pixel work (the rasteriser):
// working space -> sRGB-encoded, clamped to [0,1]. Built from the same
// constants (core/color_constants.h) and tables filled by the double
// functions:
//   SRGB:   clamp to [0,1];
//   Linear: clamp to [0,1], then linear_to_srgb via a table indexed by sqrt(x)
//           (4096 intervals, linear interpolation; error < 1e-6);
//   Lab:    CIELAB -> linear sRGB (the XYZ -> linear matrix with the white
//           point folded in, in float), clamp, then as Linear.
// Agreement with working_to_srgb() + clamping is tested to 1e-5. encode_n()
// runs 4 pixels at a time with SSE2 and gives the same bits as encode().
// Construction fills a 4097-entry table (~4 k pow() calls); keep one per image.
#include <array>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/color.h"
#include "core/color_constants.h"

namespace surf2d {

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
        float lin[3];
        lab_to_clamped_linear(in, lin);
        for (int k = 0; k < 3; ++k) out[k] = transfer(lin[k]);
        return;
      }
    }
  }

  /// encode_as<S>() of n pixels: `in` and `out` hold 3 floats per pixel (they
  /// may not overlap). Same bits as encode(); the square roots run 4 wide.
  template <ColorSpace S>
  void encode_n(const float* in, float* out, int n) const {
    const int m = 3 * n;
    if constexpr (S == ColorSpace::SRGB) {
      clamp01_n(in, out, m);
      return;
    } else {
      if constexpr (S == ColorSpace::Linear) {
        clamp01_n(in, out, m);
      } else {
        int p = 0;
#if defined(__SSE2__)
        for (; p + 4 <= n; p += 4) lab_to_clamped_linear4(in + 3 * p, out + 3 * p);
#endif
        for (; p < n; ++p) lab_to_clamped_linear(in + 3 * p, out + 3 * p);
      }
      int i = 0;
#if defined(__SSE2__)
      const __m128 scale = _mm_set1_ps(static_cast<float>(kTable));
      for (; i + 4 <= m; i += 4) _mm_storeu_ps(out + i, _mm_mul_ps(_mm_sqrt_ps(_mm_loadu_ps(out + i)), scale));
#endif
      for (; i < m; ++i) out[i] = std::sqrt(out[i]) * kTable;
      for (i = 0; i < m; ++i) out[i] = lookup(out[i]);
    }
  }

 private:
  static constexpr int kTable = 4096;
  // color_constants.h in float (each the float nearest to the double).
  static constexpr float kDelta = static_cast<float>(color::kLabDelta);
  static constexpr float kLinearSlope = 3.0f * kDelta * kDelta;
  static constexpr float kLinearOffset = static_cast<float>(color::kLabLinearOffset);
  static constexpr float kLOffset = static_cast<float>(color::kLabLOffset);
  static constexpr float kInvLScale = static_cast<float>(1.0 / color::kLabLScale);
  static constexpr float kInvAScale = static_cast<float>(1.0 / color::kLabAScale);
  static constexpr float kInvBScale = static_cast<float>(1.0 / color::kLabBScale);

  static float clamp01(float v) {  // NaN -> 0; two selects (maxss / minss), no branches
    v = v > 0.0f ? v : 0.0f;
    return v < 1.0f ? v : 1.0f;
  }
  // clamp01() of m floats (maxps / minps: the same selects, 4 wide).
  static void clamp01_n(const float* in, float* out, int m) {
    int i = 0;
#if defined(__SSE2__)
    const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
    for (; i + 4 <= m; i += 4) _mm_storeu_ps(out + i, _mm_min_ps(_mm_max_ps(_mm_loadu_ps(in + i), zero), one));
#endif
    for (; i < m; ++i) out[i] = clamp01(in[i]);
  }
  void lab_to_clamped_linear(const float in[3], float out[3]) const {
    const float fy = (in[0] + kLOffset) * kInvLScale;
    const float f[3] = {fy + in[1] * kInvAScale, fy, fy - in[2] * kInvBScale};
    float q[3];
    for (int k = 0; k < 3; ++k) q[k] = f[k] > kDelta ? f[k] * f[k] * f[k] : kLinearSlope * (f[k] - kLinearOffset);
    for (int k = 0; k < 3; ++k) out[k] = clamp01(n_[k][0] * q[0] + n_[k][1] * q[1] + n_[k][2] * q[2]);
  }
#if defined(__SSE2__)
  // lab_to_clamped_linear() of 4 pixels, lane by lane the same operations
  // in the same order (so the same bits).
  void lab_to_clamped_linear4(const float* in, float* out) const {
    const __m128 L = _mm_setr_ps(in[0], in[3], in[6], in[9]);
    const __m128 A = _mm_setr_ps(in[1], in[4], in[7], in[10]);
    const __m128 B = _mm_setr_ps(in[2], in[5], in[8], in[11]);
    const __m128 fy = _mm_mul_ps(_mm_add_ps(L, _mm_set1_ps(kLOffset)), _mm_set1_ps(kInvLScale));
    const __m128 f[3] = {_mm_add_ps(fy, _mm_mul_ps(A, _mm_set1_ps(kInvAScale))), fy,
                         _mm_sub_ps(fy, _mm_mul_ps(B, _mm_set1_ps(kInvBScale)))};
    __m128 q[3];
    for (int k = 0; k < 3; ++k) {
      const __m128 mask = _mm_cmpgt_ps(f[k], _mm_set1_ps(kDelta));
      const __m128 cube = _mm_mul_ps(_mm_mul_ps(f[k], f[k]), f[k]);
      const __m128 lin = _mm_mul_ps(_mm_set1_ps(kLinearSlope), _mm_sub_ps(f[k], _mm_set1_ps(kLinearOffset)));
      q[k] = _mm_or_ps(_mm_and_ps(mask, cube), _mm_andnot_ps(mask, lin));
    }
    alignas(16) float r[3][4];
    for (int k = 0; k < 3; ++k) {
      __m128 v = _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(n_[k][0]), q[0]), _mm_mul_ps(_mm_set1_ps(n_[k][1]), q[1])),
                            _mm_mul_ps(_mm_set1_ps(n_[k][2]), q[2]));
      v = _mm_max_ps(v, _mm_setzero_ps());  // NaN -> 0 (maxps returns the second operand)
      v = _mm_min_ps(v, _mm_set1_ps(1.0f));
      _mm_store_ps(r[k], v);
    }
    for (int p = 0; p < 4; ++p)
      for (int k = 0; k < 3; ++k) out[3 * p + k] = r[k][p];
  }
#endif
  float transfer(float linear) const { return lookup(std::sqrt(linear) * kTable); }
  float lookup(float x) const {  // x = sqrt(linear) * kTable in [0, kTable]
    const int i = static_cast<int>(x);
    const float f = x - static_cast<float>(i);
    return table_[i] + f * (table_[i + 1] - table_[i]);
  }

  ColorSpace space_;
  float n_[3][3] = {};  ///< linear rgb = n_ * (finv(fx), finv(fy), finv(fz))
  std::array<float, kTable + 2> table_{};
};

}  // namespace surf2d
