// One channel over a one-tile image (raster_height.h): the arithmetic of
// raster_geometry.cpp and rasterize_tiles.cpp (C = 1, one tile), per
// triangle and per pixel the same expressions in the same order.
#include "gradmesh/raster_height.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define SURF2D_HEIGHT_AVX2 1
#endif

#include "core/geometry.h"
#include "core/parallel.h"
#include "gradmesh/detail/raster_geometry.h"
#include "gradmesh/folds.h"

namespace surf2d {
namespace {

using detail::ceil_clamped;
using detail::floor_clamped;

constexpr double kInf = std::numeric_limits<double>::infinity();

// One non-thin triangle's rows: the exact test at the centres of columns
// [c0, c1] of rows [r0, r1] and its plane's values where it holds.
struct TriRows {
  double ea[3], eb[3], ec[3];
  double k0, gy, ay;
  float step;
  int ref, c0, c1, r0, r1;
};

#if SURF2D_HEIGHT_AVX2
bool avx2_allowed = true;  // (detail::allow_raster_height_avx2(): tests)

bool use_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has && avx2_allowed;
}

// The pair loop of rasterize_height_tile() four columns at a time (AVX2,
// chosen at run time): the same double operations per centre, the same
// float values; lanes past c1 keep their pixels. Writes up to 3 pixels past
// a row (val and owner have that padding).
[[gnu::target("avx2")]] void rows_avx2(const TriRows& t, int W, std::uint8_t* owner, float* val) {
  // (owner bytes of the 16 masks of 4 lanes)
  static constexpr std::uint32_t kOwn[16] = {
      0x00000000u, 0x00000001u, 0x00000100u, 0x00000101u, 0x00010000u, 0x00010001u, 0x00010100u, 0x00010101u,
      0x01000000u, 0x01000001u, 0x01000100u, 0x01000101u, 0x01010000u, 0x01010001u, 0x01010100u, 0x01010101u};
  const __m256d ea0 = _mm256_set1_pd(t.ea[0]), ea1 = _mm256_set1_pd(t.ea[1]), ea2 = _mm256_set1_pd(t.ea[2]);
  const __m256d zero = _mm256_setzero_pd(), four = _mm256_set1_pd(4.0);
  const __m128 stepv = _mm_set1_ps(t.step), fourf = _mm_set1_ps(4.0f);
  const __m128i lane_bits = _mm_setr_epi32(1, 2, 4, 8);
  for (int r = t.r0; r <= t.r1; ++r) {
    const double y = r + 0.5;
    const __m256d rb0 = _mm256_set1_pd(t.eb[0] * y + t.ec[0]), rb1 = _mm256_set1_pd(t.eb[1] * y + t.ec[1]),
                  rb2 = _mm256_set1_pd(t.eb[2] * y + t.ec[2]);
    const __m128 basev = _mm_set1_ps(static_cast<float>(t.k0 + t.gy * (y - t.ay)));
    std::uint8_t* own = owner + static_cast<size_t>(r) * W;
    float* out = val + static_cast<size_t>(r) * W;
    __m256d x = _mm256_add_pd(_mm256_set1_pd(t.c0), _mm256_setr_pd(0.5, 1.5, 2.5, 3.5));
    __m128 d = _mm_cvtepi32_ps(_mm_add_epi32(_mm_set1_epi32(t.c0 - t.ref), _mm_setr_epi32(0, 1, 2, 3)));
    for (int cx = t.c0; cx <= t.c1; cx += 4) {
      const __m256d w0 = _mm256_add_pd(_mm256_mul_pd(ea0, x), rb0), w1 = _mm256_add_pd(_mm256_mul_pd(ea1, x), rb1),
                    w2 = _mm256_add_pd(_mm256_mul_pd(ea2, x), rb2);
      __m256d in = _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(w0, zero, _CMP_NLT_UQ), _mm256_cmp_pd(w1, zero, _CMP_NLT_UQ)),
                                 _mm256_cmp_pd(w2, zero, _CMP_NLT_UQ));
      in = _mm256_and_pd(in, _mm256_cmp_pd(_mm256_add_pd(_mm256_add_pd(w0, w1), w2), zero, _CMP_GT_OQ));
      const int left = t.c1 - cx + 1;
      const int bits = _mm256_movemask_pd(in) & (left >= 4 ? 15 : (1 << left) - 1);
      const __m128 v = _mm_add_ps(basev, _mm_mul_ps(stepv, d));
      const __m128 keep =
          _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(bits), lane_bits), _mm_setzero_si128()));
      const __m128 old = _mm_loadu_ps(out + cx);
      _mm_storeu_ps(out + cx, _mm_or_ps(_mm_and_ps(keep, old), _mm_andnot_ps(keep, v)));
      std::uint32_t o4;
      std::memcpy(&o4, own + cx, 4);
      o4 |= kOwn[bits];
      std::memcpy(own + cx, &o4, 4);
      x = _mm256_add_pd(x, four);
      d = _mm_add_ps(d, fourf);
    }
  }
}
#endif

