#include "subdivide/evaluate.h"

#include <algorithm>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <vector>

#include "core/parallel.h"
#include "core/static_count.h"
#include "subdivide/detail/valence_tables.h"

namespace surf2d {
namespace {

// W > 0: compile-time width; W == 0: runtime width `w`.
template <int W>
using Width = StaticCount<W>;

template <int W>
inline void stencil_row(const StencilTable& t, int r, const double* src, int ss, double* dst, int ds, int w) {
  double* out = dst + static_cast<size_t>(r) * ds;
  for (int k = 0; k < w; ++k) out[k] = 0;
  for (int j = t.offsets[r]; j < t.offsets[r + 1]; ++j) {
    const double* in = src + static_cast<size_t>(t.indices[j]) * ss;
    const double a = t.weights[j];
    for (int k = 0; k < w; ++k) out[k] += a * in[k];
  }
}

template <int W>
void stencil_kernel(const StencilTable& t, const double* src, int ss, double* dst, int ds, int w_rt, int threads) {
  const int w = Width<W>::get(w_rt);
  for_range(threads, t.num_rows(), kEvalGrain, [&](int r0, int r1) {
    for (int r = r0; r < r1; ++r) stencil_row<W>(t, r, src, ss, dst, ds, w);
  });
}

template <int W>
void stencil_rows_kernel(const StencilTable& t, std::span<const int> rows, const double* src, int ss, double* dst,
                         int ds, int w_rt, int threads) {
  const int w = Width<W>::get(w_rt);
  for_range(threads, static_cast<int>(rows.size()), kEvalGrain, [&](int i0, int i1) {
    for (int i = i0; i < i1; ++i) stencil_row<W>(t, rows[i], src, ss, dst, ds, w);
  });
}

using detail::valence_tables;
using detail::ValenceTables;

// Where a Catmull-Clark step writes (and reads back its new face points):
// one interleaved buffer (W0 == 0: dst + i * ds), or, for W0 > 0, the first
// W0 channels in d0 (stride s0) and the others in d1 (stride s1), e.g.
// positions and colours of the finest level written straight into the
// output arrays from an interleaved xy + colour source. The arithmetic per
// channel is the same either way.
template <int W0>
struct Out {
  double* d0;
  int s0;
  double* d1;
  int s1;
  double& at(int i, int k) const {
    if constexpr (W0 == 0) return d0[static_cast<size_t>(i) * s0 + k];
    else return k < W0 ? d0[static_cast<size_t>(i) * s0 + k] : d1[static_cast<size_t>(i) * s1 + (k - W0)];
  }
};

// A row of W channels (W = 2, 3 or 5) in SSE2 registers: W / 2 lane pairs
// and, for odd W, one scalar. Every lane runs the operations of the scalar
// code in the same order (IEEE, no contraction), so the values are
// bit-identical to the per-channel loops below; the pairs never straddle the
// split of Out<W0> (W0 is even).
#if defined(__SSE2__)
template <int W>
inline constexpr bool kPacked = W == 2 || W == 3 || W == 5;
template <int W>
struct Row {
  static constexpr int NP = W / 2;
  __m128d p[NP];
  double s = 0;
  static Row zero() {
    Row r;
    for (int j = 0; j < NP; ++j) r.p[j] = _mm_setzero_pd();
    r.s = 0;
    return r;
  }
  static Row load(const double* x) {
    Row r;
    for (int j = 0; j < NP; ++j) r.p[j] = _mm_loadu_pd(x + 2 * j);
    if constexpr (W % 2) r.s = x[W - 1];
    return r;
  }
  template <int W0>
  static Row load(const Out<W0>& o, int i) {
    Row r;
    for (int j = 0; j < NP; ++j) r.p[j] = _mm_loadu_pd(&o.at(i, 2 * j));
    if constexpr (W % 2) r.s = o.at(i, W - 1);
    return r;
  }
  template <int W0>
  void store(const Out<W0>& o, int i) const {
    for (int j = 0; j < NP; ++j) _mm_storeu_pd(&o.at(i, 2 * j), p[j]);
    if constexpr (W % 2) o.at(i, W - 1) = s;
  }
  friend Row operator+(const Row& a, const Row& b) {
    Row r;
    for (int j = 0; j < NP; ++j) r.p[j] = _mm_add_pd(a.p[j], b.p[j]);
    r.s = a.s + b.s;
    return r;
  }
  friend Row operator*(double k, const Row& a) {
    Row r;
    const __m128d kk = _mm_set1_pd(k);
    for (int j = 0; j < NP; ++j) r.p[j] = _mm_mul_pd(kk, a.p[j]);
    r.s = k * a.s;
    return r;
  }
  friend Row operator*(const Row& a, double k) {
    Row r;
    const __m128d kk = _mm_set1_pd(k);
    for (int j = 0; j < NP; ++j) r.p[j] = _mm_mul_pd(a.p[j], kk);
    r.s = a.s * k;
    return r;
  }
};
#else
template <int W>
inline constexpr bool kPacked = false;
#endif

// One Catmull-Clark step, element by element. The full kernel and the subset
// kernel call the same member functions, so their results are bit-identical.
template <int W, int W0 = 0>
struct Catmark {
  const Level& P;
  const CatmarkTable& T;
  const double* src;
  int ss;
  Out<W0> out;
  int w;
  int V, E, fp0;
  const ValenceTables& vt = valence_tables();

