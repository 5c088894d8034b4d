#pragma once
// Screen-adaptive tessellation of the Catmull-Clark limit surface of an
// all-quad level (feature-adaptive evaluation in the manner of OpenSubdiv's
// adaptive refinement and of FASH): the cost follows the output pixels, not
// the refinement levels.
//
// Each face f of the level gets a dyadic grid of (2^u_f + 1) x (2^v_f + 1)
// parameter points. A face about as long on screen in u as in v gets a
// square grid, u_f = v_f = the smallest rate at which the piecewise-linear
// interpolation of the face's Bezier patch (patches.h) deviates from it by
// at most `position_tolerance` pixels (`boundary_tolerance` on faces with a
// boundary edge, where the outline's coverage shows every deviation; with
// `boundary_outline_only`, as render() has it, only on their boundary edges,
// the rest of such a face being tested as an interior face) and
// `value_tolerance` in the other channels, and grid neighbours are at most
// `max_spacing` pixels apart (tolerances are not pursued below
// `min_spacing`); the bound is the classic one from the control net's
// second differences (|S_uu| <= 6 max|D_uu| ..., deviation <=
// (hu^2 |S_uu| + 2 hu hv |S_uv| + hv^2 |S_vv|) / 8). A thin face (4x or more
// longer one way on screen) gets the cheapest pair (u_f, v_f) within the same
// tests at spacings (1/2^u_f, 1/2^v_f), finer along its longer side by at
// most log2 of the ratio: a long thin grid, not a square one by its length.
// Each rate at least 1 and at least ceil(s) for the sharpest semi-sharp edge
// s at its corners, at most `max_rate`.
// The points are exact
// limit values:
//  - on a face whose patch is exact (is_exact_patch(): regular interior,
//    regular crease / boundary and corner faces) the bicubic patch is
//    evaluated in closed form;
//  - on the other faces (extraordinary vertices, darts, irregular creases,
//    semi-sharp edges) the face and two rings of neighbours are refined
//    locally (detail/neighbourhood.h), and at every depth d the descendants
//    whose patch has become exact are evaluated in closed form; only the
//    descendants that touch the feature are refined again, down to depth
//    k_f, where the remaining cell corners are limit points (limit.h). So a
//    feature costs O(k_f) small refinements, not 4^k_f.
// Shared edges get the rate along them of their finer face; the edge's points are
// evaluated once (by that face) and shared by index, and each face joins its
// own grid to its four edges with a strip of triangles, so the result is
// watertight by construction (no T-junctions, no cracks), whatever the rates
// of neighbouring faces.
//
// Output: a polygon mesh of quads (grid cells) and triangles (the strips),
// all oriented as the level's faces (counter-clockwise in each face's (u, v):
// corner 0 at (0,0), u towards corner 1, v towards corner 3), vertices: first
// the level's vertices (their limit points), then the edge points, then the
// face-interior points. Deterministic: serial and parallel results are
// bit-identical (every vertex is written by one face, in a fixed order).
//
// Cost: O(output vertices * width + irregular faces * k_f * neighbourhood).
#include <cstdint>
#include <functional>
#include <vector>

#include "core/types.h"
#include "subdivide/level.h"
#include "subdivide/rules.h"

