#include "distance/distance_field.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <string>

#include "halfedge/errors.h"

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

// Seeding is conservative by this many pixels (rounding of the capsule bounds).
constexpr float kSeedEps = 1e-3f;

// floor / ceil of a float well inside the int range (no libm call without SSE4.1).
inline int ifloor(float x) {
  const int i = int(x);
  return i - (x < float(i) ? 1 : 0);
}
inline int ifloor_d(double x) {
  const int i = int(x);
  return i - (x < double(i) ? 1 : 0);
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

template <class Body>
void for_range(bool parallel, int n, int grain, const Body& body) {
  if (parallel) {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, grain),
                      [&](const tbb::blocked_range<int>& r) { body(r.begin(), r.end()); });
  } else {
    body(0, n);
  }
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
int band_rows(int W, int H) { return std::min(H, std::clamp(32768 / std::max(W, 1), 1, 64)); }

// An uninitialised array (no first-touch pass; pages are faulted in by the threads that write them).
std::unique_ptr<std::int32_t[]> raw_array(std::size_t n) { return std::unique_ptr<std::int32_t[]>(new std::int32_t[n]); }

// One parabola of the lower envelope: F = f(v) + v^2, z = left end of its region.
struct Parabola {
  double F, z;
  std::int32_t v, lab;
};

