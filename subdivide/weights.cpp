#include "subdivide/weights.h"

namespace surf2d {

ControlWeights gather_weights(const Mesh& mesh, const Level& L) {
  ControlWeights w;
  const int C = L.num_corners(), F = L.num_faces();
  w.corner_next.resize(C);
  w.corner_prev.resize(C);
  w.edge_end.assign(2 * static_cast<size_t>(L.num_edges()), kDefaultWeight);
  for (int f = 0; f < F; ++f) {
    const int b = L.face_offsets[f], n = L.face_offsets[f + 1] - b;
    for (int i = 0; i < n; ++i) {
      const int c = b + i;
      const int v = L.face_verts[c];
      const int vn = L.face_verts[b + (i + 1) % n];
      const int vp = L.face_verts[b + (i + n - 1) % n];
      w.corner_next[c] = mesh.weight(v, vn);
      w.corner_prev[c] = mesh.weight(v, vp);
      const int e = L.face_edges[c];
      w.edge_end[2 * static_cast<size_t>(e) + (L.edge_verts[2 * e] == v ? 0 : 1)] = w.corner_next[c];
      w.edge_end[2 * static_cast<size_t>(e) + (L.edge_verts[2 * e] == vn ? 0 : 1)] = mesh.weight(vn, v);
    }
  }
  return w;
}

}  // namespace surf2d
