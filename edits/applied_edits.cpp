#include "edits/applied_edits.h"

#include <string>

#include "core/color.h"

namespace surf2d {
namespace {

std::string target(int level, int vertex) {
  return "level " + std::to_string(level) + " vertex " + std::to_string(vertex);
}

}  // namespace

AppliedEdits::AppliedEdits(const Mesh& control, Edits edits, const Refiner& refiner, bool strict)
    : refiner_(&refiner), space_(control.space), strict_(strict), edits_(std::move(edits)) {
  bool deep = false, offsets = false;
  for (const auto& [key, e] : edits_.vertices) {
    deep = deep || key.first >= 1;
    offsets = offsets || e.color_mode == ColorEditMode::Offset;
  }
  if (!deep) edits_.scheme = refiner.options().scheme;
  if (!offsets) edits_.space = space_;
  check();
}

void AppliedEdits::replace(Edits edits) {
  edits_ = std::move(edits);
  check();
}

void AppliedEdits::check() {
  const RefineOptions& o = refiner_->options();
  problems_.clear();
  skipped_.clear();
  moves_.assign(o.levels + 1, 0);
  colors_.assign(o.levels + 1, 0);
  for (const auto& [key, e] : edits_.vertices) {
    const auto [level, vertex] = key;
    std::string why;
    if (level > o.levels)
      why = "deeper than the evaluated levels 0.." + std::to_string(o.levels) + "; not applied";
    else if (level >= 1 && edits_.scheme != o.scheme)
      why = "numbered for the " + to_string(edits_.scheme) + " scheme, evaluated with " + to_string(o.scheme) +
            "; not applied";
    else if (vertex >= refiner_->num_vertices(level))
      why = "no such vertex (level " + std::to_string(level) + " has " +
            std::to_string(refiner_->num_vertices(level)) + " vertices; the topology changed?); not applied";
    else if (e.color_mode == ColorEditMode::Offset && edits_.space != space_)
      why = "colour offset given in " + to_string(edits_.space) + ", working space is " + to_string(space_) +
            "; not applied";
    if (why.empty()) {
      moves_[level] = moves_[level] || e.has_move();
      colors_[level] = colors_[level] || e.has_color();
      continue;
    }
    const std::string line = target(level, vertex) + ": " + why;
    if (strict_) throw InputError("edit of " + line);
    problems_.push_back("edit of " + line);
    skipped_.insert(key);
  }
}

void AppliedEdits::pin_ring(int k, int v, std::vector<int>& out) const {
  out.push_back(v);
  if (k == 0 && refiner_->options().scheme != Scheme::CatmullClark) return;
  const Level& L = refiner_->level_with_adjacency(k);
  for (int f : L.faces_of(v))
    for (int u : L.face(f)) out.push_back(u);
}

bool AppliedEdits::changes_level(int level, Channel channel) const {
  if (level < 0 || level >= static_cast<int>(moves_.size())) return false;
  if (channel == Channel::Position) return moves_[level] != 0;
  if (channel == Channel::Color) return colors_[level] != 0;
  return false;
}

void AppliedEdits::apply(int k, const Level& L, double* values, const PrimvarDesc& d, const std::uint8_t* only) const {
  if (!changes_level(k, d.channel)) return;
  check_primvar(d, "AppliedEdits::apply");
  auto row = [&](int v) { return values + d.offset + static_cast<size_t>(v) * d.stride; };
  const auto begin = edits_.vertices.lower_bound({k, 0});
  auto level_edits = [&](auto&& fn) {
    for (auto it = begin; it != edits_.vertices.end() && it->first.first == k; ++it)
      if (!skipped_.count(it->first)) fn(it->first.second, it->second);
  };
  if (d.channel == Channel::Position) {
    if (d.length != 2) throw ArgumentError("AppliedEdits::apply: a position primvar has length 2");
    level_edits([&](int v, const VertexEdit& e) {
      if (!e.has_move() || (only && !only[v])) return;
      double* p = row(v);
      p[0] += e.move.x;
      p[1] += e.move.y;
    });
    return;
  }
  if (d.length != 3) throw ArgumentError("AppliedEdits::apply: a colour primvar has length 3");
  level_edits([&](int v, const VertexEdit& e) {
    if (e.color_mode != ColorEditMode::Offset || (only && !only[v])) return;
    double* c = row(v);
    for (int i = 0; i < 3; ++i) c[i] += e.color_offset[i];
  });
  // Pins after all offsets: the vertex and its face 1-ring take the colour.
  // Restricted to `only`: every pin whose ring touches a flagged vertex, in
  // key order, writes the flagged vertices of its ring (the others keep their
  // current values).
  const bool vertex_only = k == 0 && refiner_->options().scheme != Scheme::CatmullClark;
  level_edits([&](int v, const VertexEdit& e) {
    if (e.color_mode != ColorEditMode::Pin) return;
    const auto w = srgb_to_working(e.pin, space_);
    auto set = [&](int u) {
      if (only && !only[u]) return;
      double* c = row(u);
      c[0] = w[0], c[1] = w[1], c[2] = w[2];
    };
    set(v);
    if (vertex_only) return;
    for (int f : L.faces_of(v))
      for (int u : L.face(f)) set(u);
  });
}

}  // namespace surf2d

namespace surf2d {

RefinedMesh refine(const Mesh& control, const Edits& edits, const RefineOptions& options, Warnings* warnings) {
  if (options.levels < 0)
    throw ArgumentError("refine: levels must be >= 0 (got " + std::to_string(options.levels) + ")");
  if (edits.empty()) return refine(control, options);  // (the one-shot refiner, subdivide/refiner.h)
  Refiner r(control, options);
  const AppliedEdits layer(control, edits, r, /*strict=*/warnings == nullptr);
  if (warnings) warnings->insert(warnings->end(), layer.problems().begin(), layer.problems().end());
  return refine(std::move(r), control, &layer);
}

}  // namespace surf2d
