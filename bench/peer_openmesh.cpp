// Peer: OpenMesh's uniform Catmull-Clark subdivider.
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/CatmullClarkT.hh>

#include <stdexcept>
#include <string>
#include <vector>

#include "bench/peers.h"

namespace surf2d::bench {
namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

}  // namespace

Run openmesh_catmull_clark(const Mesh& control, int levels, std::vector<Vec2>* positions_out) {
  PolyMesh pm;
  pm.reserve(control.num_vertices(), control.num_vertices() + control.num_faces(), control.num_faces());
  std::vector<PolyMesh::VertexHandle> vh(control.num_vertices());
  for (int v = 0; v < control.num_vertices(); ++v)
    vh[v] = pm.add_vertex(PolyMesh::Point(control.positions[v].x, control.positions[v].y, 0.0));
  std::vector<PolyMesh::VertexHandle> face;
  for (int f = 0; f < control.num_faces(); ++f) {
    face.clear();
    for (int v : control.face(f)) face.push_back(vh[v]);
    if (!pm.add_face(face).is_valid())
      throw std::runtime_error("OpenMesh rejected face " + std::to_string(f) + " of the benchmark mesh");
  }
  OpenMesh::Subdivider::Uniform::CatmullClarkT<PolyMesh> cc;
  Run r = timed([&] { cc(pm, static_cast<size_t>(levels)); });
  r.faces_out = static_cast<std::int64_t>(pm.n_faces());
  r.vertices_out = static_cast<std::int64_t>(pm.n_vertices());
  if (positions_out) {
    positions_out->clear();
    for (auto v : pm.vertices()) positions_out->push_back({pm.point(v)[0], pm.point(v)[1]});
  }
  return r;
}

}  // namespace surf2d::bench
