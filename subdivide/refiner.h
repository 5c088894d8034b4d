#pragma once
// Refiner: topology refined once, level-to-level tables built once, then any
// number of cheap evaluations (OpenSubdiv Far::TopologyRefiner + stencil
// tables in one object). The API the multi-resolution editing layer builds on.
//
// Levels 0 .. levels(): level 0 is the control mesh. Step k maps level k to
// level k+1. Steps k < first_catmull_clark_level() are the special steps of
// the scheme (ternary: step 0; binary: steps 0 and 1) and have separate
// Position and Colour tables; later steps are Catmull-Clark and treat both
// channels alike. The special steps are always built, even when levels() is
// smaller, because limits of coarse levels pass through them.
//
// Vertex numbering of level k+1 (see refine_ternary.h / refine_quad.h):
//   ternary step: [0, V) vertex points (same order), then 2 edge points per
//     edge e at V + 2e (next to edge_verts[2e]) and V + 2e + 1, then one face
//     point per corner c at V + 2E + c;
//   quad steps (binary and Catmull-Clark): [0, V) vertex points, V + e edge
//     points, V + E + f face points.
// Edges of level k (edge_verts) are numbered by refine_quad.h for quad
// children and by build_adjacency() (smaller endpoint, then first use) for
// level 0 and the ternary level.
//
// Buffers are doubles described by PrimvarDesc (primvar.h: offset, length,
// stride, channel); the packed overloads take `width` values per vertex.
// Colours are in the mesh's working space (control_colors()).
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "halfedge/mesh.h"
#include "subdivide/level.h"
#include "subdivide/primvar.h"
#include "subdivide/refine.h"
#include "subdivide/stencils.h"
#include "subdivide/ternary_rules.h"
#include "subdivide/weights.h"

namespace surf2d {

namespace detail {
struct FusedCatmarkTable;  // detail/catmark_output.h
}  // namespace detail

/// Estimated sizes of the refined levels, for the size guard.
struct RefineEstimate {
  std::vector<long long> vertices, faces, edges, corners;  ///< per level 0 .. n
  double bytes = 0;                                         ///< peak memory of refine(), roughly
};
/// Estimates level sizes (and memory) for `levels` steps of `scheme` from
/// level-0 counts, without allocating. `face_point_entries`: entries of the
/// ternary step's face-point rows beyond the counts' share, Σ n² over the
/// control faces (n = face size; each of an n-gon's n face points reads all n
/// vertices through the centroid), twice that with limit projection; this
/// term makes the cost of a huge n-gon quadratic, and the guard sees it.
RefineEstimate estimate_refinement(long long V, long long E, long long F, long long C, Scheme scheme, int levels,
                                   double face_point_entries = 0);
/// Σ n² over the faces of `mesh` when `scheme` is ternary (0 otherwise),
/// doubled with `interpolate_positions`: estimate_refinement()'s last argument.
double ternary_face_point_entries(const Mesh& mesh, Scheme scheme, bool interpolate_positions);
/// Memory budget of the size guard (8 GiB).
inline constexpr double kRefineMemoryBudget = 8.0 * 1024 * 1024 * 1024;
/// The size guard: throws ArgumentError, starting with `what` and giving the
/// estimated counts, when a level would exceed 2^31-1 entries or the whole
/// refinement kRefineMemoryBudget.
void check_refinement_size(const RefineEstimate& estimate, const char* what);

class Refiner {
 public:
  /// Refines the topology of a validated control mesh and builds the tables.
  /// Throws ArgumentError for levels < 0 or a refinement that would exceed
  /// 2^31-1 entries or kRefineMemoryBudget (with the estimated counts),
  /// InputError for sharpness on a non-edge or a corner sharpness on a vertex
  /// out of range (or either < 0 or NaN), TopologyError for non-manifold
  /// faces. Corner sharpness (Mesh::corners) goes into level 0's
  /// vert_sharpness and on through every step (refine_ternary.h, refine_quad.h).
  Refiner(const Mesh& control, const RefineOptions& options);

  Refiner(const Refiner&) = delete;
  Refiner& operator=(const Refiner&) = delete;

  const RefineOptions& options() const { return options_; }
  /// Requested number of steps: levels 0 .. levels() are the output levels.
  int levels() const { return options_.levels; }
  /// Number of levels with topology (>= levels() + 1).
  int num_levels_built() const { return static_cast<int>(levels_.size()); }
  /// Steps k >= this are Catmull-Clark: 1 for ternary, 2 for binary, 0 for catmull-clark.
  int first_catmull_clark_level() const;
  bool is_special_step(int k) const { return k < first_catmull_clark_level(); }

