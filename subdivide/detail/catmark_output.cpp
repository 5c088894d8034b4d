#include "subdivide/detail/catmark_output.h"

#include <algorithm>
#include <cstddef>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/huge_pages.h"
#include "core/parallel.h"
#include "subdivide/evaluate.h"
#include "subdivide/detail/valence_tables.h"
#include "subdivide/rules.h"

namespace surf2d::detail {
namespace {

constexpr int W = 5;  // x, y, 3 colour channels

// A row of 5 doubles: two SSE2 lane pairs (x y, c0 c1) and a scalar (c2).
// Every lane runs the scalar operations in the same order (IEEE, no
// contraction), so the values are the same bits as the scalar loops (and as
// evaluate.cpp's Row<5>).
#if defined(__SSE2__)
struct Row5 {
  __m128d a, b;
  double c;
  static Row5 zero() { return {_mm_setzero_pd(), _mm_setzero_pd(), 0.0}; }
  static Row5 load(const double* x) { return {_mm_loadu_pd(x), _mm_loadu_pd(x + 2), x[4]}; }
  void store(double* o) const {
    _mm_storeu_pd(o, a);
    _mm_storeu_pd(o + 2, b);
    o[4] = c;
  }
  friend Row5 operator+(const Row5& x, const Row5& y) { return {_mm_add_pd(x.a, y.a), _mm_add_pd(x.b, y.b), x.c + y.c}; }
  friend Row5 operator*(double k, const Row5& x) {
    const __m128d kk = _mm_set1_pd(k);
    return {_mm_mul_pd(kk, x.a), _mm_mul_pd(kk, x.b), k * x.c};
  }
  friend Row5 operator*(const Row5& x, double k) {
    const __m128d kk = _mm_set1_pd(k);
    return {_mm_mul_pd(x.a, kk), _mm_mul_pd(x.b, kk), x.c * k};
  }
};
#endif

// The arithmetic of evaluate.cpp's Catmark<5> (face_point, edge_point,
// vertex_point), on rows of 5 doubles: `src` the parent's values, `fp` the
// new face points (scratch, row f = face f), results into a row `o`.
// (A twin, not a use of Catmark<5, 2> with a scratch for its face points:
// that generic kernel's runtime strides made this step 5-8 % slower on the
// 316 x 316 grid of surf2d_bench, 2026-12-18: 169-175 against 156-162 ms,
// alternated on an otherwise idle machine. The equality of the two is
// tested bit for bit: Refine.FinestLevelKernelMatchesPerLevelEvaluationBitForBit.)
struct Step {
  const Level& P;
  const CatmarkTable& T;
  const double* src;
  const double* fp;
  const ValenceTables& vt = valence_tables();

  const double* S(int i) const { return src + static_cast<std::size_t>(i) * W; }
  const double* FP(int f) const { return fp + static_cast<std::size_t>(f) * W; }

  void face_point(int f, double* o) const {
    const int b = P.face_offsets[f], e = P.face_offsets[f + 1];
    const int* fv = P.face_verts.data();
#if defined(__SSE2__)
    Row5 r = Row5::zero();
    for (int c = b; c < e; ++c) r = r + Row5::load(S(fv[c]));
    (r * vt.inverse(e - b)).store(o);
    return;
#endif
    double acc[W] = {0, 0, 0, 0, 0};
    for (int c = b; c < e; ++c) {
      const double* in = S(fv[c]);
      for (int k = 0; k < W; ++k) acc[k] += in[k];
    }
    const double inv = vt.inverse(e - b);
    for (int k = 0; k < W; ++k) o[k] = acc[k] * inv;
  }

  void edge_point(int e, double* o) const {
    const int* ev = P.edge_verts.data();
    const double* a = S(ev[2 * e]);
    const double* b = S(ev[2 * e + 1]);
    const double t = T.edge_t[e];
#if defined(__SSE2__)
    {
      const Row5 ra = Row5::load(a), rb = Row5::load(b);
      if (t >= 1.0) {
        (0.5 * (ra + rb)).store(o);
      } else {
        const int* ef = P.edge_faces.data();
        const Row5 fa = Row5::load(FP(ef[2 * e])), fb = Row5::load(FP(ef[2 * e + 1]));
        if (t <= 0.0) (0.25 * (ra + rb + fa + fb)).store(o);
        else (t * (0.5 * (ra + rb)) + (1.0 - t) * (0.25 * (ra + rb + fa + fb))).store(o);
      }
      return;
    }
#endif
    if (t >= 1.0) {
      for (int k = 0; k < W; ++k) o[k] = 0.5 * (a[k] + b[k]);
      return;
    }
    const int* ef = P.edge_faces.data();
    const double* fa = FP(ef[2 * e]);
    const double* fb = FP(ef[2 * e + 1]);
    if (t <= 0.0) {
      for (int k = 0; k < W; ++k) o[k] = 0.25 * (a[k] + b[k] + fa[k] + fb[k]);
    } else {
      for (int k = 0; k < W; ++k)
        o[k] = t * (0.5 * (a[k] + b[k])) + (1.0 - t) * (0.25 * (a[k] + b[k] + fa[k] + fb[k]));
    }
  }