namespace surf2d {

/// Grid rates of one face: 2^u cells along u (corner 0 -> 1, sides 0 and
/// 2), 2^v along v (corner 0 -> 3, sides 1 and 3).
struct GridRate {
  int u = 1, v = 1;
  int& along(int side) { return side % 2 == 0 ? u : v; }
  int along(int side) const { return side % 2 == 0 ? u : v; }
  int max() const { return u > v ? u : v; }
  bool operator==(const GridRate&) const = default;
};

struct TessellateOptions {
  CornerRule corner_rule = CornerRule::Sharp;
  /// Position (x, y) -> pixel ((x - x0) * sx, (y - y0) * sy).
  double x0 = 0, y0 = 0, sx = 1, sy = 1;
  /// The image is [0, width] x [0, height] in pixels; faces whose control
  /// points all lie outside it get the lowest rate (1). 0: no clipping.
  double width = 0, height = 0;
  double position_tolerance = 0.25;   ///< pixels, interior faces (> 0)
  double boundary_tolerance = 0.02;   ///< pixels, faces with a boundary edge (> 0)
  /// False: a face with a boundary edge is held to boundary_tolerance
  /// everywhere (and gets no interior_by_value test). True: only its boundary
  /// edges (the outline: the rows or columns of the control net along them)
  /// are held to boundary_tolerance; the rest of the face is tested as an
  /// interior face (position_tolerance, interior_by_value, ...).
  bool boundary_outline_only = false;
  double value_tolerance = 1e-3;      ///< the other channels, in their units (> 0)
  /// Interior faces (no boundary edge), whose position deviation shows only
  /// through the values it moves: such a face is also fine when its
  /// position deviation d is within position_tolerance (a cap) and the value
  /// deviation plus slope * d is within value_tolerance, slope being the
  /// steepest value change per pixel over the face's control cells (none
  /// when a cell is degenerate); otherwise it is held to
  /// min(position_tolerance, interior_fallback_tolerance) as usual. False:
  /// the position and value tests only.
  bool interior_by_value = false;
  double interior_fallback_tolerance = 0.5;  ///< pixels (> 0): interior faces' plain position test, see interior_by_value
  double max_spacing = 64;            ///< largest distance of grid neighbours in pixels (> 0)
  /// The tolerances stop refining a face once its grid neighbours are this
  /// close in pixels (finer detail falls between the pixel centres).
  double min_spacing = 0.5;
  /// Near features (extraordinary vertices, ...) a descendant's patch is
  /// used as the surface once its parent's patch deviated from the limit by
  /// at most this many pixels (and half value_tolerance in the other
  /// channels; boundary faces: at most boundary_tolerance), measured at the
  /// parent's edge midpoints and centre; 0: refine down to single grid
  /// cells, every point an exact limit point. (>= 0)
  double limit_tolerance = 0.1;
  int max_rate = 12;         ///< highest grid rate per direction (1..14)
  /// Largest difference of the rates along their shared edge of two faces
  /// (the coarser one is raised; a coarse face's strip fanning out to a much
  /// finer edge makes slivers that can fold). 0: no limit.
  int max_rate_step = 0;
  int threads = 0;           ///< 0: all cores, 1: serial, K: K threads (core/parallel.h); same bits
  /// A budget of output vertices (0: none): when the rates ask for more,
  /// tessellate_limit() allocates nothing and returns only the planned
  /// counts with over_budget set (e.g. a face whose control net reaches far
  /// outside the view: its grid is spent off-screen), before on_size.
  long long max_vertices = 0;
  /// Called with the output's vertex and face counts once the rates are
  /// known, before the output is allocated (a memory guard may throw from it).
  std::function<void(long long vertices, long long faces)> on_size;
};

struct LimitTessellation {
  int channels = 0;                    ///< values per vertex besides x and y (width - 2)
  std::vector<Vec2> positions;         ///< limit positions
  std::vector<double> values;          ///< `channels` limit values per vertex
  std::vector<int> face_offsets{0};    ///< output faces (quads and triangles), CSR
  std::vector<int> face_vertices;
  std::vector<int> source_face;        ///< per output face: the level face it lies in
  // What it did:
  int exact_faces = 0;                 ///< level faces evaluated in closed form only
  int refined_faces = 0;               ///< level faces refined locally near features
  int deepest = 0;                     ///< deepest local refinement (levels below the input level)
  int max_rate = 0;                    ///< highest grid rate used (either direction)
  long long local_faces = 0;           ///< faces created by all local refinements together
  long long approximated = 0;          ///< descendants evaluated from a patch within limit_tolerance
  long long planned_vertices = 0;      ///< the output's vertex and face counts from the rates (the
  long long planned_faces = 0;         ///< same as num_vertices() and num_faces() unless over_budget)
  bool over_budget = false;            ///< planned_vertices > TessellateOptions::max_vertices: no output

  int num_vertices() const { return static_cast<int>(positions.size()); }
  int num_faces() const { return static_cast<int>(face_offsets.size()) - 1; }
};

/// Grid rates of every face of `level` (with adjacency, all quads) for the
/// values `values` (width per vertex, x and y first): what
/// tessellate_limit() uses. O(faces * 16 * width).
std::vector<GridRate> tessellation_rates(const Level& level, const double* values, int width,
                                    const TessellateOptions& options);

/// Estimated output vertex count of tessellate_limit() for these rates
/// (level vertices + edge points + interior points). O(edges + faces).
long long tessellation_vertices(const Level& level, const std::vector<GridRate>& rates);

/// Tessellates the limit surface of `level` (with adjacency, every face a
/// quad, on which only Catmull-Clark steps follow) with vertex values
/// `values` (width doubles per vertex: x, y, then width - 2 channels treated
/// alike, e.g. colour). Throws ArgumentError for a level without adjacency, a
/// face that is not a quad, width outside 2..64, bad options, or an output of
/// more than 2^31 - 1 vertices or corners.
LimitTessellation tessellate_limit(const Level& level, const double* values, int width,
                                   const TessellateOptions& options);

}  // namespace surf2d