  /// Topology of level k (0 <= k < num_levels_built()). Adjacency (edges,
  /// vertex neighbourhoods, sharpness) is present for every level except
  /// possibly the last one; call level_with_adjacency() to force it.
  const Level& level(int k) const;
  /// Level k with adjacency, built on first use (thread-safe).
  const Level& level_with_adjacency(int k) const;
  int num_vertices(int k) const { return level(k).num_vertices; }
  int num_faces(int k) const { return level(k).num_faces(); }
  std::span<const int> face_offsets(int k) const { return level(k).face_offsets; }
  std::span<const int> face_vertices(int k) const { return level(k).face_verts; }
  /// Pairs of vertex ids, one per edge (builds adjacency on demand).
  std::span<const int> edge_vertices(int k) const { return level_with_adjacency(k).edge_verts; }

  /// Tables of special step k (k < first_catmull_clark_level()).
  const StencilTable& table(int k, Channel channel) const;
  /// Catmull-Clark table of step k (k >= first_catmull_clark_level()).
  const CatmarkTable& catmark_table(int k) const;

  /// Evaluates level k+1 from level k for one primvar (primvar.h): src holds
  /// num_vertices(k) rows of src_desc, dst num_vertices(k+1) rows of
  /// dst_desc (must not alias src). The lengths and channels of the two
  /// descriptors must agree. With options.interpolate_positions the Position
  /// table of the last special step includes the limit projection; for
  /// catmull-clark (whose one-rings are never disjoint) step 0 instead first
  /// solves the sparse system "limit of level 0 = src" for Position primvars
  /// (Eigen SparseLU, factorised once) and refines the solution.
  /// O(entries * length).
  void apply(int k, const double* src, const PrimvarDesc& src_desc, double* dst, const PrimvarDesc& dst_desc) const;
  /// The same for every primvar of a layout (src_layout[i] -> dst_layout[i]).
  /// Catmull-Clark steps evaluate primvars that are adjacent in both buffers
  /// in one pass; every value is bit-identical to the one-primvar call.
  void apply(int k, const double* src, std::span<const PrimvarDesc> src_layout, double* dst,
             std::span<const PrimvarDesc> dst_layout) const;
  /// apply() on packed buffers of `width` values per vertex: src holds
  /// num_vertices(k) * width values, dst num_vertices(k+1) * width.
  void apply(int k, Channel channel, std::span<const double> src, std::span<double> dst, int width) const;

  /// Limit values of the vertices of level k from level-k values (rows of
  /// src_desc into rows of dst_desc, num_vertices(k) each). Levels before the
  /// first Catmull-Clark level are pushed through the special steps first;
  /// levels with semi-sharp creases or corners are refined until all sharpness is 0 or
  /// +inf.
  void limit(int k, const double* src, const PrimvarDesc& src_desc, double* dst, const PrimvarDesc& dst_desc) const;
  void limit(int k, const double* src, std::span<const PrimvarDesc> src_layout, double* dst,
             std::span<const PrimvarDesc> dst_layout) const;
  /// limit() on packed buffers (num_vertices(k) * width values each).
  void limit(int k, Channel channel, std::span<const double> src, std::span<double> dst, int width) const;

  /// Every level 0 .. levels() from level-0 values (result[k] has
  /// num_vertices(k) * width values; result[0] is a copy of level0).
  std::vector<std::vector<double>> evaluate_all(Channel channel, std::span<const double> level0, int width) const;
  /// Level k only (two rolling buffers).
  std::vector<double> evaluate(Channel channel, std::span<const double> level0, int width, int k) const;

  // --- Local evaluation (incremental updates after edits) -----------------
  // Vertex sets are sorted, unique vertex ids. Every row the subset calls
  // write is bit-identical to the row the full call writes on the same input.

