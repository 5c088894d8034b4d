// The EDT's AVX-512 kernels (detail/edt.h): seeding (16 pixels of a capsule
// row per step), the exact distances of a row (permutes when the labels of 16
// pixels span few segments, gathers otherwise), the windowed row pass (16
// pixels per step) and its 4-row form (one data-dependent loop exit per 4
// blocks). Each function carries its own target attribute (no per-file
// -mavx512f: see detail/edt.h) and performs the same operations as its
// portable form in edt_scalar.cpp, which also takes the tail of every row.
#include "distance/detail/edt.h"

#if defined(SURF2D_EDT_X86_DISPATCH)
#include <immintrin.h>

#include <algorithm>
#include <cstdint>

// GCC 12's AVX-512 intrinsics start from _mm512_undefined_*() and trip
// -Wmaybe-uninitialized (GCC bug 105593): a false positive.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace surf2d::distance::detail {

__attribute__((target("avx512f"))) void seed_segment_avx512(const PixelSegment& q, const SeedBox& sb, std::int32_t s,
                                                             int jb0, int jb1, int W, float r, float* sd,
                                                             std::int32_t* sl, std::int32_t* lists, std::size_t stride,
                                                             std::int32_t* cnt, std::int32_t* top, std::int32_t* bot) {
  const int j0 = std::max(jb0, iceil(sb.ylo)), j1 = std::min(jb1 - 1, ifloor(sb.yhi));
  const __m512i iota = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
  const __m512 ax = _mm512_set1_ps(q.ax), dx = _mm512_set1_ps(q.dx), dy = _mm512_set1_ps(q.dy);
  const __m512 il2 = _mm512_set1_ps(q.inv_len2), zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.f);
  const __m512i vs = _mm512_set1_epi32(s), neg = _mm512_setzero_si512();
  for (int j = j0; j <= j1; ++j) {
    int i0, i1;
    capsule_row(q, sb, j, W, r, i0, i1);
    const std::int32_t base = std::int32_t(j - jb0) * W;
    const __m512i vj = _mm512_set1_epi32(j);
    std::int32_t* list = lists + std::size_t(j - jb0) * stride;
    std::int32_t& nt = cnt[j - jb0];
    const __m512 py = _mm512_sub_ps(_mm512_set1_ps(float(j)), _mm512_set1_ps(q.ay));
    const __m512 pydy = _mm512_mul_ps(py, dy);
    for (int i = i0; i <= i1; i += 16) {
      const __mmask16 in = i1 - i >= 15 ? __mmask16(0xffff) : __mmask16((1u << (i1 - i + 1)) - 1);
      const __m512i col = _mm512_add_epi32(_mm512_set1_epi32(i), iota);
      const __m512 px = _mm512_sub_ps(_mm512_cvtepi32_ps(col), ax);  // exact: columns < 2^24
      __m512 t = _mm512_mul_ps(_mm512_add_ps(_mm512_mul_ps(px, dx), pydy), il2);
      t = _mm512_min_ps(_mm512_max_ps(t, zero), one);
      const __m512 ex = _mm512_sub_ps(px, _mm512_mul_ps(t, dx)), ey = _mm512_sub_ps(py, _mm512_mul_ps(t, dy));
      const __m512 d2 = _mm512_add_ps(_mm512_mul_ps(ex, ex), _mm512_mul_ps(ey, ey));
      float* sdp = sd + base + i;
      std::int32_t* slp = sl + base + i;
      const __m512 old = _mm512_maskz_loadu_ps(in, sdp);
      const __m512i ol = _mm512_maskz_loadu_epi32(in, slp);
      const __mmask16 better = _mm512_mask_cmp_ps_mask(in, d2, old, _CMP_LT_OQ);
      const __mmask16 fresh = _mm512_mask_cmplt_epi32_mask(better, ol, neg);
      // (Compress in registers and store whole vectors: a compressing store
      // to memory is microcoded and slow on Intel. The lists have 16 spare.)
      _mm512_storeu_si512(list + nt, _mm512_maskz_compress_epi32(fresh, col));
      nt += __builtin_popcount(fresh);
      _mm512_mask_storeu_epi32(top + i, fresh, _mm512_min_epi32(_mm512_maskz_loadu_epi32(fresh, top + i), vj));
      _mm512_mask_storeu_epi32(bot + i, fresh, _mm512_max_epi32(_mm512_maskz_loadu_epi32(fresh, bot + i), vj));
      _mm512_mask_storeu_ps(sdp, better, d2);
      _mm512_mask_storeu_epi32(slp, better, vs);
    }
  }
}

