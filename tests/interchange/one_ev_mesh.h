#pragma once
// A quad mesh with one extraordinary vertex: five k x k parallelogram
// sectors around a valence-5 centre (every other interior vertex has valence
// 4), with a smooth sRGB colour, validated. For the per-face patch level tests.
#include <cmath>

#include "halfedge/mesh.h"
#include "halfedge/validate.h"
#include "subdivide/refine.h"

namespace surf2d::test {

inline Mesh one_extraordinary_vertex(int k = 6, double radius = 150) {
  Mesh m;
  m.space = ColorSpace::SRGB;
  const Vec2 centre{200, 200};
  auto dir = [](int s) {
    const double a = 2 * 3.14159265358979323846 * (s % 5) / 5;
    return Vec2{std::cos(a), std::sin(a)};
  };
  auto add = [&](Vec2 p) {
    const Color3 c{static_cast<float>(0.5 + 0.35 * std::sin(p.x / 40)), static_cast<float>(0.5 + 0.35 * std::cos(p.y / 32)),
                   static_cast<float>(0.5 + 0.3 * std::sin((p.x - p.y) / 50))};
    return m.add_vertex(p, c);
  };
  const int c = add(centre);
  std::vector<std::vector<int>> spoke(5, std::vector<int>(k + 1, c));
  for (int s = 0; s < 5; ++s)
    for (int i = 1; i <= k; ++i) spoke[s][i] = add(centre + (radius * i / k) * dir(s));
  for (int s = 0; s < 5; ++s) {
    std::vector<std::vector<int>> v(k + 1, std::vector<int>(k + 1, c));
    for (int i = 0; i <= k; ++i)
      for (int j = 0; j <= k; ++j)
        v[i][j] = j == 0   ? spoke[s][i]
                  : i == 0 ? spoke[(s + 1) % 5][j]
                           : add(centre + (radius * i / k) * dir(s) + (radius * j / k) * dir(s + 1));
    for (int j = 0; j < k; ++j)
      for (int i = 0; i < k; ++i) m.add_face({v[i][j], v[i + 1][j], v[i + 1][j + 1], v[i][j + 1]});
  }
  validate(m, "one extraordinary vertex");
  return m;
}

/// The scheme the tests export it with (level 0 is a patch level).
inline RefineOptions catmull_clark() {
  RefineOptions ro;
  ro.scheme = Scheme::CatmullClark;
  return ro;
}

}  // namespace surf2d::test
