#include "subdivide/binary_rules.h"

namespace surf2d {

SpecialTables build_binary_split_tables(const Level& L) {
  SpecialTables t;
  const int V = L.num_vertices, E = L.num_edges(), F = L.num_faces();
  StencilTable& p = t.position;
  p.num_sources = V;
  p.reserve(static_cast<size_t>(V) + E + F, static_cast<size_t>(V) + 2 * static_cast<size_t>(E) + L.num_corners());
  for (int v = 0; v < V; ++v) {
    p.add(v, 1.0);
    p.end_row();
  }
  for (int e = 0; e < E; ++e) {
    p.add(L.edge_verts[2 * e], 0.5);
    p.add(L.edge_verts[2 * e + 1], 0.5);
    p.end_row();
  }
  for (int f = 0; f < F; ++f) {
    const double inv = 1.0 / L.face_size(f);
    for (int v : L.face(f)) p.add(v, inv);
    p.end_row();
  }
  t.color = p;
  return t;
}

SpecialTables build_binary_special_tables(const Level& L0, const Level& L1, const ControlWeights& w) {
  SpecialTables t;
  StencilTable& p = t.position;
  StencilTable& col = t.color;
  const int V0 = L0.num_vertices, E0 = L0.num_edges(), F0 = L0.num_faces(), C0 = L0.num_corners();
  const int V1 = L1.num_vertices;
  const size_t rows = static_cast<size_t>(V1) + L1.num_edges() + L1.num_faces();
  p.num_sources = col.num_sources = V1;
  p.reserve(rows, rows * 4 + 2 * static_cast<size_t>(C0));
  col.reserve(rows, rows + 2 * static_cast<size_t>(C0));
  auto both = [&](int idx, double wt) {
    p.add(idx, wt);
    col.add(idx, wt);
  };
  auto end_both = [&] {
    p.end_row();
    col.end_row();
  };
  // vertex-vertex and edge-vertex points stay
  for (int u = 0; u < V0 + E0; ++u) {
    both(u, 1.0);
    end_both();
  }
  // face-vertex points: Catmull-Clark smooth rule at C (valence n, its
  // neighbours the midpoints M_i, its faces the level-1 quads (v_i, M_i, C, M_{i-1})).
  for (int f = 0; f < F0; ++f) {
    const int b = L0.face_offsets[f], n = L0.face_offsets[f + 1] - b;
    const int cidx = V0 + E0 + f;
    const double nn = static_cast<double>(n) * n;
    both(cidx, (n - 2.0) / n + 1.0 / (4.0 * n));
    for (int i = 0; i < n; ++i) {
      both(L0.face_verts[b + i], 1.0 / (4.0 * nn));
      both(V0 + L0.face_edges[b + i], 1.5 / nn);
    }
    end_both();
  }
  // A point at parameter t on the segment from vertex a to vertex b, with
  // a's colour.
  auto point_on = [&](int a, int b, double t) {
    p.add(a, 1.0 - t);
    p.add(b, t);
    p.end_row();
    col.add(a, 1.0);
    col.end_row();
  };
  // edge points on the halves of original edges
  for (int e = 0; e < E0; ++e)
    for (int k = 0; k < 2; ++k) point_on(L0.edge_verts[2 * e + k], V0 + e, w.edge_end[2 * static_cast<size_t>(e) + k]);
  // edge points on M-C edges (level-1 edge 2 E0 + c)
  for (int f = 0; f < F0; ++f) {
    const int b = L0.face_offsets[f], n = L0.face_offsets[f + 1] - b;
    for (int i = 0; i < n; ++i) {
      const int c = b + i, cn = b + (i + 1) % n;
      point_on(V0 + L0.face_edges[c], V0 + E0 + f, 0.5 * (w.corner_prev[c] + w.corner_next[cn]));
    }
  }
  // face points of the level-1 quads (one per level-0 corner)
  for (int f = 0; f < F0; ++f) {
    const int b = L0.face_offsets[f], n = L0.face_offsets[f + 1] - b;
    for (int i = 0; i < n; ++i) {
      const int c = b + i, cp = b + (i + n - 1) % n;
      const BilinearWeights bw = face_point_weights(w.corner_next[c], w.corner_prev[c]);
      p.add(L0.face_verts[c], bw.v);
      p.add(V0 + L0.face_edges[c], bw.e1);
      p.add(V0 + E0 + f, bw.c);
      p.add(V0 + L0.face_edges[cp], bw.e2);
      p.end_row();
      col.add(L0.face_verts[c], 1.0);
      col.end_row();
    }
  }
  return t;
}

}  // namespace surf2d