// AVX-512: 16 pixels per step. Neighbouring pixels mostly have nearby labels
// (segments are numbered along their curves): when a step's labels span less
// than 16, one load and a permute per array replace the gathers.
__attribute__((target("avx512f"))) void row_distances_avx512(const SegmentSoA& S, const std::int32_t* lab, int x0,
                                                             int m, float y, float pix, float* out) {
  const float *ax = S.ax.data(), *ay = S.ay.data(), *dx = S.dx.data(), *dy = S.dy.data(), *il2 = S.il2.data();
  const int n = int(S.ax.size());
  const __m512 vy = _mm512_set1_ps(y), vpix = _mm512_set1_ps(pix);
  const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.f);
  const __m512 step = _mm512_set_ps(15.f, 14.f, 13.f, 12.f, 11.f, 10.f, 9.f, 8.f, 7.f, 6.f, 5.f, 4.f, 3.f, 2.f, 1.f, 0.f);
  int i = 0;
  for (; i + 16 <= m; i += 16) {
    const __m512i l = _mm512_loadu_si512(lab + i);
    const int lmin = _mm512_reduce_min_epi32(l), lmax = _mm512_reduce_max_epi32(l);
    __m512 sax, say, sdx, sdy, sil2;
    if (lmax - lmin < 16 && lmin + 16 <= n) {
      const __m512i idx = _mm512_sub_epi32(l, _mm512_set1_epi32(lmin));
      sax = _mm512_permutexvar_ps(idx, _mm512_loadu_ps(ax + lmin));
      say = _mm512_permutexvar_ps(idx, _mm512_loadu_ps(ay + lmin));
      sdx = _mm512_permutexvar_ps(idx, _mm512_loadu_ps(dx + lmin));
      sdy = _mm512_permutexvar_ps(idx, _mm512_loadu_ps(dy + lmin));
      sil2 = _mm512_permutexvar_ps(idx, _mm512_loadu_ps(il2 + lmin));
    } else if (lmax - lmin < 32 && lmin + 32 <= n) {
      const __m512i idx = _mm512_sub_epi32(l, _mm512_set1_epi32(lmin));
#define SURF2D_PICK32(v) _mm512_permutex2var_ps(_mm512_loadu_ps(v + lmin), idx, _mm512_loadu_ps(v + lmin + 16))
      sax = SURF2D_PICK32(ax);
      say = SURF2D_PICK32(ay);
      sdx = SURF2D_PICK32(dx);
      sdy = SURF2D_PICK32(dy);
      sil2 = SURF2D_PICK32(il2);
#undef SURF2D_PICK32
    } else {
      sax = _mm512_i32gather_ps(l, ax, 4);
      say = _mm512_i32gather_ps(l, ay, 4);
      sdx = _mm512_i32gather_ps(l, dx, 4);
      sdy = _mm512_i32gather_ps(l, dy, 4);
      sil2 = _mm512_i32gather_ps(l, il2, 4);
    }
    const __m512 x = _mm512_add_ps(_mm512_set1_ps(float(x0 + i)), step);  // exact: integers < 2^24
    const __m512 px = _mm512_sub_ps(x, sax), py = _mm512_sub_ps(vy, say);
    __m512 t = _mm512_mul_ps(_mm512_add_ps(_mm512_mul_ps(px, sdx), _mm512_mul_ps(py, sdy)), sil2);
    t = _mm512_max_ps(t, zero);  // == (t > 0 ? t : 0)
    t = _mm512_min_ps(t, one);   // == (t < 1 ? t : 1)
    const __m512 ex = _mm512_sub_ps(px, _mm512_mul_ps(t, sdx)), ey = _mm512_sub_ps(py, _mm512_mul_ps(t, sdy));
    const __m512 d2 = _mm512_add_ps(_mm512_mul_ps(ex, ex), _mm512_mul_ps(ey, ey));
    _mm512_storeu_ps(out + i, _mm512_mul_ps(_mm512_sqrt_ps(d2), vpix));
  }
  for (; i < m; ++i) out[i] = pixel_distance(S, lab[i], float(x0 + i), y, pix);
}

