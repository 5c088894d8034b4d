#include "shading/compose.h"

#include <algorithm>
#include <cmath>

#include "core/color.h"
#include "core/color_constants.h"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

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

LabTerms lab_terms(const std::array<float, 3>& lab) {
  LabTerms t;
  t.lab = lab;
  t.L = lab[0];
  t.fa = static_cast<double>(lab[1]) / color::kLabAScale;
  t.fb = static_cast<double>(lab[2]) / color::kLabBScale;
  return t;
}

namespace {

#if defined(__SSE2__)
// lab_to_linear() of two pixels from f_y and the two a / 500, b / 200 terms,
// then SrgbTable::operator() of their linear values, as core/color.cpp and
// the table compute them: f^-1 of f_y (+ a / 500, - b / 200), times the
// white, the matrix rows summed left to right; no operation is fused or
// reordered. Pixel 0 to o0[0..2], pixel 1 to o1[0..2].
struct LabSse2 {
  const SrgbTable& tab = srgb_table();
  const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0), size = _mm_set1_pd(SrgbTable::kSize);
  const __m128d off = _mm_set1_pd(color::kLabLOffset), ls = _mm_set1_pd(color::kLabLScale),
                delta = _mm_set1_pd(color::kLabDelta), slope = _mm_set1_pd(3 * color::kLabDelta * color::kLabDelta),
                lin_off = _mm_set1_pd(color::kLabLinearOffset);

  // SrgbTable::operator() of two values: the same sqrt, truncation and
  // interpolation (the difference of the entries in float, the rest in
  // double), 0 and 1 selected for x <= 0 (or NaN) and x >= 1.
  void encode(__m128d x, float* o0, float* o1) const {
    const __m128d pos = _mm_cmpgt_pd(x, zero), full = _mm_cmpge_pd(x, one);
    const __m128d t = _mm_mul_pd(_mm_sqrt_pd(_mm_min_pd(_mm_max_pd(x, zero), one)), size);
    const __m128i ti = _mm_cvttpd_epi32(t);
    const __m128d f = _mm_sub_pd(t, _mm_cvtepi32_pd(ti));
    const int i0 = _mm_cvtsi128_si32(ti), i1 = _mm_cvtsi128_si32(_mm_shuffle_epi32(ti, _MM_SHUFFLE(1, 1, 1, 1)));
    const __m128d base = _mm_setr_pd(tab.v[i0], tab.v[i1]);
    const __m128d diff = _mm_setr_pd(tab.v[i0 + 1] - tab.v[i0], tab.v[i1 + 1] - tab.v[i1]);  // (float differences)
    __m128d r = _mm_add_pd(base, _mm_mul_pd(f, diff));
    r = _mm_or_pd(_mm_and_pd(full, one), _mm_andnot_pd(full, r));
    r = _mm_and_pd(pos, r);
    const __m128 rf = _mm_cvtpd_ps(r);
    _mm_store_ss(o0, rf);
    _mm_store_ss(o1, _mm_shuffle_ps(rf, rf, _MM_SHUFFLE(1, 1, 1, 1)));
  }
  __m128d finv(__m128d t) const {  // t > delta ? t^3 : 3 delta^2 (t - 4/29)
    const __m128d cube = _mm_mul_pd(_mm_mul_pd(t, t), t);
    const __m128d line = _mm_mul_pd(slope, _mm_sub_pd(t, lin_off));
    const __m128d m = _mm_cmpgt_pd(t, delta);
    return _mm_or_pd(_mm_and_pd(m, cube), _mm_andnot_pd(m, line));
  }
  /// L + s of two pixels, their a / 500 and b / 200 terms.
  void run(__m128d L, __m128d fa, __m128d fb, float* o0, float* o1) const {
    using namespace color;
    const __m128d fy = _mm_div_pd(_mm_add_pd(L, off), ls);
    const __m128d fx = _mm_add_pd(fy, fa);
    const __m128d fz = _mm_sub_pd(fy, fb);
    const __m128d xyz[3] = {_mm_mul_pd(_mm_set1_pd(kWhite[0]), finv(fx)), _mm_mul_pd(_mm_set1_pd(kWhite[1]), finv(fy)),
                            _mm_mul_pd(_mm_set1_pd(kWhite[2]), finv(fz))};
    for (int i = 0; i < 3; ++i) {
      const auto& m = kXyzToLinear.m[i];
      const __m128d v = _mm_add_pd(_mm_add_pd(_mm_mul_pd(_mm_set1_pd(m[0]), xyz[0]), _mm_mul_pd(_mm_set1_pd(m[1]), xyz[1])),
                                   _mm_mul_pd(_mm_set1_pd(m[2]), xyz[2]));
      encode(v, o0 + i, o1 + i);
    }
  }
};
#endif

}  // namespace

