#pragma once
// One shading surface (§5.3.2): a control mesh of offset/ (4 rows out from
// one side of a curve, or across a slope curve) refined as a plain
// Catmull-Clark surface with DeRose's boundary rules — boundary edges are
// cubic B-spline curves, valence-2 corners stay put, no semi-sharp creases —
// and pushed to the limit. Where a boundary curve has a tagged corner or an
// open end inside the mesh's edge (a junction), the edges from that point
// into the mesh along its column are made infinitely sharp, so the point
// keeps the corner rule and the surface's edge follows the curve as
// shading/curve_geometry.h draws it (a miter crease along that first row).
//
// The heights z (and the colours C of the rgb composition) are values
// carried per vertex and refined with the positions: the heights are Eq. 5.1
// (z = alpha_j h at row j), the colours C_i at every P_{i,j} of Q_i
// (Fig. 5.10d).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "halfedge/mesh.h"
#include "offset/control_mesh.h"
#include "offset/drawing.h"
#include "shading/raster.h"

namespace surf2d {
class Refiner;
}

namespace surf2d::shading {

/// A column's effective attributes and base height, from the drawing and the
/// column's provenance with offset's rules (docs/drawing.md): slope curves
/// use the mean height of both sides, "fade" ends get height 0, junction
/// columns the mean of both curves' attributes (h1 h2 > 0) or height 0.
offset::SideAttributes resolve_attributes(const offset::Drawing& drawing, const offset::ColumnSource& source,
                                          double* height);

class Surface {
 public:
  /// `control` with its columns; `levels` Catmull-Clark steps. `rgb`: the
  /// values are (z, R, G, B) instead of z alone. Builds the topology; the
  /// values come with set_columns(). Throws TopologyError for a mesh the
  /// refiner rejects.
  Surface(const offset::ControlMesh& control, const offset::Drawing& drawing, int levels, bool rgb);
  ~Surface();
  Surface(Surface&&) noexcept;
  Surface& operator=(Surface&&) noexcept;

  const offset::ControlMesh& control() const { return control_; }
  bool rgb() const { return rgb_; }
  int channels() const { return rgb_ ? 4 : 1; }
  int levels() const { return levels_; }

  /// Replaces the columns (same count and order as control().column_list:
  /// new attributes and heights, same outer points) and refines again. When
  /// the columns' shared vertices change (e.g. a zero extent column whose
  /// rows stop coinciding), the topology is rebuilt; returns true then.
  bool set_columns(const std::vector<offset::Column>& columns, const offset::Drawing& drawing);
  /// Changes the number of Catmull-Clark steps (rebuilds the topology when it
  /// differs); set_columns() evaluates again.
  void set_levels(int levels, const offset::Drawing& drawing);
  /// The drawing curves whose columns the mesh has (sorted, unique).
  std::vector<int> curves() const;

  /// The refined limit surface.
  ValueMesh value_mesh() const;
  const std::vector<Vec2>& positions() const { return positions_; }
  const std::vector<double>& values() const { return values_; }
  Box2 bounds() const { return bounds_; }
  /// Control mesh of the heights: vertex v is at (x, y, z) = control().mesh.positions[v], control_heights()[v].
  const std::vector<double>& control_heights() const { return control_.heights; }

 private:
  void build_topology(const offset::Drawing& drawing);
  void evaluate();

  offset::ControlMesh control_;
  int levels_ = 2;
  bool rgb_ = false;
  Mesh topo_;
  std::unique_ptr<Refiner> refiner_;
  std::vector<Vec2> positions_;
  std::vector<double> values_;
  std::vector<int> face_offsets_, face_vertices_;
  Box2 bounds_;
};

}  // namespace surf2d::shading