  Catmark(const Level& p, const CatmarkTable& t, const double* s, int s_stride, Out<W0> o, int w_rt)
      : P(p), T(t), src(s), ss(s_stride), out(o), w(Width<W>::get(w_rt)), V(p.num_vertices), E(p.num_edges()),
        fp0(p.num_vertices + p.num_edges()) {}

  const double* S(int i) const { return src + static_cast<size_t>(i) * ss; }
  double& O(int i, int k) const { return out.at(i, k); }

  // Face points: centroids.
  [[gnu::always_inline]] void face_point(int f) const {
    const int* fo = P.face_offsets.data();
    const int* fv = P.face_verts.data();
    const int b = fo[f], e = fo[f + 1];
#if defined(__SSE2__)
    if constexpr (kPacked<W>) {
      Row<W> acc = Row<W>::zero();
      for (int c = b; c < e; ++c) acc = acc + Row<W>::load(S(fv[c]));
      (acc * vt.inverse(e - b)).store(out, fp0 + f);
      return;
    }
#endif
    double a[W > 0 ? W : 1];
    double* acc = W > 0 ? a : &O(fp0 + f, 0);  // runtime width: accumulate in place (W0 == 0)
    for (int k = 0; k < w; ++k) acc[k] = 0;
    for (int c = b; c < e; ++c) {
      const double* in = S(fv[c]);
      for (int k = 0; k < w; ++k) acc[k] += in[k];
    }
    const double inv = vt.inverse(e - b);
    for (int k = 0; k < w; ++k) O(fp0 + f, k) = acc[k] * inv;
  }

  // Edge points: smooth (v0 + v1 + f0 + f1) / 4 blended with the midpoint.
  [[gnu::always_inline]] void edge_point(int e) const {
    const int* ev = P.edge_verts.data();
    const int* ef = P.edge_faces.data();
    const int o = V + e;
    const double* a = S(ev[2 * e]);
    const double* b = S(ev[2 * e + 1]);
    const double t = T.edge_t[e];
#if defined(__SSE2__)
    if constexpr (kPacked<W>) {
      const Row<W> ra = Row<W>::load(a), rb = Row<W>::load(b);
      if (t >= 1.0) {
        (0.5 * (ra + rb)).store(out, o);
      } else {
        const Row<W> fa = Row<W>::load(out, fp0 + ef[2 * e]), fb = Row<W>::load(out, fp0 + ef[2 * e + 1]);
        if (t <= 0.0) (0.25 * (ra + rb + fa + fb)).store(out, o);
        else (t * (0.5 * (ra + rb)) + (1.0 - t) * (0.25 * (ra + rb + fa + fb))).store(out, o);
      }
      return;
    }
#endif
    if (t >= 1.0) {
      for (int k = 0; k < w; ++k) O(o, k) = 0.5 * (a[k] + b[k]);
    } else {
      const int fa = fp0 + ef[2 * e], fb = fp0 + ef[2 * e + 1];
      if (t <= 0.0) {
        for (int k = 0; k < w; ++k) O(o, k) = 0.25 * (a[k] + b[k] + O(fa, k) + O(fb, k));
      } else {
        for (int k = 0; k < w; ++k)
          O(o, k) = t * (0.5 * (a[k] + b[k])) + (1.0 - t) * (0.25 * (a[k] + b[k] + O(fa, k) + O(fb, k)));
      }
    }
  }

