// The EDT's AVX2 kernels (detail/edt.h): the exact distances of a row (8
// pixels per step, gathers) and the windowed row pass (8 pixels per step).
// Each function carries its own target attribute (no per-file -mavx2: see
// detail/edt.h) and performs the same operations as its portable form in
// edt_scalar.cpp, which also takes the tail of every row.
#include "distance/detail/edt.h"

#if defined(SURF2D_EDT_X86_DISPATCH)
#include <immintrin.h>

#include <algorithm>
#include <cstdint>

namespace surf2d::distance::detail {

__attribute__((target("avx2"))) void row_distances_avx2(const SegmentSoA& S, const std::int32_t* lab, int x0, int m,
                                                         float y, float pix, float* out) {
  const float *ax = S.ax.data(), *ay = S.ay.data(), *dx = S.dx.data(), *dy = S.dy.data(), *il2 = S.il2.data();
  const __m256 vy = _mm256_set1_ps(y), vpix = _mm256_set1_ps(pix);
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.f);
  const __m256 step = _mm256_set_ps(7.f, 6.f, 5.f, 4.f, 3.f, 2.f, 1.f, 0.f);
  int i = 0;
  for (; i + 8 <= m; i += 8) {
    const __m256i l = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(lab + i));
    const __m256 x = _mm256_add_ps(_mm256_set1_ps(float(x0 + i)), step);  // exact: integers < 2^24
    const __m256 sdx = _mm256_i32gather_ps(dx, l, 4), sdy = _mm256_i32gather_ps(dy, l, 4);
    const __m256 px = _mm256_sub_ps(x, _mm256_i32gather_ps(ax, l, 4));
    const __m256 py = _mm256_sub_ps(vy, _mm256_i32gather_ps(ay, l, 4));
    __m256 t = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(px, sdx), _mm256_mul_ps(py, sdy)),
                             _mm256_i32gather_ps(il2, l, 4));
    t = _mm256_max_ps(t, zero);  // == (t > 0 ? t : 0)
    t = _mm256_min_ps(t, one);   // == (t < 1 ? t : 1)
    const __m256 ex = _mm256_sub_ps(px, _mm256_mul_ps(t, sdx)), ey = _mm256_sub_ps(py, _mm256_mul_ps(t, sdy));
    const __m256 d2 = _mm256_add_ps(_mm256_mul_ps(ex, ex), _mm256_mul_ps(ey, ey));
    _mm256_storeu_ps(out + i, _mm256_mul_ps(_mm256_sqrt_ps(d2), vpix));
  }
  for (; i < m; ++i) out[i] = pixel_distance(S, lab[i], float(x0 + i), y, pix);
}

namespace {
__attribute__((target("avx2"))) inline __m256i ld(const std::int32_t* q) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q));
}
}  // namespace

// The AVX2 form of the same scan, 8 pixels per step.
__attribute__((target("avx2"))) int row_window_avx2(const std::int32_t* a, const std::int32_t* cl, int o0, int m,
                                                     std::int32_t* best, std::int32_t* lab) {
  const std::int32_t *cp = kWindow.plus, *cm = kWindow.minus, *cd = kWindow.done;
  const __m256i iota = _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0);
  int unresolved = 0, i = 0;
  int kl = kWin;
  for (; i + 8 <= m; i += 8) {
    const int x0 = o0 + i;
    const std::int32_t* p = a + x0;
    __m256i b = _mm256_add_epi32(ld(p), _mm256_set1_epi32(128));
    if (_mm256_movemask_epi8(_mm256_cmpgt_epi32(b, _mm256_set1_epi32((1 << 8) - 1))) != 0) {
      for (int k = 1; k <= kl; k += 2) {
        b = _mm256_min_epi32(b, _mm256_add_epi32(ld(p - k), _mm256_set1_epi32(cm[k])));
        b = _mm256_min_epi32(b, _mm256_add_epi32(ld(p - k - 1), _mm256_set1_epi32(cm[k + 1])));
        if (_mm256_movemask_epi8(_mm256_cmpgt_epi32(b, _mm256_set1_epi32(cd[k + 1] - 1))) == 0) break;
      }
      for (int k = 1; k < kWin; k += 2) {
        b = _mm256_min_epi32(b, _mm256_add_epi32(ld(p + k), _mm256_set1_epi32(cp[k])));
        b = _mm256_min_epi32(b, _mm256_add_epi32(ld(p + k + 1), _mm256_set1_epi32(cp[k + 1])));
        if (_mm256_movemask_epi8(_mm256_cmpgt_epi32(b, _mm256_set1_epi32(cd[k + 1] - 1))) == 0) break;
      }
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(best + i), b);
    const __m256i u = _mm256_cmpgt_epi32(b, _mm256_set1_epi32(kUnresolved - 1));
    unresolved += __builtin_popcount(unsigned(_mm256_movemask_epi8(u))) / 4;
    const __m256i x = _mm256_add_epi32(_mm256_set1_epi32(x0), iota);
    const __m256i off = _mm256_sub_epi32(_mm256_and_si256(b, _mm256_set1_epi32(255)), _mm256_set1_epi32(128));
    const __m256i q = _mm256_add_epi32(x, _mm256_andnot_si256(u, off));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(lab + i), _mm256_i32gather_epi32(cl, q, 4));
    const std::int32_t last = best[i + 7];
    kl = last < kUnresolved ? std::min(kWin, x0 + 15 - key_column(x0 + 7, last)) : kWin;
  }
  return unresolved + row_window_scalar(a, cl, o0, i, m, best, lab);
}

}  // namespace surf2d::distance::detail

#endif  // SURF2D_EDT_X86_DISPATCH
