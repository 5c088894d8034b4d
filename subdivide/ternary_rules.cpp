#include "subdivide/ternary_rules.h"

#include "subdivide/detail/face_centroids.h"

namespace surf2d {

SpecialTables build_ternary_tables(const Level& L, const ControlWeights& w) {
  SpecialTables t;
  const int V = L.num_vertices, E = L.num_edges(), F = L.num_faces(), C = L.num_corners();
  const size_t rows = static_cast<size_t>(V) + 2 * static_cast<size_t>(E) + C;
  size_t face_entries = 0;
  for (int f = 0; f < F; ++f) {
    const size_t n = static_cast<size_t>(L.face_size(f));
    face_entries += detail::is_factorised_face(L.face_size(f)) ? 4 * n : n * n;
  }
  t.position.reserve(rows, V + 4 * static_cast<size_t>(E) + face_entries);
  t.color.reserve(rows, rows);
  t.position.num_sources = t.color.num_sources = V;
  for (int v = 0; v < V; ++v) {
    t.position.add(v, 1.0);
    t.position.end_row();
    t.color.add(v, 1.0);
    t.color.end_row();
  }
  for (int e = 0; e < E; ++e) {
    for (int k = 0; k < 2; ++k) {
      const int near = L.edge_verts[2 * e + k], far = L.edge_verts[2 * e + 1 - k];
      const double d = w.edge_end[2 * static_cast<size_t>(e) + k];
      t.position.add(near, edge_point_near_weight(d));
      t.position.add(far, 0.5 * d);
      t.position.end_row();
      t.color.add(near, 1.0);
      t.color.end_row();
    }
  }
  for (int f = 0; f < F; ++f) {
    const int b = L.face_offsets[f], n = L.face_offsets[f + 1] - b;
    for (int i = 0; i < n; ++i) {
      const int c = b + i;
      const BilinearWeights bw = face_point_weights(w.corner_next[c], w.corner_prev[c]);
      if (detail::is_factorised_face(n)) {
        // Local terms, then bw.c on the centroid (extended source V + f).
        t.position.add(L.face_verts[c], bw.v + 0.5 * bw.e1 + 0.5 * bw.e2);
        t.position.add(L.face_verts[b + (i + 1) % n], 0.5 * bw.e1);
        t.position.add(L.face_verts[b + (i + n - 1) % n], 0.5 * bw.e2);
        t.position.add(V + f, bw.c);
        t.position.end_row();
        t.color.add(L.face_verts[c], 1.0);
        t.color.end_row();
        continue;
      }
      detail::add_dense_face_point(t.position, L, f, i, bw);
      t.color.add(L.face_verts[c], 1.0);
      t.color.end_row();
    }
  }
  return t;
}

namespace detail {

void add_dense_face_point(StencilTable& t, const Level& L, int f, int i, const BilinearWeights& bw) {
  const int b = L.face_offsets[f], n = L.face_offsets[f + 1] - b;
  const double centroid = bw.c / n;
  // V, E1 = (V + V_next)/2, E2 = (V + V_prev)/2, C = centroid; rows list
  // the face's vertices starting at V.
  for (int j = 0; j < n; ++j) {
    double wt = centroid;
    if (j == 0) wt += bw.v + 0.5 * bw.e1 + 0.5 * bw.e2;
    if (j == 1) wt += 0.5 * bw.e1;
    if (j == n - 1) wt += 0.5 * bw.e2;
    t.add(L.face_verts[b + (i + j) % n], wt);
  }
  t.end_row();
}

bool has_factorised_faces(const Level& L) {
  for (int f = 0; f < L.num_faces(); ++f)
    if (is_factorised_face(L.face_size(f))) return true;
  return false;
}

std::vector<double> centroid_sources(const Level& L, const double* src, int ss, int width) {
  const int V = L.num_vertices, F = L.num_faces();
  const size_t w = static_cast<size_t>(width);
  std::vector<double> out((static_cast<size_t>(V) + F) * w, 0.0);
  for (int v = 0; v < V; ++v)
    for (size_t k = 0; k < w; ++k) out[v * w + k] = src[static_cast<size_t>(v) * ss + k];
  for (int f = 0; f < F; ++f) {
    const int b = L.face_offsets[f], n = L.face_offsets[f + 1] - b;
    if (!is_factorised_face(n)) continue;
    double* c = out.data() + (static_cast<size_t>(V) + f) * w;
    for (int i = 0; i < n; ++i) {
      const double* p = src + static_cast<size_t>(L.face_verts[b + i]) * ss;
      for (size_t k = 0; k < w; ++k) c[k] += p[k];
    }
    for (size_t k = 0; k < w; ++k) c[k] /= n;
  }
  return out;
}

}  // namespace detail

}  // namespace surf2d