// Per-thread scratch, reused band after band. The "sparse" buffers (seed
// distances / labels) are restored to their initial state after each band.
struct Scratch {
  // Seeding.
  std::vector<float> sd;          // band: best squared seed distance so far (init: just above r^2)
  std::vector<std::int32_t> sl;   // band: its segment (init -1)
  std::unique_ptr<std::int32_t[]> touched, touched_col;  // band: first-touched pixels (capacity B * W)
  // Column and row passes.
  std::vector<std::int32_t> seed;    // band: seed label or -1 (init -1)
  std::unique_ptr<std::int32_t[]> dy;  // band: nearest seed row (down sweep), then |row distance|
  std::unique_ptr<std::int32_t[]> cl;  // band: label of that seed
  std::vector<std::int32_t> run_row, run_lab;  // per column: sweep state
  std::vector<Parabola> stack;
  std::vector<int> mark;  // parabola start marks (see row_envelope), all <= mark_base
  int mark_base = 0;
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
  s.touched = raw_array(bw + 1);
  s.touched_col = raw_array(bw + 1);
  s.seed.assign(bw, -1);
  s.dy = raw_array(bw);
  s.cl = raw_array(bw);
  s.run_row.resize(W);
  s.run_lab.resize(W);
  s.stack.resize(W + 2);
  s.mark.assign(W + 2, 0);
  s.mark_base = 0;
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

// Segments in pixel coordinates as separate arrays (for gathers).
struct SegmentSoA {
  std::vector<float> ax, ay, dx, dy, il2;
};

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
#endif

using RowDistancesFn = void (*)(const SegmentSoA&, const std::int32_t*, int, int, float, float, float*);

RowDistancesFn pick_row_distances() {
#if defined(SURF2D_EDT_X86_DISPATCH)
  if (__builtin_cpu_supports("avx2")) return row_distances_avx2;
#endif
  return row_distances_scalar;
}

// 1-D lower envelope of parabolas (Felzenszwalb & Huttenlocher 2012) along one
// row: f[q] = dy[q]^2 (skipped where dy[q] > kFarDy). Writes, for q in
// [o0, o1), out_lab[q - o0] = cl[argmin_p (q - p)^2 + f[p]] and
// out_dist[q - o0] = exact distance from (q, y) to that label's segment.
// Arithmetic in double on integers: the envelope is exact up to the rounding
// of one division per intersection. O(n).
void row_envelope(const std::int32_t* dy, const std::int32_t* cl, int n, int o0, int o1, float y, float pix,
                  const SegmentSoA& S, RowDistancesFn row_dist, const double* half_inv, Scratch& s,
                  std::int32_t* out_lab, float* out_dist) {
  Parabola* P = s.stack.data();
  int q = 0;
  while (q < n && dy[q] > kFarDy) ++q;
  if (q == n) {
    std::fill(out_lab, out_lab + (o1 - o0), -1);
    std::fill(out_dist, out_dist + (o1 - o0), kInf);
    return;
  }
  int k = 0;
  P[0] = {double(std::int64_t(dy[q]) * dy[q]) + double(q) * double(q), -std::numeric_limits<double>::infinity(), q,
          cl[q]};
  for (++q; q < n; ++q) {
    const std::int32_t d = dy[q];
    if (d > kFarDy) continue;
    const double Fq = double(d) * double(d) + double(q) * double(q);  // exact below 2^53
    double sq;
    for (;;) {  // P[0].z == -inf ends the loop
      sq = (Fq - P[k].F) * half_inv[q - P[k].v];
      if (sq > P[k].z) break;
      --k;
    }
    P[++k] = {Fq, sq, q, cl[q]};
  }
  // Parabola t owns the q with z[t] < q <= z[t + 1]: mark where each starts
  // (the first q > z[t], clamped to the window; a later parabola overwrites an
  // empty earlier one), then a running max gives every pixel its parabola.
  // Marks are stored as base + t with base above every earlier row's marks,
  // so the array never needs clearing.
  const int m = o1 - o0;
  int* mark = s.mark.data();
  if (s.mark_base > (1 << 30)) {
    std::fill(s.mark.begin(), s.mark.end(), 0);
    s.mark_base = 0;
  }
  const int base = s.mark_base;
  const double lo = double(o0) - 1.0, hi = double(o1);
  for (int t = 1; t <= k; ++t) {
    const double zc = std::min(std::max(P[t].z, lo), hi);
    mark[ifloor_d(zc) + 1 - o0] = base + t;
  }
  int cur = base;
  for (int i = 0; i < m; ++i) {
    cur = std::max(cur, mark[i]);
    out_lab[i] = P[cur - base].lab;
  }
  s.mark_base = base + k + 1;
  row_dist(S, out_lab, o0, o1 - o0, y, pix, out_dist);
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

// Column pass, one row of the down sweep across all columns: (row, label) of
// the nearest seed at or above row j.
SURF2D_EDT_CLONES void sweep_down(const std::int32_t* __restrict seed, std::int32_t* __restrict row_out,
                                  std::int32_t* __restrict lab_out, std::int32_t* __restrict row_run,
                                  std::int32_t* __restrict lab_run, int W, std::int32_t j) {
  for (int i = 0; i < W; ++i) {
    const std::int32_t s = seed[i];
    const std::int32_t r = s >= 0 ? j : row_run[i], l = s >= 0 ? s : lab_run[i];
    row_run[i] = r;
    lab_run[i] = l;
    row_out[i] = r;
    lab_out[i] = l;
  }
}

// One row of the up sweep: nearest seed at or below row j; keeps the nearer of
// the two (the upper one on ties). row_io: in the down sweep's row, out |dy|.
SURF2D_EDT_CLONES void sweep_up(const std::int32_t* __restrict seed, std::int32_t* __restrict row_io,
                                std::int32_t* __restrict lab_io, std::int32_t* __restrict row_run,
                                std::int32_t* __restrict lab_run, int W, std::int32_t j) {
  for (int i = 0; i < W; ++i) {
    const std::int32_t s = seed[i];
    const std::int32_t r = s >= 0 ? j : row_run[i], l = s >= 0 ? s : lab_run[i];
    row_run[i] = r;
    lab_run[i] = l;
    const std::int32_t dd = j - row_io[i], du = r - j;
    const bool up = du < dd;
    row_io[i] = up ? du : dd;
    lab_io[i] = up ? l : lab_io[i];
  }
}

// The labelled EDT on the working grid `grid` (all segments are assumed to lie
// inside it); the window `out` of it is written.
void transform_on(const Grid& grid, const std::vector<Segment>& segments, const EdtOptions& options, OutWindow& out,
                  std::vector<float>& dist, std::vector<std::int32_t>& lab) {
  const int W = grid.width, H = grid.height;
  const bool par = options.parallel;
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

  // Segments in pixel coordinates.
  const double inv = 1.0 / grid.pixel;
  std::vector<PixelSegment> ps(segments.size());
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const double ax = (segments[s].a.x - grid.origin.x) * inv - 0.5, ay = (segments[s].a.y - grid.origin.y) * inv - 0.5;
    const double bx = (segments[s].b.x - grid.origin.x) * inv - 0.5, by = (segments[s].b.y - grid.origin.y) * inv - 0.5;
    const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
    ps[s] = {float(ax), float(ay), float(dx), float(dy), l2 > 0 ? float(1.0 / l2) : 0.f};
  }

  // Segments bucketed by band.
  const int B = band_rows(W, H);
  const float r = float(options.seed_radius), r2 = r * r;
  const float r2_init = std::nextafter(r2, kInf);  // "no seed yet": any d2 <= r2 beats it
  const int nbands = (H + B - 1) / B;
  std::vector<std::vector<int>> bucket(nbands);
  std::vector<SeedBox> sboxes(segments.size());
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const PixelSegment& q = ps[s];
    const float y0 = std::min(q.ay, q.ay + q.dy) - r - kSeedEps, y1 = std::max(q.ay, q.ay + q.dy) + r + kSeedEps;
    const float x0 = std::min(q.ax, q.ax + q.dx) - r - kSeedEps, x1 = std::max(q.ax, q.ax + q.dx) + r + kSeedEps;
    // Per-row capsule intervals only pay off for segments long in x and not
    // (near-)horizontal; the others use their bounding box on every row.
    sboxes[s] = {y0, y1, x0, x1, std::fabs(q.dy) < 1e-6f || std::fabs(q.dx) <= 2.f ? 0.f : 1.f / q.dy};
    if (y1 < 0 || y0 > H - 1 || x1 < 0 || x0 > W - 1) continue;
    const int b0 = std::max(0, int(std::floor(y0)) / B), b1 = std::min(nbands - 1, int(std::ceil(y1)) / B);
    for (int b = b0; b <= b1; ++b) bucket[b].push_back(int(s));
  }