// Per-thread scratch, kept between calls (a surface's few KB; the stage
// draws one surface after another on each thread).
struct HeightScratch {
  std::vector<Vec2> pix;
  std::vector<float> vals;
  std::vector<int> tris;             ///< 3 vertex ids per triangle, in face order
  std::vector<std::uint8_t> flags;   ///< detail::RasterTriFlag per triangle
  std::vector<double> area2;         ///< per triangle
  std::vector<int> kept;             ///< triangles whose box meets the image (the tile's list)
  std::vector<std::uint64_t> keys;   ///< directed edges (from << 32 | to), open addressing
  std::vector<int> counts;           ///< copies of each key
  std::vector<int> slot;             ///< per face edge: its key's slot
  detail::RasterGeometry geometry;   ///< (segments only: the coverage's input)
  std::vector<double> acc;           ///< CoverageBands scratch (all zero between uses)
  std::vector<std::uint8_t> owner;
  std::vector<float> val;
  std::vector<double> best;
};

HeightScratch& scratch() {
  thread_local HeightScratch s;
  return s;
}

constexpr std::uint64_t kEmptyKey = ~std::uint64_t{0};

inline std::size_t hash_slot(std::uint64_t key, int shift) {
  return static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ull) >> shift);
}

// The mesh's faces and finite vertices (the rest of height_tile_applies()).
bool faces_apply(const RasterMesh& m) {
  const int nv = m.num_vertices(), nf = m.num_faces();
  if (m.face_offsets.empty() || m.face_offsets.front() != 0 ||
      m.face_offsets.back() != static_cast<int>(m.face_vertices.size()))
    return false;
  for (int f = 0; f < nf; ++f) {
    const int n = m.face_offsets[f + 1] - m.face_offsets[f];
    if (n != 3 && n != 4) return false;
  }
  bool ok = true;
  for (int v : m.face_vertices) ok &= static_cast<unsigned>(v) < static_cast<unsigned>(nv);
  return ok;
}

bool options_apply(const RasterMesh& m, const RasterOptions& o) {
  if (m.channels != 1 || m.values == nullptr || !m.weld.empty()) return false;
  if (o.tile_size < 8 || o.tile_size > 1024 || (o.tile_size & (o.tile_size - 1)) != 0) return false;
  if (!(o.window == RasterOptions::Window{})) return false;  // (a sub-window: the general path)
  return o.width >= 1 && o.height >= 1 && o.width <= o.tile_size && o.height <= o.tile_size;
}

}  // namespace

bool height_tile_applies(const RasterMesh& m, const RasterOptions& o) {
  if (!options_apply(m, o) || !faces_apply(m)) return false;
  const int st = m.stride > 0 ? m.stride : 1;
  for (int v = 0; v < m.num_vertices(); ++v) {
    const Vec2 p = m.positions[v];
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(m.values[static_cast<size_t>(v) * st])))
      return false;
  }
  return true;
}

