#include "viewer/fold_tracker.h"

#include <cmath>
#include <limits>

#include "core/face_triangles.h"
#include "core/geometry.h"

namespace surf2d::viewer {
namespace {

// As gradmesh/folds.cpp: twice the signed area; NaN for unusable faces.
double face_area2(std::span<const Vec2> p, std::span<const int> fo, std::span<const int> fv, int f) {
  const int b = fo[f], e = fo[f + 1];
  if (b < 0 || e > static_cast<int>(fv.size()) || e - b < 3) return std::numeric_limits<double>::quiet_NaN();
  for (int k = b; k < e; ++k)
    if (fv[k] < 0 || fv[k] >= static_cast<int>(p.size())) return std::numeric_limits<double>::quiet_NaN();
  return signed_area2(p, fv.subspan(b, e - b));
}

bool triangles_agree(std::span<const Vec2> p, std::span<const int> fo, std::span<const int> fv, int f, int want) {
  const int b = fo[f], n = fo[f + 1] - b;
  if (n == 3) return true;
  const int* v = fv.data() + b;
  Vec2 centroid{0, 0};
  if (n >= 5) {
    for (int k = 0; k < n; ++k) centroid = centroid + p[v[k]];
    centroid = (1.0 / n) * centroid;
  }
  for (int t = 0; t < face_triangle_count(n); ++t) {
    int slots[3];
    face_triangle_corners(n, t, slots);
    Vec2 q[3];
    for (int k = 0; k < 3; ++k) q[k] = slots[k] < 0 ? centroid : p[v[slots[k]]];
    if (sign_of(cross(q[1] - q[0], q[2] - q[0])) != want) return false;
  }
  return true;
}

}  // namespace

bool FoldTracker::test(std::span<const Vec2> p, std::span<const int> fo, std::span<const int> fv, int f) const {
  const double a = area2_[f];
  return sign_of(a) != want_ || !std::isfinite(a) || !triangles_agree(p, fo, fv, f, want_);
}

int FoldTracker::majority() const {
  if (pos_ != neg_) return pos_ > neg_ ? 1 : -1;
  return total_ < 0 ? -1 : 1;
}

void FoldTracker::retest_all(std::span<const Vec2> p, std::span<const int> fo, std::span<const int> fv) {
  folds_.clear();
  for (int f = 0; f < num_faces(); ++f)
    if (test(p, fo, fv, f)) folds_.insert(folds_.end(), f);
}

void FoldTracker::reset(std::span<const Vec2> p, std::span<const int> fo, std::span<const int> fv) {
  const int nf = fo.empty() ? 0 : static_cast<int>(fo.size()) - 1;
  area2_.assign(nf, 0.0);
  pos_ = neg_ = 0;
  total_ = 0;
  for (int f = 0; f < nf; ++f) {
    const double a = face_area2(p, fo, fv, f);
    area2_[f] = a;
    pos_ += a > 0;
    neg_ += a < 0;
    if (std::isfinite(a)) total_ += a;
  }
  want_ = majority();
  retest_all(p, fo, fv);
  stamp_.assign(nf, 0);
  generation_ = 0;
}

bool FoldTracker::update(std::span<const Vec2> p, std::span<const int> fo, std::span<const int> fv,
                         std::span<const int> vfo, std::span<const int> vf, std::span<const int> changed) {
  if (++generation_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    generation_ = 1;
  }
  std::vector<int> faces;
  for (int v : changed) {
    if (v < 0 || v + 1 >= static_cast<int>(vfo.size())) continue;
    for (int k = vfo[v]; k < vfo[v + 1]; ++k) {
      const int f = vf[k];
      if (f < 0 || f >= num_faces() || stamp_[f] == generation_) continue;
      stamp_[f] = generation_;
      faces.push_back(f);
    }
  }
  for (int f : faces) {
    const double old = area2_[f], a = face_area2(p, fo, fv, f);
    pos_ += (a > 0) - (old > 0);
    neg_ += (a < 0) - (old < 0);
    if (std::isfinite(old)) total_ -= old;
    if (std::isfinite(a)) total_ += a;
    area2_[f] = a;
  }
  if (pos_ == neg_) {  // the tie is decided by the total: sum it as detect_folds does
    total_ = 0;
    for (double a : area2_)
      if (std::isfinite(a)) total_ += a;
  }
  const int want = majority();
  if (want != want_) {
    want_ = want;
    const std::set<int> before = folds_;
    retest_all(p, fo, fv);
    return before != folds_;
  }
  bool any = false;
  for (int f : faces) {
    const bool folded = test(p, fo, fv, f);
    const bool was = folds_.count(f) > 0;
    if (folded == was) continue;
    any = true;
    if (folded)
      folds_.insert(f);
    else
      folds_.erase(f);
  }
  return any;
}

}  // namespace surf2d::viewer
