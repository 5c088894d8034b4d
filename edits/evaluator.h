#pragma once
// The incremental evaluation of a control mesh with multi-resolution edits,
// for interactive editing (the viewer): the stencils of subdivide/ are applied
// level by level (Refiner) and each level's edits are applied by the same edit
// layer as the one-shot refine() (AppliedEdits, applied_edits.h), so both give
// the same bits; this one keeps every level. After a change only what depends
// on it is recomputed (docs/edits.md, "Local updates"): the changed vertices
// of level k (the edited vertex; a pin's face 1-ring; the rows of a rebuilt
// weight table that differ) are propagated step by step to the children that
// read them, only those are re-evaluated (and their level's edits
// re-applied), and the limit pass recomputes only the limits that read a
// changed vertex of the finest level. Each recomputed value runs exactly the
// operations of a full evaluation, so incremental results are bit-identical
// to a fresh evaluation (tested); the finest-level vertices whose result
// changed are reported in pending_result_change().
#include <cstdint>
#include <memory>
#include <set>
#include <span>
#include <vector>

#include "core/errors.h"
#include "edits/applied_edits.h"
#include "edits/edits.h"
#include "halfedge/mesh.h"
#include "subdivide/level.h"
#include "subdivide/refine.h"
#include "subdivide/refiner.h"

namespace surf2d {

/// Which vertices of the finest level (options().levels) changed in their
/// result values (limit values when options().limit) since the last
/// clear_result_change(). Accumulates across updates. `all` = treat every
/// vertex as changed (construction, set_edits, option changes, or when the
/// changed set is large); otherwise `positions` and `colors` are sorted,
/// unique vertex ids of the finest level (supersets are allowed, never
/// subsets).
struct ResultChange {
  bool all = true;
  std::vector<int> positions, colors;
};

/// What the last update recomputed (for benchmarks, tests and the viewer's
/// readout). Updates are local: only the vertices whose values read what
/// changed are recomputed, level by level and in the limit pass; a level
/// where that set exceeds kLocalUpdateFraction of the level, and every level
/// after it, is recomputed whole with the parallel kernels.
struct UpdateStats {
  int position_from = -1;  ///< first level whose positions were recomputed (-1: none)
  int color_from = -1;     ///< first level whose colours were recomputed (-1: none)
  /// Per level 0..levels(): vertices whose positions / colours were
  /// recomputed (the level's size when it was recomputed whole; 0: none).
  std::vector<int> positions_recomputed, colors_recomputed;
  /// Limit values recomputed (options().limit; the level size when whole).
  int limit_positions_recomputed = 0, limit_colors_recomputed = 0;
  double milliseconds = 0; ///< wall time of the update
};

/// Fraction of a level beyond which an update recomputes the level (and all
/// finer ones) whole instead of vertex by vertex.
inline constexpr double kLocalUpdateFraction = 0.25;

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
  const Edits& edits() const { return layer_->edits(); }
  const RefineOptions& options() const { return options_; }
  int levels() const { return options_.levels; }
  /// One line per edit that could not be applied ("level 2 vertex 17: ...").
  const Warnings& problems() const { return layer_->problems(); }

  /// Topology of level k (0..levels()), with adjacency.
  const Level& topology(int k) const;
  /// Vertex data of level k after its edits (working-space colours).
  const std::vector<Vec2>& positions(int k) const { return positions_.at(k); }
  const std::vector<std::array<double, 3>>& colors(int k) const { return colors_.at(k); }
  /// Working-space colour vertex v of level k has before its own colour edit
  /// (stencils of level k applied to the edited level k-1; the control colour
  /// at level 0). O(stencil size of the vertex); uses a scratch buffer, so
  /// not to be called concurrently on one evaluator.
  std::array<double, 3> unedited_color(int k, int v) const;

  /// Level k as a RefinedMesh (positions, colours, faces).
  RefinedMesh level_mesh(int k) const;
  /// The finest level; pushed to the limit surface when options().limit
  /// (the limits are kept current by every update; this copies them).
  RefinedMesh result() const;
  /// The finest level's result, by reference (no copy): limit values when
  /// options().limit, else the finest level's values after its edits.
  /// Always current after any mutating call; topology is topology(levels()).
  const std::vector<Vec2>& result_positions() const;
  const std::vector<std::array<double, 3>>& result_colors() const;  ///< working space

