#include "subdivide/refine_quad.h"

#include <algorithm>
#include <limits>
#include <vector>

#include "core/fill_vector.h"

namespace surf2d {
namespace {

// Vertex points inherit their vertex's corner sharpness (decremented like an
// edge's); edge and face points have none.
void pass_corner_sharpness(const Level& P, Level& L, SharpnessUpdate update) {
  if (P.vert_sharpness.empty()) return;
  L.vert_sharpness.assign(static_cast<size_t>(L.num_vertices), 0.0);
  bool any = false;
  for (int v = 0; v < P.num_vertices; ++v) {
    L.vert_sharpness[v] = child_sharpness(P.vert_sharpness[v], update);
    any = any || L.vert_sharpness[v] > 0;
  }
  if (!any) L.vert_sharpness.clear();  // (all decayed: the empty form)
}

// The vertex adjacency of the quad split L of P, derived from P's adjacency
// instead of sorted from L's edges and faces: the same arrays, in the same
// (ascending) order, as build_vertex_adjacency(L) makes. Child edges: 2e and
// 2e + 1 are the halves of parent edge e (at edge_verts[2e], edge_verts[2e+1]),
// 2E + c joins EP(face_edges[c]) and FP(face of c); child face c is parent
// corner c. O(parent corners), sequential writes.
void quad_split_vertex_adjacency(const Level& P, Level& L, FillVectorNoHint<int>* neighbours) {
  const int V = P.num_vertices, E = P.num_edges(), F = P.num_faces(), C = P.num_corners();
  // (L's faces, face_edges, edge_verts and edge_faces are complete.)
  const int NV = L.num_vertices, NE = 2 * E + C;
  L.edge_sharpness.assign(NE, 0.0);
  L.vert_boundary.assign(NV, 0);
  for (int e = 0; e < E; ++e) {
    if (!P.is_boundary_edge(e)) continue;
    L.edge_sharpness[2 * e] = L.edge_sharpness[2 * e + 1] = std::numeric_limits<double>::infinity();
    L.vert_boundary[P.edge_verts[2 * e]] = L.vert_boundary[P.edge_verts[2 * e + 1]] = 1;
    L.vert_boundary[V + e] = 1;
  }
  L.vert_edge_offsets.resize(static_cast<size_t>(NV) + 1);
  L.vert_edges.resize(2 * static_cast<size_t>(NE));
  L.vert_face_offsets.resize(static_cast<size_t>(NV) + 1);
  L.vert_faces.resize(4 * static_cast<size_t>(C));
  int* veo = L.vert_edge_offsets.data();
  int* ve = L.vert_edges.data();
  int* vfo = L.vert_face_offsets.data();
  int* vf = L.vert_faces.data();
  // neighbours (optional): the other end of each vert_edges entry, as
  // build_catmark_table() derives it, known here without a lookup.
  int* nb = nullptr;
  if (neighbours) {
    neighbours->resize(2 * static_cast<size_t>(NE));
    nb = neighbours->data();
  }
  int je = 0, jf = 0;
  for (int v = 0; v < V; ++v) {  // vertex points: the halves at v; the corners at v (scattered below)
    veo[v] = je;
    for (int e : P.edges_of(v)) {
      if (nb) nb[je] = V + e;
      ve[je++] = 2 * e + (P.edge_verts[2 * e] == v ? 0 : 1);
    }
    vfo[v] = jf;
    jf += P.vert_face_offsets[v + 1] - P.vert_face_offsets[v];
  }
  {
    std::vector<int> fill(vfo, vfo + V);
    for (int c = 0; c < C; ++c) vf[fill[P.face_verts[c]]++] = c;
  }
  // Edge points: both halves, then per adjacent parent face (ascending) the
  // inner edge 2E + c and the two child faces containing EP(e). The halves'
  // edge_faces (filled face by face, so slot s of both halves comes from the
  // same parent face) hold those child faces: the corners of a and of b in
  // that face; c is the one of the two whose own edge is e.
  const int* hf = L.edge_faces.data();
  for (int e = 0; e < E; ++e) {
    veo[V + e] = je;
    vfo[V + e] = jf;
    if (nb) {
      nb[je] = P.edge_verts[2 * e];
      nb[je + 1] = P.edge_verts[2 * e + 1];
    }
    ve[je++] = 2 * e;
    ve[je++] = 2 * e + 1;
    for (int s = 0; s < 2; ++s) {
      const int fa = hf[4 * static_cast<size_t>(e) + s], fb = hf[4 * static_cast<size_t>(e) + 2 + s];
      if (fa < 0) break;
      const int c = P.face_edges[fa] == e ? fa : fb;
      if (nb) nb[je] = L.face_verts[4 * static_cast<size_t>(c) + 2];  // inner edge 2E + c: EP(e) -- FP(face of c)
      ve[je++] = 2 * E + c;
      vf[jf++] = std::min(fa, fb);
      vf[jf++] = std::max(fa, fb);
    }
  }
  for (int f = 0; f < F; ++f) {  // face points: the inner edges and the child faces of the face
    veo[V + E + f] = je;
    vfo[V + E + f] = jf;
    for (int c = P.face_offsets[f]; c < P.face_offsets[f + 1]; ++c) {
      if (nb) nb[je] = V + P.face_edges[c];
      ve[je++] = 2 * E + c;
      vf[jf++] = c;
    }
  }
  veo[NV] = je;
  vfo[NV] = jf;
}

}  // namespace

Level refine_quad(const Level& P, bool adjacency, SharpnessUpdate update) {
  return refine_quad(P, adjacency, update, nullptr);
}

Level refine_quad(const Level& P, bool adjacency, SharpnessUpdate update, FillVectorNoHint<int>* neighbours) {
  const int V = P.num_vertices, E = P.num_edges(), F = P.num_faces(), C = P.num_corners();
  Level L;
  L.num_vertices = V + E + F;
  // The face arrays are std::vector (Level's API type, moved into
  // RefinedMesh by refine()), so they are filled block by block
  // (core/fill_vector.h) instead of zero-filled whole first; no huge-page
  // hint (see level.h).
  constexpr size_t kBlock = 16 * 1024;  // ints per block (64 KiB)
  if (!adjacency && P.all_quads()) {
    // Faces only, of an all-quad parent (every Catmull-Clark level after the
    // first): the loop below unrolled for four corners.
    const int* fv0 = P.face_verts.data();
    const int* fe0 = P.face_edges.data();
    fill_in_blocks(L.face_verts, 16 * static_cast<size_t>(F), kBlock, [&](size_t i0, size_t i1) {
      int* q = L.face_verts.data() + i0;
      for (size_t f = i0 / 16; f < i1 / 16; ++f, q += 16) {
        const int* fv = fv0 + 4 * f;
        const int* fe = fe0 + 4 * f;
        const int fp = V + E + static_cast<int>(f);
        const int e[4] = {V + fe[0], V + fe[1], V + fe[2], V + fe[3]};
        split_quad_into(fv, e, fp, q);
      }
    }, false);
    fill_in_blocks(L.face_offsets, static_cast<size_t>(C) + 1, kBlock, [&](size_t i0, size_t i1) {
      int* o = L.face_offsets.data();
      for (size_t c = i0; c < i1; ++c) o[c] = 4 * static_cast<int>(c);
    }, false);
    pass_corner_sharpness(P, L, update);
    return L;
  }
  // Generic split: the face arrays grow with the parent faces, a block of
  // corners at a time (grow_to(f) sizes them for the children of faces < f).
  L.face_offsets.clear();
  L.face_verts.clear();
  L.face_offsets.reserve(static_cast<size_t>(C) + 1);
  L.face_verts.reserve(4 * static_cast<size_t>(C));
  auto grow_to = [&](int f) {
    const size_t c = static_cast<size_t>(P.face_offsets[f]);
    L.face_offsets.resize(c + 1);
    L.face_verts.resize(4 * c);
  };
  grow_to(0);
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
  constexpr int kBlockFaces = static_cast<int>(kBlock / 16);
  for (int f = 0; f < F; ++f) {
    if (f % kBlockFaces == 0) grow_to(std::min(F, f + kBlockFaces));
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
  pass_corner_sharpness(P, L, update);
  if (adjacency) {
    quad_split_vertex_adjacency(P, L, neighbours);
    for (int e = 0; e < E; ++e) {
      const double s = child_sharpness(P.edge_sharpness[e], update);
      if (!L.is_boundary_edge(2 * e)) L.edge_sharpness[2 * e] = s;
      if (!L.is_boundary_edge(2 * e + 1)) L.edge_sharpness[2 * e + 1] = s;
    }
  }
  return L;
}

}  // namespace surf2d
