#include "viewer/fold_tracker.h"

#include <algorithm>

#include "gradmesh/folds.h"

namespace surf2d::viewer {

bool FoldTracker::test(std::span<const Vec2> p, std::span<const int> fo, std::span<const int> fv, int f) const {
  return face_folds(p, fo, fv, f, area2_[f], want_);
}

void FoldTracker::retest_all(std::span<const Vec2> p, std::span<const int> fo, std::span<const int> fv) {
  folds_.clear();
  for (int f = 0; f < num_faces(); ++f)
    if (test(p, fo, fv, f)) folds_.insert(folds_.end(), f);
}

void FoldTracker::reset(std::span<const Vec2> p, std::span<const int> fo, std::span<const int> fv) {
  const int nf = fo.empty() ? 0 : static_cast<int>(fo.size()) - 1;
  area2_.assign(nf, 0.0);
  vote_ = OrientationVote{};
  for (int f = 0; f < nf; ++f) {
    const double a = face_area2(p, fo, fv, f);
    area2_[f] = a;
    vote_.add(a);
  }
  want_ = vote_.majority();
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
    const double a = face_area2(p, fo, fv, f);
    vote_.remove(area2_[f]);
    vote_.add(a);
    area2_[f] = a;
  }
  if (vote_.positive == vote_.negative) {  // the tie is decided by the total: sum it as detect_folds does
    OrientationVote fresh;
    for (double a : area2_) fresh.add(a);
    vote_.total = fresh.total;
  }
  const int want = vote_.majority();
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
