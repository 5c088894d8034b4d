#pragma once
// A layer of changes the evaluation applies between refinement steps: after
// the values of level k are evaluated (level 0: the control values) and
// before step k reads them. Multi-resolution edits (dissertation §6.4,
// edits/applied_edits.h) are the implementation the library ships; the
// evaluation itself (refine() in refine.h, and the incremental EditEvaluator
// of edits/evaluator.h) only calls this interface, so every caller that
// evaluates a mesh with edits goes through the same tables and the same
// layer.
#include <cstdint>

#include "subdivide/level.h"
#include "subdivide/primvar.h"

namespace surf2d {

class EditLayer {
 public:
  virtual ~EditLayer() = default;

  /// True when level k has changes for primvars of `channel` (levels without
  /// cost the evaluation nothing). O(log edits).
  virtual bool changes_level(int level, Channel channel) const = 0;

  /// Applies level k's changes to the primvar `desc` of `values` (one row
  /// per vertex of the level; `topology` is level k with adjacency). With
  /// `only` (one flag per vertex of the level), only flagged vertices are
  /// written, with exactly the values a full application gives them (the
  /// local updates rely on it). Primvars of other channels are untouched.
  virtual void apply(int level, const Level& topology, double* values, const PrimvarDesc& desc,
                     const std::uint8_t* only = nullptr) const = 0;
};

}  // namespace surf2d
