#pragma once
// Evaluation of a control mesh with multi-resolution edits: the stencils of
// subdivide/ are applied level by level (Refiner), and each level's edits
// (edits.h) are added before the next step. After a change only what depends
// on it is recomputed: a move at level k recomputes positions from level k on,
// a colour edit at level k colours from level k on, a weight change positions
// from level 1 on. Every update runs exactly the operations a full evaluation
// runs on the same inputs, so incremental results are bit-identical to a
// fresh evaluation (tested).
#include <memory>
#include <set>
#include <span>
#include <vector>

#include "edits/edits.h"
#include "halfedge/errors.h"
#include "halfedge/mesh.h"
#include "subdivide/level.h"
#include "subdivide/refine.h"

namespace surf2d {

class Refiner;

/// What the last update recomputed (for benchmarks and the viewer's readout).
struct UpdateStats {
  int position_from = -1;  ///< first level whose positions were recomputed (-1: none)
  int color_from = -1;     ///< first level whose colours were recomputed (-1: none)
  double milliseconds = 0; ///< wall time of the update
};

class EditEvaluator {
 public:
  /// Validated control mesh, its edits and the refinement options
  /// (options.levels is the finest level). Edits that cannot be applied (a
  /// target beyond the vertex count of its level, a level deeper than
  /// options.levels, numbering of another scheme, offsets in another colour
  /// space) are skipped and reported in problems(), never silently.
  /// Throws ArgumentError for levels < 0; strict: throws InputError naming
  /// the first problem instead of recording it.
  EditEvaluator(Mesh control, Edits edits, const RefineOptions& options, bool strict = false);
  ~EditEvaluator();
  EditEvaluator(EditEvaluator&&) noexcept;
  EditEvaluator& operator=(EditEvaluator&&) noexcept;

  const Mesh& control() const { return control_; }
  const Edits& edits() const { return edits_; }
  const RefineOptions& options() const { return options_; }
  int levels() const { return options_.levels; }
  /// One line per edit that could not be applied ("level 2 vertex 17: ...").
  const Warnings& problems() const { return problems_; }

  /// Topology of level k (0..levels()), with adjacency.
  const Level& topology(int k) const;
  /// Vertex data of level k after its edits (working-space colours).
  const std::vector<Vec2>& positions(int k) const { return positions_.at(k); }
  const std::vector<std::array<double, 3>>& colors(int k) const { return colors_.at(k); }
  /// Working-space colour vertex v of level k has before its own colour edit
  /// (stencils of level k applied to the edited level k-1; the control colour
  /// at level 0). O(size of level k).
  std::array<double, 3> unedited_color(int k, int v) const;

  /// Level k as a RefinedMesh (positions, colours, faces).
  RefinedMesh level_mesh(int k) const;
  /// The finest level; pushed to the limit surface when options().limit
  /// (the limit of each channel is cached and recomputed only after a change
  /// of that channel).
  RefinedMesh result() const;

  /// Replaces the edit of (level, vertex) (empty: removes it) and updates.
  /// Throws ArgumentError when the target does not exist (level outside
  /// 0..levels(), vertex outside the level) or a pin colour is outside [0,1].
  void set_edit(int level, int vertex, const VertexEdit& edit);
  /// Replaces all edits (full re-evaluation of what they touch).
  void set_edits(const Edits& edits);
  /// Sets the directional colour weight d_(from,to) (set_weight_checked) and
  /// updates; stencils of the first step are rebuilt (Refiner::update_weights).
  void set_weight(int from, int to, double d);
  /// Replaces the control mesh's weights map (undo of weight edits).
  void set_weights(const std::map<std::pair<int, int>, double>& weights);

  /// What the last update recomputed.
  const UpdateStats& last_update() const { return stats_; }

 private:
  void check_edits();
  void apply_level_positions(int k);
  void apply_level_colors(int k);
  void update(int position_from, int color_from);

  Mesh control_;
  Edits edits_;
  RefineOptions options_;
  bool strict_ = false;
  std::unique_ptr<Refiner> refiner_;
  std::vector<std::vector<Vec2>> positions_;
  std::vector<std::vector<std::array<double, 3>>> colors_;
  Warnings problems_;
  mutable std::vector<Vec2> limit_positions_;
  mutable std::vector<std::array<double, 3>> limit_colors_;
  mutable bool limit_positions_valid_ = false, limit_colors_valid_ = false;
  std::set<std::pair<int, int>> skipped_;
  UpdateStats stats_;
};

/// The edit of (level, vertex) with its colour set to `srgb` (sRGB-encoded,
/// in [0,1]) in `mode`, other fields kept: Pin stores the colour; Offset
/// stores working(srgb) - unedited_color(level, vertex) in the evaluation's
/// working space, so that the vertex takes exactly `srgb` at its level; None
/// removes the colour edit. Throws ArgumentError for a missing target.
VertexEdit color_edit(const EditEvaluator& eval, int level, int vertex, const Color3& srgb, ColorEditMode mode);

/// Full evaluation: refine `control` with `edits` (EditEvaluator(...).result()).
/// Problems with edits are appended to *warnings (or thrown as InputError
/// when warnings is null).
RefinedMesh refine_with_edits(const Mesh& control, const Edits& edits, const RefineOptions& options,
                              Warnings* warnings = nullptr);

}  // namespace surf2d
