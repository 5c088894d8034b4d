#pragma once
// Internal interface of the dense labelled EDT (distance_field.h describes
// the algorithm). The EDT is split by layer, as OpenSubdiv keeps one file per
// kernel back-end:
//   distance_field.cpp  the public entry points: checks, the working grid, DistanceField
//   edt_bands.cpp       the banded algorithm: seeding, carries, column and row passes
//   edt_dispatch.cpp    which kernel path runs (CPU features, SURF2D_EDT_ISA)
//   edt_scalar.cpp      the portable kernels: the reference of each vector kernel, the
//                       exact envelope, and integer loops GCC clones for AVX2
//   edt_avx2.cpp        AVX2 kernels (row distances, row window)
//   edt_avx512.cpp      AVX-512 kernels (seeding, row distances, row window, 4-row groups)
// Every kernel path performs the same IEEE operations (no FMA contraction:
// every EDT file is compiled with -ffp-contract=off, see CMakeLists.txt) and
// the same integer comparisons, so every path gives the same output bit for bit.
// The vector kernels carry per-function target attributes rather than
// per-file -m flags: a file compiled with -mavx512f would also emit the
// inline helpers below and the std:: templates it uses for AVX-512, and the
// linker may keep that copy for the whole library.
// Not installed (detail/), included only by the EDT's own files.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "distance/distance_field.h"

#ifdef __linux__
#include <sys/mman.h>
#endif
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SURF2D_EDT_X86_DISPATCH 1
#endif
// Integer-only loops (identical results on every path) also get an AVX2 clone.
#if defined(SURF2D_EDT_X86_DISPATCH) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
#define SURF2D_EDT_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SURF2D_EDT_CLONES
#endif

