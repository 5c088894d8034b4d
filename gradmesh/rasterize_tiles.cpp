// The rasteriser's channel phase (detail/raster_tiles.h): per-vertex values,
// and per tile the scan conversion of its triangles (row spans, each
// triangle's plane in float) and the nearest-point pass.
#include "gradmesh/detail/raster_tiles.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/geometry.h"
#include "core/static_count.h"

namespace surf2d::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// C > 0: compile-time channel count; C == 0: run-time count `n`.
template <int C>
using Channels = StaticCount<C>;

}  // namespace

RasterScratch& thread_raster_scratch() {
  thread_local RasterScratch scratch;
  return scratch;
}

void trim_raster_scratch(RasterScratch& sc) {
  constexpr std::size_t kKeepBytes = std::size_t{8} << 20;  // (a 64-row band of 4096 px: 3 MB)
  const std::size_t bytes = sc.acc.capacity() * sizeof(double) + sc.alpha.capacity() * sizeof(float) +
                            sc.tv.val.capacity() * sizeof(float) + sc.tv.owner.capacity() +
                            sc.tv.best.capacity() * sizeof(double);
  if (bytes <= kKeepBytes) return;
  const bool busy = sc.busy;
  sc = RasterScratch{};
  sc.busy = busy;
}

template <int C>
std::vector<float> vertex_values(const RasterMesh& m, const RasterGeometry& g, const RasterOptions& o) {
  const int n = Channels<C>::get(m.channels);
  const int st = m.stride > 0 ? m.stride : m.channels;
  const int nv = g.num_vertices;
  std::vector<float> vals(g.pix.size() * n);
  for_range(o.threads, size_t(nv), size_t{4096}, [&](size_t b, size_t e) {
    for (size_t v = b; v < e; ++v) {
      const double* x = m.values + v * st;
      for (int k = 0; k < n; ++k) vals[v * n + k] = static_cast<float>(x[k]);
    }
  });
  for_range(o.threads, g.centroid_face.size(), size_t{2048}, [&](size_t b, size_t e) {
    std::vector<double> sum(n);
    for (size_t i = b; i < e; ++i) {
      const int f = g.centroid_face[i];
      const int fb = m.face_offsets[f], fn = m.face_offsets[f + 1] - fb;
      std::fill(sum.begin(), sum.end(), 0.0);
      for (int k = 0; k < fn; ++k) {
        const double* x = m.values + static_cast<size_t>(m.face_vertices[fb + k]) * st;
        for (int j = 0; j < n; ++j) sum[j] += x[j];
      }
      float* out = vals.data() + (nv + i) * n;
      for (int j = 0; j < n; ++j) out[j] = static_cast<float>(sum[j] / fn);
    }
  });
  return vals;
}

