#include "edits/evaluator.h"

#include <algorithm>
#include <chrono>
#include <set>
#include <string>

#include "subdivide/refiner.h"

namespace surf2d {
namespace {

static_assert(sizeof(Vec2) == 2 * sizeof(double), "Vec2 must be two packed doubles");
static_assert(sizeof(std::array<double, 3>) == 3 * sizeof(double), "colour triples must be packed");

std::span<const double> flat(const std::vector<Vec2>& v) {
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

bool colour_tables_equal(const Refiner& r, int steps, std::vector<StencilTable>& snapshot, bool take) {
  if (take) {
    snapshot.clear();
    for (int k = 0; k < steps; ++k) snapshot.push_back(r.table(k, Channel::Colour));
    return true;
  }
  for (int k = 0; k < steps; ++k) {
    const StencilTable& t = r.table(k, Channel::Colour);
    if (t.offsets != snapshot[k].offsets || t.indices != snapshot[k].indices || t.weights != snapshot[k].weights)
      return false;
  }
  return true;
}

}  // namespace

EditEvaluator::EditEvaluator(Mesh control, Edits edits, const RefineOptions& options, bool strict)
    : control_(std::move(control)), edits_(std::move(edits)), options_(options), strict_(strict) {
  if (options_.levels < 0) throw ArgumentError("levels must be >= 0, got " + std::to_string(options_.levels));
  // Normalise: edits without level >= 1 records follow the evaluation's
  // numbering; edits without offsets follow the mesh's working space.
  bool deep = false, offsets = false;
  for (const auto& [key, e] : edits_.vertices) {
    deep = deep || key.first >= 1;
    offsets = offsets || e.color_mode == ColorEditMode::Offset;
  }
  if (!deep) edits_.scheme = options_.scheme;
  if (!offsets) edits_.space = control_.space;
  refiner_ = std::make_unique<Refiner>(control_, options_);
  positions_.resize(options_.levels + 1);
  colors_.resize(options_.levels + 1);
  for (int k = 0; k <= options_.levels; ++k) {
    positions_[k].resize(refiner_->num_vertices(k));
    colors_[k].resize(refiner_->num_vertices(k));
  }
  check_edits();
  update(0, 0);
}

EditEvaluator::~EditEvaluator() = default;
EditEvaluator::EditEvaluator(EditEvaluator&&) noexcept = default;
EditEvaluator& EditEvaluator::operator=(EditEvaluator&&) noexcept = default;

const Level& EditEvaluator::topology(int k) const {
  if (k < 0 || k > options_.levels)
    throw ArgumentError("level " + std::to_string(k) + " outside 0.." + std::to_string(options_.levels));
  return refiner_->level_with_adjacency(k);
}

void EditEvaluator::check_edits() {
  problems_.clear();
  skipped_.clear();
  for (const auto& [key, e] : edits_.vertices) {
    const auto [level, vertex] = key;
    std::string why;
    if (level > options_.levels)
      why = "deeper than the evaluated levels 0.." + std::to_string(options_.levels) + "; not applied";
    else if (vertex >= refiner_->num_vertices(level))
      why = "no such vertex (level " + std::to_string(level) + " has " +
            std::to_string(refiner_->num_vertices(level)) + " vertices; the topology changed?); not applied";
    else if (level >= 1 && edits_.scheme != options_.scheme)
      why = "numbered for the " + to_string(edits_.scheme) + " scheme, evaluated with " +
            to_string(options_.scheme) + "; not applied";
    else if (e.color_mode == ColorEditMode::Offset && edits_.space != control_.space)
      why = "colour offset given in " + to_string(edits_.space) + ", working space is " + to_string(control_.space) +
            "; not applied";
    if (why.empty()) continue;
    const std::string line = target(level, vertex) + ": " + why;
    if (strict_) throw InputError("edit of " + line);
    problems_.push_back("edit of " + line);
    skipped_.insert(key);
  }
}

void EditEvaluator::apply_level_positions(int k) {
  auto& P = positions_[k];
  if (k == 0) {
    const std::vector<double> p0 = Refiner::control_positions(control_);
    std::copy(p0.begin(), p0.end(), flat(P).begin());
  } else {
    refiner_->apply(k - 1, Channel::Position, flat(positions_[k - 1]), flat(P), 2);
  }
  for (auto it = edits_.vertices.lower_bound({k, 0}); it != edits_.vertices.end() && it->first.first == k; ++it) {
    if (!it->second.has_move() || skipped_.count(it->first)) continue;
    P[it->first.second] = P[it->first.second] + it->second.move;
  }
}

void EditEvaluator::apply_level_colors(int k) {
  auto& C = colors_[k];
  if (k == 0) {
    const std::vector<double> c0 = Refiner::control_colours(control_);
    std::copy(c0.begin(), c0.end(), flat(C).begin());
  } else {
    refiner_->apply(k - 1, Channel::Colour, flat(colors_[k - 1]), flat(C), 3);
  }
  const auto begin = edits_.vertices.lower_bound({k, 0});
  for (auto it = begin; it != edits_.vertices.end() && it->first.first == k; ++it) {
    if (it->second.color_mode != ColorEditMode::Offset || skipped_.count(it->first)) continue;
    auto& c = C[it->first.second];
    for (int i = 0; i < 3; ++i) c[i] += it->second.color_offset[i];
  }
  // Pins after all offsets: the vertex and its face 1-ring take the colour.
  // At level 0 the special first step of ternary / binary already
  // interpolates, so only the vertex is coloured there.
  const bool vertex_only = k == 0 && options_.scheme != Scheme::CatmullClark;
  for (auto it = begin; it != edits_.vertices.end() && it->first.first == k; ++it) {
    if (it->second.color_mode != ColorEditMode::Pin || skipped_.count(it->first)) continue;
    const int v = it->first.second;
    const auto w = srgb_to_working(it->second.pin, control_.space);
    C[v] = w;
    if (vertex_only) continue;
    const Level& L = refiner_->level_with_adjacency(k);
    for (int f : L.faces_of(v))
      for (int u : L.face(f)) C[u] = w;
  }
}

void EditEvaluator::update(int position_from, int color_from) {
  const auto t0 = std::chrono::steady_clock::now();
  if (position_from >= 0) limit_positions_valid_ = false;
  if (color_from >= 0) limit_colors_valid_ = false;
  if (position_from >= 0)
    for (int k = position_from; k <= options_.levels; ++k) apply_level_positions(k);
  if (color_from >= 0)
    for (int k = color_from; k <= options_.levels; ++k) apply_level_colors(k);
  stats_.position_from = position_from;
  stats_.color_from = color_from;
  stats_.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::array<double, 3> EditEvaluator::unedited_color(int k, int v) const {
  const Level& L = topology(k);
  if (v < 0 || v >= L.num_vertices)
    throw ArgumentError(target(k, v) + ": no such vertex (level " + std::to_string(k) + " has " +
                        std::to_string(L.num_vertices) + ")");
  if (k == 0) return srgb_to_working(control_.colors[v], control_.space);
  std::vector<std::array<double, 3>> tmp(L.num_vertices);
  refiner_->apply(k - 1, Channel::Colour, flat(colors_[k - 1]), flat(tmp), 3);
  return tmp[v];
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

RefinedMesh EditEvaluator::result() const {
  const int n = options_.levels;
  if (!options_.limit) return level_mesh(n);
  if (!limit_positions_valid_) {
    limit_positions_.resize(positions_[n].size());
    refiner_->limit(n, Channel::Position, flat(positions_[n]), flat(limit_positions_), 2);
    limit_positions_valid_ = true;
  }
  if (!limit_colors_valid_) {
    limit_colors_.resize(colors_[n].size());
    refiner_->limit(n, Channel::Colour, flat(colors_[n]), flat(limit_colors_), 3);
    limit_colors_valid_ = true;
  }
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
  const bool deep_others = std::any_of(edits_.vertices.begin(), edits_.vertices.end(), [&](const auto& kv) {
    return kv.first.first >= 1 && kv.first != std::pair{level, vertex};
  });
  if (level >= 1 && edits_.scheme != options_.scheme) {
    if (deep_others)
      throw ArgumentError("edit of " + target(level, vertex) + ": the mesh's edits are numbered for the " +
                          to_string(edits_.scheme) + " scheme; evaluate with that scheme to edit");
    edits_.scheme = options_.scheme;
  }
  if (edit.color_mode == ColorEditMode::Offset && edits_.space != control_.space) {
    const bool other_offsets = std::any_of(edits_.vertices.begin(), edits_.vertices.end(), [&](const auto& kv) {
      return kv.second.color_mode == ColorEditMode::Offset && kv.first != std::pair{level, vertex};
    });
    if (other_offsets)
      throw ArgumentError("edit of " + target(level, vertex) + ": the mesh's colour offsets are in " +
                          to_string(edits_.space) + "; evaluate in that working space to edit");
    edits_.space = control_.space;
  }
  const VertexEdit old = edits_.get(level, vertex);
  const bool was_skipped = skipped_.count({level, vertex}) > 0;
  edits_.set(level, vertex, edit);
  check_edits();
  const bool moved = was_skipped || !(old.move == edit.move);
  const bool coloured = was_skipped || old.color_mode != edit.color_mode || old.color_offset != edit.color_offset ||
                        old.pin != edit.pin;
  update(moved ? level : -1, coloured ? level : -1);
}

void EditEvaluator::set_edits(const Edits& edits) {
  edits_ = edits;
  check_edits();
  update(0, 0);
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
  const int special = refiner_->first_catmull_clark_level();
  std::vector<StencilTable> snapshot;
  colour_tables_equal(*refiner_, special, snapshot, true);
  control_.weights = weights;
  refiner_->update_weights(control_);
  const bool colours_same = colour_tables_equal(*refiner_, special, snapshot, false);
  update(options_.levels >= 1 ? 1 : -1, colours_same || options_.levels < 1 ? -1 : 1);
}

VertexEdit color_edit(const EditEvaluator& eval, int level, int vertex, const Color3& srgb, ColorEditMode mode) {
  for (float c : srgb)
    if (!(c >= 0 && c <= 1)) throw ArgumentError("colour outside [0, 1]");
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

RefinedMesh refine_with_edits(const Mesh& control, const Edits& edits, const RefineOptions& options,
                              Warnings* warnings) {
  EditEvaluator eval(control, edits, options, /*strict=*/warnings == nullptr);
  if (warnings) warnings->insert(warnings->end(), eval.problems().begin(), eval.problems().end());
  return eval.result();
}

}  // namespace surf2d