  /// Appends to `out` (sorted, unique) the vertices of level k+1 whose step-k
  /// value reads a vertex of `changed` (level k): special steps through the
  /// transpose of their table (built once, lazily; thread-safe), Catmull-Clark
  /// steps from the topology (catmark_dependents()). Returns false, leaving
  /// `out` untouched, when every child depends on every parent (step 0
  /// positions of catmull-clark with interpolate_positions: a global solve).
  bool dependents(int k, Channel channel, std::span<const int> changed, std::vector<int>& out) const;
  /// False when step k couples every vertex (dependents() returns false):
  /// apply_subset() is then unavailable for the step.
  bool has_local_step(int k, Channel channel) const {
    return !(k == 0 && control_solve_ && channel == Channel::Position);
  }
  /// Adds to a sorted child set of step k what apply_subset() needs besides
  /// (Catmull-Clark: the new face points read by listed edge and vertex points).
  void complete_subset(int k, std::vector<int>& children) const;
  /// apply() for the children `children` of level k+1 only (sorted, unique,
  /// complete_subset()); other rows of dst keep their values. Throws
  /// ArgumentError when dependents() returns false for the step.
  /// O(sum of the children's stencil sizes * width).
  void apply_subset(int k, Channel channel, std::span<const int> children, std::span<const double> src,
                    std::span<double> dst, int width) const;
  /// True when limit(k, channel) applies the limit masks directly at level k
  /// (no special step in between, no semi-sharp crease or corner, no dart on a
  /// non-quad), so limit_subset() and limit_dependents() are exact.
  bool has_local_limit(int k, Channel channel) const;
  /// Appends to `out` (sorted, unique) the vertices of level k whose limit
  /// reads a vertex of `changed` (valid when has_local_limit()).
  void limit_dependents(int k, std::span<const int> changed, std::vector<int>& out) const;
  /// limit() for the vertices `verts` of level k only; other rows of dst keep
  /// their values. Throws ArgumentError unless has_local_limit(k, channel).
  void limit_subset(int k, Channel channel, std::span<const int> verts, std::span<const double> src,
                    std::span<double> dst, int width) const;

  /// Builds now what the local calls above otherwise build on first use
  /// (adjacency of levels 0 .. levels(), the special steps' transposes, the
  /// has_local_limit() classification of the finest level), so
  /// the first edit after opening costs no more than later ones.
  void prepare_local_updates() const;

  /// Rebuilds only the weight-dependent tables (the special steps and the
  /// limit projection) from `control`, whose faces must equal the original
  /// ones (ArgumentError otherwise). Directional weights and colours may change;
  /// sharpness changes (creases, corners) need a new Refiner.
  void update_weights(const Mesh& control);

  /// Level-0 buffers from a mesh: xy (width 2) and working-space colours (width 3).
  static std::vector<double> control_positions(const Mesh& control);
  static std::vector<double> control_colors(const Mesh& control);

 private:
  struct Step {
    bool special = false;
    SpecialTables tables;
    CatmarkTable catmark;
  };
  void build_special_tables();
  void project_limit();
  void factor_control_limit();
  /// Level from which limit() applies masks directly (first_catmull_clark_level(),
  /// or 1 for catmull-clark with interpolate_positions).
  int limit_level() const;
  friend RefinedMesh refine(Refiner&&, const Mesh&, const EditLayer*);
  friend RefinedMesh refine(const Mesh&, const RefineOptions&);
  /// The one-shot refiner of refine(control, options), consumed right away
  /// by refine(Refiner&&, control, nullptr): when the last two steps are
  /// quad splits with a Catmull-Clark step last and no limit is asked, level
  /// levels() - 1 is not built (only its vertex count is set; level() and
  /// level_with_adjacency() must not be used on it), fused_ holds the last
  /// step's table in terms of level levels() - 2, and level levels() gets its
  /// faces from there (detail/catmark_output.h). Otherwise as the public
  /// constructor.
  Refiner(const Mesh& control, const RefineOptions& options, bool one_shot);
  void apply_one(int k, const double* src, const PrimvarDesc& sd, double* dst, const PrimvarDesc& dd) const;
  void limit_one(int k, const double* src, const PrimvarDesc& sd, double* dst, const PrimvarDesc& dd) const;
  struct ControlSolve;  // Eigen factorisation of the level-0 limit matrix (catmull-clark + interpolate)

  RefineOptions options_;
  std::vector<int> control_face_offsets_, control_face_verts_;
  ControlWeights weights_;
  mutable std::vector<Level> levels_;
  std::vector<Step> steps_;
  mutable std::mutex mutex_;
  std::shared_ptr<ControlSolve> control_solve_;
  std::shared_ptr<const detail::FusedCatmarkTable> fused_;  // one-shot refiners only (see above)
  const StencilTranspose& transpose(int k, Channel channel) const;
  mutable std::vector<std::shared_ptr<const StencilTranspose>> transposes_;  // 2 per special step, lazily
  mutable std::vector<std::int8_t> local_limit_;                             // per level: -1 unknown, 0, 1
  mutable std::mutex local_mutex_;
};

}  // namespace surf2d