bool rasterize_height_tile(const RasterMesh& m, const RasterOptions& o, float* values, float* coverage) {
  validate_view(o.view);
  validate_size(o.width, o.height);
  check_threads(o.threads, "rasterize: RasterOptions::threads");
  if (!options_apply(m, o) || !faces_apply(m)) return false;
  HeightScratch& s = scratch();
  const int W = o.width, H = o.height;
  const int nv = m.num_vertices(), nf = m.num_faces();
  const int st = m.stride > 0 ? m.stride : 1;

  // Pixel-space vertices and float values (build_raster_geometry(),
  // vertex_values()); a non-finite one leaves the mesh to the general path.
  const double sx = o.width / (o.view.x1 - o.view.x0), sy = o.height / (o.view.y1 - o.view.y0);
  s.pix.resize(nv);
  s.vals.resize(nv);
  bool finite = true;
  for (int v = 0; v < nv; ++v) {
    const Vec2 p = m.positions[v];
    const double h = m.values[static_cast<size_t>(v) * st];
    finite &= std::isfinite(p.x) & std::isfinite(p.y) & std::isfinite(h);
    s.pix[v] = {(p.x - o.view.x0) * sx, (p.y - o.view.y0) * sy};
    s.vals[v] = static_cast<float>(h);
  }
  if (!finite) return false;
  const Vec2* pix = s.pix.data();
  const float* vals = s.vals.data();

  // Triangles in face order (core/face_triangles.h: quads as (v0 v1 v2), (v0 v2 v3)),
  // their signed areas and orientation flags.
  const int ntri = static_cast<int>(m.face_vertices.size()) - 2 * nf;
  s.tris.resize(3 * static_cast<size_t>(ntri));
  s.flags.resize(ntri);
  s.area2.resize(ntri);
  long long positive = 0, negative = 0;
  {
    int t = 0;
    for (int f = 0; f < nf; ++f) {
      const int b = m.face_offsets[f], n = m.face_offsets[f + 1] - b;
      const int* fv = m.face_vertices.data() + b;
      for (int k = 0; k < n - 2; ++k, ++t) {
        const int v0 = fv[0], v1 = fv[k + 1], v2 = fv[k + 2];
        int* tv = s.tris.data() + 3 * static_cast<size_t>(t);
        tv[0] = v0, tv[1] = v1, tv[2] = v2;
        const double a2 = cross(pix[v1] - pix[v0], pix[v2] - pix[v0]);
        s.area2[t] = a2;
        s.flags[t] = a2 > 0 ? detail::kPositive : a2 < 0 ? detail::kNegative : 0;
        positive += a2 > 0, negative += a2 < 0;
      }
    }
  }
  double total = 0;
  if (positive == negative)
    for (double a2 : s.area2)
      if (std::isfinite(a2)) total += a2;
  const std::uint8_t majority =
      majority_orientation(positive, negative, total) > 0 ? detail::kPositive : detail::kNegative;
  for (int t = 0; t < ntri; ++t)
    if (!(s.flags[t] & majority)) s.flags[t] |= detail::kFolded;

  // Boundary edges (build_raster_geometry()): face edges a->b whose count
  // exceeds that of b->a, in face order, counted in a hash table of the
  // directed edges instead of per-point lists.
  const int nedges = static_cast<int>(m.face_vertices.size());
  int bits = 4;
  while ((1 << bits) < 2 * nedges) ++bits;
  const int shift = 64 - bits;
  const std::size_t mask = (std::size_t{1} << bits) - 1;
  s.keys.assign(std::size_t{1} << bits, kEmptyKey);
  s.counts.resize(std::size_t{1} << bits);
  s.slot.resize(nedges);
  auto key_of = [](int a, int b) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
  };
  for (int f = 0; f < nf; ++f) {
    const int b = m.face_offsets[f], n = m.face_offsets[f + 1] - b;
    for (int k = 0; k < n; ++k) {
      const std::uint64_t key = key_of(m.face_vertices[b + k], m.face_vertices[b + (k + 1 == n ? 0 : k + 1)]);
      std::size_t h = hash_slot(key, shift);
      while (s.keys[h] != key && s.keys[h] != kEmptyKey) h = (h + 1) & mask;
      if (s.keys[h] == kEmptyKey) s.keys[h] = key, s.counts[h] = 0;
      ++s.counts[h];
      s.slot[b + k] = static_cast<int>(h);
    }
  }
  auto count_of = [&](std::uint64_t key) {
    std::size_t h = hash_slot(key, shift);
    while (s.keys[h] != key) {
      if (s.keys[h] == kEmptyKey) return 0;
      h = (h + 1) & mask;
    }
    return s.counts[h];
  };
  std::vector<detail::RasterSegment>& segments = s.geometry.segments;
  segments.clear();
  {
    int tri0 = 0;
    for (int f = 0; f < nf; ++f) {
      const int b = m.face_offsets[f], n = m.face_offsets[f + 1] - b;
      for (int k = 0; k < n; ++k) {
        const int va = m.face_vertices[b + k], vb = m.face_vertices[b + (k + 1 == n ? 0 : k + 1)];
        const int ab = s.counts[s.slot[b + k]], ba = count_of(key_of(vb, va));
        if (ab == ba) continue;
        s.flags[tri0 + (n == 4 && k >= 2 ? 1 : 0)] |= detail::kBoundary;  // (face_edge_triangle())
        if (ab > ba) segments.push_back({pix[va], pix[vb], static_cast<double>(ab - ba) / ab});
      }
      tri0 += n - 2;
    }
  }

  // Coverage straight into `coverage` (one band: the image is one tile).
  {
    const detail::CoverageBands bands(s.geometry, o);
    for (int band = 0; band < bands.count(); ++band)
      bands.band(band, s.acc, coverage + static_cast<size_t>(band) * o.tile_size * W);
  }

  // Scan conversion (shade_tile()): every triangle whose box meets the
  // image, in order, by the exact edge test at the pixel centres of its box
  // (later triangles overwrite earlier ones; shade_tile() tests boxes of 6
  // columns or more only where its row spans are uncertain, which decides
  // the same pixels: detail/raster_tiles.h), into the scratch `val`, which
  // holds the result where owner != 0 (stale bits elsewhere). Both have a
  // padding of 4 pixels: the groups of 2 or 4 columns below may reach up to
  // 3 past a row.
  const size_t npix = static_cast<size_t>(W) * H;
  s.owner.assign(npix + 4, 0);
  s.val.resize(npix + 4);
  std::uint8_t* owner = s.owner.data();
  float* val = s.val.data();
  s.kept.resize(ntri);
  int nkept = 0;
  bool edgy = false;