  // Vertex points; `a` is scratch of w doubles.
  void vertex_point(int v, double* a) const {
    const int* veo = P.vert_edge_offsets.data();
    const int* nb = T.neighbours.data();
    const int* vfo = P.vert_face_offsets.data();
    const int* vf = P.vert_faces.data();
    const double* me = S(v);
    const int n = veo[v + 1] - veo[v];
#if defined(__SSE2__)
    if constexpr (kPacked<W>) {
      if (T.rule_index[v] < 0) {  // the plain smooth rule (most vertices): smooth_into(1.0, true) inline
        const SmoothVertexMask m = vt.mask(n);
        Row<W> acc = Row<W>::zero();
        for (int j = veo[v]; j < veo[v + 1]; ++j) acc = acc + Row<W>::load(S(nb[j]));
        for (int j = vfo[v]; j < vfo[v + 1]; ++j) acc = acc + Row<W>::load(out, fp0 + vf[j]);
        (m.vertex * Row<W>::load(me) + m.edge * acc).store(out, v);  // 1.0 * x == x
        return;
      }
    }
#endif
    auto smooth_into = [&](double scale, bool first) {
      // scale * ((n-2)/n v + 1/n^2 sum e + 1/n^2 sum f)
      const SmoothVertexMask m = vt.mask(n);
#if defined(__SSE2__)
      if constexpr (kPacked<W>) {
        Row<W> acc = Row<W>::zero();
        for (int j = veo[v]; j < veo[v + 1]; ++j) acc = acc + Row<W>::load(S(nb[j]));
        for (int j = vfo[v]; j < vfo[v + 1]; ++j) acc = acc + Row<W>::load(out, fp0 + vf[j]);
        const Row<W> x = m.vertex * Row<W>::load(me) + m.edge * acc;
        (first ? scale * x : Row<W>::load(out, v) + scale * x).store(out, v);
        return;
      }
#endif
      for (int k = 0; k < w; ++k) a[k] = 0;
      for (int j = veo[v]; j < veo[v + 1]; ++j) {
        const double* o = S(nb[j]);
        for (int k = 0; k < w; ++k) a[k] += o[k];
      }
      for (int j = vfo[v]; j < vfo[v + 1]; ++j) {
        const int f = fp0 + vf[j];
        for (int k = 0; k < w; ++k) a[k] += O(f, k);
      }
      for (int k = 0; k < w; ++k) {
        const double x = m.vertex * me[k] + m.edge * a[k];
        O(v, k) = first ? scale * x : O(v, k) + scale * x;
      }
    };
    if (T.rule_index[v] < 0) {
      smooth_into(1.0, true);
      return;
    }
    const VertexClass& vc = T.classes[T.rule_index[v]];
    auto rule_into = [&](VertexRule r, double scale, bool first) {
      switch (r) {
        case VertexRule::Smooth:
          smooth_into(scale, first);
          break;
        case VertexRule::Crease: {
          const double* c0 = S(vc.crease[0]);
          const double* c1 = S(vc.crease[1]);
          for (int k = 0; k < w; ++k) {
            const double x = kCreaseVertexWeight * me[k] + kCreaseNeighbourWeight * (c0[k] + c1[k]);
            O(v, k) = first ? scale * x : O(v, k) + scale * x;
          }
          break;
        }
        case VertexRule::Corner:
          for (int k = 0; k < w; ++k) O(v, k) = first ? scale * me[k] : O(v, k) + scale * me[k];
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

template <int W>
struct Scratch {
  double fixed[W > 0 ? W : 1];
  std::vector<double> dyn;
  explicit Scratch(int w) : dyn(W == 0 ? w : 0) {}
  double* get() { return W > 0 ? fixed : dyn.data(); }
};

template <int W, int W0>
void catmark_kernel(const Level& P, const CatmarkTable& T, const double* src, int ss, Out<W0> dst, int w_rt,
                    int threads) {
  const Catmark<W, W0> cm(P, T, src, ss, dst, w_rt);
  for_range(threads, P.num_faces(), kEvalGrain, [&](int f0, int f1) {
    for (int f = f0; f < f1; ++f) cm.face_point(f);
  });
  for_range(threads, cm.E, kEvalGrain, [&](int e0, int e1) {
    for (int e = e0; e < e1; ++e) cm.edge_point(e);
  });
  for_range(threads, cm.V, kEvalGrain, [&](int v0, int v1) {
    Scratch<W> a(cm.w);
    for (int v = v0; v < v1; ++v) cm.vertex_point(v, a.get());
  });
}

template <int W>
void catmark_kernel(const Level& P, const CatmarkTable& T, const double* src, int ss, double* dst, int ds, int w_rt,
                    int threads) {
  catmark_kernel<W, 0>(P, T, src, ss, Out<0>{dst, ds, nullptr, 0}, w_rt, threads);
}

template <int W>
void catmark_subset_kernel(const Level& P, const CatmarkTable& T, std::span<const int> children, const double* src,
                           int ss, double* dst, int ds, int w_rt, int threads) {
  const Catmark<W> cm(P, T, src, ss, Out<0>{dst, ds, nullptr, 0}, w_rt);
  // children is sorted: vertex points [0, V), edge points [V, V+E), face points after.
  const auto vend = std::lower_bound(children.begin(), children.end(), cm.V);
  const auto eend = std::lower_bound(vend, children.end(), cm.fp0);
  const std::span<const int> verts(children.begin(), vend), edges(vend, eend), faces(eend, children.end());
  for_range(threads, static_cast<int>(faces.size()), kEvalGrain, [&](int i0, int i1) {
    for (int i = i0; i < i1; ++i) cm.face_point(faces[i] - cm.fp0);
  });
  for_range(threads, static_cast<int>(edges.size()), kEvalGrain, [&](int i0, int i1) {
    for (int i = i0; i < i1; ++i) cm.edge_point(edges[i] - cm.V);
  });
  for_range(threads, static_cast<int>(verts.size()), kEvalGrain, [&](int i0, int i1) {
    Scratch<W> a(cm.w);
    for (int i = i0; i < i1; ++i) cm.vertex_point(verts[i], a.get());
  });
}

}  // namespace

void apply_stencils(const StencilTable& t, const double* src, int ss, double* dst, int ds, int width, int threads) {
  switch (width) {
    case 1: stencil_kernel<1>(t, src, ss, dst, ds, width, threads); break;
    case 2: stencil_kernel<2>(t, src, ss, dst, ds, width, threads); break;
    case 3: stencil_kernel<3>(t, src, ss, dst, ds, width, threads); break;
    case 5: stencil_kernel<5>(t, src, ss, dst, ds, width, threads); break;
    default: stencil_kernel<0>(t, src, ss, dst, ds, width, threads); break;
  }
}

void apply_catmark(const Level& P, const CatmarkTable& T, const double* src, int ss, double* dst, int ds, int width,
                   int threads) {
  switch (width) {
    case 1: catmark_kernel<1>(P, T, src, ss, dst, ds, width, threads); break;
    case 2: catmark_kernel<2>(P, T, src, ss, dst, ds, width, threads); break;
    case 3: catmark_kernel<3>(P, T, src, ss, dst, ds, width, threads); break;
    case 5: catmark_kernel<5>(P, T, src, ss, dst, ds, width, threads); break;
    default: catmark_kernel<0>(P, T, src, ss, dst, ds, width, threads); break;
  }
}

void apply_catmark_split(const Level& P, const CatmarkTable& T, const double* src, int ss, double* dst_xy,
                         double* dst_rgb, int threads) {
  catmark_kernel<5, 2>(P, T, src, ss, Out<2>{dst_xy, 2, dst_rgb, 3}, 5, threads);
}

void apply_stencil_rows(const StencilTable& t, std::span<const int> rows, const double* src, int ss, double* dst,
                        int ds, int width, int threads) {
  switch (width) {
    case 2: stencil_rows_kernel<2>(t, rows, src, ss, dst, ds, width, threads); break;
    case 3: stencil_rows_kernel<3>(t, rows, src, ss, dst, ds, width, threads); break;
    default: stencil_rows_kernel<0>(t, rows, src, ss, dst, ds, width, threads); break;
  }
}

void apply_catmark_subset(const Level& P, const CatmarkTable& T, std::span<const int> children, const double* src,
                          int ss, double* dst, int ds, int width, int threads) {
  switch (width) {
    case 2: catmark_subset_kernel<2>(P, T, children, src, ss, dst, ds, width, threads); break;
    case 3: catmark_subset_kernel<3>(P, T, children, src, ss, dst, ds, width, threads); break;
    default: catmark_subset_kernel<0>(P, T, children, src, ss, dst, ds, width, threads); break;
  }
}

void catmark_dependents(const Level& P, std::span<const int> changed, std::vector<int>& out) {
  const int V = P.num_vertices, fp0 = P.num_vertices + P.num_edges();
  const size_t first = out.size();
  for (int s : changed) {
    for (int f : P.faces_of(s)) {
      out.push_back(fp0 + f);
      for (int c = P.face_offsets[f]; c < P.face_offsets[f + 1]; ++c) {
        out.push_back(V + P.face_edges[c]);
        out.push_back(P.face_verts[c]);
      }
    }
  }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  out.erase(std::unique(out.begin() + static_cast<std::ptrdiff_t>(first), out.end()), out.end());
}

void catmark_complete(const Level& P, std::vector<int>& children) {
  const int V = P.num_vertices, E = P.num_edges(), fp0 = V + E;
  const size_t n = children.size();
  for (size_t i = 0; i < n; ++i) {
    const int c = children[i];
    if (c < V) {
      for (int f : P.faces_of(c)) children.push_back(fp0 + f);
    } else if (c < fp0) {
      const int e = c - V;
      children.push_back(fp0 + P.edge_faces[2 * e]);
      if (P.edge_faces[2 * e + 1] >= 0) children.push_back(fp0 + P.edge_faces[2 * e + 1]);
    }
  }
  if (children.size() == n) return;
  std::sort(children.begin(), children.end());
  children.erase(std::unique(children.begin(), children.end()), children.end());
}

}  // namespace surf2d
