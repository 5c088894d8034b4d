#pragma once
// One refinement level's topology as flat int32 arrays (OpenSubdiv Vtr style).
//
// Faces are CSR (face_offsets / face_verts). When the level carries full
// adjacency (has_adjacency()), it also has:
//  - edges: edge_verts (2 per edge, in the direction of the first face that
//    uses it), edge_faces (2 per edge; the second is -1 on a boundary edge),
//  - face_edges (one per corner: the edge from that corner to the next one),
//  - vert_edges and vert_faces in CSR form (ascending edge / face order),
//  - edge_sharpness (boundary edges are infinitely sharp), vert_boundary.
// Independently of adjacency, vert_sharpness holds the corner sharpness of
// each vertex (OpenSubdiv's vertex sharpness), or is empty when every vertex
// has 0 (no cost for meshes without corners).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/fill_vector.h"

namespace surf2d {

struct Level {
  int num_vertices = 0;
  std::vector<int> face_offsets{0};
  std::vector<int> face_verts;

  // Full adjacency (empty unless build_adjacency() ran). FillVectorNoHint
  // (core/fill_vector.h): resize() leaves the elements unwritten, so each
  // array is first touched where it is filled (every builder writes all of
  // it); no huge-page hint (these live on in the viewer, where it slowed
  // the local edit updates).
  FillVectorNoHint<int> face_edges;
  FillVectorNoHint<int> edge_verts;
  FillVectorNoHint<int> edge_faces;
  FillVectorNoHint<int> vert_edge_offsets;
  FillVectorNoHint<int> vert_edges;
  FillVectorNoHint<int> vert_face_offsets;
  FillVectorNoHint<int> vert_faces;
  FillVectorNoHint<double> edge_sharpness;        ///< per edge; +inf on boundary edges
  FillVectorNoHint<std::uint8_t> vert_boundary;  ///< 1 if the vertex has a boundary edge
  /// Corner sharpness per vertex (>= 0, +inf = a sharp corner), or empty (all 0).
  std::vector<double> vert_sharpness;

  int num_faces() const { return static_cast<int>(face_offsets.size()) - 1; }
  int num_edges() const { return static_cast<int>(edge_verts.size() / 2); }
  int num_corners() const { return static_cast<int>(face_verts.size()); }
  int face_size(int f) const { return face_offsets[f + 1] - face_offsets[f]; }
  std::span<const int> face(int f) const {
    return {face_verts.data() + face_offsets[f], static_cast<size_t>(face_size(f))};
  }
  bool has_adjacency() const { return !face_edges.empty() || face_verts.empty(); }
  bool is_boundary_edge(int e) const { return edge_faces[2 * e + 1] < 0; }
  int vert_valence(int v) const { return vert_edge_offsets[v + 1] - vert_edge_offsets[v]; }
  std::span<const int> edges_of(int v) const {
    return {vert_edges.data() + vert_edge_offsets[v], static_cast<size_t>(vert_valence(v))};
  }
  std::span<const int> faces_of(int v) const {
    return {vert_faces.data() + vert_face_offsets[v],
            static_cast<size_t>(vert_face_offsets[v + 1] - vert_face_offsets[v])};
  }
  /// Corner sharpness of vertex v (0 when vert_sharpness is empty).
  double vertex_sharpness(int v) const { return vert_sharpness.empty() ? 0.0 : vert_sharpness[static_cast<size_t>(v)]; }
  /// The other end of edge e seen from v.
  int other_vertex(int e, int v) const { return edge_verts[2 * e] == v ? edge_verts[2 * e + 1] : edge_verts[2 * e]; }
  /// True when every face has four corners.
  bool all_quads() const;

  /// Consistency check of every array against the others (debugging and
  /// tests); throws TopologyError naming the first broken element. O(size).
  void validate() const;
};

/// Builds edges, face_edges, vert_edges, vert_faces, vert_boundary from the
/// faces (edge ids ordered by smaller endpoint, then first use). Edge
/// sharpness is set to 0 (+inf on boundary edges). Throws TopologyError for an
/// edge in more than two faces or used twice in the same direction.
/// O(corners * average valence).
void build_adjacency(Level& level);

/// Second half of build_adjacency(): given faces, face_edges, edge_verts and
/// edge_faces, builds vert_edges, vert_faces, vert_boundary and resets
/// edge_sharpness (0, +inf on boundary edges). O(corners).
void build_vertex_adjacency(Level& level);

}  // namespace surf2d