// 16 pixels per step. The left and the right side are scanned separately,
// two offsets at a time (a lane may look one offset further than it needs:
// the minimum is the same), each until every lane is done with that side.
// The left side stops at the nearest column of the pixel before the block,
// qL: the (leftmost) nearest column never moves left along a row (the
// matrix (x - q)^2 + f(q) is Monge), so columns left of qL cannot win.
__attribute__((target("avx512f"))) int row_window_avx512(const std::int32_t* a, const std::int32_t* cl, int o0, int m,
                                                          std::int32_t* best, std::int32_t* lab) {
  const std::int32_t *cp = kWindow.plus, *cm = kWindow.minus, *cd = kWindow.done;
  const __m512i iota = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
  int unresolved = 0, i = 0;
  int kl = kWin;  // left extent for the next block
  for (; i + 16 <= m; i += 16) {
    const int x0 = o0 + i;
    const std::int32_t* p = a + x0;
    __m512i b = _mm512_add_epi32(_mm512_loadu_si512(p), _mm512_set1_epi32(128));
    if (_mm512_cmpge_epi32_mask(b, _mm512_set1_epi32(1 << 8)) != 0) {
      for (int k = 1; k <= kl; k += 2) {
        b = _mm512_min_epi32(b, _mm512_add_epi32(_mm512_loadu_si512(p - k), _mm512_set1_epi32(cm[k])));
        b = _mm512_min_epi32(b, _mm512_add_epi32(_mm512_loadu_si512(p - k - 1), _mm512_set1_epi32(cm[k + 1])));
        if (_mm512_cmpge_epi32_mask(b, _mm512_set1_epi32(cd[k + 1])) == 0) break;
      }
      for (int k = 1; k < kWin; k += 2) {
        b = _mm512_min_epi32(b, _mm512_add_epi32(_mm512_loadu_si512(p + k), _mm512_set1_epi32(cp[k])));
        b = _mm512_min_epi32(b, _mm512_add_epi32(_mm512_loadu_si512(p + k + 1), _mm512_set1_epi32(cp[k + 1])));
        if (_mm512_cmpge_epi32_mask(b, _mm512_set1_epi32(cd[k + 1])) == 0) break;
      }
    }
    _mm512_storeu_si512(best + i, b);
    const __mmask16 u = _mm512_cmpge_epi32_mask(b, _mm512_set1_epi32(kUnresolved));
    unresolved += __builtin_popcount(u);
    // Column of each lane's key (unresolved lanes: their own column).
    const __m512i x = _mm512_add_epi32(_mm512_set1_epi32(x0), iota);
    const __m512i off = _mm512_sub_epi32(_mm512_and_si512(b, _mm512_set1_epi32(255)), _mm512_set1_epi32(128));
    const __m512i q = _mm512_mask_add_epi32(x, __mmask16(~u), x, off);
    // The columns rarely span 32 (nearest columns are monotone in x): then
    // two loads and a permute replace the gather.
    const int q0 = _mm_cvtsi128_si32(_mm512_castsi512_si128(q));
    const int q15 = _mm_extract_epi32(_mm512_extracti32x4_epi32(q, 3), 3);
    __m512i l;
    if (u == 0 && q15 - q0 < 32) {
      const __m512i lo = _mm512_loadu_si512(cl + q0), hi = _mm512_loadu_si512(cl + q0 + 16);
      l = _mm512_permutex2var_epi32(lo, _mm512_sub_epi32(q, _mm512_set1_epi32(q0)), hi);
    } else {
      l = _mm512_i32gather_epi32(q, cl, 4);
    }
    _mm512_storeu_si512(lab + i, l);
    const std::int32_t last = _mm_extract_epi32(_mm512_extracti32x4_epi32(b, 3), 3);  // best[i + 15]
    kl = last < kUnresolved ? std::min(kWin, x0 + 31 - key_column(x0 + 15, last)) : kWin;  // next block's last lane, x0 + 31
  }
  return unresolved + row_window_scalar(a, cl, o0, i, m, best, lab);
}

