#include "subdivide/refine_quad.h"

namespace surf2d {

Level refine_quad(const Level& P, bool adjacency, SharpnessUpdate update) {
  const int V = P.num_vertices, E = P.num_edges(), F = P.num_faces(), C = P.num_corners();
  Level L;
  L.num_vertices = V + E + F;
  L.face_offsets.resize(static_cast<size_t>(C) + 1);
  L.face_verts.resize(4 * static_cast<size_t>(C));
  if (adjacency) {
    L.face_edges.resize(4 * static_cast<size_t>(C));
    L.edge_verts.resize(2 * (2 * static_cast<size_t>(E) + C));
    L.edge_faces.assign(2 * (2 * static_cast<size_t>(E) + C), -1);
    for (int e = 0; e < E; ++e) {
      const int a = P.edge_verts[2 * e], b = P.edge_verts[2 * e + 1];
      int* ev = &L.edge_verts[4 * static_cast<size_t>(e)];
      ev[0] = a; ev[1] = V + e; ev[2] = V + e; ev[3] = b;
    }
  }
  auto add_face = [&](int edge, int face) {
    int* ef = &L.edge_faces[2 * static_cast<size_t>(edge)];
    if (ef[0] < 0) ef[0] = face; else ef[1] = face;
  };
  const int base_e2 = 2 * E;
  for (int f = 0; f < F; ++f) {
    const int b = P.face_offsets[f], n = P.face_offsets[f + 1] - b;
    const int fp = V + E + f;
    for (int i = 0; i < n; ++i) {
      const int c = b + i, cp = b + (i == 0 ? n - 1 : i - 1);
      const int v = P.face_verts[c];
      const int ei = P.face_edges[c], ep = P.face_edges[cp];
      int* q = &L.face_verts[4 * static_cast<size_t>(c)];
      q[0] = v; q[1] = V + ei; q[2] = fp; q[3] = V + ep;
      L.face_offsets[c + 1] = 4 * (c + 1);
      if (adjacency) {
        const int hi = 2 * ei + (P.edge_verts[2 * ei] == v ? 0 : 1);
        const int hp = 2 * ep + (P.edge_verts[2 * ep] == v ? 0 : 1);
        int* fe = &L.face_edges[4 * static_cast<size_t>(c)];
        fe[0] = hi; fe[1] = base_e2 + c; fe[2] = base_e2 + cp; fe[3] = hp;
        add_face(hi, c);
        add_face(hp, c);
        add_face(base_e2 + c, c);
        add_face(base_e2 + cp, c);
        int* ev = &L.edge_verts[2 * static_cast<size_t>(base_e2 + c)];
        ev[0] = V + ei; ev[1] = fp;
      }
    }
  }
  L.face_offsets[0] = 0;
  if (!P.vert_sharpness.empty()) {
    // Vertex points inherit their vertex's corner sharpness (decremented like
    // an edge's); edge and face points have none.
    L.vert_sharpness.assign(static_cast<size_t>(L.num_vertices), 0.0);
    bool any = false;
    for (int v = 0; v < V; ++v) {
      L.vert_sharpness[v] = child_sharpness(P.vert_sharpness[v], update);
      any = any || L.vert_sharpness[v] > 0;
    }
    if (!any) L.vert_sharpness.clear();  // (all decayed: the empty form)
  }
  if (adjacency) {
    build_vertex_adjacency(L);
    for (int e = 0; e < E; ++e) {
      const double s = child_sharpness(P.edge_sharpness[e], update);
      if (!L.is_boundary_edge(2 * e)) L.edge_sharpness[2 * e] = s;
      if (!L.is_boundary_edge(2 * e + 1)) L.edge_sharpness[2 * e + 1] = s;
    }
  }
  return L;
}

}  // namespace surf2d
