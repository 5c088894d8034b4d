#include "distance/distance_field.h"

#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>
#include <string>

#include "core/errors.h"
#include "core/parallel.h"

#ifdef __linux__
#include <sys/mman.h>
#endif
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SURF2D_EDT_X86_DISPATCH 1
#include <immintrin.h>
#endif
// Integer-only loops (identical results on every path) also get an AVX2 clone.
// GCC 12's AVX-512 intrinsics start from _mm512_undefined_*() and trip
// -Wmaybe-uninitialized (GCC bug 105593): a false positive.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#if defined(SURF2D_EDT_X86_DISPATCH) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
#define SURF2D_EDT_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SURF2D_EDT_CLONES
#endif


namespace surf2d::distance {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::int32_t kFar = 1 << 30;      // "no seed" row sentinel offset (rows are < 2^24)
constexpr std::int32_t kFarDy = 1 << 29;    // column distances above this mean "no seed in this column"

// Windowed row pass: half-width of the window (|q - x| <= kWin, at most 127:
// the offset lives in the key's low 8 bits), the key of a column without a
// seed within 2047 rows (or outside the row), and the largest row distance
// that gets a real key (its square, shifted by 8, stays below 2^30).
constexpr int kWin = 112;
static_assert(kWin % 2 == 0 && kWin <= 126, "the vector scans go two offsets at a time; offsets fit in 8 bits");
constexpr std::int32_t kKeyFar = std::int32_t(1) << 30;
constexpr std::int32_t kKeyMaxDy = 2047;
// Rows the AVX-512 window pass takes at once (one loop exit per group of
// blocks instead of per block: the exits are data-dependent and mispredict).
constexpr int kRowGroup = 4;
// Offset (int32s: 208 bytes) between the starts of the band arrays (see init_scratch).
constexpr std::size_t kStagger = 52;

// Seeding is conservative by this many pixels (rounding of the capsule bounds).
constexpr float kSeedEps = 1e-3f;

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

void check_grid(const Grid& grid, const char* fn) {
  if (grid.width <= 0 || grid.height <= 0 || !(grid.pixel > 0) || !std::isfinite(grid.pixel) ||
      !std::isfinite(grid.origin.x) || !std::isfinite(grid.origin.y))
    throw ArgumentError(std::string(fn) + ": grid must have width, height >= 1 and a finite pixel size > 0 (got " +
                        std::to_string(grid.width) + " x " + std::to_string(grid.height) + ", pixel " +
                        std::to_string(grid.pixel) + ")");
  if (double(grid.width) * grid.height > 2.0e9 || grid.width > (1 << 24) || grid.height > (1 << 24))
    throw ArgumentError(std::string(fn) + ": grid of " + std::to_string(grid.width) + " x " +
                        std::to_string(grid.height) + " pixels is too large for a dense field; use SparseDistanceField");
}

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

}  // namespace

Grid grid_covering(const Box2& box, double pixel) {
  if (box.empty() || !(pixel > 0) || !std::isfinite(pixel))
    throw ArgumentError("grid_covering: need a non-empty box and a finite pixel size > 0");
  Grid g;
  g.origin = {box.x0, box.y0};
  g.pixel = pixel;
  g.width = std::max(1, int(std::ceil((box.x1 - box.x0) / pixel)));
  g.height = std::max(1, int(std::ceil((box.y1 - box.y0) / pixel)));
  return g;
}

DistanceField::DistanceField(Grid grid, std::vector<Segment> segments, std::vector<float> distance,
                             std::vector<std::int32_t> labels)
    : grid_(grid), segments_(std::move(segments)), distance_(std::move(distance)), labels_(std::move(labels)) {
  const std::size_t n = std::size_t(grid_.width) * std::size_t(grid_.height);
  if (distance_.size() != n || labels_.size() != n)
    throw ArgumentError("DistanceField: distance and label arrays must have width * height = " + std::to_string(n) +
                        " entries");
}

double DistanceField::far_distance() const { return std::numeric_limits<double>::infinity(); }

int DistanceField::label(Vec2 p) const {
  const Box2 b = grid_.box();
  if (!(p.x >= b.x0 && p.x <= b.x1 && p.y >= b.y0 && p.y <= b.y1) || segments_.empty()) return -1;
  const double u = (p.x - grid_.origin.x) / grid_.pixel - 0.5, v = (p.y - grid_.origin.y) / grid_.pixel - 0.5;
  const int i0 = std::clamp(int(std::floor(u)), 0, grid_.width - 1), j0 = std::clamp(int(std::floor(v)), 0, grid_.height - 1);
  const int i1 = std::min(i0 + 1, grid_.width - 1), j1 = std::min(j0 + 1, grid_.height - 1);
  const int cand[4] = {label_at(i0, j0), label_at(i1, j0), label_at(i0, j1), label_at(i1, j1)};
  int best = -1;
  double bd = 0;
  for (int l : cand) {
    if (l < 0) continue;
    const Vec2 q = closest_point(segments_[l], p).point;
    const double d = dot(p - q, p - q);
    if (best < 0 || d < bd || (d == bd && l < best)) { best = l; bd = d; }
  }
  return best;
}