  /// Finest-level vertices whose result changed since clear_result_change().
  const ResultChange& pending_result_change() const { return change_; }
  void clear_result_change();
  /// Builds the lazily built parts of the local updates now (adjacency of
  /// every level, the special steps' transposes; Refiner::prepare_local_updates),
  /// e.g. right after opening a document in an interactive tool.
  void prepare_local_updates() const;

  /// Replaces the edit of (level, vertex) (empty: removes it) and updates.
  /// Throws ArgumentError when the target does not exist (level outside
  /// 0..levels(), vertex outside the level) or a pin colour is outside [0,1].
  void set_edit(int level, int vertex, const VertexEdit& edit);
  /// Replaces all edits (full re-evaluation of what they touch).
  void set_edits(const Edits& edits);
  /// Sets the directional colour weight d_(from,to) (set_weight_checked) and
  /// updates; stencils of the first step are rebuilt (Refiner::update_weights)
  /// and only the rows that differ from the old ones are propagated.
  void set_weight(int from, int to, double d);
  /// Replaces the control mesh's weights map (undo of weight edits).
  void set_weights(const std::map<std::pair<int, int>, double>& weights);
  /// Replaces the control mesh's corner sharpness map (vertex -> s >= 0 or
  /// kInfiniteSharpness; entries of 0 are dropped) and re-evaluates every
  /// level: a corner changes its vertex's rule at each level until its
  /// sharpness runs out, and the refinement tables with it (a full
  /// evaluation, as set_edits; the result equals a fresh EditEvaluator's bit
  /// for bit). Throws ArgumentError, changing nothing, for a vertex outside
  /// the control mesh or a sharpness that is negative or NaN.
  void set_corners(const std::map<int, double>& corners);

  /// What the last update recomputed.
  const UpdateStats& last_update() const { return stats_; }

 private:
  /// What an update must recompute in one channel.
  struct ChannelUpdate {
    std::vector<std::vector<int>> seeds;  ///< per level: vertices to recompute there (sorted, unique)
    int full_from = -1;                   ///< first level recomputed whole (-1: none)
    bool full_limit = false;              ///< recompute the whole limit (a table beyond the levels changed)
    bool any() const;
  };
  ChannelUpdate no_update() const;
  ChannelUpdate full_update() const;
  void apply_level_positions(int k, const std::vector<std::uint8_t>* only);
  void apply_level_colors(int k, const std::vector<std::uint8_t>* only);
  template <class T>
  void propagate(Channel channel, ChannelUpdate& u, std::vector<std::vector<T>>& values, std::vector<T>& limit,
                 std::vector<int>& counts, int& limit_count, int& from, std::vector<int>& result_changed,
                 bool& result_all);
  void update(ChannelUpdate positions, ChannelUpdate colors);

  Mesh control_;
  RefineOptions options_;
  std::unique_ptr<Refiner> refiner_;
  std::unique_ptr<AppliedEdits> layer_;  // the edits, checked against refiner_ and applied between the levels
  std::vector<std::vector<Vec2>> positions_;
  std::vector<std::vector<std::array<double, 3>>> colors_;
  std::vector<Vec2> limit_positions_;
  std::vector<std::array<double, 3>> limit_colors_;
  UpdateStats stats_;
  ResultChange change_;
  std::vector<std::uint8_t> mark_;        // scratch membership flags (all 0 between updates)
  mutable std::vector<double> scratch_;  // unedited_color()
};

/// The edit of (level, vertex) with its colour set to `srgb` (sRGB-encoded,
/// in [0,1]) in `mode`, other fields kept: Pin stores the colour; Offset
/// stores working(srgb) - unedited_color(level, vertex) in the evaluation's
/// working space, so that the vertex takes exactly `srgb` at its level; None
/// removes the colour edit. Throws ArgumentError for a missing target.
VertexEdit color_edit(const EditEvaluator& eval, int level, int vertex, const Color3& srgb, ColorEditMode mode);

}  // namespace surf2d
