#include "halfedge/detail/polymesh.h"

#include <vector>

#include "core/errors.h"

namespace surf2d::detail {

PolyMesh to_polymesh(const Mesh& mesh, const std::string& source) {
  PolyMesh pm;
  pm.reserve(mesh.num_vertices(), mesh.face_vertices.size(), mesh.num_faces());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const auto h = pm.add_vertex(PolyMesh::Point(mesh.positions[v].x, mesh.positions[v].y));
    const Color3& c = mesh.colors[v];
    pm.set_color(h, PolyMesh::Color(c[0], c[1], c[2]));
  }
  std::vector<PolyMesh::VertexHandle> handles;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    handles.clear();
    for (int v : mesh.face(f)) {
      if (v < 0 || v >= mesh.num_vertices())
        throw TopologyError(source + ": face " + std::to_string(f) + " refers to missing vertex " + std::to_string(v));
      handles.push_back(pm.vertex_handle(static_cast<unsigned>(v)));
    }
    const auto fh = pm.add_face(handles);
    if (!fh.is_valid())
      throw TopologyError(source + ": face " + std::to_string(f) +
                          " cannot be added to a manifold halfedge mesh (non-manifold edge or vertex); run validate()");
  }
  return pm;
}

}  // namespace surf2d::detail