namespace surf2d::distance::detail {

inline constexpr float kInf = std::numeric_limits<float>::infinity();
inline constexpr std::int32_t kFar = 1 << 30;      // "no seed" row sentinel offset (rows are < 2^24)
inline constexpr std::int32_t kFarDy = 1 << 29;    // column distances above this mean "no seed in this column"

// Windowed row pass: half-width of the window (|q - x| <= kWin, at most 127:
// the offset lives in the key's low 8 bits), the key of a column without a
// seed within 2047 rows (or outside the row), and the largest row distance
// that gets a real key (its square, shifted by 8, stays below 2^30).
inline constexpr int kWin = 112;
static_assert(kWin % 2 == 0 && kWin <= 126, "the vector scans go two offsets at a time; offsets fit in 8 bits");
inline constexpr std::int32_t kKeyFar = std::int32_t(1) << 30;
inline constexpr std::int32_t kKeyMaxDy = 2047;
// Rows the AVX-512 window pass takes at once (one loop exit per group of
// blocks instead of per block: the exits are data-dependent and mispredict).
inline constexpr int kRowGroup = 4;

// Seeding is conservative by this many pixels (rounding of the capsule bounds).
inline constexpr float kSeedEps = 1e-3f;

// floor / ceil of a float well inside the int range (no libm call without SSE4.1).
inline int ifloor(float x) {
  const int i = int(x);
  return i - (x < float(i) ? 1 : 0);
}
inline int iceil(float x) {
  const int i = int(x);
  return i + (x > float(i) ? 1 : 0);
}

// A segment's seeding capsule bounds in pixel coordinates (widened by the seed
// radius and kSeedEps); inv_dy = 1 / dy, or 0: use the box on every row.
struct SeedBox {
  float ylo, yhi, xlo, xhi, inv_dy;
};

// A segment in pixel coordinates (pixel centres at integers), ready for fast distances.
struct PixelSegment {
  float ax, ay, dx, dy, inv_len2;
};

inline float pixel_distance2(const PixelSegment& s, float x, float y) {
  const float px = x - s.ax, py = y - s.ay;
  float t = (px * s.dx + py * s.dy) * s.inv_len2;
  t = std::min(std::max(t, 0.f), 1.f);  // branch-free clamp
  const float ex = px - t * s.dx, ey = py - t * s.dy;
  return ex * ex + ey * ey;
}

// Segments in pixel coordinates as separate arrays (for gathers).
struct SegmentSoA {
  std::vector<float> ax, ay, dx, dy, il2;
  PixelSegment segment(std::size_t s) const { return {ax[s], ay[s], dx[s], dy[s], il2[s]}; }
};

// The capsule's bounding box (widened by the seed radius and kSeedEps).
inline SeedBox seed_box(const PixelSegment& q, float r) {
  const float y0 = std::min(q.ay, q.ay + q.dy) - r - kSeedEps, y1 = std::max(q.ay, q.ay + q.dy) + r + kSeedEps;
  const float x0 = std::min(q.ax, q.ax + q.dx) - r - kSeedEps, x1 = std::max(q.ax, q.ax + q.dx) + r + kSeedEps;
  // Per-row capsule intervals only pay off for segments long in x and not
  // (near-)horizontal; the others use their bounding box on every row.
  return {y0, y1, x0, x1, std::fabs(q.dy) < 1e-6f || std::fabs(q.dx) <= 2.f ? 0.f : 1.f / q.dy};
}

inline void capsule_row(const PixelSegment& q, const SeedBox& sb, int j, int W, float r, int& i0, int& i1) {
  // Conservative x interval of the capsule on row j (widened by kSeedEps).
  float xlo = sb.xlo, xhi = sb.xhi;
  if (sb.inv_dy != 0.f) {
    float t0 = (float(j) - r - q.ay) * sb.inv_dy, t1 = (float(j) + r - q.ay) * sb.inv_dy;
    if (t0 > t1) std::swap(t0, t1);
    t0 = std::clamp(t0, 0.f, 1.f);
    t1 = std::clamp(t1, 0.f, 1.f);
    xlo = std::min(q.ax + t0 * q.dx, q.ax + t1 * q.dx) - r - kSeedEps;
    xhi = std::max(q.ax + t0 * q.dx, q.ax + t1 * q.dx) + r + kSeedEps;
  }
  i0 = std::max(0, iceil(xlo));
  i1 = std::min(W - 1, ifloor(xhi));
}

// out[i] = pix * distance from pixel centre (x0 + i, y) to segment lab[i], for
// i < m (all labels >= 0). Every path performs the same IEEE operations in the
// same order (no contraction), so the results are identical bit for bit.
inline float pixel_distance(const SegmentSoA& S, std::int32_t l, float x, float y, float pix) {
  const float px = x - S.ax[l], py = y - S.ay[l];
  const float sdx = S.dx[l], sdy = S.dy[l];
  float t = (px * sdx + py * sdy) * S.il2[l];
  t = t > 0.f ? t : 0.f;
  t = t < 1.f ? t : 1.f;
  const float ex = px - t * sdx, ey = py - t * sdy;
  const float d2 = ex * ex + ey * ey;
#if defined(__SSE2__)
  return _mm_cvtss_f32(_mm_sqrt_ss(_mm_set_ss(d2))) * pix;  // no errno check
#else
  return std::sqrt(d2) * pix;
#endif
}

// Windowed row pass. Most pixels of a drawing lie within a few dozen pixels of
// a seed, so instead of the envelope (whose data-dependent pops mispredict)
// each pixel x scans the columns q = x, x +- 1, x +- 2, ... for the minimum of
// the integer key
//   key(x, q) = ((q - x)^2 + dy[q]^2) << 8 | (q - x + 128),
// stopping once (k + 1)^2 exceeds the best squared distance found: every
// column further away is then strictly worse. The key is exact (integers
// below 2^31), so the argmin is the exact nearest seed, ties going to the
// smaller q, and every code path (AVX-512, AVX2, scalar) gives the same
// result. Pixels whose nearest seed is more than kWin columns away keep a key
// >= kUnresolved and are taken from the envelope instead.
// `a` = keys_pad + kWin + 16: a[q] = dy[q]^2 << 8 (kKeyFar for dy > kKeyMaxDy
// and for q outside [0, n)), valid for q in [-kWin - 16, n + kWin + 16).
inline constexpr std::int32_t kUnresolved = std::int32_t((kWin + 1) * (kWin + 1)) << 8;

// The nearest column of a resolved key.
inline int key_column(int x, std::int32_t key) { return x + (key & 255) - 128; }

// Per-offset constants of the window scan: plus[k] / minus[k] are added to
// a[x + k] / a[x - k]; a lane is done once its key is below done[k].
struct WindowTables {
  alignas(64) std::int32_t plus[kWin + 2]{}, minus[kWin + 2]{}, done[kWin + 2]{};
  constexpr WindowTables() {
    for (int k = 0; k <= kWin + 1; ++k) {
      plus[k] = ((k * k) << 8) + 128 + k;
      minus[k] = ((k * k) << 8) + 128 - k;
      done[k] = ((k + 1) * (k + 1)) << 8;
    }
  }
};
inline constexpr WindowTables kWindow;

// One parabola of the lower envelope: F = f(v) + v^2 and the left end of its
// region, z = zn / zd exactly (zd > 0; the first parabola's is -inf).
struct Parabola {
  std::int64_t F, zn, zd;
  std::int32_t v, lab;
};

// The envelope's per-thread scratch (see row_envelope), reused row after row.
struct EnvelopeScratch {
  std::vector<Parabola> stack;
  std::vector<int> mark;  // parabola start marks, all <= mark_base
  int mark_base = 0;
};

// A value-initialised vector of n elements whose pages the kernel may back by
// transparent huge pages (fewer page faults on the first touch of a large raster).
// (The capacity is 2 MB larger, never touched, so that the huge pages can
// reach the end of the data; only the part before the first 2 MB boundary
// uses small pages.)
template <class T>
std::vector<T> big_vector(std::size_t n, T value) {
  std::vector<T> v;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::size_t kHuge = std::size_t(2) << 20;
  if (n * sizeof(T) >= 2 * kHuge) {
    v.reserve(n + kHuge / sizeof(T));
    const std::uintptr_t b = (reinterpret_cast<std::uintptr_t>(v.data()) + kHuge - 1) & ~std::uintptr_t(kHuge - 1);
    const std::uintptr_t e = (reinterpret_cast<std::uintptr_t>(v.data() + n) + kHuge - 1) & ~std::uintptr_t(kHuge - 1);
    if (e > b) (void)madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
  }
#endif
  v.resize(n, value);
  return v;
}

// Where transform_on writes: the window [x0, x0 + width) x [y0, y0 + height)
// of the working grid goes to `dist` / `lab` (row-major, `width` wide).
struct OutWindow {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  float* dist = nullptr;
  std::int32_t* lab = nullptr;
};

// The labelled EDT on the working grid `grid` (all segments are assumed to lie
// inside it); the window `out` of it is written (edt_bands.cpp).
void transform_on(const Grid& grid, const std::vector<Segment>& segments, const EdtOptions& options, OutWindow& out,
                  std::vector<float>& dist, std::vector<std::int32_t>& lab);

// ---- Kernels. Each has a portable form (edt_scalar.cpp) and, where it pays,
// AVX2 / AVX-512 forms (edt_avx2.cpp, edt_avx512.cpp), chosen once per
// transform by edt_kernels() (edt_dispatch.cpp).

// Seeding of one segment over the rows [jb0, jb1) of a band: every pixel of
// its capsule gets d2 = squared distance to it if that beats sd (strictly: the
// earlier segment keeps ties); first-touched pixels are appended to their
// row's list (columns; row t's list at lists + t * stride, cnt[t] long) and
// lower top[i] / raise bot[i], the column's seed rows. The vector path
// performs the same IEEE operations on each pixel and appends in the same
// order.
using SeedSegmentFn = void (*)(const PixelSegment& q, const SeedBox& sb, std::int32_t s, int jb0, int jb1, int W,
                               float r, float* sd, std::int32_t* sl, std::int32_t* lists, std::size_t stride,
                               std::int32_t* cnt, std::int32_t* top, std::int32_t* bot);
void seed_segment_scalar(const PixelSegment& q, const SeedBox& sb, std::int32_t s, int jb0, int jb1, int W, float r,
                         float* sd, std::int32_t* sl, std::int32_t* lists, std::size_t stride, std::int32_t* cnt,
                         std::int32_t* top, std::int32_t* bot);
void seed_segment_avx512(const PixelSegment& q, const SeedBox& sb, std::int32_t s, int jb0, int jb1, int W, float r,
                         float* sd, std::int32_t* sl, std::int32_t* lists, std::size_t stride, std::int32_t* cnt,
                         std::int32_t* top, std::int32_t* bot);

// out[i] = pix * distance from pixel centre (x0 + i, y) to segment lab[i], for
// i < m (all labels >= 0), with pixel_distance's operations.
using RowDistancesFn = void (*)(const SegmentSoA& S, const std::int32_t* lab, int x0, int m, float y, float pix,
                                float* out);
void row_distances_scalar(const SegmentSoA& S, const std::int32_t* lab, int x0, int m, float y, float pix, float* out);
void row_distances_avx2(const SegmentSoA& S, const std::int32_t* lab, int x0, int m, float y, float pix, float* out);
void row_distances_avx512(const SegmentSoA& S, const std::int32_t* lab, int x0, int m, float y, float pix, float* out);

// The windowed row pass over pixels [o0, o0 + m) of a row (keys `a`, column
// labels cl): best[i] = the minimal key of pixel o0 + i and lab[i] = cl[its
// column] (unresolved pixels: cl[o0 + i], to be replaced by the envelope's).
// Returns how many are unresolved. row_window_scalar starts at pixel o0 + i0
// (the vector kernels' tail).
using RowWindowFn = int (*)(const std::int32_t* a, const std::int32_t* cl, int o0, int m, std::int32_t* best,
                            std::int32_t* lab);
int row_window_scalar(const std::int32_t* a, const std::int32_t* cl, int o0, int i0, int m, std::int32_t* best,
                      std::int32_t* lab);
int row_window_avx2(const std::int32_t* a, const std::int32_t* cl, int o0, int m, std::int32_t* best,
                    std::int32_t* lab);
int row_window_avx512(const std::int32_t* a, const std::int32_t* cl, int o0, int m, std::int32_t* best,
                      std::int32_t* lab);
// kRowGroup rows at once (a[r], cl[r], best[r], lab[r]: row r's arrays as for
// RowWindowFn; unresolved[r]: its count).
using RowWindowGroupFn = void (*)(const std::int32_t* const* a, const std::int32_t* const* cl, int o0, int m,
                                  std::int32_t* const* best, std::int32_t* const* lab, int* unresolved);
void row_window_group_avx512(const std::int32_t* const* a, const std::int32_t* const* cl, int o0, int m,
                             std::int32_t* const* best, std::int32_t* const* lab, int* unresolved);

// The exact integer envelope of one row (edt_scalar.cpp; every path uses it
// for the pixels the window leaves unresolved, and for every row without AVX2).
bool row_envelope(const std::int32_t* dy, const std::int32_t* cl, int n, int o0, int o1, EnvelopeScratch& s,
                  std::int32_t* out_lab);
// a[q] = dy[q]^2 << 8, or kKeyFar beyond kKeyMaxDy, for q < n.
void row_keys(const std::int32_t* __restrict dy, int n, std::int32_t* __restrict a);
// Carries, one band: out = the running nearest seed; then the band's own extreme seed (row >= 0) replaces it.
void carry_step(const std::int32_t* __restrict row_in, const std::int32_t* __restrict lab_in,
                std::int32_t* __restrict row_out, std::int32_t* __restrict lab_out, std::int32_t* __restrict run_row,
                std::int32_t* __restrict run_lab, int m);
// Column pass, one row j across all columns: of the nearest seed at or above
// (row ra, label la) and at or below (rb, lb), the nearer (the upper on ties),
// as |dy| and label.
void column_row(const std::int32_t* __restrict ra, const std::int32_t* __restrict la,
                const std::int32_t* __restrict rb, const std::int32_t* __restrict lb, int W, std::int32_t j,
                std::int32_t* __restrict dy, std::int32_t* __restrict cl);

// The kernels of one transform. row_window / row_window_group are null where
// the path has none (scalar: the envelope takes every row; AVX2: single rows).
struct EdtKernels {
  SeedSegmentFn seed_segment = seed_segment_scalar;
  RowDistancesFn row_distances = row_distances_scalar;
  RowWindowFn row_window = nullptr;
  RowWindowGroupFn row_window_group = nullptr;
};
// The widest path the CPU has, or a narrower one named by SURF2D_EDT_ISA
// (read on every call; see edt_dispatch.cpp).
EdtKernels edt_kernels();

}  // namespace surf2d::distance::detail
