#include "subdivide/refine_ternary.h"

#include <algorithm>

namespace surf2d {

Level refine_ternary(const Level& P, bool adjacency) {
  const int V = P.num_vertices, E = P.num_edges(), F = P.num_faces(), C = P.num_corners();
  Level L;
  L.num_vertices = V + 2 * E + C;
  L.face_offsets.resize(static_cast<size_t>(F) + 2 * static_cast<size_t>(C) + 1);
  L.face_verts.resize(9 * static_cast<size_t>(C));
  L.face_offsets[0] = 0;
  const int fp0 = V + 2 * E;
  for (int f = 0; f < F; ++f) {
    const int b = P.face_offsets[f], n = P.face_offsets[f + 1] - b;
    int child = f + 2 * b;
    int* out = &L.face_verts[9 * static_cast<size_t>(b)];
    // centre n-gon
    for (int i = 0; i < n; ++i) out[i] = fp0 + b + i;
    L.face_offsets[child + 1] = 9 * b + n;
    int pos = 9 * b + n;
    out += n;
    for (int i = 0; i < n; ++i) {
      const int c = b + i, cp = b + (i == 0 ? n - 1 : i - 1), cn = b + (i + 1 == n ? 0 : i + 1);
      const int v = P.face_verts[c], vn = P.face_verts[cn];
      const int ei = P.face_edges[c], ep = P.face_edges[cp];
      // corner quad
      out[0] = v; out[1] = ternary_edge_point(P, ei, v); out[2] = fp0 + c; out[3] = ternary_edge_point(P, ep, v);
      pos += 4;
      L.face_offsets[child + 2 + 2 * i] = pos;
      // edge quad
      out[4] = ternary_edge_point(P, ei, v); out[5] = ternary_edge_point(P, ei, vn); out[6] = fp0 + cn; out[7] = fp0 + c;
      pos += 4;
      L.face_offsets[child + 3 + 2 * i] = pos;
      out += 8;
    }
  }
  if (!P.vert_sharpness.empty()) {
    // The ternary step is no Catmull-Clark step: vertex points keep their
    // vertex's corner sharpness unchanged (as edge pieces keep theirs).
    L.vert_sharpness.assign(static_cast<size_t>(L.num_vertices), 0.0);
    std::copy(P.vert_sharpness.begin(), P.vert_sharpness.end(), L.vert_sharpness.begin());
  }
  if (adjacency) {
    build_adjacency(L);
    // Pieces of a parent edge: (v, EP) with v a vertex point, or (EP, EP) of the same edge.
    const int ne = L.num_edges();
    for (int e = 0; e < ne; ++e) {
      if (L.is_boundary_edge(e)) continue;
      const int lo = std::min(L.edge_verts[2 * e], L.edge_verts[2 * e + 1]);
      const int hi = std::max(L.edge_verts[2 * e], L.edge_verts[2 * e + 1]);
      if (hi < V || hi >= fp0) continue;
      const int pe = (hi - V) / 2;
      if (lo < V || (lo >= V && (lo - V) / 2 == pe)) L.edge_sharpness[e] = P.edge_sharpness[pe];
    }
  }
  return L;
}

}  // namespace surf2d