void add_luminance_lab_n(const float* lab, const float* s, float* out, int n) {
  int k = 0;
#if defined(__SSE2__)
  const LabSse2 sse;
  const __m128d as = _mm_set1_pd(color::kLabAScale), bs = _mm_set1_pd(color::kLabBScale);
  for (; k + 2 <= n; k += 2) {
    const float* p = lab + 3 * k;
    const __m128d L = _mm_add_pd(_mm_setr_pd(p[0], p[3]), _mm_setr_pd(s[k], s[k + 1]));
    sse.run(L, _mm_div_pd(_mm_setr_pd(p[1], p[4]), as), _mm_div_pd(_mm_setr_pd(p[2], p[5]), bs), out + 3 * k,
            out + 3 * k + 3);
  }
#endif
  for (; k < n; ++k) {
    const auto o = add_luminance_lab({lab[3 * k], lab[3 * k + 1], lab[3 * k + 2]}, s[k]);
    out[3 * k] = o[0], out[3 * k + 1] = o[1], out[3 * k + 2] = o[2];
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
namespace {

// LabSse2 four pixels at a time (AVX2, chosen at run time): the same double
// operations per lane (no FMA: the target does not enable it), the table's
// two entries gathered and their difference taken in float as
// SrgbTable::operator() does.
struct LabAvx2 {
  const SrgbTable& tab = srgb_table();

  [[gnu::target("avx2"), gnu::always_inline]] inline __m128 encode(__m256d x) const {
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
    const __m256d pos = _mm256_cmp_pd(x, zero, _CMP_GT_OQ), full = _mm256_cmp_pd(x, one, _CMP_GE_OQ);
    const __m256d t =
        _mm256_mul_pd(_mm256_sqrt_pd(_mm256_min_pd(_mm256_max_pd(x, zero), one)), _mm256_set1_pd(SrgbTable::kSize));
    const __m128i ti = _mm256_cvttpd_epi32(t);
    const __m256d f = _mm256_sub_pd(t, _mm256_cvtepi32_pd(ti));
    const __m128 lo = _mm_i32gather_ps(tab.v, ti, 4), hi = _mm_i32gather_ps(tab.v + 1, ti, 4);
    const __m256d base = _mm256_cvtps_pd(lo), diff = _mm256_cvtps_pd(_mm_sub_ps(hi, lo));  // (float differences)
    __m256d r = _mm256_add_pd(base, _mm256_mul_pd(f, diff));
    r = _mm256_or_pd(_mm256_and_pd(full, one), _mm256_andnot_pd(full, r));
    r = _mm256_and_pd(pos, r);
    return _mm256_cvtpd_ps(r);
  }
  [[gnu::target("avx2"), gnu::always_inline]] inline __m256d finv(__m256d t) const {
    const __m256d cube = _mm256_mul_pd(_mm256_mul_pd(t, t), t);
    const __m256d line =
        _mm256_mul_pd(_mm256_set1_pd(3 * color::kLabDelta * color::kLabDelta),
                      _mm256_sub_pd(t, _mm256_set1_pd(color::kLabLinearOffset)));
    const __m256d m = _mm256_cmp_pd(t, _mm256_set1_pd(color::kLabDelta), _CMP_GT_OQ);
    return _mm256_or_pd(_mm256_and_pd(m, cube), _mm256_andnot_pd(m, line));
  }
  /// L + s of four pixels, their a / 500 and b / 200 terms, to out[0..11].
  [[gnu::target("avx2"), gnu::always_inline]] inline void run(__m256d L, __m256d fa, __m256d fb, float* out) const {
    using namespace color;
    const __m256d fy = _mm256_div_pd(_mm256_add_pd(L, _mm256_set1_pd(kLabLOffset)), _mm256_set1_pd(kLabLScale));
    const __m256d fx = _mm256_add_pd(fy, fa);
    const __m256d fz = _mm256_sub_pd(fy, fb);
    const __m256d xyz[3] = {_mm256_mul_pd(_mm256_set1_pd(kWhite[0]), finv(fx)),
                            _mm256_mul_pd(_mm256_set1_pd(kWhite[1]), finv(fy)),
                            _mm256_mul_pd(_mm256_set1_pd(kWhite[2]), finv(fz))};
    alignas(16) float c[3][4];
    for (int i = 0; i < 3; ++i) {
      const auto& m = kXyzToLinear.m[i];
      const __m256d v = _mm256_add_pd(
          _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(m[0]), xyz[0]), _mm256_mul_pd(_mm256_set1_pd(m[1]), xyz[1])),
          _mm256_mul_pd(_mm256_set1_pd(m[2]), xyz[2]));
      _mm_store_ps(c[i], encode(v));
    }
    for (int j = 0; j < 4; ++j) out[3 * j] = c[0][j], out[3 * j + 1] = c[1][j], out[3 * j + 2] = c[2][j];
  }
};

// The pixels [0, n & ~3) of add_luminance_terms_n(); returns that count.
[[gnu::target("avx2")]] int terms_avx2(const LabTerms* terms, const int* ids, const float* s, float* out, int n) {
  const LabAvx2 avx;
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    const LabTerms &t0 = terms[ids[k]], &t1 = terms[ids[k + 1]], &t2 = terms[ids[k + 2]], &t3 = terms[ids[k + 3]];
    const __m256d L = _mm256_add_pd(_mm256_setr_pd(t0.L, t1.L, t2.L, t3.L),
                                    _mm256_cvtps_pd(_mm_loadu_ps(s + k)));
    avx.run(L, _mm256_setr_pd(t0.fa, t1.fa, t2.fa, t3.fa), _mm256_setr_pd(t0.fb, t1.fb, t2.fb, t3.fb), out + 3 * k);
  }
  return k;
}

