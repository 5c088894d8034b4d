#include "subdivide/detail/catmark_output.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>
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
// new face points (scratch, one row per parent face), results into a row `o`.
// The neighbourhoods come from the caller as ordered lists (each_*(fn) calls
// fn once per member, in the order of the parent level's arrays), so the
// per-level step (Step below: a Level with adjacency and its CatmarkTable)
// and the fused step (FusedStep: the same neighbourhoods derived from the
// grandparent level) run the same operations in the same order.
// (A twin of evaluate.cpp, not a use of Catmark<5, 2> with a scratch for its
// face points: that generic kernel's runtime strides made this step 5-8 %
// slower on the 316 x 316 grid of surf2d_bench, 2026-12-18: 169-175 against
// 156-162 ms, alternated on an otherwise idle machine. The equality of the
// two is tested bit for bit: Refine.FinestLevelKernelMatchesPerLevelEvaluationBitForBit,
// Refine.FusedLastStepMatchesPerLevelEvaluationBitForBit.)
struct Arith {
  const double* src;
  const double* fp;
  const ValenceTables& vt = valence_tables();

  const double* S(int i) const { return src + static_cast<std::size_t>(i) * W; }
  const double* FP(int f) const { return fp + static_cast<std::size_t>(f) * W; }

  // Centroid of the n vertices each_vertex(fn) lists.
  template <class EachVertex>
  [[gnu::always_inline]] void face_point(int n, EachVertex&& each_vertex, double* o) const {
#if defined(__SSE2__)
    Row5 r = Row5::zero();
    each_vertex([&](int i) { r = r + Row5::load(S(i)); });
    (r * vt.inverse(n)).store(o);
    return;
#endif
    double acc[W] = {0, 0, 0, 0, 0};
    each_vertex([&](int i) {
      const double* in = S(i);
      for (int k = 0; k < W; ++k) acc[k] += in[k];
    });
    const double inv = vt.inverse(n);
    for (int k = 0; k < W; ++k) o[k] = acc[k] * inv;
  }

