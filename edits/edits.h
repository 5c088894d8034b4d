#pragma once
// Multi-resolution edits (dissertation §6.4): offsets of a vertex's position
// and colour at any refinement level k (0 = control mesh, 1 = after the first
// step, ...). Targets are (level, vertex index) in the numbering of
// subdivide/refine.h: the first N_k vertices of level k+1 descend from the
// N_k vertices of level k, in the same order, so a target is stable and a
// vertex can be followed down the levels.
//
// Semantics (evaluator.h applies them between the stencil steps):
//  * move: added to the vertex position at its level after the stencils, so
//    finer edits follow coarser ones.
//  * colour Offset: a working-space delta added at its level (approximating:
//    the limit colour moves towards, not onto, the colour).
//  * colour Pin: the vertex AND every vertex of its incident faces at that
//    level take the given colour, so the limit colour at the vertex equals it
//    exactly (Condition 1 for edited vertices; the dissertation's "colouring
//    the 1-ring"). At level 0 with the ternary or binary scheme the special
//    first step already interpolates, so only the vertex itself is coloured.
//  * Within a level: all moves and offsets first, then pins in (vertex) order.
#include <array>
#include <map>
#include <string>
#include <utility>

#include "core/color.h"
#include "core/types.h"
#include "halfedge/mesh.h"
#include "subdivide/refine.h"

namespace surf2d {

enum class ColorEditMode { None, Offset, Pin };
std::string to_string(ColorEditMode m);  ///< "none" | "offset" | "pin"

/// The edit of one vertex at one level.
struct VertexEdit {
  Vec2 move{};                                  ///< position offset at its level
  ColorEditMode color_mode = ColorEditMode::None;
  std::array<double, 3> color_offset{0, 0, 0};  ///< Offset: delta in Edits::space
  Color3 pin{0, 0, 0};                          ///< Pin: sRGB-encoded colour in [0,1]

  /// True when the edit changes nothing (no move, no colour).
  bool empty() const { return move == Vec2{} && color_mode == ColorEditMode::None; }
  bool has_move() const { return !(move == Vec2{}); }
  bool has_color() const { return color_mode != ColorEditMode::None; }
  friend bool operator==(const VertexEdit&, const VertexEdit&) = default;
};

/// All edits of a mesh, one record per (level, vertex).
struct Edits {
  /// The scheme whose numbering targets at levels >= 1 refer to.
  Scheme scheme = Scheme::Ternary;
  /// The working space colour offsets are expressed in.
  ColorSpace space = ColorSpace::Lab;
  /// Keyed by (level, vertex); never holds empty edits.
  std::map<std::pair<int, int>, VertexEdit> vertices;

  bool empty() const { return vertices.empty(); }
  int size() const { return static_cast<int>(vertices.size()); }
  /// The edit of (level, vertex), or nullptr.
  const VertexEdit* find(int level, int vertex) const;
  /// The edit of (level, vertex), or an empty edit.
  VertexEdit get(int level, int vertex) const;
  /// Sets the edit of (level, vertex); an empty edit removes the record.
  /// Throws ArgumentError for a negative level or vertex.
  void set(int level, int vertex, const VertexEdit& edit);
  /// Deepest level with an edit, -1 when there are none.
  int max_level() const;
  /// "the edit of level L vertex V" for the deepest edit (the last record),
  /// for messages; "no edit" when there are none.
  std::string deepest_text() const;
  friend bool operator==(const Edits&, const Edits&) = default;
};

/// True when (from, to) or (to, from) is an edge of a face of `mesh`. O(corners).
bool has_edge(const Mesh& mesh, int from, int to);

/// The largest admissible d_(from,to): 2 - d_(to,from) (so that the two
/// first-step edge points never cross, §6.3.3), and at most 2.
double max_weight(const Mesh& mesh, int from, int to);

/// `d` clamped to [0, max_weight(mesh, from, to)] (the viewer's drag rule).
double clamp_weight(const Mesh& mesh, int from, int to, double d);

/// Sets d_(from,to) = d. Throws ArgumentError naming the edge unless (from,to)
/// is an edge, d is finite and 0 <= d <= max_weight(mesh, from, to).
void set_weight_checked(Mesh& mesh, int from, int to, double d);

/// Sets the corner sharpness of control vertex v (Mesh::corners): 0 removes
/// it, a positive number is semi-sharp, kInfiniteSharpness a sharp corner.
/// Throws ArgumentError naming the vertex unless v is a vertex of `mesh` and
/// s >= 0 (not NaN).
void set_corner_checked(Mesh& mesh, int v, double s);

}  // namespace surf2d
