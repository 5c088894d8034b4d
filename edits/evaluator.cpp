#include "edits/evaluator.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <iterator>
#include <type_traits>
#include <set>
#include <string>

#include "subdivide/refiner.h"

namespace surf2d {
namespace {

static_assert(sizeof(Vec2) == 2 * sizeof(double), "Vec2 must be two packed doubles");
static_assert(sizeof(std::array<double, 3>) == 3 * sizeof(double), "colour triples must be packed");

[[maybe_unused]] std::span<const double> flat(const std::vector<Vec2>& v) {
  return {reinterpret_cast<const double*>(v.data()), v.size() * 2};
}
std::span<double> flat(std::vector<Vec2>& v) { return {reinterpret_cast<double*>(v.data()), v.size() * 2}; }
std::span<const double> flat(const std::vector<std::array<double, 3>>& v) {
  return {reinterpret_cast<const double*>(v.data()), v.size() * 3};
}
std::span<double> flat(std::vector<std::array<double, 3>>& v) {
  return {reinterpret_cast<double*>(v.data()), v.size() * 3};
}

std::string target(int level, int vertex) {
  return "level " + std::to_string(level) + " vertex " + std::to_string(vertex);
}

// Sorted, unique union of a and b.
std::vector<int> merge_sets(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> out;
  out.reserve(a.size() + b.size());
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

bool too_many(size_t n, int level_size) { return static_cast<double>(n) > kLocalUpdateFraction * level_size; }

template <class T>
std::span<const double> flat_values(const std::vector<T>& v) {
  return {reinterpret_cast<const double*>(v.data()), v.size() * (sizeof(T) / sizeof(double))};
}
template <class T>
std::span<double> flat_values(std::vector<T>& v) {
  return {reinterpret_cast<double*>(v.data()), v.size() * (sizeof(T) / sizeof(double))};
}

}  // namespace

EditEvaluator::EditEvaluator(Mesh control, Edits edits, const RefineOptions& options, bool strict)
    : control_(std::move(control)), options_(options) {
  if (options_.levels < 0) throw ArgumentError("EditEvaluator: levels must be >= 0, got " + std::to_string(options_.levels));
  refiner_ = std::make_unique<Refiner>(control_, options_);
  layer_ = std::make_unique<AppliedEdits>(control_, std::move(edits), *refiner_, strict);
  positions_.resize(options_.levels + 1);
  colors_.resize(options_.levels + 1);
  for (int k = 0; k <= options_.levels; ++k) {
    positions_[k].resize(refiner_->num_vertices(k));
    colors_[k].resize(refiner_->num_vertices(k));
  }
  mark_.assign(refiner_->num_vertices(options_.levels), 0);
  for (int k = 0; k <= options_.levels; ++k)
    if (static_cast<int>(mark_.size()) < refiner_->num_vertices(k)) mark_.resize(refiner_->num_vertices(k), 0);
  update(full_update(), full_update());
}

EditEvaluator::~EditEvaluator() = default;
EditEvaluator::EditEvaluator(EditEvaluator&&) noexcept = default;
EditEvaluator& EditEvaluator::operator=(EditEvaluator&&) noexcept = default;

const Level& EditEvaluator::topology(int k) const {
  if (k < 0 || k > options_.levels)
    throw ArgumentError("EditEvaluator::topology: level " + std::to_string(k) + " outside 0.." + std::to_string(options_.levels));
  return refiner_->level_with_adjacency(k);
}

bool EditEvaluator::ChannelUpdate::any() const {
  if (full_from >= 0 || full_limit) return true;
  for (const auto& s : seeds)
    if (!s.empty()) return true;
  return false;
}

EditEvaluator::ChannelUpdate EditEvaluator::no_update() const {
  ChannelUpdate u;
  u.seeds.resize(options_.levels + 1);
  return u;
}

EditEvaluator::ChannelUpdate EditEvaluator::full_update() const {
  ChannelUpdate u = no_update();
  u.full_from = 0;
  return u;
}

// Level k's values of one channel: stencils (or the control mesh), then the
// level's edits (AppliedEdits). With `only`, just the flagged vertices are
// edited (their stencil values must be in place already); without, every
// vertex is recomputed.
void EditEvaluator::apply_level_positions(int k, const std::vector<std::uint8_t>* only) {
  auto& P = positions_[k];
  if (!only) {
    if (k == 0) {
      const std::vector<double> p0 = Refiner::control_positions(control_);
      std::copy(p0.begin(), p0.end(), flat(P).begin());
    } else {
      refiner_->apply(k - 1, Channel::Position, flat(positions_[k - 1]), flat(P), 2);
    }
  }
  if (layer_->changes_level(k, Channel::Position))
    layer_->apply(k, refiner_->level_with_adjacency(k), flat(P).data(), packed(Channel::Position, 2),
                  only ? only->data() : nullptr);
}

void EditEvaluator::apply_level_colors(int k, const std::vector<std::uint8_t>* only) {
  auto& C = colors_[k];
  if (!only) {
    if (k == 0) {
      const std::vector<double> c0 = Refiner::control_colors(control_);
      std::copy(c0.begin(), c0.end(), flat(C).begin());
    } else {
      refiner_->apply(k - 1, Channel::Color, flat(colors_[k - 1]), flat(C), 3);
    }
  }
  if (layer_->changes_level(k, Channel::Color))
    layer_->apply(k, refiner_->level_with_adjacency(k), flat(C).data(), packed(Channel::Color, 3),
                  only ? only->data() : nullptr);
}

template <class T>
void EditEvaluator::propagate(Channel channel, ChannelUpdate& u, std::vector<std::vector<T>>& values,
                              std::vector<T>& limit, std::vector<int>& counts, int& limit_count, int& from,
                              std::vector<int>& result_changed, bool& result_all) {
  constexpr int width = static_cast<int>(sizeof(T) / sizeof(double));
  const int n = options_.levels;
  counts.assign(n + 1, 0);
  limit_count = 0;
  from = -1;
  result_changed.clear();
  result_all = false;
  if (!u.any()) return;
  auto apply_level = [&](int k, const std::vector<std::uint8_t>* only) {
    if constexpr (std::is_same_v<T, Vec2>) apply_level_positions(k, only);
    else apply_level_colors(k, only);
  };
  std::vector<int> changed;  // vertices of the previous level whose values changed
  bool all = false;          // every vertex of the previous level (may have) changed
  std::vector<int> R;
  std::vector<T> old;
  for (int k = 0; k <= n; ++k) {
    const int N = refiner_->num_vertices(k);
    bool global = false;  // step k-1 couples every vertex: recompute level k whole, then diff it
    if (!all) {
      R = u.seeds[k];
      if (k > 0 && !changed.empty()) {
        std::vector<int> dep;
        if (!refiner_->dependents(k - 1, channel, changed, dep)) global = true;
        else R = merge_sets(R, dep);
      }
      if (k > 0 && !R.empty() && !refiner_->has_local_step(k - 1, channel)) global = true;
      if (k == u.full_from || (!global && too_many(R.size(), N))) all = true;
    }
    if (all) {
      apply_level(k, nullptr);
      counts[k] = N;
      if (from < 0) from = k;
      continue;
    }
    if (global) {
      const std::vector<T> prev = values[k];
      apply_level(k, nullptr);
      counts[k] = N;
      if (from < 0) from = k;
      changed.clear();
      for (int v = 0; v < N; ++v)
        if (std::memcmp(&prev[v], &values[k][v], sizeof(T)) != 0) changed.push_back(v);
      if (too_many(changed.size(), N)) all = true;
      continue;
    }
    changed.clear();
    if (R.empty()) continue;
    if (k > 0) refiner_->complete_subset(k - 1, R);
    if (from < 0) from = k;
    counts[k] = static_cast<int>(R.size());
    auto& V = values[k];
    old.resize(R.size());
    for (size_t i = 0; i < R.size(); ++i) old[i] = V[R[i]];
    if (k == 0) {
      for (int v : R) {
        if constexpr (std::is_same_v<T, Vec2>) V[v] = control_.positions[v];
        else V[v] = srgb_to_working(control_.colors[v], control_.space);
      }
    } else {
      refiner_->apply_subset(k - 1, channel, R, flat_values(values[k - 1]), flat_values(V), width);
    }
    for (int v : R) mark_[v] = 1;
    apply_level(k, &mark_);
    for (int v : R) mark_[v] = 0;
    for (size_t i = 0; i < R.size(); ++i)
      if (std::memcmp(&old[i], &V[R[i]], sizeof(T)) != 0) changed.push_back(R[i]);
  }
  // The result: the finest level, or its limit.
  const int N = refiner_->num_vertices(n);
  if (!options_.limit) {
    if (all) result_all = true;
    else result_changed = changed;
    return;
  }
  if (!all && !u.full_limit && changed.empty()) return;
  std::vector<int> L;
  bool full = all || u.full_limit || !refiner_->has_local_limit(n, channel);
  if (!full) {
    refiner_->limit_dependents(n, changed, L);
    full = too_many(L.size(), N);
  }
  if (full) {
    // After a local update of the levels (a limit through special steps or
    // semi-sharp creases, or a large limit set) the whole limit is
    // recomputed but compared, so the change set stays exact.
    std::vector<T> prev;
    const bool compare = !all && limit.size() == static_cast<size_t>(N);
    if (compare) prev = limit;
    limit.resize(N);
    refiner_->limit(n, channel, flat_values(values[n]), flat_values(limit), width);
    limit_count = N;
    if (!compare) {
      result_all = true;
      return;
    }
    for (int v = 0; v < N; ++v)
      if (std::memcmp(&prev[v], &limit[v], sizeof(T)) != 0) result_changed.push_back(v);
    if (too_many(result_changed.size(), N)) {
      result_all = true;
      result_changed.clear();
    }
    return;
  }
  old.resize(L.size());
  for (size_t i = 0; i < L.size(); ++i) old[i] = limit[L[i]];
  refiner_->limit_subset(n, channel, L, flat_values(values[n]), flat_values(limit), width);
  limit_count = static_cast<int>(L.size());
  for (size_t i = 0; i < L.size(); ++i)
    if (std::memcmp(&old[i], &limit[L[i]], sizeof(T)) != 0) result_changed.push_back(L[i]);
}

void EditEvaluator::update(ChannelUpdate positions, ChannelUpdate colors) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<int> pos_changed, col_changed;
  bool pos_all = false, col_all = false;
  propagate<Vec2>(Channel::Position, positions, positions_, limit_positions_, stats_.positions_recomputed,
                  stats_.limit_positions_recomputed, stats_.position_from, pos_changed, pos_all);
  propagate<std::array<double, 3>>(Channel::Color, colors, colors_, limit_colors_, stats_.colors_recomputed,
                                   stats_.limit_colors_recomputed, stats_.color_from, col_changed, col_all);
  if (!change_.all) {
    const int N = refiner_->num_vertices(options_.levels);
    if (pos_all || col_all) {
      change_.all = true;
    } else {
      if (!pos_changed.empty()) change_.positions = merge_sets(change_.positions, pos_changed);
      if (!col_changed.empty()) change_.colors = merge_sets(change_.colors, col_changed);
      change_.all = too_many(change_.positions.size() + change_.colors.size(), 2 * N);
    }
    if (change_.all) {
      change_.positions.clear();
      change_.colors.clear();
    }
  }
  stats_.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::array<double, 3> EditEvaluator::unedited_color(int k, int v) const {
  const Level& L = topology(k);
  if (v < 0 || v >= L.num_vertices)
    throw ArgumentError(target(k, v) + ": no such vertex (level " + std::to_string(k) + " has " +
                        std::to_string(L.num_vertices) + ")");
  if (k == 0) return srgb_to_working(control_.colors[v], control_.space);
  // The stencil row of v alone (with the face points it reads), into scratch.
  std::vector<int> rows{v};
  refiner_->complete_subset(k - 1, rows);
  if (scratch_.size() < static_cast<size_t>(L.num_vertices) * 3) scratch_.resize(static_cast<size_t>(L.num_vertices) * 3);
  refiner_->apply_subset(k - 1, Channel::Color, rows, flat(colors_[k - 1]), scratch_, 3);
  return {scratch_[3 * static_cast<size_t>(v)], scratch_[3 * static_cast<size_t>(v) + 1],
          scratch_[3 * static_cast<size_t>(v) + 2]};
}

RefinedMesh EditEvaluator::level_mesh(int k) const {
  const Level& L = topology(k);
  RefinedMesh m;
  m.space = control_.space;
  m.level = k;
  m.num_control_vertices = control_.num_vertices();
  m.positions = positions_[k];
  m.colors = colors_[k];
  m.face_offsets = L.face_offsets;
  m.face_vertices = L.face_verts;
  return m;
}

const std::vector<Vec2>& EditEvaluator::result_positions() const {
  return options_.limit ? limit_positions_ : positions_[options_.levels];
}

const std::vector<std::array<double, 3>>& EditEvaluator::result_colors() const {
  return options_.limit ? limit_colors_ : colors_[options_.levels];
}

void EditEvaluator::prepare_local_updates() const { refiner_->prepare_local_updates(); }

void EditEvaluator::clear_result_change() {
  change_.all = false;
  change_.positions.clear();
  change_.colors.clear();
}

RefinedMesh EditEvaluator::result() const {
  const int n = options_.levels;
  if (!options_.limit) return level_mesh(n);
  const Level& L = topology(n);
  RefinedMesh m;
  m.space = control_.space;
  m.level = n;
  m.num_control_vertices = control_.num_vertices();
  m.positions = limit_positions_;
  m.colors = limit_colors_;
  m.face_offsets = L.face_offsets;
  m.face_vertices = L.face_verts;
  return m;
}

void EditEvaluator::set_edit(int level, int vertex, const VertexEdit& edit) {
  if (level < 0 || level > options_.levels)
    throw ArgumentError("edit of " + target(level, vertex) + ": level outside the evaluated levels 0.." +
                        std::to_string(options_.levels));
  if (vertex < 0 || vertex >= refiner_->num_vertices(level))
    throw ArgumentError("edit of " + target(level, vertex) + ": no such vertex (level " + std::to_string(level) +
                        " has " + std::to_string(refiner_->num_vertices(level)) + ")");
  for (float c : edit.pin)
    if (edit.color_mode == ColorEditMode::Pin && !(c >= 0 && c <= 1))
      throw ArgumentError("edit of " + target(level, vertex) + ": pin colour outside [0, 1]");
  if (!std::isfinite(edit.move.x) || !std::isfinite(edit.move.y))
    throw ArgumentError("edit of " + target(level, vertex) + ": move must be finite");
  for (double c : edit.color_offset)
    if (!std::isfinite(c)) throw ArgumentError("edit of " + target(level, vertex) + ": colour offset must be finite");
  Edits edits = layer_->edits();
  const bool deep_others = std::any_of(edits.vertices.begin(), edits.vertices.end(), [&](const auto& kv) {
    return kv.first.first >= 1 && kv.first != std::pair{level, vertex};
  });
  if (level >= 1 && edits.scheme != options_.scheme) {
    if (deep_others)
      throw ArgumentError("edit of " + target(level, vertex) + ": the mesh's edits are numbered for the " +
                          to_string(edits.scheme) + " scheme; evaluate with that scheme to edit");
    edits.scheme = options_.scheme;
  }
  if (edit.color_mode == ColorEditMode::Offset && edits.space != control_.space) {
    const bool other_offsets = std::any_of(edits.vertices.begin(), edits.vertices.end(), [&](const auto& kv) {
      return kv.second.color_mode == ColorEditMode::Offset && kv.first != std::pair{level, vertex};
    });
    if (other_offsets)
      throw ArgumentError("edit of " + target(level, vertex) + ": the mesh's colour offsets are in " +
                          to_string(edits.space) + "; evaluate in that working space to edit");
    edits.space = control_.space;
  }
  const VertexEdit old = edits.get(level, vertex);
  std::set<std::pair<int, int>> skipped_before = layer_->skipped();
  const bool was_skipped = skipped_before.erase({level, vertex}) > 0;
  edits.set(level, vertex, edit);
  layer_->replace(std::move(edits));
  std::set<std::pair<int, int>> skipped_after = layer_->skipped();
  skipped_after.erase({level, vertex});
  if (skipped_before != skipped_after) {  // other edits became (in)applicable: start over
    update(full_update(), full_update());
    return;
  }
  const bool moved = was_skipped || !(old.move == edit.move);
  const bool colored = was_skipped || old.color_mode != edit.color_mode || old.color_offset != edit.color_offset ||
                        old.pin != edit.pin;
  ChannelUpdate pos = no_update(), col = no_update();
  if (moved) pos.seeds[level] = {vertex};
  if (colored) {
    std::vector<int>& s = col.seeds[level];
    s.push_back(vertex);
    if (old.color_mode == ColorEditMode::Pin) layer_->pin_ring(level, vertex, s);
    if (edit.color_mode == ColorEditMode::Pin) layer_->pin_ring(level, vertex, s);
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
  }
  update(std::move(pos), std::move(col));
}

void EditEvaluator::set_edits(const Edits& edits) {
  layer_->replace(edits);
  change_.all = true;
  update(full_update(), full_update());
}

void EditEvaluator::set_weight(int from, int to, double d) {
  Mesh probe = control_;
  set_weight_checked(probe, from, to, d);
  set_weights(probe.weights);
}

void EditEvaluator::set_weights(const std::map<std::pair<int, int>, double>& weights) {
  for (const auto& [key, d] : weights)
    if (!(d >= 0 && d <= 2))
      throw ArgumentError("weight (" + std::to_string(key.first) + ", " + std::to_string(key.second) +
                          ") outside [0, 2]");
  // Diff the rebuilt special-step tables (with the limit projection, for
  // interpolate_positions) against the old ones: the rows that differ are
  // the vertices to recompute at level j + 1; a changed step beyond the
  // evaluated levels only changes the limit (which passes through it).
  const int special = refiner_->first_catmull_clark_level();
  std::vector<StencilTable> old_pos, old_col;
  for (int j = 0; j < special; ++j) {
    old_pos.push_back(refiner_->table(j, Channel::Position));
    old_col.push_back(refiner_->table(j, Channel::Color));
  }
  control_.weights = weights;
  refiner_->update_weights(control_);
  ChannelUpdate pos = no_update(), col = no_update();
  for (int j = 0; j < special; ++j) {
    for (Channel ch : {Channel::Position, Channel::Color}) {
      ChannelUpdate& u = ch == Channel::Position ? pos : col;
      std::vector<int> rows = changed_rows(ch == Channel::Position ? old_pos[j] : old_col[j], refiner_->table(j, ch));
      if (rows.empty()) continue;
      if (j + 1 <= options_.levels) u.seeds[j + 1] = merge_sets(u.seeds[j + 1], rows);
      else u.full_limit = options_.limit;
    }
  }
  update(std::move(pos), std::move(col));
}

void EditEvaluator::set_corners(const std::map<int, double>& corners) {
  const int n = control_.num_vertices();
  Mesh mesh = control_;
  mesh.corners.clear();
  for (const auto& [v, s] : corners) {
    if (v < 0 || v >= n)
      throw ArgumentError("EditEvaluator::set_corners: vertex " + std::to_string(v) + " outside the control mesh's 0.." +
                          std::to_string(n - 1));
    if (!(s >= 0))
      throw ArgumentError("EditEvaluator::set_corners: corner sharpness of vertex " + std::to_string(v) +
                          " must be a number >= 0 or inf");
    mesh.set_vertex_sharpness(v, s);
  }
  // The refiner's tables depend on the corners level by level: rebuild the
  // whole evaluation (the edits' targets do not move: topology is unchanged).
  EditEvaluator fresh(std::move(mesh), layer_->edits(), options_);
  *this = std::move(fresh);
  change_.all = true;
}

VertexEdit color_edit(const EditEvaluator& eval, int level, int vertex, const Color3& srgb, ColorEditMode mode) {
  for (float c : srgb)
    if (!(c >= 0 && c <= 1)) throw ArgumentError("color_edit: colour outside [0, 1]");
  VertexEdit e = eval.edits().get(level, vertex);
  e.color_offset = {0, 0, 0};
  e.pin = {0, 0, 0};
  e.color_mode = mode;
  if (mode == ColorEditMode::Pin) {
    eval.topology(level);  // range checks
    e.pin = srgb;
  } else if (mode == ColorEditMode::Offset) {
    const auto u = eval.unedited_color(level, vertex);
    const auto w = srgb_to_working(srgb, eval.control().space);
    for (int i = 0; i < 3; ++i) e.color_offset[i] = w[i] - u[i];
  }
  return e;
}

}  // namespace surf2d
