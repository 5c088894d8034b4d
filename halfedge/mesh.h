#pragma once
// The gradient mesh as plain data: the form every file reader produces, every
// writer consumes, and subdivide/ refines. No OpenMesh types here; halfedge
// queries (validation, valences, boundary loops) live in validate.h and
// analysis.h and use OpenMesh internally.
#include <map>
#include <span>
#include <utility>
#include <vector>

#include "core/color.h"
#include "core/types.h"

namespace surf2d {

/// Default directional colour weight: puts the ternary edge points at thirds.
inline constexpr double kDefaultWeight = 2.0 / 3.0;
/// Sharpness of an infinitely sharp crease or corner.
inline constexpr double kInfiniteSharpness = INFINITY;

/// A 2D polygon mesh with a colour per vertex, a directional colour weight per
/// halfedge, a crease sharpness per edge and a corner sharpness per vertex.
///
/// Invariants after validate(): every face has >= 3 distinct vertices and
/// non-zero area; each edge lies in one or two faces with opposite
/// orientations; each vertex's faces form one fan; coordinates are finite;
/// colours are finite and in [0,1]; weights in [0,2]; sharpness (edges and
/// corners) >= 0 on existing elements.
struct Mesh {
  std::vector<Vec2> positions;
  /// sRGB-encoded colours in [0,1], one per vertex (what files carry).
  std::vector<Color3> colors;
  /// Faces in CSR form: face f has vertices
  /// face_vertices[face_offsets[f] .. face_offsets[f+1]), counter-clockwise
  /// or clockwise but consistently for the whole mesh.
  std::vector<int> face_offsets{0};
  std::vector<int> face_vertices;
  /// Directional colour weight d of vertex `from` towards the edge (from, to),
  /// keyed by (from, to). Absent entries are kDefaultWeight. Range [0, 2].
  std::map<std::pair<int, int>, double> weights;
  /// Crease sharpness of edge {a, b}, keyed by (min(a,b), max(a,b)).
  /// Absent = 0 (smooth); fractional = semi-sharp; kInfiniteSharpness = sharp.
  std::map<std::pair<int, int>, double> sharpness;
  /// Corner sharpness of vertex v (OpenSubdiv's vertex sharpness), keyed by v.
  /// Absent = 0 (the vertex follows its edges' rules); fractional =
  /// semi-sharp (decays by 1 per Catmull-Clark step); kInfiniteSharpness = a
  /// corner the surface passes through (its limit is the vertex itself).
  std::map<int, double> corners;
  /// Working colour space that interpolation runs in.
  ColorSpace space = ColorSpace::Lab;

  int num_vertices() const { return static_cast<int>(positions.size()); }
  int num_faces() const { return static_cast<int>(face_offsets.size()) - 1; }
  int face_size(int f) const { return face_offsets[f + 1] - face_offsets[f]; }
  std::span<const int> face(int f) const {
    return {face_vertices.data() + face_offsets[f], static_cast<size_t>(face_size(f))};
  }
  /// Appends a vertex; returns its index.
  int add_vertex(Vec2 p, Color3 c) {
    positions.push_back(p);
    colors.push_back(c);
    return num_vertices() - 1;
  }
  /// Appends a face (no validation here); returns its index.
  int add_face(std::span<const int> verts) {
    face_vertices.insert(face_vertices.end(), verts.begin(), verts.end());
    face_offsets.push_back(static_cast<int>(face_vertices.size()));
    return num_faces() - 1;
  }
  int add_face(std::initializer_list<int> verts) {
    return add_face(std::span<const int>(verts.begin(), verts.size()));
  }
  double weight(int from, int to) const {
    auto it = weights.find({from, to});
    return it == weights.end() ? kDefaultWeight : it->second;
  }
  void set_weight(int from, int to, double d) { weights[{from, to}] = d; }
  double edge_sharpness(int a, int b) const {
    auto it = sharpness.find(a < b ? std::pair{a, b} : std::pair{b, a});
    return it == sharpness.end() ? 0.0 : it->second;
  }
  void set_sharpness(int a, int b, double s) { sharpness[a < b ? std::pair{a, b} : std::pair{b, a}] = s; }
  double vertex_sharpness(int v) const {
    auto it = corners.find(v);
    return it == corners.end() ? 0.0 : it->second;
  }
  /// Sets the corner sharpness of v; 0 removes the entry (0 is the default).
  void set_vertex_sharpness(int v, double s) {
    if (s == 0) corners.erase(v);
    else corners[v] = s;
  }
};

}  // namespace surf2d
