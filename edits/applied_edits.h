#pragma once
// The edits of a mesh checked against one refinement and applied as its
// edit layer (subdivide/edit_layer.h) between the levels. Both evaluations
// use it: the one-shot refine() below and the incremental
// EditEvaluator (evaluator.h), so an edit means the same in `surf2d render`,
// `surf2d refine` and the viewer.
//
// Semantics (edits.h): moves are added to Position primvars at their level;
// colour offsets are added to Colour primvars, then pins colour the vertex
// and its face 1-ring (only the vertex at level 0 with the ternary and
// binary schemes, whose first step already interpolates); within a level all
// moves and offsets come first, then pins in (vertex) order. Attribute
// primvars are never edited.
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "edits/edits.h"
#include "halfedge/mesh.h"
#include "subdivide/edit_layer.h"
#include "subdivide/refiner.h"

namespace surf2d {

class AppliedEdits final : public EditLayer {
 public:
  /// `edits` of `control` for the refinement `refiner` (which must outlive
  /// this object). Edits without level >= 1 records follow the refinement's
  /// scheme numbering; edits without colour offsets follow the mesh's working
  /// space. Edits that cannot be applied (a target beyond the vertex count of
  /// its level, a level deeper than the refinement's levels, numbering of
  /// another scheme, offsets in another colour space) are skipped and
  /// reported in problems(), never silently; with `strict` the first one
  /// throws InputError instead. O(edits log edits).
  AppliedEdits(const Mesh& control, Edits edits, const Refiner& refiner, bool strict = false);

  const Edits& edits() const { return edits_; }
  /// One line per edit that could not be applied ("edit of level 2 vertex 17: ...").
  const Warnings& problems() const { return problems_; }
  /// The (level, vertex) keys of the skipped edits.
  const std::set<std::pair<int, int>>& skipped() const { return skipped_; }
  /// Replaces the edits (no renumbering of scheme or space) and checks them again.
  void replace(Edits edits);

  /// The vertices a pin of (level, vertex) colours: the vertex and the
  /// vertices of its incident faces (the vertex alone at level 0 with the
  /// ternary and binary schemes), appended to `out` (unsorted, repeats).
  void pin_ring(int level, int vertex, std::vector<int>& out) const;

  bool changes_level(int level, Channel channel) const override;
  void apply(int level, const Level& topology, double* values, const PrimvarDesc& desc,
             const std::uint8_t* only = nullptr) const override;

 private:
  void check();

  const Refiner* refiner_;
  ColorSpace space_;
  bool strict_;
  Edits edits_;
  Warnings problems_;
  std::set<std::pair<int, int>> skipped_;
  std::vector<std::uint8_t> moves_, colours_;  // per level 0..levels: has applicable moves / colour edits
};

/// The one-shot evaluation of a mesh with edits: refine(Refiner(control,
/// options), control, &AppliedEdits(...)) (subdivide/refine.h). With no edits
/// it is refine(control, options) exactly. Problems with edits are appended
/// to *warnings, or thrown as InputError naming the first one when warnings
/// is null. Bit-identical to EditEvaluator(control, edits, options).result().
RefinedMesh refine(const Mesh& control, const Edits& edits, const RefineOptions& options,
                   Warnings* warnings = nullptr);

}  // namespace surf2d
