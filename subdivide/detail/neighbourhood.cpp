#include "subdivide/detail/neighbourhood.h"

#include <algorithm>
#include <unordered_map>

namespace surf2d::detail {

void grow_face_rings(const Level& L, std::vector<int>& sel, int rings) {
  // Sorted sets, no per-call array over all faces (one call per group of
  // the tessellation made it O(groups * faces)), and each distinct vertex's
  // faces visited once per ring (faces around a vertex of valence n each
  // visiting its n faces made it O(n^2)). Same set as before, ascending.
  std::vector<int> out(sel), verts, next;
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  for (int ring = 0; ring < rings; ++ring) {
    verts.clear();
    for (int f : out)
      for (int v : L.face(f)) verts.push_back(v);
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    next = out;
    for (int v : verts)
      for (int h : L.faces_of(v)) next.push_back(h);
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    out.swap(next);
  }
  sel.swap(out);
}

Level extract_faces(const Level& L, const std::vector<int>& sel, std::vector<int>& verts) {
  std::unordered_map<int, int> vmap;
  verts.clear();
  Level S;
  for (int f : sel) {
    for (int v : L.face(f)) {
      const auto found = vmap.emplace(v, static_cast<int>(verts.size()));
      if (found.second) verts.push_back(v);
      S.face_verts.push_back(found.first->second);
    }
    S.face_offsets.push_back(static_cast<int>(S.face_verts.size()));
  }
  S.num_vertices = static_cast<int>(verts.size());
  build_adjacency(S);
  if (!L.vert_sharpness.empty()) {
    S.vert_sharpness.resize(verts.size());
    for (size_t i = 0; i < verts.size(); ++i) S.vert_sharpness[i] = L.vert_sharpness[verts[i]];
  }
  for (int e = 0; e < S.num_edges(); ++e) {
    if (S.is_boundary_edge(e)) continue;
    const int a = verts[S.edge_verts[2 * e]], b = verts[S.edge_verts[2 * e + 1]];
    for (int oe : L.edges_of(a))
      if (L.other_vertex(oe, a) == b) S.edge_sharpness[e] = L.edge_sharpness[oe];
  }
  return S;
}

}  // namespace surf2d::detail
