#pragma once
// The gradient mesh as plain data: the form every file reader produces, every
// writer consumes, and subdivide/ refines. No OpenMesh types here; halfedge
// queries (validation, valences, boundary loops) live in validate.h and
// analysis.h and use OpenMesh internally.
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/color.h"
#include "core/types.h"

namespace surf2d {

/// Default directional colour weight: puts the ternary edge points at thirds.
inline constexpr double kDefaultWeight = 2.0 / 3.0;
/// Sharpness of an infinitely sharp crease or corner.
inline constexpr double kInfiniteSharpness = INFINITY;

/// How a face-varying colour channel is interpolated along its
/// discontinuities: OpenSubdiv's Sdc::Options::FVarLinearInterpolation, with
/// its meanings (docs/format.md, subdivide/fvar.h).
enum class FVarInterpolation {
  None,          ///< smooth everywhere: seams are smooth boundary curves of each side
  CornersOnly,   ///< also sharpen the corners of each side (a value used by one face at its vertex)
  CornersPlus1,  ///< also sharpen junctions of 3 or more values and values beside an interior sharp edge
  CornersPlus2,  ///< plus1, and both values where one is a corner, and the ends of seams inside the mesh
  Boundaries,    ///< linear along every seam and mesh boundary (smooth inside each side)
  All,           ///< linear everywhere (bilinear colour for Catmull-Clark)
};
/// "none" | "corners_only" | "corners_plus1" | "corners_plus2" | "boundaries" | "all".
std::string_view to_string(FVarInterpolation m);
/// The mode named s (the names above), or nullopt.
std::optional<FVarInterpolation> parse_fvar_interpolation(std::string_view s);
/// The valid names, for messages: "none, corners_only, ...".
std::string fvar_interpolation_names();

/// Face-varying colours (colour discontinuities without geometric creases):
/// per face corner (face, vertex), an index into a table of colours. Corners
/// not listed take their vertex's colour (Mesh::colors); at one vertex, the
/// corners with the same source (the vertex colour, or table entry k) share
/// one value where they are adjacent, and corners with different sources are
/// separated by a colour seam along the edges between them. Empty `corners`:
/// no face-varying colours (the mesh is colour-continuous).
struct CornerColors {
  FVarInterpolation interpolation = FVarInterpolation::CornersPlus1;
  std::vector<Color3> colors;             ///< sRGB-encoded, in [0,1]
  std::map<std::pair<int, int>, int> corners;  ///< (face, vertex) -> index into colors

  bool empty() const { return corners.empty(); }
  /// The table index of corner (face, vertex), or -1 (the vertex colour).
  int index(int face, int vertex) const {
    auto it = corners.find({face, vertex});
    return it == corners.end() ? -1 : it->second;
  }
};

/// A 2D polygon mesh with a colour per vertex, a directional colour weight per
/// halfedge, a crease sharpness per edge and a corner sharpness per vertex.
///
/// Invariants after validate(): every face has >= 3 distinct vertices (faces of zero area are
/// allowed, as refined nets degenerate, but not all); each edge lies in one or two faces with opposite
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
  /// Optional per-face-corner colours (colour seams); see CornerColors.
  CornerColors corner_colors;
  /// Working colour space that interpolation runs in.
  ColorSpace space = ColorSpace::Lab;

  int num_vertices() const { return static_cast<int>(positions.size()); }
  int num_faces() const { return static_cast<int>(face_offsets.size()) - 1; }
  int face_size(int f) const { return face_offsets[f + 1] - face_offsets[f]; }
  std::span<const int> face(int f) const {
    return {face_vertices.data() + face_offsets[f], static_cast<size_t>(face_size(f))};
  }
  bool has_corner_colors() const { return !corner_colors.empty(); }
  /// The colour of corner (face, vertex): its table entry or the vertex's colour.
  Color3 corner_color(int face, int vertex) const {
    const int k = corner_colors.index(face, vertex);
    return k < 0 ? colors[static_cast<size_t>(vertex)] : corner_colors.colors[static_cast<size_t>(k)];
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