double DistanceField::interpolated_distance(Vec2 p) const {
  const double u = std::clamp((p.x - grid_.origin.x) / grid_.pixel - 0.5, 0.0, double(grid_.width - 1));
  const double v = std::clamp((p.y - grid_.origin.y) / grid_.pixel - 0.5, 0.0, double(grid_.height - 1));
  const int i0 = std::min(int(u), grid_.width - 1), j0 = std::min(int(v), grid_.height - 1);
  const int i1 = std::min(i0 + 1, grid_.width - 1), j1 = std::min(j0 + 1, grid_.height - 1);
  const double fu = u - i0, fv = v - j0;
  return (1 - fv) * ((1 - fu) * distance_at(i0, j0) + fu * distance_at(i1, j0)) +
         fv * ((1 - fu) * distance_at(i0, j1) + fu * distance_at(i1, j1));
}

namespace {

// Where transform_on writes: the window [x0, x0 + width) x [y0, y0 + height)
// of the working grid goes to `dist` / `lab` (row-major, `width` wide).
struct OutWindow {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  float* dist = nullptr;
  std::int32_t* lab = nullptr;
};

// Rows per band: about 32k pixels per band so that the band's scratch stays in
// L2 (1 to 64 rows, at most the height).
int band_shift(int W) {
  int k = 0;
  while (k < 6 && (2 << k) * std::max(W, 1) <= 32768) ++k;
  return k;  // 2^k rows: the largest power of two <= clamp(32768 / W, 1, 64)
}
int band_rows(int W, int H) { return std::min(H, 1 << band_shift(W)); }

// An uninitialised array (no first-touch pass; pages are faulted in by the threads that write them).
std::unique_ptr<std::int32_t[]> raw_array(std::size_t n) { return std::unique_ptr<std::int32_t[]>(new std::int32_t[n]); }

// One parabola of the lower envelope: F = f(v) + v^2 and the left end of its
// region, z = zn / zd exactly (zd > 0; the first parabola's is -inf).
struct Parabola {
  std::int64_t F, zn, zd;
  std::int32_t v, lab;
};

// Per-thread scratch, reused band after band. The "sparse" buffers (seed
// distances / labels) are restored to their initial state after each band.
struct Scratch {
  // Seeding.
  std::vector<float> sd;          // band: best squared seed distance so far (init: just above r^2)
  std::vector<std::int32_t> sl;   // band: its segment (init -1)
  std::unique_ptr<std::int32_t[]> touched;  // band: per row the first-touched columns (rows of W + 16)
  std::vector<std::int32_t> touched_count;  // per band row
  // Column and row passes.
  std::unique_ptr<std::int32_t[]> dy;  // band: |row distance| to the column's nearest seed
  std::unique_ptr<std::int32_t[]> cl;  // band: label of that seed
  std::vector<std::int32_t> run_row, run_lab;    // per column: the nearest seed at or above the current row
  std::vector<std::int32_t> run_row2, run_lab2;  // per column: the nearest seed at or below it
  // Per seed of the band: the next seed below in its column (row, label).
  std::vector<std::int32_t> next_row, next_lab;
  std::vector<Parabola> stack;
  std::vector<int> mark;  // parabola start marks (see row_envelope), all <= mark_base
  int mark_base = 0;
  // Windowed row pass (see row_window): padded column keys, per-pixel best keys, fallback labels.
  std::vector<std::int32_t> keys_pad, best, fallback;  // keys_pad, best: kRowGroup rows of key_stride / W + 16
};

// The scratch of one for_range chunk. Each thread keeps its scratch between
// calls (up to kCachedScratch band pixels) so that repeated transforms do not
// allocate and page-fault it in again; it is re-initialised unless the last
// chunk that used it finished cleanly with the same sizes and seed radius.
// A thread runs one chunk at a time (chunks never wait on other TBB work).
constexpr std::size_t kCachedScratch = std::size_t(1) << 20;

void init_scratch(Scratch& s, std::size_t bw, int W, float r2_init) {
  s.sd.assign(bw, r2_init);
  s.sl.assign(bw, -1);
  s.touched = raw_array(bw + 16 * (bw / std::size_t(W)));
  s.touched_count.assign(bw / std::size_t(W), 0);
  // The sweeps stream the seed raster, dy, cl and the run arrays at the same
  // index: start each at a different offset within a 4 KB page, or every
  // load would falsely wait on the store to the same page offset (4K aliasing).
  s.dy = raw_array(bw + kStagger);
  s.cl = raw_array(bw + 2 * kStagger + 32);  // (+32: row_window_avx512 may load up to 31 entries past a row)
  std::fill(s.cl.get() + 2 * kStagger + bw, s.cl.get() + 2 * kStagger + bw + 32, -1);
  s.run_row.resize(W + 3 * kStagger);
  s.run_lab.resize(W + 4 * kStagger);
  s.run_row2.resize(W + 5 * kStagger);
  s.run_lab2.resize(W + 6 * kStagger);
  s.stack.resize(W + 2);
  s.mark.assign(W + 2, 0);
  s.mark_base = 0;
  s.keys_pad.assign(kRowGroup * (std::size_t(W) + 2 * kWin + 32), kKeyFar);
  s.best.resize(kRowGroup * (std::size_t(W) + 16));
  s.fallback.resize(std::size_t(W) + 16);
}

class ScratchLease {
 public:
  ScratchLease(std::size_t bw, int W, float r2_init) {
    Cache& c = cache();
    if (bw <= kCachedScratch && !c.busy) {
      cached_ = true;
      c.busy = true;
      if (!c.clean || c.bw != bw || c.W != W || c.r2_init != r2_init) {
        c.clean = false;
        init_scratch(c.s, bw, W, r2_init);
        c.bw = bw;
        c.W = W;
        c.r2_init = r2_init;
      }
      c.clean = false;  // until the chunk completes
    } else {
      init_scratch(own_, bw, W, r2_init);
    }
  }
  ~ScratchLease() {
    if (!cached_) return;
    Cache& c = cache();
    c.busy = false;
    c.clean = std::uncaught_exceptions() == 0;
  }
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;
  Scratch& get() { return cached_ ? cache().s : own_; }

