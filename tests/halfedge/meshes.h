#pragma once
// Test meshes shared by the halfedge tests.
#include <algorithm>
#include <numeric>
#include <random>

#include "halfedge/mesh.h"

namespace surf2d::test {

/// A disc of 12 vertices and 6 faces: three quads, a pentagon, two triangles,
/// counter-clockwise. Colours mix exact byte values and arbitrary floats.
inline Mesh irregular_mesh() {
  Mesh m;
  const Vec2 p[] = {{0, 0},   {1, 0},   {2, 0}, {0, 1},   {1, 1.2}, {2, 1},
                    {0, 2},   {1, 2},   {2, 2}, {3, 1},   {1.5, -1}, {1.5, 2.3}};
  for (int i = 0; i < 12; ++i) {
    const Color3 c = i % 2 ? Color3{static_cast<float>(i / 255.0), 1.0f, 0.0f}
                           : Color3{0.1f * i / 1.3f, 0.333333f, 1.0f / (i + 3)};
    m.add_vertex({p[i].x + 0.1 / 3, p[i].y * (1.0 + 1e-9)}, c);
  }
  m.add_face({0, 1, 4, 3});
  m.add_face({1, 2, 5, 4});
  m.add_face({3, 4, 7, 6});
  m.add_face({4, 5, 8, 11, 7});
  m.add_face({2, 9, 5});
  m.add_face({1, 10, 2});
  return m;
}

/// nx x ny grid of unit quads (optionally split into triangles at random),
/// jittered, with vertices, faces and face start corners shuffled.
inline Mesh random_grid(std::mt19937& rng, int nx, int ny, bool split, bool clockwise) {
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  std::uniform_real_distribution<float> col(0, 1);
  const int nv = (nx + 1) * (ny + 1);
  std::vector<int> perm(nv);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  Mesh m;
  m.positions.resize(nv);
  m.colors.resize(nv);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const int v = perm[j * (nx + 1) + i];
      m.positions[v] = {i + jitter(rng), j + jitter(rng)};
      m.colors[v] = {col(rng), col(rng), col(rng)};
    }
  std::vector<std::vector<int>> faces;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = perm[j * (nx + 1) + i], b = perm[j * (nx + 1) + i + 1];
      const int c = perm[(j + 1) * (nx + 1) + i + 1], d = perm[(j + 1) * (nx + 1) + i];
      if (split && rng() % 2) {
        faces.push_back({a, b, c});
        faces.push_back({a, c, d});
      } else {
        faces.push_back({a, b, c, d});
      }
    }
  std::shuffle(faces.begin(), faces.end(), rng);
  for (auto& f : faces) {
    std::rotate(f.begin(), f.begin() + rng() % f.size(), f.end());
    if (clockwise) std::reverse(f.begin(), f.end());
    m.add_face(std::span<const int>(f));
  }
  return m;
}

}  // namespace surf2d::test
