#pragma once
// Control meshes from a drawing (dissertation §4.2): Solution 1 (§4.2.3,
// Voronoi partition of curve pieces, rays with five termination cases, corner
// fans, intersection resolution, threshold T) and Solution 2 (§4.2.4,
// particles on the distance surface), with the special cases of §4.2.5
// (junctions, high-curvature points, curve ends).
//
// Conventions settled here (docs/drawing.md has the details):
// - The control meshes are built on the control polygon (row 1 is Q_i), so
//   the distance structures are built from the control polygons' segments,
//   labelled (curve, piece). Rays / particles start at Q_i along N_i.
// - Junctions: open-curve end points that coincide exactly. Around a
//   junction the curves are sorted by angle; the two curve sides facing one
//   sector get the sector bisector as direction (a tagged ray in the union of
//   both pieces' cells), and attributes (e, h, shape) averaged when h1 h2 > 0
//   (their meshes are then merged into one), zero otherwise.
#include <functional>
#include <string>
#include <vector>

#include "core/errors.h"
#include "offset/check.h"
#include "offset/control_mesh.h"
#include "offset/drawing.h"

namespace surf2d::offset {

/// Which construction of the dissertation builds the control meshes (the
/// values are the solutions' numbers; the CLI's --solution 1|2).
enum class Solution {
  /// Solution 1 (§4.2.3): rays inside the Voronoi cells of the curve pieces,
  /// intersections resolved, optional threshold T; robust to large extents.
  Rays = 1,
  /// Solution 2 (§4.2.4): particles climbing the distance surface; one step,
  /// needs sensible extents (fix_folds shrinks them where meshes fold).
  Particles = 2,
};

struct OffsetOptions {
  Solution solution = Solution::Particles;
  /// true: work on the dense distance transform (S1: Appendix A.1 discrete
  /// cells for the rays; S2: A.2.1 pixel hill-climbing, continuous gradient
  /// tracing for end / corner / junction columns). false: exact Voronoi
  /// diagram (S1: exact ray exits; S2: A.2.2 Voronoi traversal). S1's
  /// containment step always uses the exact cells.
  bool raster = false;
  double pixel = 0;          ///< raster pixel size; 0: domain diagonal / 1024
  double threshold = -1;     ///< S1 optional step 3 threshold T (< 0: off)
  double max_angle = 90;     ///< high-curvature threshold in degrees (>= 180: off)
  bool merge_junctions = true;
  /// S2: shrink the extents where folds are detected (the fix of §4.2.4).
  /// On by default: without it extents larger than the local gaps (a tight
  /// spiral, a zig-zag) give meshes that overlap; false only for diagnosis.
  bool fix_folds = true;
  int fix_iterations = 30;
  /// Solution 1: after the construction, check the meshes and shrink the
  /// columns of any folded / overlapping faces (x0.7 per round) as a last
  /// resort; counted in OffsetResult::safety_net_columns. false: report the
  /// problems only (for diagnosis).
  bool safety_net = true;
  int threads = 0;  ///< 0: all cores, 1: serial, K: K threads (core/parallel.h); same result
  /// Fill OffsetResult::debug's medial axis (exact mode; the `--svg` picture
  /// draws it). false skips it (rays and normals are kept: they are cheap).
  bool debug_medial_axis = true;
  /// The caller has checked this drawing with validate_drawing() (and not
  /// changed it since): make_control_meshes does not check it again.
  bool validated = false;
  /// Called once with the meshes as first assembled, before the fold check
  /// and its shrinking rounds, and (with more than one thread) on another
  /// thread while that first check runs, so that work on the meshes can
  /// overlap it. The meshes are only read meanwhile and live during the
  /// call only. OffsetResult::reassembled names the final meshes that differ
  /// from them. Empty: not called.
  std::function<void(const std::vector<ControlMesh>&)> on_assembled;
};

/// Debug geometry for the SVG (Figs 4.13, 4.15).
struct OffsetDebug {
  struct Ray {
    Vec2 from, to;
    bool tagged = false;  ///< corner / junction / end ray r̂
  };
  std::vector<Ray> rays;                         ///< final L_i lines
  std::vector<std::vector<Vec2>> medial_axis;    ///< exact mode only
  std::vector<std::pair<Vec2, Vec2>> normals;    ///< Q_i -> Q_i + N_i * scale
};

/// One column of a final mesh: the rows P_{i,1..m} out from `base` to
/// `outer` (docs/drawing.md), with the control point it came from.
struct MeshColumn {
  int curve = -1, point = -1;  ///< drawing curve and control point index
  int side = 0;                ///< 0 left, 1 right
  bool tagged = false;         ///< corner, junction or end ray (r̂)
  bool extra = false;          ///< added at a high-curvature point (Eq. 4.6)
  Vec2 base, outer;            ///< Q_i and (x_{i,m}, y_{i,m})
  double height = 0;           ///< h_i as used (0 where a junction zeroed it)
  SideAttributes attributes;   ///< as used (junction averages / zeros applied)
};

/// The column structure of one mesh, for building surfaces on it (Chapter 7).
struct MeshLayout {
  std::vector<MeshColumn> columns;  ///< in mesh order
  bool closed = false;              ///< the last column joins the first
};

struct OffsetResult {
  std::vector<ControlMesh> meshes;
  std::vector<MeshLayout> layouts;  ///< per mesh (same order as meshes)
  Warnings warnings;
  CheckReport check;  ///< of the final meshes
  OffsetDebug debug;
  Box2 domain;        ///< the domain used
  /// Columns shrunk by the final check-and-shrink loop (S1 safety net or S2
  /// --fix-folds); 0 when the construction alone satisfied Conditions 1 and 2.
  int safety_net_columns = 0;
  /// Per mesh: 1 if that loop assembled it again after its first assembly
  /// (the one OffsetOptions::on_assembled is given), 0 if it is that mesh
  /// bit for bit.
  std::vector<char> reassembled;
};

/// Builds one control mesh per enabled curve side (merged at junctions; one
/// per slope curve). The drawing must satisfy validate_drawing(). Throws
/// ArgumentError for bad options (a solution other than Rays / Particles,
/// max_angle not > 0).
OffsetResult make_control_meshes(const Drawing& drawing, const OffsetOptions& options = {});

}  // namespace surf2d::offset