namespace {

// The row spans of a triangle (its edges: RasterEdge, detail/raster_geometry.h).
// For row y the columns whose centres may be inside are [olo, ohi] (outside
// it some edge function is certainly negative) and those certainly inside
// are [ilo, ihi] (every edge function is certainly positive there), so only
// the columns between need the exact test. Edge k's function vanishes at
// x = t_k(y) = -(b y + c) / a; with |t| capped at kFar and |x| <= 32768 its
// rounding error, and that of t_k, is below 1e-8 pixel, so a margin of
// kMargin pixels around t_k is certain.
// floor(x) and ceil(x) clamped to [lo, hi] (|lo|, |hi| < 2^29), up to an
// error of 2^-23 in x (the rounding of x + 2^30): no int -> double round trip.
// Good enough for the outer span bounds, whose margin is far wider.
inline int near_floor(double x, int lo, int hi) {
  x = x > lo ? x : lo;  // (NaN: lo)
  x = x < hi ? x : hi;
  return static_cast<int>(static_cast<long long>(x + 1073741824.0) - 1073741824);
}
inline int near_ceil(double x, int lo, int hi) { return -near_floor(-x, -hi, -lo); }

#if defined(__SSE2__)
// Plane::eval_run's masked groups of 0..4 pixels: lanes of the 12 floats (3 per
// pixel) and bytes of the 4 owner flags that belong to the run.
alignas(16) const std::uint32_t kTailMaskBits[5][12] = {
    {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {~0u, ~0u, ~0u, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {~0u, ~0u, ~0u, ~0u, ~0u, ~0u, 0, 0, 0, 0, 0, 0},
    {~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u, 0, 0, 0},
    {~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u}};
constexpr std::uint32_t kTailOwnerMask[5] = {0, 0xffu, 0xffffu, 0xffffffu, 0xffffffffu};
#endif

// Triangles whose box is narrower than this many columns are tested exactly
// at every column of their box (shade_tile()).
constexpr int kNarrowColumns = 6;

struct RowSpans {
  static constexpr double kFar = 1e7, kMargin = 1e-4;
  // Per edge, for its t in [-kFar, kFar]: min(t, lo_cap) is t for a lower
  // bound on x (a > 0), else -kFar; max(t, hi_cap) is t for an upper bound
  // (a < 0), else kFar (selects without branches).
  double lo_cap[3], hi_cap[3];
  bool flat[3];  ///< a == 0
  bool any_flat = false;
  double inv_a[3];
  RowSpans() = default;  ///< (unused spans: narrow triangles)
#if defined(__SSE2__)
  // The same per edge in two lanes (edges 0, 1 | edge 2 and a stand-in
  // that bounds nothing): -inv_a, the caps and the flat masks.
  __m128d nia01, nia2x, lo01, lo2x, hi01, hi2x, flat01, flat2x;
#endif
  explicit RowSpans(const RasterEdge e[3]) {
    for (int k = 0; k < 3; ++k) {
      flat[k] = e[k].a == 0;
      lo_cap[k] = e[k].a > 0 ? kFar : -kFar, hi_cap[k] = e[k].a < 0 ? -kFar : kFar;
      inv_a[k] = flat[k] ? 0.0 : 1.0 / e[k].a;
    }
    any_flat = flat[0] || flat[1] || flat[2];
#if defined(__SSE2__)
    nia01 = _mm_setr_pd(-inv_a[0], -inv_a[1]), nia2x = _mm_setr_pd(-inv_a[2], 0.0);
    lo01 = _mm_setr_pd(lo_cap[0], lo_cap[1]), lo2x = _mm_setr_pd(lo_cap[2], -kFar);
    hi01 = _mm_setr_pd(hi_cap[0], hi_cap[1]), hi2x = _mm_setr_pd(hi_cap[2], kFar);
    auto mask = [](bool f) { return f ? ~std::uint64_t{0} : std::uint64_t{0}; };
    flat01 = _mm_castsi128_pd(
        _mm_set_epi64x(static_cast<long long>(mask(flat[1])), static_cast<long long>(mask(flat[0]))));
    flat2x = _mm_castsi128_pd(_mm_set_epi64x(0, static_cast<long long>(mask(flat[2]))));
#endif
  }
  struct Span {
    int olo, ohi, ilo, ihi;
  };
  // rb[k] = b_k y + c_k; columns clamped to [c0, c1]. With SSE2, rb01 and
  // rb2x hold the same values in lanes (rb0, rb1) and (rb2, 0).
#if defined(__SSE2__)
  // The column clamps of x below, fixed per triangle and tile (clamps()).
  struct Clamps {
    __m128d lo, hi;
  };
  static Clamps clamps(int c0, int c1) {
    return {_mm_setr_pd(-(c1 + 1.0), c0 - 1.0), _mm_setr_pd(-static_cast<double>(c0), static_cast<double>(c1))};
  }
  [[gnu::always_inline]] Span at(__m128d rb01, __m128d rb2x, const Clamps& cl) const {
    // The loop below in two lanes, the same operations per edge (maxpd /
    // minpd are its selects, NaN included: -rb * inv_a == rb * -inv_a).
    const __m128d far = _mm_set1_pd(kFar), nfar = _mm_set1_pd(-kFar), zero = _mm_setzero_pd();
    if (any_flat) {  // (per triangle: predictable)
      const __m128d e01 = _mm_and_pd(flat01, _mm_cmpnge_pd(rb01, zero));
      const __m128d e2 = _mm_and_pd(flat2x, _mm_cmpnge_pd(rb2x, zero));
      if (_mm_movemask_pd(_mm_or_pd(e01, e2)) != 0) return {1, 0, 1, 0};  // w = rb exactly on the whole row
    }
    const __m128d t01 = _mm_min_pd(_mm_max_pd(_mm_mul_pd(rb01, nia01), nfar), far);
    const __m128d t2 = _mm_min_pd(_mm_max_pd(_mm_mul_pd(rb2x, nia2x), nfar), far);
    // (the lower bounds' largest, the upper bounds' smallest: t is finite
    // and within [-kFar, kFar], so the other edges' stand-ins change nothing)
    const __m128d l = _mm_max_pd(_mm_min_pd(t01, lo01), _mm_min_pd(t2, lo2x));
    const __m128d h = _mm_min_pd(_mm_max_pd(t01, hi01), _mm_max_pd(t2, hi2x));
    const __m128d lohi = _mm_unpacklo_pd(_mm_max_sd(l, _mm_unpackhi_pd(l, l)), _mm_min_sd(h, _mm_unpackhi_pd(h, h)));
    // The bounds below for (lo, hi) in two lanes: near_ceil(lo - kMargin -
    // 1/2) as -near_floor of its negation, and near_floor(hi + kMargin -
    // 1/2) (x + 2^30 lies in (0, 2^31): a 32-bit truncation is the same),
    // then the certain columns.
    const __m128d sign0 = _mm_setr_pd(-0.0, 0.0);
    __m128d x = _mm_xor_pd(_mm_sub_pd(_mm_add_pd(lohi, _mm_setr_pd(-kMargin, kMargin)), _mm_set1_pd(0.5)), sign0);
    x = _mm_max_pd(x, cl.lo);
    x = _mm_min_pd(x, cl.hi);
    const __m128i f =
        _mm_sub_epi32(_mm_cvttpd_epi32(_mm_add_pd(x, _mm_set1_pd(1073741824.0))), _mm_set1_epi32(1073741824));
    Span s;
    s.olo = -_mm_cvtsi128_si32(f);
    s.ohi = _mm_cvtsi128_si32(_mm_shuffle_epi32(f, _MM_SHUFFLE(1, 1, 1, 1)));
    // (olo + 1/2 < lo + kMargin, hi - kMargin < ohi + 1/2)
    const __m128d centre = _mm_add_pd(_mm_xor_pd(_mm_cvtepi32_pd(f), sign0), _mm_set1_pd(0.5));
    const __m128d inner = _mm_add_pd(lohi, _mm_setr_pd(kMargin, -kMargin));
    const int certain = _mm_movemask_pd(_mm_cmplt_pd(_mm_move_sd(inner, centre), _mm_move_sd(centre, inner)));
    s.ilo = s.olo + (certain & 1);
    s.ihi = s.ohi - ((certain >> 1) & 1);
#else
  [[gnu::always_inline]] Span at(const double rb[3], int c0, int c1) const {
    double lo = -kFar, hi = kFar;
    bool empty = false;
    for (int k = 0; k < 3; ++k) {
      empty |= flat[k] && !(rb[k] >= 0);  // w = rb exactly on the whole row
      double t = -rb[k] * inv_a[k];
      t = t > -kFar ? t : -kFar;  // (NaN: -kFar)
      t = t < kFar ? t : kFar;
      // (the lower bounds' largest, the upper bounds' smallest: t is finite
      // and within [-kFar, kFar], so the other edges' stand-ins change nothing)
      const double tl = t < lo_cap[k] ? t : lo_cap[k], th = t > hi_cap[k] ? t : hi_cap[k];
      lo = tl > lo ? tl : lo;
      hi = th < hi ? th : hi;
    }
    if (empty) return {1, 0, 1, 0};
    // Centre x = col + 1/2.
    Span s;
    s.olo = near_ceil(lo - kMargin - 0.5, c0, c1 + 1);
    s.ohi = near_floor(hi + kMargin - 0.5, c0 - 1, c1);
    // The first column is certain when its centre is kMargin inside; the
    // next one always is (kMargin < 1/2). Likewise the last.
    s.ilo = s.olo + (s.olo + 0.5 < lo + kMargin);
    s.ihi = s.ohi - (s.ohi + 0.5 > hi - kMargin);
#endif
    const bool none = s.ilo > s.ihi;  // (selects: this is unpredictable on short rows)
    s.ilo = none ? s.ohi + 1 : s.ilo;
    s.ihi = none ? s.ohi : s.ihi;
    return s;
  }
};

// The linear function of a triangle's values over the pixel plane (in
// double), evaluated relative to a point of each run in float. Thin
// triangles (longest edge^2 > 64 x twice the area), whose gradients would
// amplify rounding, are interpolated by their barycentric weights instead.
template <int C>
struct Plane {
  static constexpr int kMax = C > 0 ? C : kMaxRasterChannels;
  double gx[kMax], gy[kMax], v0[kMax];
  /// v0 + gx * (ref + 1/2 - origin.x): the part of row()'s sum that is fixed
  /// per triangle (the sum is evaluated left to right: the same bits).
  double k0[kMax];
  float step[kMax];  ///< gx in float: the step per column of every row (Row)
  Vec2 origin;
  int ref = 0;
  bool thin = false;
#if defined(__SSE2__)
  // C == 3: eval_run's step vectors (4 pixels = 12 interleaved floats) and
  // row()'s double pairs (channels 0, 1 and 2).
  __m128 sv[3];
  __m128d k01, k2x, gy01, gy2x;
#endif
  // `ref_col`: the column of reference for the values (fixed per triangle).
  Plane(Vec2 a, Vec2 b, Vec2 c, double area2, const float* va, const float* vb, const float* vc, int n_rt,
        int ref_col) {
    const int n = Channels<C>::get(n_rt);
    const Vec2 d1 = b - a, d2 = c - a, d3 = c - b;
    const double longest = std::max({dot(d1, d1), dot(d2, d2), dot(d3, d3)});
    thin = !(longest <= 64 * std::fabs(area2));
    origin = a;
    ref = ref_col;
    const double inv = thin ? 0.0 : 1.0 / area2;  // (thin: a constant plane, unused)
    const double dx = ref + 0.5 - origin.x;
    for (int k = 0; k < n; ++k) {
      const double f1 = static_cast<double>(vb[k]) - va[k], f2 = static_cast<double>(vc[k]) - va[k];
      gx[k] = (f1 * d2.y - f2 * d1.y) * inv;
      gy[k] = (f2 * d1.x - f1 * d2.x) * inv;
      v0[k] = va[k];
      k0[k] = v0[k] + gx[k] * dx;
      step[k] = static_cast<float>(gx[k]);
    }
#if defined(__SSE2__)
    if constexpr (C == 3) {
      const float s0 = static_cast<float>(gx[0]), s1 = static_cast<float>(gx[1]), s2 = static_cast<float>(gx[2]);
      sv[0] = _mm_setr_ps(s0, s1, s2, s0);
      sv[1] = _mm_setr_ps(s1, s2, s0, s1);
      sv[2] = _mm_setr_ps(s2, s0, s1, s2);
      k01 = _mm_setr_pd(k0[0], k0[1]), k2x = _mm_setr_pd(k0[2], 0.0);
      gy01 = _mm_setr_pd(gy[0], gy[1]), gy2x = _mm_setr_pd(gy[2], 0.0);
    }
#endif
  }
  // Per row: the values at column `ref` of row centre y (the step per
  // column is `step`). Pixel cx gets base + step * (cx - ref), in float: the same
  // expression wherever the tile boundaries fall (ref is fixed per triangle).
  struct Row {
    float base[kMax + 1];
#if defined(__SSE2__)
    __m128 bv[3];  ///< (C == 3) base in eval_run's lane order
#endif
  };
  [[gnu::always_inline]] void row(double y, Row& r, int n_rt) const {
    const int n = Channels<C>::get(n_rt);
    const double dy = y - origin.y;
#if defined(__SSE2__)
    if constexpr (C == 3) {
      // (k0 + gy * dy per channel in double, rounded to float: the bits of the loop below)
      const __m128d dyv = _mm_set1_pd(dy);
      const __m128 lo = _mm_cvtpd_ps(_mm_add_pd(k01, _mm_mul_pd(gy01, dyv)));
      const __m128 hi = _mm_cvtpd_ps(_mm_add_pd(k2x, _mm_mul_pd(gy2x, dyv)));
      const __m128 bb = _mm_movelh_ps(lo, hi);  // (b0, b1, b2, 0)
      _mm_storeu_ps(r.base, bb);
      r.bv[0] = _mm_shuffle_ps(bb, bb, _MM_SHUFFLE(0, 2, 1, 0));
      r.bv[1] = _mm_shuffle_ps(bb, bb, _MM_SHUFFLE(1, 0, 2, 1));
      r.bv[2] = _mm_shuffle_ps(bb, bb, _MM_SHUFFLE(2, 1, 0, 2));
      return;
    }
#endif
    for (int k = 0; k < n; ++k) r.base[k] = static_cast<float>(k0[k] + gy[k] * dy);
  }
  void eval(const Row& r, int cx, float* out, int n_rt) const { eval_at(r, static_cast<float>(cx - ref), out, n_rt); }
  // d = cx - ref as a float (exact: |cx - ref| < 2^24)
  [[gnu::always_inline]] void eval_at(const Row& r, float d, float* out, int n_rt) const {
    const int n = Channels<C>::get(n_rt);
    for (int k = 0; k < n; ++k) out[k] = r.base[k] + step[k] * d;
  }
  // Columns [c0, c1] to out, which holds column col0 at out[0], and 1 to
  // own[c0 - col0 .. c1 - col0]. With SSE2 and 3 channels, a run of under
  // 4 pixels reads up to 3 pixels after c1 and writes them back unchanged
  // (out needs 9 floats and own 3 bytes of padding after the tile; 24 and 8
  // are there).
  [[gnu::always_inline]] void eval_run(const Row& r, int c0, int c1, int col0, float* out, std::uint8_t* own,
                                       int n_rt) const {
    const int n = Channels<C>::get(n_rt);
#if defined(__SSE2__)
    if constexpr (C == 3) {
      // 4 pixels = 12 interleaved floats per step, the same operations per
      // value as below (base + step * d, d exact integers in float).
      const __m128 b0 = r.bv[0], b1 = r.bv[1], b2 = r.bv[2];
      const __m128 s0 = sv[0], s1 = sv[1], s2 = sv[2];
      const __m128 d = _mm_set1_ps(static_cast<float>(c0 - ref));
      __m128 d0 = _mm_add_ps(d, _mm_setr_ps(0, 0, 0, 1)), d1 = _mm_add_ps(d, _mm_setr_ps(1, 1, 2, 2)),
             d2 = _mm_add_ps(d, _mm_setr_ps(2, 3, 3, 3));
      const __m128 four = _mm_set1_ps(4.0f);
      auto masked = [&](int count) {
        float* o = out + 3 * static_cast<size_t>(c0 - col0);
        const __m128i* m = reinterpret_cast<const __m128i*>(kTailMaskBits[count]);  // (aligned: 48-byte rows)
        auto blend = [](__m128 old, __m128 v, __m128i mask) {
          const __m128 mk = _mm_castsi128_ps(mask);
          return _mm_or_ps(_mm_and_ps(mk, v), _mm_andnot_ps(mk, old));
        };
        _mm_storeu_ps(o, blend(_mm_loadu_ps(o), _mm_add_ps(b0, _mm_mul_ps(s0, d0)), _mm_load_si128(m)));
        _mm_storeu_ps(o + 4, blend(_mm_loadu_ps(o + 4), _mm_add_ps(b1, _mm_mul_ps(s1, d1)), _mm_load_si128(m + 1)));
        _mm_storeu_ps(o + 8, blend(_mm_loadu_ps(o + 8), _mm_add_ps(b2, _mm_mul_ps(s2, d2)), _mm_load_si128(m + 2)));
        std::uint32_t own4;
        std::memcpy(&own4, own + (c0 - col0), 4);
        own4 |= 0x01010101u & kTailOwnerMask[count];  // (shade_tile's flags are 0 or 1)
        std::memcpy(own + (c0 - col0), &own4, 4);
      };
      // 4 pixels from column x, all in the run (no blend)
      auto full = [&](int x, __m128 e0, __m128 e1, __m128 e2) {
        float* o = out + 3 * static_cast<size_t>(x - col0);
        _mm_storeu_ps(o, _mm_add_ps(b0, _mm_mul_ps(s0, e0)));
        _mm_storeu_ps(o + 4, _mm_add_ps(b1, _mm_mul_ps(s1, e1)));
        _mm_storeu_ps(o + 8, _mm_add_ps(b2, _mm_mul_ps(s2, e2)));
        const std::uint32_t ones = 0x01010101u;
        std::memcpy(own + (x - col0), &ones, 4);
      };
      const int len = c1 - c0 + 1;
      if (len < 4) {
        masked(len);
        return;
      }
      // Runs of 4 or more: groups of 4 from c0, the last one ending at c1
      // (overlapping the group before it: the same values, d exact in float).
      auto last = [&] {
        const __m128 dl = _mm_set1_ps(static_cast<float>(c1 - 3 - ref));
        full(c1 - 3, _mm_add_ps(dl, _mm_setr_ps(0, 0, 0, 1)), _mm_add_ps(dl, _mm_setr_ps(1, 1, 2, 2)),
             _mm_add_ps(dl, _mm_setr_ps(2, 3, 3, 3)));
      };
      if (len <= 8) {  // (most runs: two groups, no loop whose exit mispredicts)
        full(c0, d0, d1, d2);
        last();
        return;
      }
      for (; c0 + 3 <= c1; c0 += 4) {
        full(c0, d0, d1, d2);
        d0 = _mm_add_ps(d0, four), d1 = _mm_add_ps(d1, four), d2 = _mm_add_ps(d2, four);
      }
      if (c0 <= c1) last();  // the last 1..3 pixels
      return;
    }
#endif
    std::fill(own + (c0 - col0), own + (c1 - col0) + 1, std::uint8_t{1});
    for (int cx = c0; cx <= c1; ++cx) {
      const float d = static_cast<float>(cx - ref);
      for (int k = 0; k < n; ++k) out[n * (cx - col0) + k] = r.base[k] + step[k] * d;
    }
  }
};

template <int C>
void fill_nearest(const RasterGeometry& s, const std::vector<float>& vals, int n, const RasterBins& bins,
                  const float* alpha, const RasterOptions& o, int tile, TileValues& tv);
template <int C>
void blend_seams(const RasterGeometry& s, const std::vector<float>& vals, int n, const RasterBins& bins,
                 const float* alpha, const RasterOptions& o, int tile, TileValues& tv);

}  // namespace

template <int C>
void shade_tile(const RasterGeometry& s, const std::vector<float>& vals, int n_rt, const RasterBins& bins,
                const float* alpha, const RasterOptions& o, int tile, TileValues& tv) {
  const int n = Channels<C>::get(n_rt);
  const int W = o.width, H = o.height, T = o.tile_size;
  const int tx0 = (tile % bins.tiles_x) * T, ty0 = (tile / bins.tiles_x) * T;
  const int tw = std::min(T, W - tx0), th = std::min(T, H - ty0);
  tv.x0 = tx0, tv.y0 = ty0, tv.w = tw, tv.h = th;
  std::vector<std::uint8_t>& owner = tv.owner;
  std::vector<float>& col = tv.val;
  // (+ the padding of Plane::eval_run's masked groups: up to 7 pixels past a run)
  owner.assign(static_cast<size_t>(tw) * th + 8, 0);
  col.resize(static_cast<size_t>(tw) * th * n + 24);
  const int* list = bins.tris.data() + bins.start[tile];
  const int count = bins.start[tile + 1] - bins.start[tile];

  bool edgy = false;  // a boundary or folded triangle reaches the tile
  for (int li = 0; li < count; ++li) {
    const int ti = list[li];
    edgy |= (s.flags[ti] & (kBoundary | kFolded)) != 0;
    const RasterTri& t = s.tris[ti];
    const Vec2 a = s.pix[t.v[0]], b = s.pix[t.v[1]], c = s.pix[t.v[2]];
    // Pixel centres (col + 1/2, row + 1/2) inside the bounding box and tile.
    const double minx = std::min({a.x, b.x, c.x}), maxx = std::max({a.x, b.x, c.x});
    const double miny = std::min({a.y, b.y, c.y}), maxy = std::max({a.y, b.y, c.y});
    const int c0 = ceil_clamped(minx - 0.5, tx0, tx0 + tw), c1 = floor_clamped(maxx - 0.5, tx0 - 1, tx0 + tw - 1);
    const int r0 = ceil_clamped(miny - 0.5, ty0, ty0 + th), r1 = floor_clamped(maxy - 0.5, ty0 - 1, ty0 + th - 1);
    if (c0 > c1 || r0 > r1) continue;
    const double area2 = cross(b - a, c - a);
    if (!(area2 != 0)) continue;
    // e0: edge b->c (weight of a), e1: c->a (weight of b), e2: a->b (weight of c),
    // negated for clockwise triangles (exact, so shared edges stay consistent).
    const double sg = area2 < 0 ? -1.0 : 1.0;
    const RasterEdge e[3] = {raster_edge(b, c, t.v[1], t.v[2], sg), raster_edge(c, a, t.v[2], t.v[0], sg),
                             raster_edge(a, b, t.v[0], t.v[1], sg)};
    const float* ca = vals.data() + static_cast<size_t>(t.v[0]) * n;
    const float* cb = vals.data() + static_cast<size_t>(t.v[1]) * n;
    const float* cc = vals.data() + static_cast<size_t>(t.v[2]) * n;
    // Column of reference for the values (fixed per triangle, |cx - ref| <= width).
    const Plane<C> plane(a, b, c, area2, ca, cb, cc, n, floor_clamped(minx, 0, W));
    typename Plane<C>::Row pr;
    // Narrow triangles (the refined meshes' usual few pixels) skip the row
    // spans: every column of the box takes the exact test, which decides
    // each pixel as the spans do (a span is certain only where the test
    // cannot differ; see RowSpans), so the pixels and values are the same.
    const bool narrow = c1 - c0 < kNarrowColumns;
    const RowSpans spans = narrow ? RowSpans() : RowSpans(e);
#if defined(__SSE2__)
    const __m128d eb01 = _mm_setr_pd(e[0].b, e[1].b), eb2x = _mm_setr_pd(e[2].b, 0.0);
    const __m128d ec01 = _mm_setr_pd(e[0].c, e[1].c), ec2x = _mm_setr_pd(e[2].c, 0.0);
    const RowSpans::Clamps clamps = RowSpans::clamps(c0, c1);
#endif
    // (y, own and out stepped per row: y = r + 1/2 exactly)
    double y = r0 + 0.5;
    std::uint8_t* own = owner.data() + static_cast<size_t>(r0 - ty0) * tw;  // column tx0
    float* out = col.data() + static_cast<size_t>(r0 - ty0) * tw * n;
    for (int r = r0; r <= r1; ++r, y += 1.0, own += tw, out += static_cast<size_t>(tw) * n) {
#if defined(__SSE2__)
      // rb_k = b_k y + c_k, edges 0 and 1 in one register (the same operations)
      const __m128d yv = _mm_set1_pd(y);
      const __m128d rb01 = _mm_add_pd(_mm_mul_pd(eb01, yv), ec01);
      const __m128d rb2x = _mm_add_pd(_mm_mul_pd(eb2x, yv), ec2x);
      double rb[3];
      _mm_storeu_pd(rb, rb01);
      rb[2] = _mm_cvtsd_f64(rb2x);
#else
      const double rb[3] = {e[0].b * y + e[0].c, e[1].b * y + e[1].c, e[2].b * y + e[2].c};
#endif
      if (narrow && !plane.thin) {
        // The exact test below without branches: each pixel of the box
        // keeps its bits unless the test holds (the unpredictable branches
        // cost more than the few extra evaluations).
        plane.row(y, pr, n);
        // (x = cx + 1/2 and d = cx - ref stepped exactly)
        double x = c0 + 0.5;
        float d = static_cast<float>(c0 - plane.ref);
        for (int cx = c0; cx <= c1; ++cx, x += 1.0, d += 1.0f) {
          const double w0 = e[0].a * x + rb[0], w1 = e[1].a * x + rb[1], w2 = e[2].a * x + rb[2];
          const bool in = !(w0 < 0) & !(w1 < 0) & !(w2 < 0) & (w0 + w1 + w2 > 0);
          own[cx - tx0] |= static_cast<std::uint8_t>(in);
#if defined(__SSE2__)
          if constexpr (C == 3) {
            // The pixel's 3 values in lanes 0-2 (base + step * d: bv[0] and
            // sv[0] are (b0, b1, b2, b0) and (s0, s1, s2, s0)), blended into
            // 4 floats of the tile (the 4th, the next pixel's or the
            // padding's, written back unchanged).
            const __m128 v = _mm_add_ps(pr.bv[0], _mm_mul_ps(plane.sv[0], _mm_set1_ps(d)));
            const __m128 m = _mm_and_ps(_mm_castsi128_ps(_mm_setr_epi32(-1, -1, -1, 0)),
                                        _mm_castsi128_ps(_mm_set1_epi32(-static_cast<int>(in))));
            float* o = out + 3 * static_cast<size_t>(cx - tx0);
            _mm_storeu_ps(o, _mm_or_ps(_mm_and_ps(m, v), _mm_andnot_ps(m, _mm_loadu_ps(o))));
            continue;
          }
#endif
          const std::uint32_t keep = in ? 0u : ~0u;  // (a select: no branch)
          float v[Plane<C>::kMax];
          plane.eval_at(pr, d, v, n);
          float* o = out + static_cast<size_t>(n) * (cx - tx0);
          for (int k = 0; k < n; ++k) {
            std::uint32_t ob, vb;
            std::memcpy(&ob, o + k, 4);
            std::memcpy(&vb, v + k, 4);
            ob = (ob & keep) | (vb & ~keep);
            std::memcpy(o + k, &ob, 4);
          }
        }
        continue;
      }
      const RowSpans::Span sp = narrow ? RowSpans::Span{c0, c1, c1 + 1, c1} : 
#if defined(__SSE2__)
                                                     spans.at(rb01, rb2x, clamps);
#else
                                                     spans.at(rb, c0, c1);
#endif
      if (sp.olo > sp.ohi) continue;
      plane.row(y, pr, n);
      // The exact test (the same expressions at every pixel: shared edges
      // are decided consistently) where the span is not certain.
      auto exact = [&](int cx) {
        const double x = cx + 0.5;
        const double w0 = e[0].a * x + rb[0], w1 = e[1].a * x + rb[1], w2 = e[2].a * x + rb[2];
        if (w0 < 0 || w1 < 0 || w2 < 0) return;
        const double sum = w0 + w1 + w2;
        if (!(sum > 0)) return;
        own[cx - tx0] = 1;
        if (plane.thin) {
          const double inv = 1.0 / sum;
          const float l0 = static_cast<float>(w0 * inv), l1 = static_cast<float>(w1 * inv),
                      l2 = static_cast<float>(w2 * inv);
          for (int k = 0; k < n; ++k) out[n * (cx - tx0) + k] = l0 * ca[k] + l1 * cb[k] + l2 * cc[k];
        } else {
          plane.eval(pr, cx, out + static_cast<size_t>(n) * (cx - tx0), n);
        }
      };
      const int ilo = plane.thin ? sp.ohi + 1 : sp.ilo, ihi = plane.thin ? sp.ohi : sp.ihi;
      if (ilo <= ihi) plane.eval_run(pr, ilo, ihi, tx0, out, own, n);
      // (rare: a row end within kMargin of an edge, a row without certain columns, a thin triangle)
      if (sp.olo != ilo || ihi != sp.ohi) [[unlikely]] {
        for (int cx = sp.olo; cx < ilo; ++cx) exact(cx);
        for (int cx = std::max(ihi + 1, ilo); cx <= sp.ohi; ++cx) exact(cx);
      }
    }
  }
  if (edgy) fill_nearest<C>(s, vals, n, bins, alpha, o, tile, tv);
  if (bins.seam_start[tile] != bins.seam_start[tile + 1]) blend_seams<C>(s, vals, n, bins, alpha, o, tile, tv);
}

namespace {

// Partially covered pixels whose centre no triangle contains. There are
// none unless a boundary edge crosses the tile (the mesh has no cracks:
// shared edges are tested consistently, and a pixel whose square the
// outline does not cross is either uncovered or has its centre inside) or
// a folded (or degenerate) triangle lies in it (`edgy`, shade_tile()).
template <int C>
void fill_nearest(const RasterGeometry& s, const std::vector<float>& vals, int n, const RasterBins& bins,
                  const float* alpha, const RasterOptions& o, int tile, TileValues& tv) {
  const int W = o.width;
  const int tx0 = tv.x0, ty0 = tv.y0, tw = tv.w, th = tv.h;
  std::vector<std::uint8_t>& owner = tv.owner;
  std::vector<float>& col = tv.val;
  const int* list = bins.tris.data() + bins.start[tile];
  const int count = bins.start[tile + 1] - bins.start[tile];
  // Is any covered pixel without values? (16 pixels per step with SSE2)
  int missing = 0;
  for (int r = 0; r < th && missing == 0; ++r) {
    const std::uint8_t* own = owner.data() + static_cast<size_t>(r) * tw;
    const float* al = alpha + static_cast<size_t>(r) * W + tx0;
    int cx = 0;
#if defined(__SSE2__)
    const __m128 zero = _mm_setzero_ps();
    for (; cx + 16 <= tw; cx += 16) {
      const __m128i none = _mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(own + cx)), _mm_setzero_si128());
      const __m128i a01 = _mm_packs_epi32(_mm_castps_si128(_mm_cmpgt_ps(_mm_loadu_ps(al + cx), zero)),
                                          _mm_castps_si128(_mm_cmpgt_ps(_mm_loadu_ps(al + cx + 4), zero)));
      const __m128i a23 = _mm_packs_epi32(_mm_castps_si128(_mm_cmpgt_ps(_mm_loadu_ps(al + cx + 8), zero)),
                                          _mm_castps_si128(_mm_cmpgt_ps(_mm_loadu_ps(al + cx + 12), zero)));
      missing |= _mm_movemask_epi8(_mm_and_si128(none, _mm_packs_epi16(a01, a23)));
    }
#endif
    for (; cx < tw; ++cx) missing |= (own[cx] == 0) & (al[cx] > 0);
  }
  if (missing == 0) return;
  std::vector<double>& best = tv.best;
  best.assign(static_cast<size_t>(tw) * th, kInf);
  // Pass 0: boundary and folded triangles, near the pixel (the nearest
  // covered point is within half a pixel diagonal of the centre). Pass 1
  // (rare, numerical corner cases): every triangle of the tile.
  for (int pass = 0; pass < 2 && missing > 0; ++pass) {
    for (int li = 0; li < count; ++li) {
      const int ti = list[li];
      if (pass == 0 && !(s.flags[ti] & (kBoundary | kFolded))) continue;
      const RasterTri& t = s.tris[ti];
      const Vec2 a = s.pix[t.v[0]], b = s.pix[t.v[1]], c = s.pix[t.v[2]];
      const double reach = pass == 0 ? 0.7072 : kInf;
      const double minx = std::min({a.x, b.x, c.x}) - reach, maxx = std::max({a.x, b.x, c.x}) + reach;
      const double miny = std::min({a.y, b.y, c.y}) - reach, maxy = std::max({a.y, b.y, c.y}) + reach;
      const int c0 = ceil_clamped(minx - 0.5, tx0, tx0 + tw), c1 = floor_clamped(maxx - 0.5, tx0 - 1, tx0 + tw - 1);
      const int r0 = ceil_clamped(miny - 0.5, ty0, ty0 + th), r1 = floor_clamped(maxy - 0.5, ty0 - 1, ty0 + th - 1);
      const float* va = vals.data() + static_cast<size_t>(t.v[0]) * n;
      const float* vb = vals.data() + static_cast<size_t>(t.v[1]) * n;
      const float* vc = vals.data() + static_cast<size_t>(t.v[2]) * n;
      for (int r = r0; r <= r1; ++r)
        for (int cx = c0; cx <= c1; ++cx) {
          const size_t i = static_cast<size_t>(r - ty0) * tw + (cx - tx0);
          if (owner[i] != 0 || !(alpha[static_cast<size_t>(r - ty0) * W + cx] > 0)) continue;
          double w[3];
          const double d = closest_point_on_triangle({cx + 0.5, r + 0.5}, a, b, c, w);
          if (!(d < best[i])) continue;
          best[i] = d;
          for (int k = 0; k < n; ++k) col[n * i + k] = static_cast<float>(w[0] * va[k] + w[1] * vb[k] + w[2] * vc[k]);
        }
    }
    missing = 0;
    for (int r = 0; r < th; ++r) {  // (rows and columns: no division per pixel)
      const size_t row = static_cast<size_t>(r) * tw;
      const float* al = alpha + static_cast<size_t>(r) * W + tx0;
      for (int cx = 0; cx < tw; ++cx)
        missing += (owner[row + cx] == 0) & (best[row + cx] == kInf) & (al[cx] > 0);
    }
  }
  for (size_t i = 0; i < best.size(); ++i)  // coloured by nearest: 2 (branch-free)
    owner[i] = static_cast<std::uint8_t>(owner[i] + 2 * ((owner[i] == 0) & (best[i] < kInf)));
}

// True when segment (a, b) passes through the open unit square at (x0, y0)
// (not only along its sides or through a corner): the part of the segment
// inside the closed square (Liang-Barsky) has positive length and its
// midpoint lies strictly inside (a chord of a convex square either lies on
// one side line or has its midpoint in the interior).
bool crosses_open_square(Vec2 a, Vec2 b, double x0, double y0) {
  a = a - Vec2{x0, y0}, b = b - Vec2{x0, y0};
  const Vec2 d = b - a;
  double t0 = 0, t1 = 1;
  auto clip = [&](double p, double q) {  // keep t with p t <= q
    if (p == 0) return q >= 0;
    const double t = q / p;
    if (p < 0) {
      if (t > t1) return false;
      t0 = std::max(t0, t);
    } else {
      if (t < t0) return false;
      t1 = std::min(t1, t);
    }
    return true;
  };
  if (!clip(-d.x, a.x) || !clip(d.x, 1 - a.x) || !clip(-d.y, a.y) || !clip(d.y, 1 - a.y) || !(t0 < t1)) return false;
  const double tm = 0.5 * (t0 + t1);
  const double mx = a.x + tm * d.x, my = a.y + tm * d.y;
  return mx > 0 && mx < 1 && my > 0 && my < 1;
}

// The area and centroid of triangle (a, b, c) inside the unit square
// [0, 1]^2 (Sutherland-Hodgman against its four sides); area 0 when they
// do not overlap.
double clipped_area(Vec2 a, Vec2 b, Vec2 c, Vec2& centroid) {
  Vec2 buf[2][8];
  int count = 3;
  buf[0][0] = a, buf[0][1] = b, buf[0][2] = c;
  int cur = 0;
  for (int side = 0; side < 4 && count > 0; ++side) {
    const int axis = side & 1;             // 0: x, 1: y
    const double bound = side < 2 ? 0 : 1;  // sides 0, 1: >= 0; sides 2, 3: <= 1
    auto inside = [&](Vec2 p) {
      const double v = axis == 0 ? p.x : p.y;
      return side < 2 ? v >= bound : v <= bound;
    };
    const Vec2* in = buf[cur];
    Vec2* out = buf[cur ^ 1];
    int m = 0;
    for (int i = 0; i < count; ++i) {
      const Vec2 p = in[i], q = in[(i + 1) % count];
      const bool pin = inside(p), qin = inside(q);
      if (pin) out[m++] = p;
      if (pin != qin) {
        const double pv = axis == 0 ? p.x : p.y, qv = axis == 0 ? q.x : q.y;
        const double t = (bound - pv) / (qv - pv);
        Vec2 x{p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
        (axis == 0 ? x.x : x.y) = bound;
        out[m++] = x;
      }
    }
    count = m;
    cur ^= 1;
  }
  if (count < 3) return 0;
  const Vec2* poly = buf[cur];
  double a2 = 0, cx = 0, cy = 0;
  for (int i = 0; i < count; ++i) {
    const Vec2 p = poly[i], q = poly[(i + 1) % count];
    const double w = cross(p, q);
    a2 += w, cx += (p.x + q.x) * w, cy += (p.y + q.y) * w;
  }
  if (!(a2 != 0)) return 0;
  centroid = {cx / (3 * a2), cy / (3 * a2)};
  return 0.5 * std::fabs(a2);
}

// Pixels whose open square a colour seam crosses (and that are covered)
// take the exact area average of the triangles' values over the pixel
// (rasterize.h): per pixel, the triangles of the tile's list in ascending
// order (every triangle meeting the pixel is in its tile's list, so the sums
// are the same bits whatever the tiles and threads).
template <int C>
void blend_seams(const RasterGeometry& s, const std::vector<float>& vals, int n, const RasterBins& bins,
                 const float* alpha, const RasterOptions& o, int tile, TileValues& tv) {
  const int W = o.width;
  const int tx0 = tv.x0, ty0 = tv.y0, tw = tv.w, th = tv.h;
  std::vector<int>& slot = tv.seam_slot;
  slot.assign(static_cast<size_t>(tw) * th, -1);
  int slots = 0, bx0 = tw, bx1 = -1, by0 = th, by1 = -1;  // the marked pixels' box (tile columns / rows)
  for (int k = bins.seam_start[tile]; k < bins.seam_start[tile + 1]; ++k) {
    const RasterSegment& g = s.seams[bins.seam_ids[k]];
    const int c0 = floor_clamped(std::min(g.a.x, g.b.x), tx0, tx0 + tw - 1);
    const int c1 = floor_clamped(std::max(g.a.x, g.b.x), tx0, tx0 + tw - 1);
    const int r0 = floor_clamped(std::min(g.a.y, g.b.y), ty0, ty0 + th - 1);
    const int r1 = floor_clamped(std::max(g.a.y, g.b.y), ty0, ty0 + th - 1);
    for (int r = r0; r <= r1; ++r)
      for (int cx = c0; cx <= c1; ++cx) {
        const size_t i = static_cast<size_t>(r - ty0) * tw + (cx - tx0);
        if (slot[i] >= 0 || !(alpha[static_cast<size_t>(r - ty0) * W + cx] > 0)) continue;
        if (!crosses_open_square(g.a, g.b, cx, r)) continue;
        slot[i] = slots++;
        bx0 = std::min(bx0, cx - tx0), bx1 = std::max(bx1, cx - tx0);
        by0 = std::min(by0, r - ty0), by1 = std::max(by1, r - ty0);
      }
  }
  if (slots == 0) return;
  std::vector<double>& sum = tv.seam_sum;  // per slot: area, then n area-weighted values
  sum.assign(static_cast<size_t>(slots) * (n + 1), 0.0);
  const int* list = bins.tris.data() + bins.start[tile];
  const int count = bins.start[tile + 1] - bins.start[tile];
  for (int li = 0; li < count; ++li) {
    const RasterTri& t = s.tris[list[li]];
    const Vec2 a = s.pix[t.v[0]], b = s.pix[t.v[1]], c = s.pix[t.v[2]];
    // The pixel squares the triangle's box meets, within the marked box.
    const int c0 = std::max(floor_clamped(std::min({a.x, b.x, c.x}), tx0 - 1, tx0 + tw), tx0 + bx0);
    const int c1 = std::min(ceil_clamped(std::max({a.x, b.x, c.x}), tx0 - 1, tx0 + tw) - 1, tx0 + bx1);
    const int r0 = std::max(floor_clamped(std::min({a.y, b.y, c.y}), ty0 - 1, ty0 + th), ty0 + by0);
    const int r1 = std::min(ceil_clamped(std::max({a.y, b.y, c.y}), ty0 - 1, ty0 + th) - 1, ty0 + by1);
    if (c0 > c1 || r0 > r1) continue;
    const float* va = vals.data() + static_cast<size_t>(t.v[0]) * n;
    const float* vb = vals.data() + static_cast<size_t>(t.v[1]) * n;
    const float* vc = vals.data() + static_cast<size_t>(t.v[2]) * n;
    for (int r = r0; r <= r1; ++r)
      for (int cx = c0; cx <= c1; ++cx) {
        const int k = slot[static_cast<size_t>(r - ty0) * tw + (cx - tx0)];
        if (k < 0) continue;
        // In the pixel's own coordinates (its square is [0, 1]^2).
        const Vec2 o0{static_cast<double>(cx), static_cast<double>(r)};
        const Vec2 pa = a - o0, pb = b - o0, pc = c - o0;
        const double area2 = cross(pb - pa, pc - pa);
        if (!(area2 != 0)) continue;
        Vec2 g{};
        const double area = clipped_area(pa, pb, pc, g);
        if (!(area > 0)) continue;
        // The triangle's values at the centroid g of its part: their mean over it.
        const double l0 = cross(pb - g, pc - g) / area2, l1 = cross(pc - g, pa - g) / area2, l2 = 1 - l0 - l1;
        double* acc = sum.data() + static_cast<size_t>(k) * (n + 1);
        acc[0] += area;
        for (int j = 0; j < n; ++j) acc[1 + j] += area * (l0 * va[j] + l1 * vb[j] + l2 * vc[j]);
      }
  }
  for (int r = by0; r <= by1; ++r)
    for (int cx = bx0; cx <= bx1; ++cx) {
      const size_t i = static_cast<size_t>(r) * tw + cx;
      const int k = slot[i];
      if (k < 0) continue;
      const double* acc = sum.data() + static_cast<size_t>(k) * (n + 1);
      if (!(acc[0] > 0)) continue;
      float* out = tv.val.data() + i * n;
      for (int j = 0; j < n; ++j) out[j] = static_cast<float>(acc[1 + j] / acc[0]);
      if (tv.owner[i] == 0) tv.owner[i] = 1;
    }
}

}  // namespace

#define SURF2D_RASTER_TILES_INSTANTIATE(C)                                                                     \
  template std::vector<float> vertex_values<C>(const RasterMesh&, const RasterGeometry&, const RasterOptions&); \
  template void shade_tile<C>(const RasterGeometry&, const std::vector<float>&, int, const RasterBins&,        \
                              const float*, const RasterOptions&, int, TileValues&);
SURF2D_RASTER_TILES_INSTANTIATE(0)
SURF2D_RASTER_TILES_INSTANTIATE(1)
SURF2D_RASTER_TILES_INSTANTIATE(2)
SURF2D_RASTER_TILES_INSTANTIATE(3)
SURF2D_RASTER_TILES_INSTANTIATE(4)

}  // namespace surf2d::detail