  // Edge point of the edge (ia, ib) with sharp fraction t and faces fa, fb
  // (read only when t < 1).
  [[gnu::always_inline]] void edge_point(int ia, int ib, double t, int fa_id, int fb_id, double* o) const {
    const double* a = S(ia);
    const double* b = S(ib);
#if defined(__SSE2__)
    {
      const Row5 ra = Row5::load(a), rb = Row5::load(b);
      if (t >= 1.0) {
        (0.5 * (ra + rb)).store(o);
      } else {
        const Row5 fa = Row5::load(FP(fa_id)), fb = Row5::load(FP(fb_id));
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
    const double* fa = FP(fa_id);
    const double* fb = FP(fb_id);
    if (t <= 0.0) {
      for (int k = 0; k < W; ++k) o[k] = 0.25 * (a[k] + b[k] + fa[k] + fb[k]);
    } else {
      for (int k = 0; k < W; ++k)
        o[k] = t * (0.5 * (a[k] + b[k])) + (1.0 - t) * (0.25 * (a[k] + b[k] + fa[k] + fb[k]));
    }
  }

  // Vertex point of v (valence n: the number of edge neighbours), rule
  // `rule` (-1: the plain smooth rule, else an index into `classes`, whose
  // crease[] hold vertex ids); each_neighbour(fn) lists the other ends of
  // v's edges, each_face(fn) v's faces (rows of fp).
  template <class EachNeighbour, class EachFace>
  [[gnu::always_inline]] void vertex_point(int v, int n, int rule, const std::vector<VertexClass>& classes,
                                           EachNeighbour&& each_neighbour, EachFace&& each_face, double* o) const {
    const double* me = S(v);
    // scale * ((n-2)/n v + 1/n^2 sum e + 1/n^2 sum f), into o or added to it
    auto smooth_into = [&](double scale, bool first) {
      const SmoothVertexMask m = vt.mask(n);
      double a[W] = {0, 0, 0, 0, 0};
      each_neighbour([&](int i) {
        const double* x = S(i);
        for (int k = 0; k < W; ++k) a[k] += x[k];
      });
      each_face([&](int f) {
        const double* x = FP(f);
        for (int k = 0; k < W; ++k) a[k] += x[k];
      });
      for (int k = 0; k < W; ++k) {
        const double x = m.vertex * me[k] + m.edge * a[k];
        o[k] = first ? scale * x : o[k] + scale * x;
      }
    };
    if (rule < 0) {
      // the plain smooth rule (most vertices); 1.0 * x == x, as in evaluate.cpp
#if defined(__SSE2__)
      const SmoothVertexMask m = vt.mask(n);
      Row5 acc = Row5::zero();
      each_neighbour([&](int i) { acc = acc + Row5::load(S(i)); });
      each_face([&](int f) { acc = acc + Row5::load(FP(f)); });
      (m.vertex * Row5::load(me) + m.edge * acc).store(o);
      return;
#else
      smooth_into(1.0, true);
      return;
#endif
    }
    const VertexClass& vc = classes[static_cast<std::size_t>(rule)];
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

// The per-level step: neighbourhoods from the parent's adjacency arrays.
struct Step {
  const Level& P;
  const CatmarkTable& T;
  Arith a;

  void face_point(int f, double* o) const {
    const int b = P.face_offsets[f], e = P.face_offsets[f + 1];
    const int* fv = P.face_verts.data();
    a.face_point(e - b, [&](auto&& fn) {
      for (int c = b; c < e; ++c) fn(fv[c]);
    }, o);
  }

  void edge_point(int e, double* o) const {
    const int* ev = P.edge_verts.data();
    const int* ef = P.edge_faces.data();
    a.edge_point(ev[2 * e], ev[2 * e + 1], T.edge_t[e], ef[2 * e], ef[2 * e + 1], o);
  }

  void vertex_point(int v, double* o) const {
    const int* veo = P.vert_edge_offsets.data();
    const int* nb = T.neighbours.data();
    const int* vfo = P.vert_face_offsets.data();
    const int* vf = P.vert_faces.data();
    a.vertex_point(v, veo[v + 1] - veo[v], T.rule_index[v], T.classes, [&](auto&& fn) {
      for (int j = veo[v]; j < veo[v + 1]; ++j) fn(nb[j]);
    }, [&](auto&& fn) {
      for (int j = vfo[v]; j < vfo[v + 1]; ++j) fn(vf[j]);
    }, o);
  }
};

inline void store(const double* o, Vec2& p, std::array<double, 3>& c) {
  p.x = o[0];
  p.y = o[1];
  c[0] = o[2];
  c[1] = o[3];
  c[2] = o[4];
}

// The outputs in index order, a block of rows at a time: each block of both
// arrays is value-initialised (resize) and then overwritten while in cache,
// rows(r0, r1, p, c) writing rows [r0, r1) of p and c in parallel pieces.
template <class Rows>
void write_in_blocks(std::size_t N, int threads, std::vector<Vec2>& positions,
                     std::vector<std::array<double, 3>>& colors, const Rows& rows) {
  positions.clear();
  colors.clear();
  positions.reserve(N);
  colors.reserve(N);
  advise_huge_pages(positions.data(), N * sizeof(Vec2));
  advise_huge_pages(colors.data(), N * sizeof(colors[0]));
  constexpr std::size_t kBlock = 16 * 1024;  // rows: 640 KiB of output per block
  for (std::size_t b0 = 0; b0 < N; b0 += kBlock) {
    const std::size_t b1 = std::min(N, b0 + kBlock);
    positions.resize(b1);
    colors.resize(b1);
    Vec2* p = positions.data();
    std::array<double, 3>* c = colors.data();
    for_range(threads, b1 - b0, static_cast<std::size_t>(kEvalGrain),
              [&](std::size_t i0, std::size_t i1) { rows(b0 + i0, b0 + i1, p, c); });
  }
}

}  // namespace

void catmark_step_into(const Level& P, const CatmarkTable& T, const double* src, double* scratch,
                       std::vector<Vec2>& positions, std::vector<std::array<double, 3>>& colors, int threads) {
  const int V = P.num_vertices, E = P.num_edges(), F = P.num_faces();
  const std::size_t N = static_cast<std::size_t>(V) + E + F;
  const Step s{P, T, Arith{src, scratch}};
  // 1. Face points into the scratch rows (fresh memory there is first
  //    touched here, in order).
  for_range(threads, F, kEvalGrain, [&](int f0, int f1) {
    for (int f = f0; f < f1; ++f) s.face_point(f, scratch + static_cast<std::size_t>(f) * W);
  });
  // 2. The outputs in index order, a block at a time: each block of both
  //    arrays is value-initialised (resize) and then overwritten while in
  //    cache. Blocks are cut at the region boundaries (V, V + E) only by the
  //    per-row dispatch below, which keeps the inner loops branch-free.
  const std::size_t VE = static_cast<std::size_t>(V) + E;
  write_in_blocks(N, threads, positions, colors,
                  [&](std::size_t r0, std::size_t r1, Vec2* p, std::array<double, 3>* c) {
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

}  // namespace surf2d::detail

// ---------------------------------------------------------------------------
// The fused step (catmark_output.h): L = the quad split of G, never built.

namespace surf2d::detail {
namespace {

// The face of corner c: the f with face_offsets[f] <= c < face_offsets[f + 1].
int face_of_corner(const Level& G, int c) {
  const int* fo = G.face_offsets.data();
  return static_cast<int>(std::upper_bound(fo, fo + G.num_faces() + 1, c) - fo) - 1;
}

// The half of G's edge e at vertex v: L edge 2e or 2e + 1 (refine_quad.h).
inline int half_at(const int* ev, int e, int v) { return 2 * e + (ev[2 * e] == v ? 0 : 1); }

struct FusedStep {
  const Level& G;
  const FusedCatmarkTable& T;
  Arith a;
  int V, E;

  // L's face c of G's face f (corners [b, b + n)): (v_c, EP(e_c), FP(f), EP(e_{c-1})).
  void face_points(int f, double* scratch) const {
    const int* fv = G.face_verts.data();
    const int* fe = G.face_edges.data();
    const int b = G.face_offsets[f], n = G.face_offsets[f + 1] - b;
    const int fp = V + E + f;
    for (int i = 0; i < n; ++i) {
      const int c = b + i, cp = b + (i == 0 ? n - 1 : i - 1);
      const int q[4] = {fv[c], V + fe[c], fp, V + fe[cp]};
      a.face_point(4, [&](auto&& fn) {
        for (int j = 0; j < 4; ++j) fn(q[j]);
      }, scratch + static_cast<std::size_t>(c) * W);
    }
  }

  // L's vertex point v (= G's vertex v): the halves' edge points V + e of
  // G's edges at v (G's order), the L faces at v (G's corners, ascending).
  void vertex_point_of_vertex(int v, double* o) const {
    const int* veo = G.vert_edge_offsets.data();
    const int* ve = G.vert_edges.data();
    const int* vfo = G.vert_face_offsets.data();
    const int* vc = T.vert_corners.data();
    a.vertex_point(v, veo[v + 1] - veo[v], T.rule_index[v], T.classes, [&](auto&& fn) {
      for (int j = veo[v]; j < veo[v + 1]; ++j) fn(V + ve[j]);
    }, [&](auto&& fn) {
      for (int j = vfo[v]; j < vfo[v + 1]; ++j) fn(vc[j]);
    }, o);
  }

  // L's edge point V + e: its edges are the halves 2e, 2e + 1, then one
  // inner edge per face of e (ascending), to FP(face); its faces per face of
  // e the two L faces at EP(e), ascending (quad_split_vertex_adjacency()).
  void vertex_point_of_edge(int e, double* o) const {
    const int* ev = G.edge_verts.data();
    const int* ef = G.edge_faces.data();
    const int* hf = T.half_faces.data() + 4 * static_cast<std::size_t>(e);
    const int f0 = ef[2 * e], f1 = ef[2 * e + 1];
    const int nf = f1 < 0 ? 1 : 2;
    const int lo = nf == 2 ? std::min(f0, f1) : f0, hi = std::max(f0, f1);
    a.vertex_point(V + e, 2 + nf, T.rule_index[V + e], T.classes, [&](auto&& fn) {
      fn(ev[2 * e]);
      fn(ev[2 * e + 1]);
      fn(V + E + lo);
      if (nf == 2) fn(V + E + hi);
    }, [&](auto&& fn) {
      for (int s = 0; s < nf; ++s) {
        const int x = hf[s], y = hf[2 + s];
        fn(std::min(x, y));
        fn(std::max(x, y));
      }
    }, o);
  }

  // L's face point V + E + f: the inner edges of f's corners (to EP(e_c)),
  // the L faces c of f; always the plain smooth rule.
  void vertex_point_of_face(int f, double* o) const {
    const int* fe = G.face_edges.data();
    const int b = G.face_offsets[f], e = G.face_offsets[f + 1];
    a.vertex_point(V + E + f, e - b, -1, T.classes, [&](auto&& fn) {
      for (int c = b; c < e; ++c) fn(V + fe[c]);
    }, [&](auto&& fn) {
      for (int c = b; c < e; ++c) fn(c);
    }, o);
  }

  // L's edge 2e + side: (edge_verts[2e], EP(e)) or (EP(e), edge_verts[2e + 1]).
  void edge_point_of_half(int h, double* o) const {
    const int e = h >> 1, side = h & 1;
    const int* ev = G.edge_verts.data();
    const int* hf = T.half_faces.data() + 4 * static_cast<std::size_t>(e) + 2 * side;
    a.edge_point(side ? V + e : ev[2 * e], side ? ev[2 * e + 1] : V + e, T.half_t[e], hf[0], hf[1], o);
  }

  // L's inner edge 2E + c (EP(e_c), FP(f)), sharpness 0; its faces c and
  // the next corner's, in the order refine_quad() adds them.
  void edge_point_of_corner(int c, int b, int n, int f, double* o) const {
    const int last = b + n - 1;
    a.edge_point(V + G.face_edges[c], V + E + f, edge_sharp_fraction(0.0), c == last ? b : c,
                 c == last ? c : c + 1, o);
  }
};

}  // namespace

FusedCatmarkTable build_fused_catmark_table(const Level& G, SharpnessUpdate update, CornerRule corner_rule) {
  FusedCatmarkTable t;
  const int V = G.num_vertices, E = G.num_edges(), F = G.num_faces(), C = G.num_corners();
  const int* ev = G.edge_verts.data();
  const int* fv = G.face_verts.data();
  const int* fe = G.face_edges.data();
  // L's edge sharpness of the halves (refine_quad(): +inf on boundaries).
  auto half_s = [&](int e) {
    return G.is_boundary_edge(e) ? std::numeric_limits<double>::infinity()
                                 : child_sharpness(G.edge_sharpness[e], update);
  };
  t.half_t.resize(E);
  for (int e = 0; e < E; ++e) t.half_t[e] = edge_sharp_fraction(half_s(e));
  // The halves' edge_faces as refine_quad() fills them (face by face).
  t.half_faces.resize(4 * static_cast<std::size_t>(E));
  std::fill(t.half_faces.begin(), t.half_faces.end(), -1);
  int* hf = t.half_faces.data();
  auto add = [&](int h, int c) {
    int* x = hf + 2 * static_cast<std::size_t>(h);
    if (x[0] < 0) x[0] = c; else x[1] = c;
  };
  for (int f = 0; f < F; ++f) {
    const int b = G.face_offsets[f], n = G.face_offsets[f + 1] - b;
    for (int i = 0; i < n; ++i) {
      const int c = b + i, cp = b + (i == 0 ? n - 1 : i - 1);
      add(half_at(ev, fe[c], fv[c]), c);
      add(half_at(ev, fe[cp], fv[c]), c);
    }
  }
  t.vert_corners.resize(C);
  {
    std::vector<int> fill(G.vert_face_offsets.begin(), G.vert_face_offsets.end() - 1);
    for (int c = 0; c < C; ++c) t.vert_corners[fill[fv[c]]++] = c;
  }
  // build_catmark_table(L)'s classification (L's face points are smooth:
  // inner edges of sharpness 0, no boundary, no corner sharpness).
  t.rule_index.resize(static_cast<std::size_t>(V) + E);
  std::vector<double> sharp;
  auto keep = [&](int u, VertexClass vc) {
    const bool plain = vc.parent == VertexRule::Smooth && vc.child == VertexRule::Smooth;
    if (plain) {
      t.rule_index[u] = -1;
      return;
    }
    t.rule_index[u] = static_cast<int>(t.classes.size());
    t.classes.push_back(vc);
  };
  for (int v = 0; v < V; ++v) {
    const bool boundary = G.vert_boundary[v] != 0;
    const double corner = G.vert_sharpness.empty() ? 0.0 : child_sharpness(G.vert_sharpness[v], update);
    const auto edges = G.edges_of(v);
    bool any = boundary || corner > 0;
    for (int e : edges) any = any || t.half_t[e] > 0;  // (fraction > 0 exactly when the sharpness is)
    if (!any) {
      t.rule_index[v] = -1;
      continue;
    }
    sharp.clear();
    for (int e : edges) sharp.push_back(half_s(e));
    VertexClass vc = classify_vertex(sharp, corner_rule == CornerRule::Sharp && boundary && G.vert_valence(v) == 2,
                                     corner);
    for (int k = 0; k < 2; ++k)
      if (vc.crease[k] >= 0) vc.crease[k] = V + edges[vc.crease[k]];
    keep(v, vc);
  }
  for (int e = 0; e < E; ++e) {
    if (!(t.half_t[e] > 0)) {  // (boundary edges: fraction 1)
      t.rule_index[V + e] = -1;
      continue;
    }
    const double s = half_s(e);
    const int f0 = G.edge_faces[2 * e], f1 = G.edge_faces[2 * e + 1];
    const int nf = f1 < 0 ? 1 : 2;
    const int lo = nf == 2 ? std::min(f0, f1) : f0, hi = std::max(f0, f1);
    sharp.assign({s, s});
    for (int k = 0; k < nf; ++k) sharp.push_back(0.0);  // the inner edges
    VertexClass vc = classify_vertex(sharp, false, 0.0);  // (valence >= 3: never a sharp corner)
    for (int k = 0; k < 2; ++k) {
      const int j = vc.crease[k];
      if (j >= 0) vc.crease[k] = j == 0 ? ev[2 * e] : j == 1 ? ev[2 * e + 1] : V + E + (j == 2 ? lo : hi);
    }
    keep(V + e, vc);
  }
  return t;
}

void fused_child_faces(const Level& G, std::vector<int>& face_offsets, std::vector<int>& face_verts) {
  const int V = G.num_vertices, E = G.num_edges(), F = G.num_faces(), C = G.num_corners();
  const int VL = V + E + F, EL = 2 * E + C;
  const int* fo = G.face_offsets.data();
  const int* fv = G.face_verts.data();
  const int* fe = G.face_edges.data();
  const int* ev = G.edge_verts.data();
  constexpr std::size_t kBlock = 16 * 1024;  // ints (64 KiB); a multiple of 16: whole L faces
  fill_in_blocks(face_verts, 16 * static_cast<std::size_t>(C), kBlock, [&](std::size_t i0, std::size_t i1) {
    const int c0 = static_cast<int>(i0 / 16), c1 = static_cast<int>(i1 / 16);
    int* q = face_verts.data() + i0;
    int f = c0 < C ? face_of_corner(G, c0) : F;
    for (int c = c0; c < c1; ++c, q += 16) {
      while (c >= fo[f + 1]) ++f;
      const int b = fo[f], n = fo[f + 1] - b;
      const int cp = c == b ? b + n - 1 : c - 1;
      const int v = fv[c], ei = fe[c], ep = fe[cp];
      // L's face c and its edges (refine_quad(G)), then its split (refine_quad(L), all quads)
      const int l[4] = {v, V + ei, V + E + f, V + ep};
      const int le[4] = {half_at(ev, ei, v), 2 * E + c, 2 * E + cp, half_at(ev, ep, v)};
      const int fp = VL + EL + c;
      const int e[4] = {VL + le[0], VL + le[1], VL + le[2], VL + le[3]};
      split_quad_into(l, e, fp, q);
    }
  }, false);
  fill_in_blocks(face_offsets, 4 * static_cast<std::size_t>(C) + 1, kBlock, [&](std::size_t i0, std::size_t i1) {
    int* o = face_offsets.data();
    for (std::size_t i = i0; i < i1; ++i) o[i] = 4 * static_cast<int>(i);
  }, false);
}

void fused_catmark_step_into(const Level& G, const FusedCatmarkTable& T, const double* src, double* scratch,
                             std::vector<Vec2>& positions, std::vector<std::array<double, 3>>& colors, int threads) {
  const int V = G.num_vertices, E = G.num_edges(), F = G.num_faces(), C = G.num_corners();
  const std::size_t VL = static_cast<std::size_t>(V) + E + F, EL = 2 * static_cast<std::size_t>(E) + C;
  const std::size_t N = VL + EL + static_cast<std::size_t>(C);
  const FusedStep s{G, T, Arith{src, scratch}, V, E};
  // 1. L's face points (one per G corner) into the scratch rows.
  for_range(threads, F, kEvalGrain, [&](int f0, int f1) {
    for (int f = f0; f < f1; ++f) s.face_points(f, scratch);
  });
  // 2. The outputs in index order, a block at a time (as catmark_step_into()).
  const std::size_t r_vert = V, r_edge = r_vert + E, r_face = VL, r_half = VL + 2 * static_cast<std::size_t>(E),
                    r_inner = VL + EL;
  write_in_blocks(N, threads, positions, colors,
                  [&](std::size_t r0, std::size_t r1, Vec2* p, std::array<double, 3>* c) {
    double o[W];
    std::size_t i = r0;
    for (const std::size_t end = std::min(r1, r_vert); i < end; ++i) {
      s.vertex_point_of_vertex(static_cast<int>(i), o);
      store(o, p[i], c[i]);
    }
    for (const std::size_t end = std::min(r1, r_edge); i < end; ++i) {
      s.vertex_point_of_edge(static_cast<int>(i - r_vert), o);
      store(o, p[i], c[i]);
    }
    for (const std::size_t end = std::min(r1, r_face); i < end; ++i) {
      s.vertex_point_of_face(static_cast<int>(i - r_edge), o);
      store(o, p[i], c[i]);
    }
    for (const std::size_t end = std::min(r1, r_half); i < end; ++i) {
      s.edge_point_of_half(static_cast<int>(i - r_face), o);
      store(o, p[i], c[i]);
    }
    if (i < std::min(r1, r_inner)) {
      const int* fo = G.face_offsets.data();
      int cn = static_cast<int>(i - r_half);
      int f = face_of_corner(G, cn);
      for (const std::size_t end = std::min(r1, r_inner); i < end; ++i, ++cn) {
        while (cn >= fo[f + 1]) ++f;
        s.edge_point_of_corner(cn, fo[f], fo[f + 1] - fo[f], f, o);
        store(o, p[i], c[i]);
      }
    }
    for (; i < r1; ++i) store(scratch + (i - r_inner) * W, p[i], c[i]);
  });
}

}  // namespace surf2d::detail
