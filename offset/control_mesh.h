#pragma once
// 3D control meshes (x, y, height) built out from one side of a curve
// (§4.1.2): rows j = 1..m, P_{i,1} = (Q_i, h_i), z_{i,m} = 0, the inner rows
// from the shape attributes (§5.3.1 for m = 4, §7.3.3 for m = 3).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "halfedge/mesh.h"
#include "offset/drawing.h"

namespace surf2d::offset {

/// Where a column's attributes come from (docs/drawing.md, "What the
/// solutions do"): the drawing's control point (curve, side, point), unless
/// a junction rule replaced them.
struct ColumnSource {
  int curve = -1, side = -1, point = -1;  ///< side 0 left, 1 right
  bool extra = false;     ///< an extra high-curvature column (its point's attributes)
  bool fade = false;      ///< an open end with ends "fade": extent and height 0
  /// A junction column: its attributes are the mean of its own and the
  /// partner's (`averaged`, h1 h2 > 0) or have zero extent and height.
  bool junction = false, averaged = false;
  int partner_curve = -1, partner_side = -1, partner_point = -1;
};

/// One column of a mesh: the rows P_{i,1..m} out from base point Q with
/// outer point `outer` (= P_{i,m} projected), attributes `a` and base height.
struct Column {
  Vec2 base;      ///< Q_i
  Vec2 outer;     ///< (x_{i,m}, y_{i,m})
  SideAttributes a;
  double height = 0;  ///< h_i (z of P_{i,1})
  ColumnSource source;
};

/// One control mesh: the 2D Mesh (halfedge/mesh.h, faces counter-clockwise)
/// plus per-vertex height z and NURBS weight (1 except row 2 of a 3-row
/// mesh, which carries the side's Cornsweet weight w).
struct ControlMesh {
  std::string name;   ///< e.g. "curve2_left", "curve0_slope", "junction0"
  int curve = -1;     ///< drawing curve index (the first one for merged meshes)
  int side = 0;       ///< 0 left, 1 right, 2 both (slope curve)
  int rows = 4;       ///< m
  Mesh mesh;
  std::vector<double> heights;  ///< z per vertex
  std::vector<double> weights;  ///< NURBS weight per vertex
  /// Per face: index of the first of the two columns it joins (in the order
  /// the columns were given, strips appended later continue the count).
  std::vector<int> face_column;
  int columns = 0;  ///< columns added so far

  /// What the mesh was assembled from, so that attribute changes (height,
  /// shape, colour) can rebuild it without tracing again (reassemble()):
  /// the columns in order, the strips they form (ranges of `column_list`),
  /// and per vertex the column (index into column_list) and row (0-based) it
  /// was first made from.
  std::vector<Column> column_list;
  struct StripRange {
    int first = 0, count = 0;
    bool closed = false, left = true;
  };
  std::vector<StripRange> strips;
  std::vector<int> vertex_column, vertex_row;
};

/// Positions (x, y, z) and weight of row j (0-based, 0..m-1) of a column.
/// m = 4: P_j = Q + alpha_j (P_1 - Q) + beta_j (P_4 - Q) with (x, y) from beta
/// and z = alpha_j h. m = 3: P_1 = (Q, h), P_2 = (Q, 0) with weight w,
/// P_3 = (outer, 0).
struct RowPoint {
  Vec2 xy;
  double z = 0;
  double weight = 1;
};
RowPoint row_point(const Column& c, int j, int m);

/// Builds the mesh of one strip of columns. Consecutive columns become quads
/// per row pair; vertices that coincide exactly in (x, y, z, weight) within the
/// strip are shared, so equal outer points (or zero extents) give triangles
/// and a shared base gives a fan. `left` orients faces counter-clockwise for a
/// strip on the left of its direction (false: the right side). `closed`
/// joins the last column to the first. Faces that collapse to < 3 distinct
/// vertices are dropped.
ControlMesh assemble(const std::vector<Column>& columns, bool closed, bool left, int m);

/// Appends `strip` to `mesh` (used for slope curves: the two sides share the
/// base row): builds the strip's faces into the existing mesh, sharing
/// vertices that coincide exactly.
void append_strip(ControlMesh& mesh, const std::vector<Column>& columns, bool closed, bool left);

/// The mesh `cm` assembled again, strip by strip, from `columns` (one per
/// entry of cm.column_list, e.g. with new attributes): name, curve, side and
/// rows are kept. Vertex sharing follows the new positions, so the topology
/// may differ from cm's. Throws ArgumentError for a wrong column count.
ControlMesh reassemble(const ControlMesh& cm, const std::vector<Column>& columns);

/// Writes the meshes atomically: *.obj (one `o NAME` group per mesh, v x y z),
/// *.ply (all meshes, vertex x y z weight and a per-face `mesh` index), or
/// *.json (format "surf2d-control-meshes", see docs/drawing.md). Throws
/// ArgumentError for another extension, IoError when writing fails.
void write_control_meshes(const std::vector<ControlMesh>& meshes, const std::filesystem::path& path);
std::string control_meshes_to_obj(const std::vector<ControlMesh>& meshes);
std::string control_meshes_to_json(const std::vector<ControlMesh>& meshes);

/// Reads what write_control_meshes() writes, from the file's contents (the
/// format from the text: JSON, ascii PLY, else OBJ); `name` is used in
/// messages. Strict: ParseError (file, line, element) for malformed numbers,
/// indices outside the mesh, missing keys. OBJ vertices belong to the `o`
/// group they follow; PLY faces to their `mesh` index (vertices are
/// renumbered per mesh, names are "meshK"). The meshes are not validated
/// (halfedge/validate.h). Cost O(text).
std::vector<ControlMesh> parse_control_meshes(std::string_view text, const std::string& name);

/// The heights of control meshes as a gradient mesh, for pictures of
/// `surf2d offset` results (`surf2d render` / `view` of a control-mesh file):
/// all meshes in one Mesh (vertices renumbered, faces in order), every
/// vertex grey with linear value t = (z - lo) / (hi - lo) and working space
/// Linear, so that refining interpolates t exactly as it would the height
/// (the schemes are affine). lo, hi: the smallest and largest height (hi = lo
/// + 1 when all are equal). The NURBS weights are not applied (the picture
/// shows the heights refined like colours, not the rational surface).
struct HeightMesh {
  Mesh mesh;
  double lo = 0, hi = 1;
};
HeightMesh height_mesh(const std::vector<ControlMesh>& meshes);

/// The colour (sRGB-encoded) of t in [0, 1] on a perceptually ordered ramp
/// from dark blue-violet (0) through teal to yellow (1), matplotlib's
/// "viridis" sampled at nine points and interpolated linearly; t is clamped.
Color3 height_colour(double t);

}  // namespace surf2d::offset