  const std::size_t bw = std::size_t(B) * W;

  // 1. Seeding, parallel over bands: per band the list of seeds (local index
  // r * W + i, label), and per column its top-most and bottom-most seed.
  std::vector<std::vector<std::int32_t>> seed_idx(nbands), seed_lab(nbands);
  // (Uninitialised: every entry is written before it is read, by the thread that uses it.)
  const std::size_t nbw = std::size_t(nbands) * W;
  const auto top_row = raw_array(nbw), top_lab = raw_array(nbw), bot_row = raw_array(nbw), bot_lab = raw_array(nbw);
  for_range(par, nbands, 1, [&](int bb0, int bb1) {
    ScratchLease lease(bw, W, r2_init);
    Scratch& sc = lease.get();
    float* sd = sc.sd.data();
    std::int32_t* sl = sc.sl.data();
    std::int32_t* tr_ = sc.touched.get();
    std::int32_t* tc_ = sc.touched_col.get();
    for (int b = bb0; b < bb1; ++b) {
      const int jb0 = b * B, jb1 = std::min(H, jb0 + B);
      int nt = 0;
      for (int s : bucket[b]) {
        const PixelSegment& q = ps[s];
        const SeedBox& sb = sboxes[s];
        const int j0 = std::max(jb0, iceil(sb.ylo)), j1 = std::min(jb1 - 1, ifloor(sb.yhi));
        for (int j = j0; j <= j1; ++j) {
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
          const int i0 = std::max(0, iceil(xlo)), i1 = std::min(W - 1, ifloor(xhi));
          const std::int32_t base = std::int32_t(j - jb0) * W;
          const float y = float(j);
          for (int i = i0; i <= i1; ++i) {
            const float d2 = pixel_distance2(q, float(i), y);
            const std::int32_t k = base + i;
            const float old = sd[k];
            const std::int32_t ol = sl[k];
            const bool better = d2 < old;  // strict: the smaller index wins ties (buckets are in index order)
            tr_[nt] = k;
            tc_[nt] = i;
            nt += (better & (ol < 0)) ? 1 : 0;
            sd[k] = better ? d2 : old;
            sl[k] = better ? s : ol;
          }
        }
      }
      // Collect the seeds (in segment order: deterministic), the column extremes, and reset the scratch.
      std::vector<std::int32_t>& si = seed_idx[b];
      std::vector<std::int32_t>& sv = seed_lab[b];
      si.assign(tr_, tr_ + nt);
      sv.resize(si.size());
      std::int32_t *tr = top_row.get() + std::size_t(b) * W, *tl = top_lab.get() + std::size_t(b) * W;
      std::int32_t *br = bot_row.get() + std::size_t(b) * W, *bl = bot_lab.get() + std::size_t(b) * W;
      std::fill(tr, tr + W, std::numeric_limits<std::int32_t>::max());
      std::fill(br, br + W, -1);
      std::fill(tl, tl + W, -1);
      std::fill(bl, bl + W, -1);
      for (int n = 0; n < nt; ++n) {
        const std::int32_t k = tr_[n], i = tc_[n], l = sl[k];
        sv[n] = l;
        sd[k] = r2_init;
        sl[k] = -1;
        const int j = jb0 + (k - i) / W;
        if (j < tr[i]) { tr[i] = j; tl[i] = l; }
        if (j > br[i]) { br[i] = j; bl[i] = l; }
      }
      for (int i = 0; i < W; ++i)
        if (br[i] < 0) tr[i] = -1;
    }
  });

