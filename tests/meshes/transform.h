#pragma once
// Scaled and translated copies of test inputs (part of the test mesh
// library, meshes.h), for the property tests that must hold at any scale and
// far from the origin (libigl's tests do the same on copies scaled by 1e8 and
// 1e-8): p -> scale * p + shift.
#include <array>
#include <string>
#include <vector>

#include "core/types.h"
#include "halfedge/mesh.h"
#include "subdivide/refine.h"

namespace surf2d::test {

struct Placement {
  double scale = 1;
  Vec2 shift{0, 0};
  std::string name;  ///< for test messages
  Vec2 apply(Vec2 p) const { return {scale * p.x + shift.x, scale * p.y + shift.y}; }
};

/// The placements the scale tests run: scaled by 1e8 and by 1e-8 about the
/// origin, and translated far from it (by (3e6, -7e6), where a unit step
/// keeps 30 of the 53 bits of a double).
inline const std::vector<Placement>& placements() {
  static const std::vector<Placement> p{
      {1e8, {0, 0}, "scaled by 1e8"}, {1e-8, {0, 0}, "scaled by 1e-8"}, {1, {3e6, -7e6}, "translated by (3e6, -7e6)"}};
  return p;
}

/// Scalings that are exact in binary (2^27 ~ 1.3e8 and 2^-27 ~ 7.5e-9): a
/// computation whose tolerances are all relative gives exactly the scaled
/// result, so any difference points to an absolute constant.
inline const std::vector<Placement>& exact_placements() {
  static const std::vector<Placement> p{{0x1p27, {0, 0}, "scaled by 2^27"}, {0x1p-27, {0, 0}, "scaled by 2^-27"}};
  return p;
}

inline Mesh placed(Mesh m, const Placement& t) {
  for (Vec2& p : m.positions) p = t.apply(p);
  return m;
}
inline RefinedMesh placed(RefinedMesh m, const Placement& t) {
  for (Vec2& p : m.positions) p = t.apply(p);
  return m;
}
inline std::vector<Vec2> placed(std::vector<Vec2> ps, const Placement& t) {
  for (Vec2& p : ps) p = t.apply(p);
  return ps;
}

}  // namespace surf2d::test
