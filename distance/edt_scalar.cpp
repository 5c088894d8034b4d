// The EDT's portable kernels (detail/edt.h): the reference form of each
// vector kernel (seeding, row distances, row window), the exact integer
// envelope that every path falls back to, and the integer loops of the column
// pass that GCC clones for AVX2 (target_clones: identical results either way).
#include <algorithm>
#include <cstdint>

#include "distance/detail/edt.h"

namespace surf2d::distance::detail {

void seed_segment_scalar(const PixelSegment& q, const SeedBox& sb, std::int32_t s, int jb0, int jb1, int W, float r,
                         float* sd, std::int32_t* sl, std::int32_t* lists, std::size_t stride, std::int32_t* cnt,
                         std::int32_t* top, std::int32_t* bot) {
  const int j0 = std::max(jb0, iceil(sb.ylo)), j1 = std::min(jb1 - 1, ifloor(sb.yhi));
  for (int j = j0; j <= j1; ++j) {
    int i0, i1;
    capsule_row(q, sb, j, W, r, i0, i1);
    const std::int32_t base = std::int32_t(j - jb0) * W;
    const float y = float(j);
    std::int32_t* list = lists + std::size_t(j - jb0) * stride;
    std::int32_t& nt = cnt[j - jb0];
    for (int i = i0; i <= i1; ++i) {
      const float d2 = pixel_distance2(q, float(i), y);
      const std::int32_t k = base + i;
      const float old = sd[k];
      const std::int32_t ol = sl[k];
      const bool better = d2 < old;  // strict: the smaller index wins ties (buckets are in index order)
      const bool fresh = better & (ol < 0);
      list[nt] = i;
      nt += fresh ? 1 : 0;
      sd[k] = better ? d2 : old;
      sl[k] = better ? s : ol;
      top[i] = fresh && j < top[i] ? j : top[i];
      bot[i] = fresh && j > bot[i] ? j : bot[i];
    }
  }
}

void row_distances_scalar(const SegmentSoA& S, const std::int32_t* lab, int x0, int m, float y, float pix,
                          float* out) {
  for (int i = 0; i < m; ++i) out[i] = pixel_distance(S, lab[i], float(x0 + i), y, pix);
}

namespace {
// floor(n / d) for d > 0.
inline std::int64_t floor_div(std::int64_t n, std::int64_t d) {
  const std::int64_t q = n / d;
  return q - ((n % d != 0 && n < 0) ? 1 : 0);
}
}  // namespace

// 1-D lower envelope of parabolas (Felzenszwalb & Huttenlocher 2012) along one
// row: f[q] = dy[q]^2 (skipped where dy[q] > kFarDy). Writes, for q in
// [o0, o1), out_lab[q - o0] = cl[argmin_p (q - p)^2 + f[p]]; returns false
// (and writes nothing) when the row has no seed at all. O(n), in exact
// integer arithmetic (intersections as fractions, compared by 128-bit cross
// products), so that ties go to the left-most column exactly as in
// row_window: both passes give the same answer for every pixel. Used for
// the pixels row_window leaves unresolved, and for every row on CPUs
// without AVX2 (where it is the faster of the two).
bool row_envelope(const std::int32_t* dy, const std::int32_t* cl, int n, int o0, int o1, EnvelopeScratch& s,
                  std::int32_t* out_lab) {
  Parabola* P = s.stack.data();
  int q = 0;
  while (q < n && dy[q] > kFarDy) ++q;
  if (q == n) return false;
  int k = 0;
  P[0] = {std::int64_t(dy[q]) * dy[q] + std::int64_t(q) * q, -1, 0, q, cl[q]};  // zd == 0: -inf
  for (++q; q < n; ++q) {
    const std::int32_t d = dy[q];
    if (d > kFarDy) continue;
    const std::int64_t Fq = std::int64_t(d) * d + std::int64_t(q) * q;  // < 2^49
    std::int64_t sn, sd;
    for (;;) {  // pop while the intersection with the top, sn / sd, is at or left of the top's start
      sn = Fq - P[k].F;
      sd = 2 * std::int64_t(q - P[k].v);
      if (P[k].zd == 0 || __int128(sn) * P[k].zd > __int128(P[k].zn) * sd) break;
      --k;
    }
    P[++k] = {Fq, sn, sd, q, cl[q]};
  }
  // Parabola t owns the q with z[t] < q <= z[t + 1] (a pixel on a boundary
  // goes to the left parabola: the left-most column on ties): mark where
  // each starts (the first q > z[t], clamped to the window; a later parabola
  // overwrites an empty earlier one), then a running max gives every pixel
  // its parabola. Marks are stored as base + t with base above every earlier
  // row's marks, so the array never needs clearing.
  const int m = o1 - o0;
  int* mark = s.mark.data();
  if (s.mark_base > (1 << 30)) {
    std::fill(s.mark.begin(), s.mark.end(), 0);
    s.mark_base = 0;
  }
  const int base = s.mark_base;
  for (int t = 1; t <= k; ++t) {
    const std::int64_t f = std::clamp(floor_div(P[t].zn, P[t].zd), std::int64_t(o0) - 1, std::int64_t(o1));
    mark[f + 1 - o0] = base + t;
  }
  int cur = base;
  for (int i = 0; i < m; ++i) {
    cur = std::max(cur, mark[i]);
    out_lab[i] = P[cur - base].lab;
  }
  s.mark_base = base + k + 1;
  return true;
}

SURF2D_EDT_CLONES void row_keys(const std::int32_t* __restrict dy, int n, std::int32_t* __restrict a) {
  for (int q = 0; q < n; ++q) {
    const std::int32_t d = dy[q];
    a[q] = d <= kKeyMaxDy ? (d * d) << 8 : kKeyFar;
  }
}

namespace {
inline std::int32_t window_key_scalar(const std::int32_t* a, int x) {
  std::int32_t b = a[x] + 128;
  if (b < (1 << 8)) return b;
  for (int k = 1; k <= kWin; ++k) {
    const std::int32_t c = (k * k) << 8;
    b = std::min(b, a[x + k] + (c + 128 + k));
    b = std::min(b, a[x - k] + (c + 128 - k));
    if (b < (((k + 1) * (k + 1)) << 8)) break;
  }
  return b;
}
}  // namespace

int row_window_scalar(const std::int32_t* a, const std::int32_t* cl, int o0, int i0, int m, std::int32_t* best,
                      std::int32_t* lab) {
  int unresolved = 0;
  for (int i = i0; i < m; ++i) {
    const std::int32_t k = window_key_scalar(a, o0 + i);
    best[i] = k;
    const bool u = k >= kUnresolved;
    unresolved += u ? 1 : 0;
    lab[i] = cl[u ? o0 + i : key_column(o0 + i, k)];
  }
  return unresolved;
}

// Carries, one band: out = the running nearest seed; then the band's own extreme seed (row >= 0) replaces it.
SURF2D_EDT_CLONES void carry_step(const std::int32_t* __restrict row_in, const std::int32_t* __restrict lab_in,
                                  std::int32_t* __restrict row_out, std::int32_t* __restrict lab_out,
                                  std::int32_t* __restrict run_row, std::int32_t* __restrict run_lab, int m) {
  for (int i = 0; i < m; ++i) {
    row_out[i] = run_row[i];
    lab_out[i] = run_lab[i];
    const bool has = row_in[i] >= 0;
    run_row[i] = has ? row_in[i] : run_row[i];
    run_lab[i] = has ? lab_in[i] : run_lab[i];
  }
}

// Column pass, one row j across all columns: of the nearest seed at or above
// (row ra, label la) and at or below (rb, lb), the nearer (the upper on ties),
// as |dy| and label.
SURF2D_EDT_CLONES void column_row(const std::int32_t* __restrict ra, const std::int32_t* __restrict la,
                                  const std::int32_t* __restrict rb, const std::int32_t* __restrict lb, int W,
                                  std::int32_t j, std::int32_t* __restrict dy, std::int32_t* __restrict cl) {
  for (int i = 0; i < W; ++i) {
    const std::int32_t du = j - ra[i], dd = rb[i] - j;
    const bool up = du <= dd;
    dy[i] = up ? du : dd;
    cl[i] = up ? la[i] : lb[i];
  }
}

}  // namespace surf2d::distance::detail
