// Refiner: local evaluation (the rows that read a changed set, for the
// incremental updates after edits; refiner.h, "Local evaluation").
#include "subdivide/refiner.h"

#include <string>

#include "core/errors.h"
#include "subdivide/detail/face_centroids.h"
#include "subdivide/evaluate.h"
#include "subdivide/limit.h"

namespace surf2d {

namespace {

// True when step k's table for `channel` has factorised face points (the
// positions of the ternary step of a mesh with a large face).
bool factorised(const Refiner& r, int k, Channel channel) {
  return k == 0 && r.options().scheme == Scheme::Ternary && !uses_color_rules(channel) &&
         detail::has_factorised_faces(r.level(0));
}

}  // namespace

const StencilTranspose& Refiner::transpose(int k, Channel channel) const {
  const StencilTable& t = table(k, channel);
  std::lock_guard<std::mutex> lock(local_mutex_);
  const size_t slot = 2 * static_cast<size_t>(k) + (channel == Channel::Position ? 0 : 1);
  if (transposes_.size() <= slot) transposes_.resize(slot + 1);
  if (!transposes_[slot]) {
    if (factorised(*this, k, channel)) {
      // Extended sources V + f (the centroids of large faces) get their own
      // transpose entries: the rows reading face f's centroid.
      StencilTable ext = t;
      ext.num_sources = levels_[0].num_vertices + levels_[0].num_faces();
      transposes_[slot] = std::make_shared<const StencilTranspose>(transpose_stencils(ext));
    } else {
      transposes_[slot] = std::make_shared<const StencilTranspose>(transpose_stencils(t));
    }
  }
  return *transposes_[slot];
}

void Refiner::prepare_local_updates() const {
  for (int k = 0; k <= levels() && k < num_levels_built(); ++k) level_with_adjacency(k);
  for (int k = 0; k < first_catmull_clark_level() && k + 1 < num_levels_built(); ++k) {
    transpose(k, Channel::Position);
    transpose(k, Channel::Color);
  }
  has_local_limit(levels(), Channel::Position);  // caches the O(N) semi-sharp / dart scan
  has_local_limit(levels(), Channel::Color);
}

bool Refiner::dependents(int k, Channel channel, std::span<const int> changed, std::vector<int>& out) const {
  if (k < 0 || k + 1 >= num_levels_built())
    throw ArgumentError("Refiner::dependents: step " + std::to_string(k) + " is out of range");
  if (is_special_step(k)) {
    if (factorised(*this, k, channel)) {
      // A changed vertex of a large face changes its centroid, which every
      // face point of that face reads.
      const Level& L0 = levels_[0];
      std::vector<int> ext(changed.begin(), changed.end());
      for (int v : changed)
        for (int f : L0.faces_of(v))
          if (detail::is_factorised_face(L0.face_size(f))) ext.push_back(L0.num_vertices + f);
      stencil_dependents(transpose(k, channel), ext, out);
      return true;
    }
    stencil_dependents(transpose(k, channel), changed, out);
    return true;
  }
  if (k == 0 && control_solve_ && channel == Channel::Position) return false;
  catmark_dependents(level_with_adjacency(k), changed, out);
  return true;
}

void Refiner::complete_subset(int k, std::vector<int>& children) const {
  if (k < 0 || k + 1 >= num_levels_built())
    throw ArgumentError("Refiner::complete_subset: step " + std::to_string(k) + " is out of range");
  if (!is_special_step(k)) catmark_complete(level_with_adjacency(k), children);
}

void Refiner::apply_subset(int k, Channel channel, std::span<const int> children, std::span<const double> src,
                           std::span<double> dst, int width) const {
  if (width <= 0) throw ArgumentError("Refiner::apply_subset: width must be positive");
  if (k < 0 || k + 1 >= num_levels_built())
    throw ArgumentError("Refiner::apply_subset: step " + std::to_string(k) + " is out of range");
  const size_t need_src = static_cast<size_t>(num_vertices(k)) * width;
  const size_t need_dst = static_cast<size_t>(num_vertices(k + 1)) * width;
  if (src.size() < need_src || dst.size() < need_dst)
    throw ArgumentError("Refiner::apply_subset: step " + std::to_string(k) + " needs " + std::to_string(need_src) +
                        " source and " + std::to_string(need_dst) + " destination values");
  for (int c : children)
    if (c < 0 || c >= num_vertices(k + 1))
      throw ArgumentError("Refiner::apply_subset: child " + std::to_string(c) + " is not a vertex of level " +
                          std::to_string(k + 1));
  const Step& s = steps_[k];
  if (s.special && factorised(*this, k, channel)) {
    const std::vector<double> ext = detail::centroid_sources(levels_[0], src.data(), width, width);
    apply_stencil_rows(s.tables.position, children, ext.data(), width, dst.data(), width, width, options_.threads);
  } else if (s.special) {
    apply_stencil_rows(channel == Channel::Position ? s.tables.position : s.tables.color, children, src.data(),
                       width, dst.data(), width, width, options_.threads);
  } else {
    if (k == 0 && control_solve_ && channel == Channel::Position)
      throw ArgumentError("Refiner::apply_subset: step 0 positions of catmull-clark with interpolate_positions "
                          "couple every vertex; use apply()");
    apply_catmark_subset(level_with_adjacency(k), s.catmark, children, src.data(), width, dst.data(), width, width,
                         options_.threads);
  }
}

bool Refiner::has_local_limit(int k, Channel channel) const {
  const int fc = uses_color_rules(channel) ? first_catmull_clark_level() : limit_level();
  if (k < 0 || k >= num_levels_built()) return false;
  if (k < fc) return false;
  const Level& L = level_with_adjacency(k);
  std::lock_guard<std::mutex> lock(local_mutex_);
  if (local_limit_.size() < levels_.size()) local_limit_.resize(levels_.size(), -1);
  if (local_limit_[k] < 0) local_limit_[k] = !has_semi_sharp_features(L) && !has_nonquad_dart(L) ? 1 : 0;
  return local_limit_[k] == 1;
}

void Refiner::limit_dependents(int k, std::span<const int> changed, std::vector<int>& out) const {
  surf2d::limit_dependents(level_with_adjacency(k), changed, out);
}

void Refiner::limit_subset(int k, Channel channel, std::span<const int> verts, std::span<const double> src,
                           std::span<double> dst, int width) const {
  if (width <= 0) throw ArgumentError("Refiner::limit_subset: width must be positive");
  if (!has_local_limit(k, channel))
    throw ArgumentError("Refiner::limit_subset: the limit of level " + std::to_string(k) +
                        " is not local (special steps or semi-sharp creases or corners); use limit()");
  const size_t need = static_cast<size_t>(num_vertices(k)) * width;
  if (src.size() < need || dst.size() < need)
    throw ArgumentError("Refiner::limit_subset: level " + std::to_string(k) + " needs " + std::to_string(need) +
                        " values");
  for (int v : verts)
    if (v < 0 || v >= num_vertices(k))
      throw ArgumentError("Refiner::limit_subset: " + std::to_string(v) + " is not a vertex of level " +
                          std::to_string(k));
  apply_limit_subset(level_with_adjacency(k), options_.corner_rule, verts, src.data(), width, dst.data(), width,
                     width, options_.threads);
}

}  // namespace surf2d