bool has_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}

}  // namespace
#endif

namespace detail {

void add_luminance_terms_n_sse2(const LabTerms* terms, const int* ids, const float* s, float* out, int n) {
  int k = 0;
#if defined(__SSE2__)
  const LabSse2 sse;
  for (; k + 2 <= n; k += 2) {
    const LabTerms &t0 = terms[ids[k]], &t1 = terms[ids[k + 1]];
    const __m128d L = _mm_add_pd(_mm_setr_pd(t0.L, t1.L), _mm_setr_pd(s[k], s[k + 1]));
    sse.run(L, _mm_setr_pd(t0.fa, t1.fa), _mm_setr_pd(t0.fb, t1.fb), out + 3 * k, out + 3 * k + 3);
  }
  if (k < n) {  // the last pixel in both lanes (the lanes are independent: the same bits as alone)
    const LabTerms& t0 = terms[ids[k]];
    float spare[3];
    const __m128d L = _mm_add_pd(_mm_set1_pd(t0.L), _mm_set1_pd(s[k]));
    sse.run(L, _mm_set1_pd(t0.fa), _mm_set1_pd(t0.fb), out + 3 * k, spare);
    return;
  }
#endif
  for (; k < n; ++k) {
    const auto o = add_luminance_lab(terms[ids[k]].lab, s[k]);
    out[3 * k] = o[0], out[3 * k + 1] = o[1], out[3 * k + 2] = o[2];
  }
}

}  // namespace detail

void add_luminance_terms_n(const LabTerms* terms, const int* ids, const float* s, float* out, int n) {
  int k = 0;
#if defined(__x86_64__) && defined(__GNUC__)
  if (n >= 4 && has_avx2()) k = terms_avx2(terms, ids, s, out, n);
#endif
  detail::add_luminance_terms_n_sse2(terms, ids + k, s + k, out + 3 * k, n - k);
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
