#pragma once
// Folded faces of the viewer's result, kept up to date locally: after an edit
// only the faces that use a changed vertex are re-tested (plus a full pass
// when the majority orientation flips). The tests are gradmesh/folds.h's
// (OrientationVote, face_folds), so the answer always equals detect_folds()
// on the same data (tested). No OpenGL.
#include <set>
#include <span>
#include <vector>

#include "core/types.h"
#include "gradmesh/folds.h"

namespace surf2d::viewer {

class FoldTracker {
 public:
  /// Tests every face. O(faces).
  void reset(std::span<const Vec2> positions, std::span<const int> face_offsets, std::span<const int> face_vertices);
  /// Re-tests the faces that use a vertex of `changed` (any order, repeats
  /// allowed), found through the vertex -> face CSR (vert_face_offsets has
  /// num_vertices + 1 entries). O(faces around the changed vertices), or
  /// O(faces) when the majority orientation flips. Returns true when the fold
  /// set changed. Needs a reset() with the same topology before.
  bool update(std::span<const Vec2> positions, std::span<const int> face_offsets, std::span<const int> face_vertices,
              std::span<const int> vert_face_offsets, std::span<const int> vert_faces, std::span<const int> changed);
  /// Folded (flipped or degenerate) faces, ascending.
  const std::set<int>& folds() const { return folds_; }
  /// Majority orientation (+1 / -1) as gradmesh's majority_orientation().
  int orientation() const { return want_; }
  int num_faces() const { return static_cast<int>(area2_.size()); }

 private:
  bool test(std::span<const Vec2> positions, std::span<const int> face_offsets, std::span<const int> face_vertices,
            int f) const;
  void retest_all(std::span<const Vec2> positions, std::span<const int> face_offsets,
                  std::span<const int> face_vertices);

  std::vector<double> area2_;  ///< twice the signed area per face (NaN: unusable face)
  OrientationVote vote_;
  int want_ = 1;
  std::set<int> folds_;
  std::vector<int> stamp_;
  int generation_ = 0;
};

}  // namespace surf2d::viewer