#if SURF2D_HEIGHT_AVX2
  const bool avx2 = use_avx2();
#endif
  for (int t = 0; t < ntri; ++t) {
    const int* tv = s.tris.data() + 3 * static_cast<size_t>(t);
    const Vec2 a = pix[tv[0]], b = pix[tv[1]], c = pix[tv[2]];
    const double minx = std::min({a.x, b.x, c.x}), maxx = std::max({a.x, b.x, c.x});
    const double miny = std::min({a.y, b.y, c.y}), maxy = std::max({a.y, b.y, c.y});
    if (!(maxx >= 0 && maxy >= 0 && minx < W && miny < H)) continue;  // (bin_raster_triangles()'s one-tile list)
    s.kept[nkept++] = t;
    edgy |= (s.flags[t] & (detail::kBoundary | detail::kFolded)) != 0;
    const int c0 = ceil_clamped(minx - 0.5, 0, W), c1 = floor_clamped(maxx - 0.5, -1, W - 1);
    const int r0 = ceil_clamped(miny - 0.5, 0, H), r1 = floor_clamped(maxy - 0.5, -1, H - 1);
    if (c0 > c1 || r0 > r1) continue;
    const double area2 = s.area2[t];
    if (!(area2 != 0)) continue;
    const double sg = area2 < 0 ? -1.0 : 1.0;
    const detail::RasterEdge e0 = detail::raster_edge(b, c, tv[1], tv[2], sg),
                             e1 = detail::raster_edge(c, a, tv[2], tv[0], sg),
                             e2 = detail::raster_edge(a, b, tv[0], tv[1], sg);
    const float ca = vals[tv[0]], cb = vals[tv[1]], cc = vals[tv[2]];
    // The plane (Plane<1>): reference column, thin test, gradient.
    const int ref = floor_clamped(minx, 0, W);
    const Vec2 d1 = b - a, d2 = c - a, d3 = c - b;
    const double longest = std::max({dot(d1, d1), dot(d2, d2), dot(d3, d3)});
    const bool thin = !(longest <= 64 * std::fabs(area2));
    if (!thin) {
      const double inv = 1.0 / area2;
      const double dx = ref + 0.5 - a.x;
      const double f1 = static_cast<double>(cb) - ca, f2 = static_cast<double>(cc) - ca;
      const double gx = (f1 * d2.y - f2 * d1.y) * inv;
      const double gy = (f2 * d1.x - f1 * d2.x) * inv;
      const double k0 = static_cast<double>(ca) + gx * dx;
      const float step = static_cast<float>(gx);
#if SURF2D_HEIGHT_AVX2
      if (avx2) {
        const TriRows tr{{e0.a, e1.a, e2.a}, {e0.b, e1.b, e2.b}, {e0.c, e1.c, e2.c}, k0, gy, a.y, step, ref, c0, c1, r0, r1};
        rows_avx2(tr, W, owner, val);
        continue;
      }
#endif
#if defined(__SSE2__)
      // Two columns at a time: the same double operations per centre
      // (a x + rb, the four comparisons), the values base + step (cx - ref)
      // in float; a lane past c1 keeps its pixel.
      const __m128d ea0 = _mm_set1_pd(e0.a), ea1 = _mm_set1_pd(e1.a), ea2 = _mm_set1_pd(e2.a);
      const __m128d zero = _mm_setzero_pd(), two = _mm_set1_pd(2.0);
      const __m128 stepv = _mm_set1_ps(step), twof = _mm_set1_ps(2.0f);
      for (int r = r0; r <= r1; ++r) {
        const double y = r + 0.5;
        const double rb0 = e0.b * y + e0.c, rb1 = e1.b * y + e1.c, rb2 = e2.b * y + e2.c;
        const int lo = c0, hi = c1;
        const __m128d rbv0 = _mm_set1_pd(rb0), rbv1 = _mm_set1_pd(rb1), rbv2 = _mm_set1_pd(rb2);
        const __m128 basev = _mm_set1_ps(static_cast<float>(k0 + gy * (y - a.y)));
        std::uint8_t* own = owner + static_cast<size_t>(r) * W;
        float* out = val + static_cast<size_t>(r) * W;
        // (x = cx + 1/2 and d = cx - ref stepped by 2: exact, small integers)
        __m128d x = _mm_add_pd(_mm_set1_pd(lo), _mm_setr_pd(0.5, 1.5));
        __m128 d = _mm_cvtepi32_ps(_mm_setr_epi32(lo - ref, lo + 1 - ref, 0, 0));
        for (int cx = lo; cx <= hi; cx += 2) {
          const __m128d w0 = _mm_add_pd(_mm_mul_pd(ea0, x), rbv0), w1 = _mm_add_pd(_mm_mul_pd(ea1, x), rbv1),
                        w2 = _mm_add_pd(_mm_mul_pd(ea2, x), rbv2);
          __m128d in = _mm_and_pd(_mm_and_pd(_mm_cmpnlt_pd(w0, zero), _mm_cmpnlt_pd(w1, zero)), _mm_cmpnlt_pd(w2, zero));
          in = _mm_and_pd(in, _mm_cmpgt_pd(_mm_add_pd(_mm_add_pd(w0, w1), w2), zero));
          const int bitsin = _mm_movemask_pd(in) & (cx < hi ? 3 : 1);
          const __m128 v = _mm_add_ps(basev, _mm_mul_ps(stepv, d));
          const __m128 keep = _mm_castsi128_ps(_mm_cmpeq_epi32(
              _mm_and_si128(_mm_set1_epi32(bitsin), _mm_setr_epi32(1, 2, 0, 0)), _mm_setzero_si128()));
          const __m128 old = _mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(out + cx)));
          _mm_store_sd(reinterpret_cast<double*>(out + cx),
                       _mm_castps_pd(_mm_or_ps(_mm_and_ps(keep, old), _mm_andnot_ps(keep, v))));
          own[cx] |= static_cast<std::uint8_t>(bitsin & 1);
          own[cx + 1] |= static_cast<std::uint8_t>(bitsin >> 1);
          x = _mm_add_pd(x, two);
          d = _mm_add_ps(d, twof);
        }
      }