  void vertex_point(int v, double* o) const {
    const int* veo = P.vert_edge_offsets.data();
    const int* nb = T.neighbours.data();
    const int* vfo = P.vert_face_offsets.data();
    const int* vf = P.vert_faces.data();
    const double* me = S(v);
    const int n = veo[v + 1] - veo[v];
    // scale * ((n-2)/n v + 1/n^2 sum e + 1/n^2 sum f), into o or added to it
    auto smooth_into = [&](double scale, bool first) {
      const SmoothVertexMask m = vt.mask(n);
      double a[W] = {0, 0, 0, 0, 0};
      for (int j = veo[v]; j < veo[v + 1]; ++j) {
        const double* x = S(nb[j]);
        for (int k = 0; k < W; ++k) a[k] += x[k];
      }
      for (int j = vfo[v]; j < vfo[v + 1]; ++j) {
        const double* x = FP(vf[j]);
        for (int k = 0; k < W; ++k) a[k] += x[k];
      }
      for (int k = 0; k < W; ++k) {
        const double x = m.vertex * me[k] + m.edge * a[k];
        o[k] = first ? scale * x : o[k] + scale * x;
      }
    };
    if (T.rule_index[v] < 0) {
      // the plain smooth rule (most vertices); 1.0 * x == x, as in evaluate.cpp
#if defined(__SSE2__)
      const SmoothVertexMask m = vt.mask(n);
      Row5 acc = Row5::zero();
      for (int j = veo[v]; j < veo[v + 1]; ++j) acc = acc + Row5::load(S(nb[j]));
      for (int j = vfo[v]; j < vfo[v + 1]; ++j) acc = acc + Row5::load(FP(vf[j]));
      (m.vertex * Row5::load(me) + m.edge * acc).store(o);
      return;
#else
      smooth_into(1.0, true);
      return;
#endif
    }
    const VertexClass& vc = T.classes[static_cast<std::size_t>(T.rule_index[v])];
    auto rule_into = [&](VertexRule r, double scale, bool first) {
      switch (r) {
        case VertexRule::Smooth:
          smooth_into(scale, first);
          break;
        case VertexRule::Crease: {
          const double* c0 = S(vc.crease[0]);
          const double* c1 = S(vc.crease[1]);
          for (int k = 0; k < W; ++k) {
            const double x = kCreaseVertexWeight * me[k] + kCreaseNeighbourWeight * (c0[k] + c1[k]);
            o[k] = first ? scale * x : o[k] + scale * x;
          }
          break;
        }
        case VertexRule::Corner:
          for (int k = 0; k < W; ++k) o[k] = first ? scale * me[k] : o[k] + scale * me[k];
          break;
      }
    };
    if (vc.parent == vc.child) {
      rule_into(vc.parent, 1.0, true);
    } else {
      rule_into(vc.parent, vc.alpha, true);
      rule_into(vc.child, 1.0 - vc.alpha, false);
    }
  }
};

inline void store(const double* o, Vec2& p, std::array<double, 3>& c) {
  p.x = o[0];
  p.y = o[1];
  c[0] = o[2];
  c[1] = o[3];
  c[2] = o[4];
}

}  // namespace

void catmark_step_into(const Level& P, const CatmarkTable& T, const double* src, double* scratch,
                       std::vector<Vec2>& positions, std::vector<std::array<double, 3>>& colors, int threads) {
  const int V = P.num_vertices, E = P.num_edges(), F = P.num_faces();
  const std::size_t N = static_cast<std::size_t>(V) + E + F;
  const Step s{P, T, src, scratch};
  // 1. Face points into the scratch rows (fresh memory there is first
  //    touched here, in order).
  for_range(threads, F, kEvalGrain, [&](int f0, int f1) {
    for (int f = f0; f < f1; ++f) s.face_point(f, scratch + static_cast<std::size_t>(f) * W);
  });
  // 2. The outputs in index order, a block at a time: each block of both
  //    arrays is value-initialised (resize) and then overwritten while in
  //    cache. Blocks are cut at the region boundaries (V, V + E) only by the
  //    per-row dispatch below, which keeps the inner loops branch-free.
  positions.clear();
  colors.clear();
  positions.reserve(N);
  colors.reserve(N);
  advise_huge_pages(positions.data(), N * sizeof(Vec2));
  advise_huge_pages(colors.data(), N * sizeof(colors[0]));
  constexpr std::size_t kBlock = 16 * 1024;  // rows: 640 KiB of output per block
  const std::size_t VE = static_cast<std::size_t>(V) + E;
  for (std::size_t b0 = 0; b0 < N; b0 += kBlock) {
    const std::size_t b1 = std::min(N, b0 + kBlock);
    positions.resize(b1);
    colors.resize(b1);
    Vec2* p = positions.data();
    std::array<double, 3>* c = colors.data();
    for_range(threads, b1 - b0, static_cast<std::size_t>(kEvalGrain), [&](std::size_t i0, std::size_t i1) {
      const std::size_t r0 = b0 + i0, r1 = b0 + i1;
      double o[W];
      std::size_t i = r0;
      for (const std::size_t end = std::min(r1, static_cast<std::size_t>(V)); i < end; ++i) {
        s.vertex_point(static_cast<int>(i), o);
        store(o, p[i], c[i]);
      }
      for (const std::size_t end = std::min(r1, VE); i < end; ++i) {
        s.edge_point(static_cast<int>(i - V), o);
        store(o, p[i], c[i]);
      }
      for (; i < r1; ++i) store(scratch + (i - VE) * W, p[i], c[i]);
    });
  }
}

}  // namespace surf2d::detail