 private:
  struct Cache {
    Scratch s;
    std::size_t bw = 0;
    int W = 0;
    float r2_init = 0;
    bool clean = false, busy = false;
  };
  static Cache& cache() {
    thread_local Cache c;
    return c;
  }
  bool cached_ = false;
  Scratch own_;
};

// Which vector path the hand-written kernels take: the widest the CPU has,
// or a narrower one named by the environment variable SURF2D_EDT_ISA
// ("scalar", "avx2", "avx512"; any other value, or none: the widest; read on
// every transform, never wider than the CPU allows). Every path gives the
// same result bit for bit; the variable exists so that tests can prove it.
enum class EdtIsa { kScalar, kAvx2, kAvx512 };

EdtIsa edt_isa() {
  EdtIsa best = EdtIsa::kScalar;
#if defined(SURF2D_EDT_X86_DISPATCH)
  if (__builtin_cpu_supports("avx512f")) best = EdtIsa::kAvx512;
  else if (__builtin_cpu_supports("avx2")) best = EdtIsa::kAvx2;
#endif
  if (const char* want = std::getenv("SURF2D_EDT_ISA")) {
    const std::string w = want;
    const EdtIsa asked = w == "scalar" ? EdtIsa::kScalar : w == "avx2" ? EdtIsa::kAvx2 : EdtIsa::kAvx512;
    best = std::min(best, asked);
  }
  return best;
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

// Seeding of one segment over the rows [jb0, jb1) of a band: every pixel of
// its capsule gets d2 = squared distance to it if that beats sd (strictly: the
// earlier segment keeps ties); first-touched pixels are appended to their
// row's list (columns; row t's list at lists + t * stride, cnt[t] long) and
// lower top[i] / raise bot[i], the column's seed rows. The vector path
// performs the same IEEE operations on each pixel and appends in the same
// order.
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

#if defined(SURF2D_EDT_X86_DISPATCH)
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
#endif

// After a band's seeding: its seeds row by row (columns, labels, row starts
// rs), and the seeding scratch restored for the next band.
__attribute__((noinline)) void collect_seeds(const std::int32_t* __restrict lists, std::size_t stride,
                                             const std::int32_t* __restrict cnt, int R, int W, float r2_init,
                                             float* __restrict sd, std::int32_t* __restrict sl,
                                             std::vector<std::int32_t>& cols, std::vector<std::int32_t>& labs,
                                             std::vector<std::int32_t>& rs) {
  std::int32_t n = 0;
  for (int t = 0; t < R; ++t) n += cnt[t];
  cols.resize(std::size_t(n));
  labs.resize(std::size_t(n));
  rs.resize(std::size_t(R) + 1);
  std::int32_t* __restrict c = cols.data();
  std::int32_t* __restrict l = labs.data();
  std::int32_t m = 0;
  for (int t = 0; t < R; ++t) {
    rs[t] = m;
    const std::int32_t* list = lists + std::size_t(t) * stride;
    for (std::int32_t e = 0; e < cnt[t]; ++e, ++m) {
      const std::int32_t i = list[e];
      const std::size_t k = std::size_t(t) * W + i;
      c[m] = i;
      l[m] = sl[k];
      sd[k] = r2_init;
      sl[k] = -1;
    }
  }
  rs[R] = m;
}

using SeedSegmentFn = void (*)(const PixelSegment&, const SeedBox&, std::int32_t, int, int, int, float, float*,
                               std::int32_t*, std::int32_t*, std::size_t, std::int32_t*, std::int32_t*, std::int32_t*);

SeedSegmentFn pick_seed_segment() {
#if defined(SURF2D_EDT_X86_DISPATCH)
  if (edt_isa() == EdtIsa::kAvx512) return seed_segment_avx512;
#endif
  return seed_segment_scalar;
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

void row_distances_scalar(const SegmentSoA& S, const std::int32_t* lab, int x0, int m, float y, float pix,
                          float* out) {
  for (int i = 0; i < m; ++i) out[i] = pixel_distance(S, lab[i], float(x0 + i), y, pix);
}

#if defined(SURF2D_EDT_X86_DISPATCH)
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
#endif

using RowDistancesFn = void (*)(const SegmentSoA&, const std::int32_t*, int, int, float, float, float*);

RowDistancesFn pick_row_distances() {
#if defined(SURF2D_EDT_X86_DISPATCH)
  const EdtIsa isa = edt_isa();
  if (isa == EdtIsa::kAvx512) return row_distances_avx512;
  if (isa == EdtIsa::kAvx2) return row_distances_avx2;
#endif
  return row_distances_scalar;
}

// floor(n / d) for d > 0.
inline std::int64_t floor_div(std::int64_t n, std::int64_t d) {
  const std::int64_t q = n / d;
  return q - ((n % d != 0 && n < 0) ? 1 : 0);
}

// 1-D lower envelope of parabolas (Felzenszwalb & Huttenlocher 2012) along one
// row: f[q] = dy[q]^2 (skipped where dy[q] > kFarDy). Writes, for q in
// [o0, o1), out_lab[q - o0] = cl[argmin_p (q - p)^2 + f[p]]; returns false
// (and writes nothing) when the row has no seed at all. O(n), in exact
// integer arithmetic (intersections as fractions, compared by 128-bit cross
// products), so that ties go to the left-most column exactly as in
// row_window: both passes give the same answer for every pixel. Used for
// the pixels row_window leaves unresolved, and for every row on CPUs
// without AVX2 (where it is the faster of the two).
bool row_envelope(const std::int32_t* dy, const std::int32_t* cl, int n, int o0, int o1, Scratch& s,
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
constexpr std::int32_t kUnresolved = std::int32_t((kWin + 1) * (kWin + 1)) << 8;

SURF2D_EDT_CLONES void row_keys(const std::int32_t* __restrict dy, int n, std::int32_t* __restrict a) {
  for (int q = 0; q < n; ++q) {
    const std::int32_t d = dy[q];
    a[q] = d <= kKeyMaxDy ? (d * d) << 8 : kKeyFar;
  }
}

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

// The nearest column of a resolved key.
inline int key_column(int x, std::int32_t key) { return x + (key & 255) - 128; }

// For i in [i0, m): best[i] = the minimal key of pixel o0 + i and lab[i] =
// cl[its column] (unresolved pixels: cl[o0 + i], to be replaced). Returns how
// many are unresolved.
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

// Per-offset constants of the window scan: plus[k] / minus[k] are added to
// a[x + k] / a[x - k]; a lane is done once its key is below done[k].
struct WindowTables {
  alignas(64) std::int32_t plus[kWin + 2], minus[kWin + 2], done[kWin + 2];
  WindowTables() {
    for (int k = 0; k <= kWin + 1; ++k) {
      plus[k] = ((k * k) << 8) + 128 + k;
      minus[k] = ((k * k) << 8) + 128 - k;
      done[k] = ((k + 1) * (k + 1)) << 8;
    }
  }
};
const WindowTables kWindow;

#if defined(SURF2D_EDT_X86_DISPATCH)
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

using RowWindowGroupFn = void (*)(const std::int32_t* const*, const std::int32_t* const*, int, int,
                                  std::int32_t* const*, std::int32_t* const*, int*);

__attribute__((target("avx2"))) inline __m256i ld(const std::int32_t* q) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q));
}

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
#endif

using RowWindowFn = int (*)(const std::int32_t*, const std::int32_t*, int, int, std::int32_t*, std::int32_t*);

RowWindowGroupFn pick_row_window_group() {
#if defined(SURF2D_EDT_X86_DISPATCH)
  if (edt_isa() == EdtIsa::kAvx512) return row_window_group_avx512;
#endif
  return nullptr;
}

RowWindowFn pick_row_window() {
#if defined(SURF2D_EDT_X86_DISPATCH)
  const EdtIsa isa = edt_isa();
  if (isa == EdtIsa::kAvx512) return row_window_avx512;
  if (isa == EdtIsa::kAvx2) return row_window_avx2;
#endif
  return nullptr;  // scalar: the envelope for every row (faster than a scalar window scan)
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

// The labelled EDT on the working grid `grid` (all segments are assumed to lie
// inside it); the window `out` of it is written.
void transform_on(const Grid& grid, const std::vector<Segment>& segments, const EdtOptions& options, OutWindow& out,
                  std::vector<float>& dist, std::vector<std::int32_t>& lab) {
  const int W = grid.width, H = grid.height;
  // Parallel loops (core/parallel.h) run one task per `grain` indices
  // (Chunks::Grain): the bands' work varies with the drawing, and with few,
  // large chunks one thread would wait for the other.
  const int threads = options.threads;
  const bool par = threads != 1;
  // The output arrays (unless reused) are allocated and their pages faulted in
  // by other threads while this one seeds.
  const std::size_t N = std::size_t(out.width) * std::size_t(out.height);
  auto alloc_dist = [&] {
    if (dist.size() != N) dist = big_vector<float>(N, 0.f);
  };
  auto alloc_lab = [&] {
    if (lab.size() != N) lab = big_vector<std::int32_t>(N, 0);
  };
  tbb::task_group alloc_tasks;
  struct WaitGuard {  // never leave with allocation tasks running
    tbb::task_group& g;
    bool done = false;
    ~WaitGuard() {
      if (!done) try { g.wait(); } catch (...) {}
    }
  } alloc_guard{alloc_tasks};
  if (par) {
    alloc_tasks.run(alloc_dist);
    alloc_tasks.run(alloc_lab);
  }
  const int ow = out.width;

  // Segments in pixel coordinates (also as arrays, for the distance pass),
  // their seeding boxes and the bands they touch (parallel over segments).
  const std::size_t ns = segments.size();
  const int B = band_rows(W, H), bshift = band_shift(W);  // band of row j: j >> bshift (B < 2^bshift only when there is one band)
  const float r = float(options.seed_radius), r2 = r * r;
  const float r2_init = std::nextafter(r2, kInf);  // "no seed yet": any d2 <= r2 beats it
  const int nbands = (H + B - 1) / B;
  const double inv = 1.0 / grid.pixel;
  std::vector<std::int32_t> band_lo(ns), band_hi(ns);  // band_lo > band_hi: outside the grid
  SegmentSoA soa;
  for (auto* v : {&soa.ax, &soa.ay, &soa.dx, &soa.dy, &soa.il2}) v->resize(ns);
  for_range(threads, int(ns), 4096, [&](int s0, int s1) {
    for (int s = s0; s < s1; ++s) {
      const double ax = (segments[s].a.x - grid.origin.x) * inv - 0.5, ay = (segments[s].a.y - grid.origin.y) * inv - 0.5;
      const double bx = (segments[s].b.x - grid.origin.x) * inv - 0.5, by = (segments[s].b.y - grid.origin.y) * inv - 0.5;
      const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
      const PixelSegment q{float(ax), float(ay), float(dx), float(dy), l2 > 0 ? float(1.0 / l2) : 0.f};
      soa.ax[s] = q.ax;
      soa.ay[s] = q.ay;
      soa.dx[s] = q.dx;
      soa.dy[s] = q.dy;
      soa.il2[s] = q.inv_len2;
      const SeedBox sb = seed_box(q, r);
      const bool outside = sb.yhi < 0 || sb.ylo > H - 1 || sb.xhi < 0 || sb.xlo > W - 1;
      band_lo[s] = outside ? 1 : std::max(0, ifloor(sb.ylo) >> bshift);  // (floor division: no idiv per segment)
      band_hi[s] = outside ? 0 : std::min(nbands - 1, iceil(sb.yhi) >> bshift);
    }
  }, Chunks::Grain);
  // Segments bucketed by band, in index order (a counting sort).
  std::vector<std::int32_t> bucket_start(std::size_t(nbands) + 1, 0);
  for (std::size_t s = 0; s < ns; ++s)
    for (int b = band_lo[s]; b <= band_hi[s]; ++b) ++bucket_start[std::size_t(b) + 1];
  for (int b = 0; b < nbands; ++b) bucket_start[std::size_t(b) + 1] += bucket_start[b];
  std::vector<std::int32_t> bucket(std::size_t(bucket_start[nbands]));
  {
    std::vector<std::int32_t> fill(bucket_start.begin(), bucket_start.end() - 1);
    for (std::size_t s = 0; s < ns; ++s)
      for (int b = band_lo[s]; b <= band_hi[s]; ++b) bucket[std::size_t(fill[b]++)] = std::int32_t(s);
  }

  const std::size_t bw = std::size_t(B) * W;

  // 1. Seeding, parallel over bands: per band the list of seeds (local index
  // r * W + i, label), and per column its top-most and bottom-most seed.
  std::vector<std::vector<std::int32_t>> seed_col(nbands), seed_lab(nbands), seed_rows(nbands);
  // (Uninitialised: every entry is written before it is read, by the thread that uses it.)
  const std::size_t nbw = std::size_t(nbands) * W;
  const auto top_row = raw_array(nbw), top_lab = raw_array(nbw), bot_row = raw_array(nbw), bot_lab = raw_array(nbw);
  const SeedSegmentFn seed_segment = pick_seed_segment();
  for_range(threads, nbands, 1, [&](int bb0, int bb1) {
    ScratchLease lease(bw, W, r2_init);
    Scratch& sc = lease.get();
    float* sd = sc.sd.data();
    std::int32_t* sl = sc.sl.data();
    std::int32_t* tr_ = sc.touched.get();
    for (int b = bb0; b < bb1; ++b) {
      const int jb0 = b * B, jb1 = std::min(H, jb0 + B);
      // Per column the top-most and bottom-most seed (rows; seeding keeps them
      // up to date), then their labels, once the band's labels are final.
      std::int32_t *tr = top_row.get() + std::size_t(b) * W, *tl = top_lab.get() + std::size_t(b) * W;
      std::int32_t *br = bot_row.get() + std::size_t(b) * W, *bl = bot_lab.get() + std::size_t(b) * W;
      std::fill(tr, tr + W, std::numeric_limits<std::int32_t>::max());
      std::fill(br, br + W, -1);
      std::int32_t* cnt = sc.touched_count.data();
      std::fill(cnt, cnt + (jb1 - jb0), 0);
      const std::size_t stride = std::size_t(W) + 16;
      for (std::int32_t n = bucket_start[b]; n < bucket_start[std::size_t(b) + 1]; ++n) {
        const std::int32_t s = bucket[std::size_t(n)];
        const PixelSegment q = soa.segment(s);
        seed_segment(q, seed_box(q, r), s, jb0, jb1, W, r, sd, sl, tr_, stride, cnt, tr, br);
      }
      for (int i = 0; i < W; ++i) {
        const bool has = br[i] >= 0;
        tl[i] = has ? sl[std::size_t(tr[i] - jb0) * W + i] : -1;
        bl[i] = has ? sl[std::size_t(br[i] - jb0) * W + i] : -1;
        tr[i] = has ? tr[i] : -1;
      }
      // The seeds row by row with their labels; the scratch reset.
      collect_seeds(tr_, stride, cnt, jb1 - jb0, W, r2_init, sd, sl, seed_col[b], seed_lab[b], seed_rows[b]);
    }
  }, Chunks::Grain);

  // 2. Carries: per band and column, the nearest seed above the band (row, label)
  // and below it. O(nbands * W).
  const auto above_row = raw_array(nbw), above_lab = raw_array(nbw), below_row = raw_array(nbw),
             below_lab = raw_array(nbw);
  for_range(threads, W, 256, [&](int x0, int x1) {
    const int m = x1 - x0;
    std::vector<std::int32_t> run_row(m, -kFar), run_lab(m, -1);
    for (int b = 0; b < nbands; ++b) {
      const std::size_t o = std::size_t(b) * W + x0;
      carry_step(bot_row.get() + o, bot_lab.get() + o, above_row.get() + o, above_lab.get() + o, run_row.data(),
                 run_lab.data(), m);
    }
    std::fill(run_row.begin(), run_row.end(), kFar);
    std::fill(run_lab.begin(), run_lab.end(), -1);
    for (int b = nbands - 1; b >= 0; --b) {
      const std::size_t o = std::size_t(b) * W + x0;
      carry_step(top_row.get() + o, top_lab.get() + o, below_row.get() + o, below_lab.get() + o, run_row.data(),
                 run_lab.data(), m);
    }
  }, Chunks::Grain);

  // 3. Per band (parallel): vertical nearest seed per column (down and up
  // sweeps across all columns at once, started from the carries), then per row
  // the lower envelope of parabolas along x with the exact distances.
  const float pix = float(grid.pixel);
  const RowDistancesFn row_dist = pick_row_distances();
  const RowWindowFn row_window = pick_row_window();
  const RowWindowGroupFn row_window_group = pick_row_window_group();
  if (par) {
    alloc_guard.done = true;
    alloc_tasks.wait();
  } else {
    alloc_dist();
    alloc_lab();
  }
  out.dist = dist.data();
  out.lab = lab.data();
  const int ob0 = out.y0 / B, ob1 = (out.y0 + out.height - 1) / B + 1;  // bands touching the window
  for_range(threads, ob1 - ob0, 1, [&](int bb0, int bb1) {
    ScratchLease lease(bw, W, r2_init);
    Scratch& sc = lease.get();
    std::int32_t* dyb = sc.dy.get() + kStagger;
    std::int32_t* clb = sc.cl.get() + 2 * kStagger;
    std::int32_t* rr = sc.run_row.data() + 3 * kStagger;
    std::int32_t* rl = sc.run_lab.data() + 4 * kStagger;
    for (int b = ob0 + bb0; b < ob0 + bb1; ++b) {
      const int jb0 = b * B, jb1 = std::min(H, jb0 + B);
      // Column pass. The band's seeds come by row; one backward pass over
      // them gives each seed the next seed below it in its column and each
      // column its first seed in the band (or the carry from below); then row
      // by row: the nearest seed at or above (the state rr, rl, started from
      // the carry from above) and at or below (rr2, rl2), updated only at the
      // row's seeds, give every column's |dy| and label. No per-pixel
      // intermediate: O(W) per row plus O(1) per seed.
      const int R = jb1 - jb0;
      const std::int32_t *rs = seed_rows[b].data(), *scol = seed_col[b].data(), *slb = seed_lab[b].data();
      const std::size_t ns_b = seed_col[b].size();
      if (sc.next_row.size() < ns_b) {
        sc.next_row.resize(ns_b);
        sc.next_lab.resize(ns_b);
      }
      std::int32_t *nr = sc.next_row.data(), *nl = sc.next_lab.data();
      std::int32_t *rr2 = sc.run_row2.data() + 5 * kStagger, *rl2 = sc.run_lab2.data() + 6 * kStagger;
      std::copy_n(below_row.get() + std::size_t(b) * W, W, rr2);
      std::copy_n(below_lab.get() + std::size_t(b) * W, W, rl2);
      for (int t = R - 1; t >= 0; --t)
        for (std::int32_t n = rs[t]; n < rs[t + 1]; ++n) {
          const std::int32_t q = scol[n];
          nr[n] = rr2[q];
          nl[n] = rl2[q];
          rr2[q] = jb0 + t;
          rl2[q] = slb[n];
        }
      std::copy_n(above_row.get() + std::size_t(b) * W, W, rr);
      std::copy_n(above_lab.get() + std::size_t(b) * W, W, rl);
      for (int t = 0; t < R; ++t) {
        const std::int32_t j = jb0 + t;
        for (std::int32_t n = rs[t]; n < rs[t + 1]; ++n) {
          rr[scol[n]] = j;
          rl[scol[n]] = slb[n];
        }
        column_row(rr, rl, rr2, rl2, W, j, dyb + std::size_t(t) * W, clb + std::size_t(t) * W);
        for (std::int32_t n = rs[t]; n < rs[t + 1]; ++n) {
          rr2[scol[n]] = nr[n];
          rl2[scol[n]] = nl[n];
        }
      }
      // Rows: the windowed pass, the envelope for the pixels it leaves
      // unresolved. After a row where most pixels were unresolved (a large
      // empty area) the following rows of the band go straight to the
      // envelope, except every 8th, which probes the window again. (The
      // choice depends only on the data and the band layout, and both passes
      // give the exact nearest seed with the same tie rule, so every run and
      // every vector path agree bit for bit. Without AVX2 every row takes the
      // envelope.)
      const std::size_t kstride = std::size_t(W) + 2 * kWin + 32, bstride = std::size_t(W) + 16;
      bool envelope_only = false;
      const int j0 = std::max(jb0, out.y0), j1 = std::min(jb1, out.y0 + out.height);
      // Row j's label and distance arrays, and its fallback: the envelope for
      // the pixels the window left unresolved (best keys in bk).
      auto lab_row = [&](int j) { return out.lab + std::size_t(j - out.y0) * ow; };
      auto finish_row = [&](int j, bool has_seed) {
        std::int32_t* lr = lab_row(j);
        float* dr = out.dist + std::size_t(j - out.y0) * ow;
        if (has_seed) {
          row_dist(soa, lr, out.x0, ow, float(j), pix, dr);
        } else {
          std::fill(lr, lr + ow, -1);
          std::fill(dr, dr + ow, kInf);
        }
      };
      auto patch_row = [&](int j, const std::int32_t* bk) {
        const std::size_t o = std::size_t(j - jb0) * W;
        std::int32_t* fb = sc.fallback.data();
        const bool has_seed = row_envelope(dyb + o, clb + o, W, out.x0, out.x0 + ow, sc, fb);
        std::int32_t* lr = lab_row(j);
        for (int i = 0; i < ow; ++i)
          if (bk[i] >= kUnresolved) lr[i] = fb[i];
        return has_seed;
      };
      for (int j = j0; j < j1;) {
        if (row_window_group && !envelope_only && j + kRowGroup <= j1) {
          const std::int32_t* ka[kRowGroup];
          const std::int32_t* kc[kRowGroup];
          std::int32_t* kb[kRowGroup];
          std::int32_t* kl[kRowGroup];
          int unresolved[kRowGroup];
          for (int r = 0; r < kRowGroup; ++r) {
            const std::size_t o = std::size_t(j + r - jb0) * W;
            std::int32_t* a = sc.keys_pad.data() + r * kstride + kWin + 16;
            row_keys(dyb + o, W, a);
            ka[r] = a;
            kc[r] = clb + o;
            kb[r] = sc.best.data() + r * bstride;
            kl[r] = lab_row(j + r);
          }
          row_window_group(ka, kc, out.x0, ow, kb, kl, unresolved);
          for (int r = 0; r < kRowGroup; ++r) finish_row(j + r, unresolved[r] > 0 ? patch_row(j + r, kb[r]) : true);
          envelope_only = 2 * unresolved[kRowGroup - 1] > ow;
          j += kRowGroup;
          continue;
        }
        const std::size_t o = std::size_t(j - jb0) * W;
        const std::int32_t *dyr = dyb + o, *clr = clb + o;
        bool has_seed = true;
        if (!row_window || (envelope_only && (j - jb0) % 8 != 0)) {
          has_seed = row_envelope(dyr, clr, W, out.x0, out.x0 + ow, sc, lab_row(j));
        } else {
          std::int32_t* a = sc.keys_pad.data() + kWin + 16;
          row_keys(dyr, W, a);
          const int unresolved = row_window(a, clr, out.x0, ow, sc.best.data(), lab_row(j));
          if (unresolved > 0) has_seed = patch_row(j, sc.best.data());
          envelope_only = 2 * unresolved > ow;
        }
        finish_row(j, has_seed);
        ++j;
      }
    }
  }, Chunks::Grain);
}

}  // namespace

void distance_transform_into(DistanceField& field, const Grid& grid, std::vector<Segment> segments,
                             const EdtOptions& options) {
  check_grid(grid, "distance_transform");
  check_threads(options.threads, "distance_transform");
  validate_segments(segments);
  if (!(options.seed_radius >= 0.7071067811865476) || !std::isfinite(options.seed_radius))
    throw ArgumentError("distance_transform: seed_radius must be >= sqrt(2)/2 pixels (got " +
                        std::to_string(options.seed_radius) + ")");
  // Take the arrays out (reused when their size fits); `field` stays empty until done.
  const std::size_t N = std::size_t(grid.width) * std::size_t(grid.height);
  std::vector<float> dist = std::move(field.distance_);
  std::vector<std::int32_t> lab = std::move(field.labels_);
  field = DistanceField();
  if (dist.size() != N) dist = std::vector<float>();
  if (lab.size() != N) lab = std::vector<std::int32_t>();
  if (segments.empty()) {
    if (dist.empty()) dist = big_vector<float>(N, kInf);
    else std::fill(dist.begin(), dist.end(), kInf);
    if (lab.empty()) lab = big_vector<std::int32_t>(N, -1);
    else std::fill(lab.begin(), lab.end(), -1);
    field = DistanceField(grid, std::move(segments), std::move(dist), std::move(lab));
    return;
  }
  // Segments reaching outside the grid: their nearest points may be off-grid, so
  // work on the grid grown to cover them (plus the seed radius), and write only
  // the original grid's window.
  Box2 all = grid.box();
  {
    // (Plain comparisons: Box2::add's fmin/fmax calls cost more than the rest of the setup.)
    double x0 = all.x0, y0 = all.y0, x1 = all.x1, y1 = all.y1;
    for (const Segment& s : segments) {
      x0 = s.a.x < x0 ? s.a.x : x0;
      x0 = s.b.x < x0 ? s.b.x : x0;
      y0 = s.a.y < y0 ? s.a.y : y0;
      y0 = s.b.y < y0 ? s.b.y : y0;
      x1 = s.a.x > x1 ? s.a.x : x1;
      x1 = s.b.x > x1 ? s.b.x : x1;
      y1 = s.a.y > y1 ? s.a.y : y1;
      y1 = s.b.y > y1 ? s.b.y : y1;
    }
    all = {x0, y0, x1, y1};
  }
  const double m = options.seed_radius * grid.pixel;
  const Box2 gb = grid.box();
  const int gl = all.x0 < gb.x0 ? int(std::ceil((gb.x0 - all.x0 + m) / grid.pixel)) : 0;
  const int gr = all.x1 > gb.x1 ? int(std::ceil((all.x1 - gb.x1 + m) / grid.pixel)) : 0;
  const int gt = all.y0 < gb.y0 ? int(std::ceil((gb.y0 - all.y0 + m) / grid.pixel)) : 0;
  const int gbm = all.y1 > gb.y1 ? int(std::ceil((all.y1 - gb.y1 + m) / grid.pixel)) : 0;
  Grid work = grid;
  if (gl + gr + gt + gbm != 0) {
    work.origin = {grid.origin.x - gl * grid.pixel, grid.origin.y - gt * grid.pixel};
    work.width = grid.width + gl + gr;
    work.height = grid.height + gt + gbm;
    if (double(work.width) * work.height > 64.0 * grid.width * grid.height + 1e6)
      throw ArgumentError("distance_transform: the segments reach far outside the " + std::to_string(grid.width) +
                          " x " + std::to_string(grid.height) + " grid (covering them needs " +
                          std::to_string(work.width) + " x " + std::to_string(work.height) +
                          " pixels); enlarge the grid or drop far-away segments");
    check_grid(work, "distance_transform");
  }
  OutWindow out{gl, gt, grid.width, grid.height, nullptr, nullptr};
  with_threads(options.threads, [&] { transform_on(work, segments, options, out, dist, lab); });
  field = DistanceField(grid, std::move(segments), std::move(dist), std::move(lab));
}

DistanceField distance_transform(const Grid& grid, std::vector<Segment> segments, const EdtOptions& options) {
  DistanceField f;
  distance_transform_into(f, grid, std::move(segments), options);
  return f;
}

DistanceField distance_transform_brute_force(const Grid& grid, std::vector<Segment> segments) {
  check_grid(grid, "distance_transform_brute_force");
  validate_segments(segments);
  const std::size_t N = std::size_t(grid.width) * std::size_t(grid.height);
  std::vector<float> dist(N, kInf);
  std::vector<std::int32_t> lab(N, -1);
  for (int j = 0; j < grid.height; ++j)
    for (int i = 0; i < grid.width; ++i) {
      const Vec2 p = grid.centre(i, j);
      const int l = nearest_segment_brute_force(segments, p);
      if (l < 0) continue;
      lab[std::size_t(j) * grid.width + i] = l;
      dist[std::size_t(j) * grid.width + i] = float(segment_distance(segments[l], p));
    }
  return DistanceField(grid, std::move(segments), std::move(dist), std::move(lab));
}

}  // namespace surf2d::distance