#else
      for (int r = r0; r <= r1; ++r) {
        const double y = r + 0.5;
        const double rb0 = e0.b * y + e0.c, rb1 = e1.b * y + e1.c, rb2 = e2.b * y + e2.c;
        const float base = static_cast<float>(k0 + gy * (y - a.y));
        std::uint8_t* own = owner + static_cast<size_t>(r) * W;
        float* out = val + static_cast<size_t>(r) * W;
        for (int cx = c0; cx <= c1; ++cx) {
          const double x = cx + 0.5;
          const double w0 = e0.a * x + rb0, w1 = e1.a * x + rb1, w2 = e2.a * x + rb2;
          const bool in = !(w0 < 0) & !(w1 < 0) & !(w2 < 0) & (w0 + w1 + w2 > 0);
          const float v = base + step * static_cast<float>(cx - ref);
          own[cx] |= static_cast<std::uint8_t>(in);
          out[cx] = in ? v : out[cx];
        }
      }
#endif
    } else {
      // Thin: barycentric weights in float at each centre inside.
      for (int r = r0; r <= r1; ++r) {
        const double y = r + 0.5;
        const double rb0 = e0.b * y + e0.c, rb1 = e1.b * y + e1.c, rb2 = e2.b * y + e2.c;
        std::uint8_t* own = owner + static_cast<size_t>(r) * W;
        float* out = val + static_cast<size_t>(r) * W;
        for (int cx = c0; cx <= c1; ++cx) {
          const double x = cx + 0.5;
          const double w0 = e0.a * x + rb0, w1 = e1.a * x + rb1, w2 = e2.a * x + rb2;
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          const double sum = w0 + w1 + w2;
          if (!(sum > 0)) continue;
          own[cx] = 1;
          const double inv = 1.0 / sum;
          const float l0 = static_cast<float>(w0 * inv), l1 = static_cast<float>(w1 * inv),
                      l2 = static_cast<float>(w2 * inv);
          out[cx] = l0 * ca + l1 * cb + l2 * cc;
        }
      }
    }
  }

  // The nearest-point pass (fill_nearest()): partially covered pixels whose
  // centre no triangle holds, from the boundary and folded triangles near
  // them, then (rare) from every triangle of the list. Pixels it gives a
  // value count as drawn (owner 2 there).
  if (edgy) {
    int missing = 0;
    for (size_t i = 0; i < npix; ++i) missing += (owner[i] == 0) & (coverage[i] > 0);
    if (missing > 0) {
      s.best.assign(npix, kInf);
      double* best = s.best.data();
      for (int pass = 0; pass < 2 && missing > 0; ++pass) {
        const double reach = pass == 0 ? 0.7072 : kInf;
        for (int li = 0; li < nkept; ++li) {
          const int t = s.kept[li];
          if (pass == 0 && !(s.flags[t] & (detail::kBoundary | detail::kFolded))) continue;
          const int* tv = s.tris.data() + 3 * static_cast<size_t>(t);
          const Vec2 a = pix[tv[0]], b = pix[tv[1]], c = pix[tv[2]];
          const double minx = std::min({a.x, b.x, c.x}) - reach, maxx = std::max({a.x, b.x, c.x}) + reach;
          const double miny = std::min({a.y, b.y, c.y}) - reach, maxy = std::max({a.y, b.y, c.y}) + reach;
          const int c0 = ceil_clamped(minx - 0.5, 0, W), c1 = floor_clamped(maxx - 0.5, -1, W - 1);
          const int r0 = ceil_clamped(miny - 0.5, 0, H), r1 = floor_clamped(maxy - 0.5, -1, H - 1);
          const float va = vals[tv[0]], vb = vals[tv[1]], vc = vals[tv[2]];
          for (int r = r0; r <= r1; ++r)
            for (int cx = c0; cx <= c1; ++cx) {
              const size_t i = static_cast<size_t>(r) * W + cx;
              if (owner[i] != 0 || !(coverage[i] > 0)) continue;
              double w[3];
              const double d = closest_point_on_triangle({cx + 0.5, r + 0.5}, a, b, c, w);
              if (!(d < best[i])) continue;
              missing -= best[i] == kInf;  // (the count of fill_nearest()'s rescan)
              best[i] = d;
              val[i] = static_cast<float>(w[0] * va + w[1] * vb + w[2] * vc);
            }
        }
      }
      for (size_t i = 0; i < npix; ++i) owner[i] = static_cast<std::uint8_t>(owner[i] | (best[i] < kInf));
    }
  }

  // What rasterize_channels() stores: values and coverage where drawn, 0 elsewhere.
  for (size_t i = 0; i < npix; ++i) {
    const bool on = (owner[i] != 0) & (coverage[i] > 0);
    coverage[i] = on ? coverage[i] : 0.0f;
    values[i] = on ? val[i] : 0.0f;
  }
  return true;
}

#if SURF2D_HEIGHT_AVX2
namespace detail {
void allow_raster_height_avx2(bool allow) { avx2_allowed = allow; }
}  // namespace detail
#else
namespace detail {
void allow_raster_height_avx2(bool) {}
}  // namespace detail
#endif

}  // namespace surf2d
