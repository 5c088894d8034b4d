#include "halfedge/analysis.h"

#include <numeric>
#include <sstream>

#include "halfedge/detail/polymesh.h"

namespace surf2d {

MeshReport analyze(const Mesh& mesh) {
  const detail::PolyMesh pm = detail::to_polymesh(mesh, "analyze");
  MeshReport r;
  r.vertices = static_cast<int>(pm.n_vertices());
  r.edges = static_cast<int>(pm.n_edges());
  r.faces = static_cast<int>(pm.n_faces());
  r.euler_characteristic = r.vertices - r.edges + r.faces;
  r.space = mesh.space;
  for (const Vec2& p : mesh.positions) r.bounds.add(p);

  for (auto e : pm.edges())
    if (pm.is_boundary(e)) ++r.boundary_edges;
  for (auto f : pm.faces()) {
    const int n = static_cast<int>(pm.valence(f));
    ++r.face_sizes[n];
    if (n != 4) ++r.non_quad_faces;
  }
  for (auto v : pm.vertices()) {
    const int n = static_cast<int>(pm.valence(v));
    ++r.valences[n];
    const bool irregular = pm.is_boundary(v) ? (n != 2 && n != 3) : n != 4;
    if (irregular) ++r.irregular_vertices;
  }

  // Boundary loops: follow next_halfedge along boundary halfedges.
  std::vector<char> seen(pm.n_halfedges(), 0);
  for (auto h : pm.halfedges()) {
    if (!pm.is_boundary(h) || seen[h.idx()]) continue;
    int count = 0;
    auto g = h;
    do {
      seen[g.idx()] = 1;
      ++count;
      g = pm.next_halfedge_handle(g);
    } while (g != h && count <= static_cast<int>(pm.n_halfedges()));
    r.boundary_loops.push_back(count);
  }

  // Components: union-find over vertices joined by edges.
  std::vector<int> parent(pm.n_vertices());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (auto e : pm.edges()) {
    const auto h = pm.halfedge_handle(e, 0);
    const int a = find(pm.from_vertex_handle(h).idx()), b = find(pm.to_vertex_handle(h).idx());
    if (a != b) parent[a] = b;
  }
  for (int v = 0; v < r.vertices; ++v)
    if (find(v) == v) ++r.components;

  r.custom_weights = static_cast<int>(mesh.weights.size());
  for (auto e : pm.edges()) {
    const auto h = pm.halfedge_handle(e, 0);
    const int a = pm.from_vertex_handle(h).idx(), b = pm.to_vertex_handle(h).idx();
    if (mesh.weight(a, b) + mesh.weight(b, a) > 2.0 + 1e-12) r.folding_edges.push_back({std::min(a, b), std::max(a, b)});
  }
  std::sort(r.folding_edges.begin(), r.folding_edges.end());
  for (const auto& [key, s] : mesh.sharpness) {
    if (std::isinf(s)) ++r.sharp_edges;
    else if (s > 0) ++r.semi_sharp_edges;
  }
  for (const auto& [v, s] : mesh.corners) {
    if (std::isinf(s)) ++r.sharp_corners;
    else if (s > 0) ++r.semi_sharp_corners;
  }
  return r;
}

std::string format_report(const MeshReport& r) {
  std::ostringstream s;
  s << "vertices " << r.vertices << ", edges " << r.edges << " (" << r.boundary_edges << " on the boundary), faces "
    << r.faces << "\n";
  s << "Euler characteristic " << r.euler_characteristic << ", " << r.components << " connected component"
    << (r.components == 1 ? "" : "s") << "\n";
  s << "face sizes:";
  for (const auto& [n, c] : r.face_sizes) s << " " << n << "-gon x" << c;
  s << " (" << r.non_quad_faces << " non-quad)\n";
  s << "vertex valences:";
  for (const auto& [n, c] : r.valences) s << " " << n << ": " << c;
  s << " (" << r.irregular_vertices << " irregular)\n";
  s << "boundary loops: " << r.boundary_loops.size();
  if (!r.boundary_loops.empty()) {
    s << " (vertices:";
    for (int n : r.boundary_loops) s << " " << n;
    s << ")";
  }
  s << "\n";
  if (!r.bounds.empty())
    s << "bounds: [" << r.bounds.x0 << ", " << r.bounds.x1 << "] x [" << r.bounds.y0 << ", " << r.bounds.y1 << "]\n";
  s << "colour space: " << to_string(r.space) << "\n";
  s << "weights: " << r.custom_weights << " set (others 2/3), " << r.folding_edges.size() << " edge"
    << (r.folding_edges.size() == 1 ? "" : "s") << " with d_ab + d_ba > 2 (folds)";
  for (size_t i = 0; i < r.folding_edges.size() && i < 10; ++i)
    s << (i ? ", " : ": ") << "(" << r.folding_edges[i].first << ", " << r.folding_edges[i].second << ")";
  if (r.folding_edges.size() > 10) s << ", ...";
  s << "\n";
  s << "creases: " << r.sharp_edges << " sharp, " << r.semi_sharp_edges << " semi-sharp edges\n";
  if (r.sharp_corners + r.semi_sharp_corners > 0)  // (the line is new: reports of meshes without corners are unchanged)
    s << "corners: " << r.sharp_corners << " sharp, " << r.semi_sharp_corners << " semi-sharp vertices\n";
  return s.str();
}

}  // namespace surf2d
