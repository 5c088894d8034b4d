#pragma once
// The public face of subdivide/: refine a gradient mesh uniformly.
//
// Numbering convention (relied on by multi-resolution edits): the first N_k
// vertices of level k+1 are the descendants (vertex points) of the N_k
// vertices of level k, in the same order. So at every level the first N_0
// vertices descend from the control vertices.
//
// The rest of level k+1 (details in subdivide/refiner.h):
//  - after a ternary step: two edge points per level-k edge e, at N_k + 2e
//    (next to the edge's first vertex) and N_k + 2e + 1, then one face point
//    per face corner c at N_k + 2E_k + c (c indexes face_vertices);
//  - after a quad step (binary and Catmull-Clark): one edge point per edge at
//    N_k + e, then one face point per face at N_k + E_k + f.
// Faces of level k+1: a quad split makes one quad per parent corner (in
// corner order); a ternary split makes, per parent face, its centre n-gon
// followed by a corner quad and an edge quad per corner.
//
// Colours: refine() converts control colours from sRGB to control.space,
// evaluates there and returns working-space colours; to_mesh() converts back.
//
// Levels: level 0 is the control mesh. For Scheme::Ternary level 1 is the
// ternary step and levels 2.. are Catmull-Clark steps; for Scheme::Binary
// levels 1 and 2 are the two special binary steps; for Scheme::CatmullClark
// every level is a Catmull-Clark step.
#include <array>
#include <vector>

#include "core/color.h"
#include "core/types.h"
#include "halfedge/mesh.h"
#include "subdivide/rules.h"

namespace surf2d {

struct RefineOptions {
  Scheme scheme = Scheme::Ternary;
  int levels = 3;                         ///< >= 0 refinement steps (the first step counts as level 1)
  CornerRule corner_rule = CornerRule::Sharp;
  bool limit = false;                     ///< push the finest level's positions and colours to the limit surface
  /// Limit projection (§6.3.3): each control vertex's limit point is the
  /// control point. Ternary: applied to the level-1 vertex points; binary: to
  /// the level-2 ones; catmull-clark: by solving the level-0 limit system.
  bool interpolate_positions = false;
  int threads = 0;                        ///< 0: all cores, 1: serial, K: K threads (core/parallel.h); same bits
};

/// A refined mesh at one level: positions, working-space colours and faces.
struct RefinedMesh {
  ColorSpace space = ColorSpace::Lab;
  int level = 0;
  int num_control_vertices = 0;           ///< the first this-many vertices descend from the control vertices
  std::vector<Vec2> positions;
  std::vector<std::array<double, 3>> colors;  ///< in `space`
  std::vector<int> face_offsets{0};
  std::vector<int> face_vertices;
  /// Face-varying colours (a control mesh with corner colours, subdivide/fvar.h),
  /// else all three empty: fvar_corners[c] (parallel to face_vertices) is corner
  /// c's value, fvar_colors its working-space colour, fvar_vertex its vertex.
  /// `colors` then holds the refined vertex colours, which only consumers
  /// that ignore corner colours show.
  std::vector<std::array<double, 3>> fvar_colors;
  std::vector<int> fvar_corners;
  std::vector<int> fvar_vertex;

  int num_vertices() const { return static_cast<int>(positions.size()); }
  int num_faces() const { return static_cast<int>(face_offsets.size()) - 1; }
  bool has_fvar() const { return !fvar_corners.empty(); }
  /// Corner c's colour: its face-varying value, or its vertex's colour.
  const std::array<double, 3>& corner_color(int c) const {
    return has_fvar() ? fvar_colors[static_cast<size_t>(fvar_corners[c])] : colors[static_cast<size_t>(face_vertices[c])];
  }
};

class EditLayer;
class Refiner;

/// Refines a validated control mesh: refine(Refiner(control, options),
/// control), with a one-shot Refiner that skips the next-to-last level's
/// topology when the last two steps are Catmull-Clark (refiner.h; the same
/// bits, less memory). Throws ArgumentError for levels < 0 or absurd sizes
/// (the refined mesh would not fit in memory).
RefinedMesh refine(const Mesh& control, const RefineOptions& options);

/// The one-shot evaluation every caller goes through (with edits:
/// edits/applied_edits.h): level 0 from `control` (positions, working-space
/// colours), then each step through the refiner's tables as one interleaved
/// xy + colour buffer, with `edits` (may be null) applied to every level right
/// after it is evaluated (edit_layer.h), and the finest level pushed to the
/// limit when refiner.options().limit. The refiner must have been built from
/// `control` (the same vertex count is checked) and is consumed: its finest
/// faces move into the result. Bit-identical to the incremental
/// EditEvaluator on the same input. O(refined vertices * 5 + edits).
RefinedMesh refine(Refiner&& refiner, const Mesh& control, const EditLayer* edits = nullptr);

/// Converts to a plain Mesh with sRGB-encoded colours (clamped to [0,1]; CIELAB
/// interpolation can leave the sRGB gamut slightly), for writing to files.
/// Face-varying colours become corner colours: each vertex takes the value of
/// its first corner, and the corners with another value list it (one table
/// entry per such value), with the control mesh's interpolation mode
/// `fvar_mode`.
Mesh to_mesh(const RefinedMesh& refined, FVarInterpolation fvar_mode = FVarInterpolation::CornersPlus1);

}  // namespace surf2d
