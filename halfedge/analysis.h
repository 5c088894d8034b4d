#pragma once
// Mesh statistics for `surf2d check`: counts, histograms, boundary loops,
// components and weight / crease summaries. Uses OpenMesh internally.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "halfedge/mesh.h"

namespace surf2d {

struct MeshReport {
  int vertices = 0, edges = 0, faces = 0;
  int boundary_edges = 0;
  std::map<int, int> face_sizes;  ///< face size -> number of faces
  std::map<int, int> valences;    ///< vertex valence (incident edges) -> number of vertices
  /// Vertices that are extraordinary for Catmull-Clark: interior with valence
  /// != 4, boundary with valence other than 2 (corner) or 3.
  int irregular_vertices = 0;
  int non_quad_faces = 0;
  std::vector<int> boundary_loops;  ///< number of vertices of each boundary loop
  int components = 0;               ///< edge-connected components
  int euler_characteristic = 0;     ///< V - E + F
  int custom_weights = 0;           ///< halfedges whose weight is given (not the default 2/3)
  /// Edges {a, b} with d_ab + d_ba > 2, which fold the colour surface (§6.3.3).
  std::vector<std::pair<int, int>> folding_edges;
  int sharp_edges = 0;       ///< infinite sharpness
  int semi_sharp_edges = 0;  ///< finite sharpness > 0
  int sharp_corners = 0;       ///< vertices of infinite corner sharpness
  int semi_sharp_corners = 0;  ///< vertices of finite corner sharpness > 0
  Box2 bounds;
  ColorSpace space = ColorSpace::Lab;
};

/// Precondition: `mesh` passed validate() (throws TopologyError otherwise).
/// O(V + E + F log F).
MeshReport analyze(const Mesh& mesh);

/// Multi-line human-readable summary of a report.
std::string format_report(const MeshReport& report);

}  // namespace surf2d
