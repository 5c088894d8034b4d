// Peer: CGAL's Catmull-Clark subdivision on Polyhedron_3.
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/subdivision_method_3.h>

#include <array>
#include <stdexcept>
#include <vector>

#include "bench/peers.h"

namespace surf2d::bench {
namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Polyhedron = CGAL::Polyhedron_3<Kernel>;
}  // namespace

Run cgal_polyhedron_catmull_clark(const Mesh& control, int levels, std::vector<Vec2>* positions_out) {
  std::vector<Kernel::Point_3> points;
  points.reserve(control.num_vertices());
  for (const Vec2& p : control.positions) points.emplace_back(p.x, p.y, 0.0);
  std::vector<std::vector<std::size_t>> polygons(control.num_faces());
  for (int f = 0; f < control.num_faces(); ++f)
    for (int v : control.face(f)) polygons[f].push_back(static_cast<std::size_t>(v));
  Polyhedron poly;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, poly);
  if (static_cast<int>(poly.size_of_facets()) != control.num_faces())
    throw std::runtime_error("CGAL Polyhedron_3 construction lost faces of the benchmark mesh");
  Run r = timed([&] {
    CGAL::Subdivision_method_3::CatmullClark_subdivision(poly, CGAL::parameters::number_of_iterations(levels));
  });
  r.faces_out = static_cast<std::int64_t>(poly.size_of_facets());
  r.vertices_out = static_cast<std::int64_t>(poly.size_of_vertices());
  if (positions_out) {
    positions_out->clear();
    for (auto v = poly.vertices_begin(); v != poly.vertices_end(); ++v)
      positions_out->push_back({v->point().x(), v->point().y()});
  }
  return r;
}

}  // namespace surf2d::bench