// kRowGroup rows at once: the scans of the blocks at the same x in each row
// run in one loop, to the largest extent any of them needs (a superset of each
// row's own scan: the same minima). a[r], cl[r], best[r], lab[r]: row r's
// arrays as for row_window_avx512; unresolved[r]: its count.
__attribute__((target("avx512f"))) void row_window_group_avx512(const std::int32_t* const* a,
                                                                 const std::int32_t* const* cl, int o0, int m,
                                                                 std::int32_t* const* best, std::int32_t* const* lab,
                                                                 int* unresolved) {
  constexpr int R = kRowGroup;
  const std::int32_t *cp = kWindow.plus, *cm = kWindow.minus, *cd = kWindow.done;
  const __m512i iota = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
  int kl[R];
  for (int r = 0; r < R; ++r) {
    kl[r] = kWin;
    unresolved[r] = 0;
  }
  int i = 0;
  for (; i + 16 <= m; i += 16) {
    const int x0 = o0 + i;
    __m512i b[R];
    __mmask16 todo = 0;
    int kmax = 0;
    for (int r = 0; r < R; ++r) {
      b[r] = _mm512_add_epi32(_mm512_loadu_si512(a[r] + x0), _mm512_set1_epi32(128));
      todo |= _mm512_cmpge_epi32_mask(b[r], _mm512_set1_epi32(1 << 8));
      kmax = std::max(kmax, kl[r]);
    }
    if (todo != 0) {
      // (Done when the largest key of all rows is below the bound: one compare.)
      static_assert(R == 4, "the stopping test below takes the maximum of 4 rows");
      for (int k = 1; k <= kmax; k += 2) {
        for (int r = 0; r < R; ++r) {
          const std::int32_t* p = a[r] + x0;
          b[r] = _mm512_min_epi32(b[r], _mm512_add_epi32(_mm512_loadu_si512(p - k), _mm512_set1_epi32(cm[k])));
          b[r] = _mm512_min_epi32(b[r], _mm512_add_epi32(_mm512_loadu_si512(p - k - 1), _mm512_set1_epi32(cm[k + 1])));
        }
        const __m512i mx = _mm512_max_epi32(_mm512_max_epi32(b[0], b[1]), _mm512_max_epi32(b[2], b[3]));
        if (_mm512_cmpge_epi32_mask(mx, _mm512_set1_epi32(cd[k + 1])) == 0) break;
      }
      for (int k = 1; k < kWin; k += 2) {
        for (int r = 0; r < R; ++r) {
          const std::int32_t* p = a[r] + x0;
          b[r] = _mm512_min_epi32(b[r], _mm512_add_epi32(_mm512_loadu_si512(p + k), _mm512_set1_epi32(cp[k])));
          b[r] = _mm512_min_epi32(b[r], _mm512_add_epi32(_mm512_loadu_si512(p + k + 1), _mm512_set1_epi32(cp[k + 1])));
        }
        const __m512i mx = _mm512_max_epi32(_mm512_max_epi32(b[0], b[1]), _mm512_max_epi32(b[2], b[3]));
        if (_mm512_cmpge_epi32_mask(mx, _mm512_set1_epi32(cd[k + 1])) == 0) break;
      }
    }
    const __m512i x = _mm512_add_epi32(_mm512_set1_epi32(x0), iota);
    for (int r = 0; r < R; ++r) {
      _mm512_storeu_si512(best[r] + i, b[r]);
      const __mmask16 u = _mm512_cmpge_epi32_mask(b[r], _mm512_set1_epi32(kUnresolved));
      unresolved[r] += __builtin_popcount(u);
      const __m512i off = _mm512_sub_epi32(_mm512_and_si512(b[r], _mm512_set1_epi32(255)), _mm512_set1_epi32(128));
      const __m512i q = _mm512_mask_add_epi32(x, __mmask16(~u), x, off);
      const int q0 = _mm_cvtsi128_si32(_mm512_castsi512_si128(q));
      const int q15 = _mm_extract_epi32(_mm512_extracti32x4_epi32(q, 3), 3);
      __m512i l;
      if (u == 0 && q15 - q0 < 32) {
        const __m512i lo = _mm512_loadu_si512(cl[r] + q0), hi = _mm512_loadu_si512(cl[r] + q0 + 16);
        l = _mm512_permutex2var_epi32(lo, _mm512_sub_epi32(q, _mm512_set1_epi32(q0)), hi);
      } else {
        l = _mm512_i32gather_epi32(q, cl[r], 4);
      }
      _mm512_storeu_si512(lab[r] + i, l);
      const std::int32_t last = _mm_extract_epi32(_mm512_extracti32x4_epi32(b[r], 3), 3);
      kl[r] = last < kUnresolved ? std::min(kWin, x0 + 31 - key_column(x0 + 15, last)) : kWin;
    }
  }
  for (int r = 0; r < R; ++r) unresolved[r] += row_window_scalar(a[r], cl[r], o0, i, m, best[r], lab[r]);
}

}  // namespace surf2d::distance::detail

#endif  // SURF2D_EDT_X86_DISPATCH
