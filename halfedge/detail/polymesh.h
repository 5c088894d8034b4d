#pragma once
// Private: an OpenMesh polygon mesh built from a surf2d::Mesh. Only .cpp files
// of halfedge/ include this header (it is not installed).
#include <string>

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include "halfedge/mesh.h"

namespace surf2d::detail {

struct PolyTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec2d;
  using Color = OpenMesh::Vec3f;
  VertexAttributes(OpenMesh::Attributes::Color);
  HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge);
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<PolyTraits>;

/// Vertex i of `mesh` becomes vertex handle i, face f becomes face handle f.
/// Precondition: `mesh` passed the explicit checks of validate(); throws
/// TopologyError naming `source` and the face if OpenMesh still refuses one.
PolyMesh to_polymesh(const Mesh& mesh, const std::string& source);

}  // namespace surf2d::detail
