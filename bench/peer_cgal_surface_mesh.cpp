// Peer: CGAL's Catmull-Clark subdivision on Surface_mesh.
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/subdivision_method_3.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "bench/peers.h"

namespace surf2d::bench {
namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
}  // namespace

Run cgal_surface_mesh_catmull_clark(const Mesh& control, int levels, std::vector<Vec2>* positions_out) {
  SurfaceMesh sm;
  sm.reserve(control.num_vertices(), control.num_vertices() + control.num_faces(), control.num_faces());
  std::vector<SurfaceMesh::Vertex_index> vi(control.num_vertices());
  for (int v = 0; v < control.num_vertices(); ++v)
    vi[v] = sm.add_vertex(Kernel::Point_3(control.positions[v].x, control.positions[v].y, 0.0));
  std::vector<SurfaceMesh::Vertex_index> face;
  for (int f = 0; f < control.num_faces(); ++f) {
    face.clear();
    for (int v : control.face(f)) face.push_back(vi[v]);
    if (sm.add_face(face) == SurfaceMesh::null_face())
      throw std::runtime_error("CGAL Surface_mesh rejected face " + std::to_string(f) + " of the benchmark mesh");
  }
  Run r = timed([&] {
    CGAL::Subdivision_method_3::CatmullClark_subdivision(sm, CGAL::parameters::number_of_iterations(levels));
  });
  r.faces_out = static_cast<std::int64_t>(sm.number_of_faces());
  r.vertices_out = static_cast<std::int64_t>(sm.number_of_vertices());
  if (positions_out) {
    positions_out->clear();
    for (auto v : sm.vertices()) positions_out->push_back({sm.point(v).x(), sm.point(v).y()});
  }
  return r;
}

}  // namespace surf2d::bench
