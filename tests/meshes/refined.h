#pragma once
// Hand-built refined meshes for the rasteriser and fold tests (part of the
// test mesh library, meshes.h).
#include <array>
#include <cmath>
#include <initializer_list>

#include "core/color.h"
#include "subdivide/refine.h"

namespace surf2d::test {

inline int add_vertex(RefinedMesh& m, Vec2 p, std::array<double, 3> c) {
  m.positions.push_back(p);
  m.colors.push_back(c);
  return m.num_vertices() - 1;
}
inline void add_face(RefinedMesh& m, std::initializer_list<int> vs) {
  m.face_vertices.insert(m.face_vertices.end(), vs.begin(), vs.end());
  m.face_offsets.push_back(static_cast<int>(m.face_vertices.size()));
}

/// Unit square [0,1]^2 as two triangles (0 1 2), (0 2 3) with vertices
/// (0,0) (1,0) (1,1) (0,1) and the given sRGB colours converted to `space`.
inline RefinedMesh unit_square(ColorSpace space, const Color3 (&srgb)[4]) {
  RefinedMesh m;
  m.space = space;
  const Vec2 p[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 4; ++i) add_vertex(m, p[i], srgb_to_working(srgb[i], space));
  add_face(m, {0, 1, 2});
  add_face(m, {0, 2, 3});
  m.num_control_vertices = 4;
  return m;
}

/// Axis-aligned rectangle as one quad, constant colour.
inline RefinedMesh rectangle(double x0, double y0, double x1, double y1, std::array<double, 3> c = {0.2, 0.4, 0.6},
                             ColorSpace space = ColorSpace::SRGB) {
  RefinedMesh m;
  m.space = space;
  add_vertex(m, {x0, y0}, c);
  add_vertex(m, {x1, y0}, c);
  add_vertex(m, {x1, y1}, c);
  add_vertex(m, {x0, y1}, c);
  add_face(m, {0, 1, 2, 3});
  return m;
}

/// An n x n grid of quads over [x0, x0 + size]^2, rotated by `angle` about its
/// centre, with colour f(u, v) at parameter (u, v) in [0,1]^2.
template <class F>
RefinedMesh refined_grid(int n, double x0, double y0, double size, double angle, ColorSpace space, F color) {
  RefinedMesh m;
  m.space = space;
  const double cx = x0 + size / 2, cy = y0 + size / 2, c = std::cos(angle), s = std::sin(angle);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double u = static_cast<double>(i) / n, v = static_cast<double>(j) / n;
      const double x = x0 + u * size - cx, y = y0 + v * size - cy;
      add_vertex(m, {cx + c * x - s * y, cy + s * x + c * y}, color(u, v));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      add_face(m, {a, a + 1, a + n + 2, a + n + 1});
    }
  return m;
}

}  // namespace surf2d::test
