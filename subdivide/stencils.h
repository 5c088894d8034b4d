#pragma once
// Level-to-level tables (OpenSubdiv Far style), built once per topology.
//
// StencilTable: explicit sparse rows (sizes via offsets, indices, weights),
// used by the special first steps (ternary, binary), which have separate
// position and colour tables.
//
// CatmarkTable: the Catmull-Clark step in factorised form. Its weights depend
// only on valences and sharpness, so instead of ~6 explicit entries per child
// vertex it stores, per parent edge, the sharp fraction of the edge rule and,
// per parent vertex, the rule classification; evaluate.h applies the masks
// directly on the parent's flat adjacency arrays (positions and colours share
// it). This keeps memory and time linear in the corners with small constants.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/fill_vector.h"

#include "subdivide/level.h"
#include "subdivide/rules.h"

namespace surf2d {

struct StencilTable {
  int num_sources = 0;               ///< rows index [0, num_sources)
  std::vector<int> offsets{0};       ///< row r is entries [offsets[r], offsets[r+1])
  std::vector<int> indices;
  std::vector<double> weights;

  int num_rows() const { return static_cast<int>(offsets.size()) - 1; }
  int row_size(int r) const { return offsets[r + 1] - offsets[r]; }
  void reserve(size_t rows, size_t entries) {
    offsets.reserve(rows + 1);
    indices.reserve(entries);
    weights.reserve(entries);
  }
  void add(int index, double weight) {
    indices.push_back(index);
    weights.push_back(weight);
  }
  void end_row() { offsets.push_back(static_cast<int>(indices.size())); }
  /// Sum of the weights of row r (1 for every affine rule).
  double row_sum(int r) const;
};

/// The transpose of a StencilTable's sparsity: for each source i, the rows
/// that read it (rows[offsets[i] .. offsets[i+1]), ascending).
struct StencilTranspose {
  std::vector<int> offsets{0};
  std::vector<int> rows;
};
/// Builds the transpose of `table` (entries with weight 0 count as reads).
/// O(entries + num_sources).
StencilTranspose transpose_stencils(const StencilTable& table);
/// Appends to `out` (then sorted, unique) the rows of the table that read any
/// source of `changed`. O(sum of the rows reading them).
void stencil_dependents(const StencilTranspose& transpose, std::span<const int> changed, std::vector<int>& out);
/// Rows of `a` and `b` that differ (sizes, indices or weights, bitwise
/// equal doubles compare equal), ascending; every row when the row counts
/// differ. O(entries).
std::vector<int> changed_rows(const StencilTable& a, const StencilTable& b);

/// Accumulates (index, weight) pairs and merges duplicates in index order.
class RowBuilder {
 public:
  void clear() { entries_.clear(); }
  void add(int index, double weight) { entries_.emplace_back(index, weight); }
  /// Sorts by index and merges duplicates; returns the merged entries.
  const std::vector<std::pair<int, double>>& merged();

 private:
  std::vector<std::pair<int, double>> entries_;
};

/// Factorised Catmull-Clark step for one parent level.
struct CatmarkTable {
  // (FillVectorNoHint, core/fill_vector.h: first touched where build_catmark_table() fills them.)
  FillVectorNoHint<double> edge_t;           ///< per parent edge: fraction of the sharp rule (1 on boundaries)
  FillVectorNoHint<int> rule_index;          ///< per parent vertex: -1 for the plain smooth rule, else an index into classes
  std::vector<VertexClass> classes;    ///< only the non-smooth vertices; crease[] hold vertex ids
  FillVectorNoHint<int> neighbours;          ///< CSR with vert_edge_offsets: the other end of each vert_edges entry
};

/// Builds the Catmull-Clark step table of a level with adjacency. O(edges + vertices).
CatmarkTable build_catmark_table(const Level& level, CornerRule corner_rule);
/// The same with the neighbours given (refine_quad() with neighbours, equal
/// to what the call above computes; the table takes them over).
CatmarkTable build_catmark_table(const Level& level, CornerRule corner_rule, FillVectorNoHint<int>&& neighbours);

/// True when a valence-2 boundary vertex is a sharp corner under `rule`.
inline bool is_sharp_corner(const Level& L, int v, CornerRule rule) {
  return rule == CornerRule::Sharp && L.vert_boundary[v] && L.vert_valence(v) == 2;
}
/// True when vertex v takes the Corner rule at this level by itself: a sharp
/// corner under `rule`, or a corner sharpness > 0 (at a level where every
/// sharpness is 0 or +inf, as limits and patches see it: an infinitely sharp
/// corner, whose limit is the vertex).
inline bool is_corner_vertex(const Level& L, int v, CornerRule rule) {
  return is_sharp_corner(L, v, rule) || L.vertex_sharpness(v) > 0;
}

}  // namespace surf2d