  // 2. Carries: per band and column, the nearest seed above the band (row, label)
  // and below it. O(nbands * W).
  const auto above_row = raw_array(nbw), above_lab = raw_array(nbw), below_row = raw_array(nbw),
             below_lab = raw_array(nbw);
  for_range(par, W, 256, [&](int x0, int x1) {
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
  });

  // 3. Per band (parallel): vertical nearest seed per column (down and up
  // sweeps across all columns at once, started from the carries), then per row
  // the lower envelope of parabolas along x with the exact distances.
  const float pix = float(grid.pixel);
  SegmentSoA soa;
  for (auto* a : {&soa.ax, &soa.ay, &soa.dx, &soa.dy, &soa.il2}) a->resize(ps.size());
  for (std::size_t k = 0; k < ps.size(); ++k) {
    soa.ax[k] = ps[k].ax;
    soa.ay[k] = ps[k].ay;
    soa.dx[k] = ps[k].dx;
    soa.dy[k] = ps[k].dy;
    soa.il2[k] = ps[k].inv_len2;
  }
  const RowDistancesFn row_dist = pick_row_distances();
  std::vector<double> half_inv(W + 1, 0.0);
  for (int d = 1; d <= W; ++d) half_inv[d] = 1.0 / double(2 * d);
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
  for_range(par, ob1 - ob0, 1, [&](int bb0, int bb1) {
    ScratchLease lease(bw, W, r2_init);
    Scratch& sc = lease.get();
    std::int32_t* seed = sc.seed.data();
    std::int32_t* dyb = sc.dy.get();
    std::int32_t* clb = sc.cl.get();
    std::int32_t* rr = sc.run_row.data();
    std::int32_t* rl = sc.run_lab.data();
    for (int b = ob0 + bb0; b < ob0 + bb1; ++b) {
      const int jb0 = b * B, jb1 = std::min(H, jb0 + B);
      const std::vector<std::int32_t>& si = seed_idx[b];
      const std::vector<std::int32_t>& sv = seed_lab[b];
      for (std::size_t n = 0; n < si.size(); ++n) seed[si[n]] = sv[n];
      // Down sweep: nearest seed at or above, as (row, label).
      std::copy_n(above_row.get() + std::size_t(b) * W, W, rr);
      std::copy_n(above_lab.get() + std::size_t(b) * W, W, rl);
      for (int j = jb0; j < jb1; ++j) {
        const std::size_t o = std::size_t(j - jb0) * W;
        const std::int32_t* srow = seed + o;
        std::int32_t* drow = dyb + o;
        std::int32_t* lrow = clb + o;
        sweep_down(srow, drow, lrow, rr, rl, W, j);
      }
      // Up sweep: nearest seed at or below; keep the nearer (the upper on ties).
      std::copy_n(below_row.get() + std::size_t(b) * W, W, rr);
      std::copy_n(below_lab.get() + std::size_t(b) * W, W, rl);
      for (int j = jb1 - 1; j >= jb0; --j) {
        const std::size_t o = std::size_t(j - jb0) * W;
        const std::int32_t* srow = seed + o;
        std::int32_t* drow = dyb + o;
        std::int32_t* lrow = clb + o;
        sweep_up(srow, drow, lrow, rr, rl, W, j);
      }
      for (std::size_t n = 0; n < si.size(); ++n) seed[si[n]] = -1;
      // Rows.
      const int j0 = std::max(jb0, out.y0), j1 = std::min(jb1, out.y0 + out.height);
      for (int j = j0; j < j1; ++j) {
        const std::size_t o = std::size_t(j - jb0) * W, oo = std::size_t(j - out.y0) * ow;
        row_envelope(dyb + o, clb + o, W, out.x0, out.x0 + ow, float(j), pix, soa, row_dist, half_inv.data(), sc,
                     out.lab + oo, out.dist + oo);
      }
    }
  });
}

}  // namespace

void distance_transform_into(DistanceField& field, const Grid& grid, std::vector<Segment> segments,
                             const EdtOptions& options) {
  check_grid(grid, "distance_transform");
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
  for (const Segment& s : segments) { all.add(s.a); all.add(s.b); }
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
  transform_on(work, segments, options, out, dist, lab);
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
