#pragma once
// The peer implementations of Catmull-Clark refinement, each in its own .cpp
// (they compile slowly). Each call builds the peer's own mesh from `control`
// (positions as 3D points with z = 0; colours are not carried: neither peer's
// subdivider interpolates vertex attributes) outside the timer, then times
// only the subdivision call. When `positions_out` is given, the refined
// vertices' (x, y) are copied there after the timer stops.
#include <vector>

#include "bench/harness.h"
#include "halfedge/mesh.h"

namespace surf2d::bench {

/// OpenMesh::Subdivider::Uniform::CatmullClarkT on a PolyMesh_ArrayKernelT
/// with double-precision points.
Run openmesh_catmull_clark(const Mesh& control, int levels, std::vector<Vec2>* positions_out = nullptr);

/// CGAL::Subdivision_method_3::CatmullClark_subdivision on
/// CGAL::Surface_mesh<Simple_cartesian<double>::Point_3>.
Run cgal_surface_mesh_catmull_clark(const Mesh& control, int levels, std::vector<Vec2>* positions_out = nullptr);

/// CGAL::Subdivision_method_3::CatmullClark_subdivision on
/// CGAL::Polyhedron_3<Simple_cartesian<double>>.
Run cgal_polyhedron_catmull_clark(const Mesh& control, int levels, std::vector<Vec2>* positions_out = nullptr);

}  // namespace surf2d::bench
