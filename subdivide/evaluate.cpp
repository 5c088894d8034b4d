#include "subdivide/evaluate.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <vector>

namespace surf2d {
namespace {

template <class Body>
void for_range(int n, bool serial, const Body& body) {
  if (n <= 0) return;
  if (serial || n <= kEvalGrain) {
    body(0, n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<int>(0, n, kEvalGrain),
                    [&](const tbb::blocked_range<int>& r) { body(r.begin(), r.end()); });
}

// W > 0: compile-time width; W == 0: runtime width `w`.
template <int W>
struct Width {
  static constexpr int get(int) { return W; }
};
template <>
struct Width<0> {
  static int get(int w) { return w; }
};

template <int W>
void stencil_kernel(const StencilTable& t, const double* src, int ss, double* dst, int ds, int w_rt, bool serial) {
  const int w = Width<W>::get(w_rt);
  const int* off = t.offsets.data();
  const int* idx = t.indices.data();
  const double* wt = t.weights.data();
  for_range(t.num_rows(), serial, [&](int r0, int r1) {
    for (int r = r0; r < r1; ++r) {
      double* out = dst + static_cast<size_t>(r) * ds;
      for (int k = 0; k < w; ++k) out[k] = 0;
      for (int j = off[r]; j < off[r + 1]; ++j) {
        const double* in = src + static_cast<size_t>(idx[j]) * ss;
        const double a = wt[j];
        for (int k = 0; k < w; ++k) out[k] += a * in[k];
      }
    }
  });
}

template <int W>
void catmark_kernel(const Level& P, const CatmarkTable& T, const double* src, int ss, double* dst, int ds, int w_rt,
                    bool serial) {
  const int w = Width<W>::get(w_rt);
  const int V = P.num_vertices, E = P.num_edges(), F = P.num_faces();
  const int* fo = P.face_offsets.data();
  const int* fv = P.face_verts.data();
  const int* ev = P.edge_verts.data();
  const int* ef = P.edge_faces.data();
  const int* veo = P.vert_edge_offsets.data();
  const int* nb = T.neighbours.data();
  const int* vfo = P.vert_face_offsets.data();
  const int* vf = P.vert_faces.data();
  auto S = [&](int i) { return src + static_cast<size_t>(i) * ss; };
  auto D = [&](int i) { return dst + static_cast<size_t>(i) * ds; };
  const int fp0 = V + E;
  // Face points: centroids.
  for_range(F, serial, [&](int f0, int f1) {
    for (int f = f0; f < f1; ++f) {
      double* out = D(fp0 + f);
      for (int k = 0; k < w; ++k) out[k] = 0;
      for (int c = fo[f]; c < fo[f + 1]; ++c) {
        const double* in = S(fv[c]);
        for (int k = 0; k < w; ++k) out[k] += in[k];
      }
      const double inv = 1.0 / (fo[f + 1] - fo[f]);
      for (int k = 0; k < w; ++k) out[k] *= inv;
    }
  });
  // Edge points: smooth (v0 + v1 + f0 + f1) / 4 blended with the midpoint.
  const double* et = T.edge_t.data();
  for_range(E, serial, [&](int e0, int e1) {
    for (int e = e0; e < e1; ++e) {
      double* out = D(V + e);
      const double* a = S(ev[2 * e]);
      const double* b = S(ev[2 * e + 1]);
      const double t = et[e];
      if (t >= 1.0) {
        for (int k = 0; k < w; ++k) out[k] = 0.5 * (a[k] + b[k]);
      } else {
        const double* fa = D(fp0 + ef[2 * e]);
        const double* fb = D(fp0 + ef[2 * e + 1]);
        if (t <= 0.0) {
          for (int k = 0; k < w; ++k) out[k] = 0.25 * (a[k] + b[k] + fa[k] + fb[k]);
        } else {
          for (int k = 0; k < w; ++k)
            out[k] = t * (0.5 * (a[k] + b[k])) + (1.0 - t) * (0.25 * (a[k] + b[k] + fa[k] + fb[k]));
        }
      }
    }
  });
  // Vertex points.
  const int* rule_index = T.rule_index.data();
  for_range(V, serial, [&](int v0, int v1) {
    double acc_fixed[W > 0 ? W : 1];
    std::vector<double> acc_dyn(W == 0 ? w : 0);
    double* a = W > 0 ? acc_fixed : acc_dyn.data();
    for (int v = v0; v < v1; ++v) {
      double* out = D(v);
      const double* me = S(v);
      const int n = veo[v + 1] - veo[v];
      auto smooth_into = [&](double scale, bool first) {
        // scale * ((n-2)/n v + 1/n^2 sum e + 1/n^2 sum f)
        const SmoothVertexMask m = smooth_vertex_mask(n);
        for (int k = 0; k < w; ++k) a[k] = 0;
        for (int j = veo[v]; j < veo[v + 1]; ++j) {
          const double* o = S(nb[j]);
          for (int k = 0; k < w; ++k) a[k] += o[k];
        }
        for (int j = vfo[v]; j < vfo[v + 1]; ++j) {
          const double* o = D(fp0 + vf[j]);
          for (int k = 0; k < w; ++k) a[k] += o[k];
        }
        for (int k = 0; k < w; ++k) {
          const double x = m.vertex * me[k] + m.edge * a[k];
          out[k] = first ? scale * x : out[k] + scale * x;
        }
      };
      if (rule_index[v] < 0) {
        smooth_into(1.0, true);
        continue;
      }
      const VertexClass& vc = T.classes[rule_index[v]];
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
              out[k] = first ? scale * x : out[k] + scale * x;
            }
            break;
          }
          case VertexRule::Corner:
            for (int k = 0; k < w; ++k) out[k] = first ? scale * me[k] : out[k] + scale * me[k];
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
  });
}

}  // namespace

void apply_stencils(const StencilTable& t, const double* src, int ss, double* dst, int ds, int width, bool serial) {
  switch (width) {
    case 1: stencil_kernel<1>(t, src, ss, dst, ds, width, serial); break;
    case 2: stencil_kernel<2>(t, src, ss, dst, ds, width, serial); break;
    case 3: stencil_kernel<3>(t, src, ss, dst, ds, width, serial); break;
    case 5: stencil_kernel<5>(t, src, ss, dst, ds, width, serial); break;
    default: stencil_kernel<0>(t, src, ss, dst, ds, width, serial); break;
  }
}

void apply_catmark(const Level& P, const CatmarkTable& T, const double* src, int ss, double* dst, int ds, int width,
                   bool serial) {
  switch (width) {
    case 1: catmark_kernel<1>(P, T, src, ss, dst, ds, width, serial); break;
    case 2: catmark_kernel<2>(P, T, src, ss, dst, ds, width, serial); break;
    case 3: catmark_kernel<3>(P, T, src, ss, dst, ds, width, serial); break;
    case 5: catmark_kernel<5>(P, T, src, ss, dst, ds, width, serial); break;
    default: catmark_kernel<0>(P, T, src, ss, dst, ds, width, serial); break;
  }
}

}  // namespace surf2d
