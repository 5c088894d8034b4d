#include "subdivide/detail/neighbourhood.h"

#include <algorithm>
#include <unordered_map>

namespace surf2d::detail {

void grow_face_rings(const Level& L, std::vector<int>& sel, int rings) {
  std::vector<std::uint8_t> in(L.num_faces(), 0);
  std::vector<int> out;
  for (int f : sel)
    if (!in[f]) in[f] = 1, out.push_back(f);
  for (int ring = 0; ring < rings; ++ring) {
    const size_t n = out.size();
    for (size_t t = 0; t < n; ++t)
      for (int v : L.face(out[t]))
        for (int h : L.faces_of(v))
          if (!in[h]) {
            in[h] = 1;
            out.push_back(h);
          }
  }
  std::sort(out.begin(), out.end());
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
