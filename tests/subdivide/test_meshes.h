#pragma once
// Mesh generators shared by the subdivide tests.
#include <random>

#include "halfedge/mesh.h"
#include "halfedge/validate.h"

namespace surf2d::test {

/// nx x ny unit quads, vertex (i, j) at index j * (nx + 1) + i, colours from f.
template <class ColorFn>
Mesh grid(int nx, int ny, ColorFn color, double h = 1.0) {
  Mesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.add_vertex({i * h, j * h}, color(i, j));
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) m.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return m;
}

inline Color3 random_color(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.f, 1.f);
  return {u(rng), u(rng), u(rng)};
}

/// Jittered grid with random triangles, hexagons, octagons and holes.
/// Colours: random, or one of `palette` when non-empty. Validated; returns an
/// empty mesh when the random choices gave an invalid one (e.g. a bow-tie).
inline Mesh random_grid_mesh(std::mt19937& rng, int nx, int ny, const std::vector<Color3>& palette = {}) {
  std::uniform_real_distribution<double> u(0, 1);
  Mesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      Color3 c = palette.empty() ? random_color(rng) : palette[rng() % palette.size()];
      m.add_vertex({i + 0.4 * (u(rng) - 0.5), j + 0.4 * (u(rng) - 0.5)}, c);
    }
  auto v = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j) {
    int i = 0;
    while (i < nx) {
      const double r = u(rng);
      if (r < 0.06) {
        ++i;  // hole
      } else if (r < 0.2 && i + 1 < nx) {
        m.add_face({v(i, j), v(i + 1, j), v(i + 2, j), v(i + 2, j + 1), v(i + 1, j + 1), v(i, j + 1)});
        i += 2;
      } else if (r < 0.27 && i + 2 < nx) {
        m.add_face({v(i, j), v(i + 1, j), v(i + 2, j), v(i + 3, j), v(i + 3, j + 1), v(i + 2, j + 1),
                    v(i + 1, j + 1), v(i, j + 1)});
        i += 3;
      } else if (r < 0.45) {
        m.add_face({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
        m.add_face({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
        ++i;
      } else {
        m.add_face({v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
        ++i;
      }
    }
  }
  std::uniform_real_distribution<double> w(0.0, 1.0);
  for (int f = 0; f < m.num_faces(); ++f) {
    auto fv = m.face(f);
    for (size_t k = 0; k < fv.size(); ++k) m.set_weight(fv[k], fv[(k + 1) % fv.size()], w(rng));
  }
  if (m.num_faces() == 0) return Mesh{};
  try {
    validate(m, "random");
  } catch (const Error&) {
    return Mesh{};
  }
  return m;
}

/// A fan of k ring vertices around a centre, consecutive triangles merged into
/// polygons of 3..9 sides; the ring may be closed (interior centre of valence
/// up to k) or open (boundary centre).
inline Mesh random_fan_mesh(std::mt19937& rng, const std::vector<Color3>& palette = {}) {
  std::uniform_int_distribution<int> kd(6, 20);
  const int k = kd(rng);
  const bool closed = rng() % 2 == 0;
  Mesh m;
  auto col = [&] { return palette.empty() ? random_color(rng) : palette[rng() % palette.size()]; };
  m.add_vertex({0, 0}, col());
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < k; ++i) {
    const double a = 2 * M_PI * (i + 0.3 * (u(rng) - 0.5)) / k;
    const double r = 1.0 + 0.3 * u(rng);
    m.add_vertex({r * std::cos(a), r * std::sin(a)}, col());
  }
  const int segs = closed ? k : k - 1;
  int i = 0;
  const int maxspan = std::max(1, std::min(7, (k - 1) / 2));
  while (i < segs) {
    int span = 1 + static_cast<int>(rng() % maxspan);
    span = std::min(span, segs - i);
    if (closed && span == segs) span = segs - 1;
    std::vector<int> f{0};
    for (int s = 0; s <= span; ++s) f.push_back(1 + (i + s) % k);
    m.add_face(std::span<const int>(f.data(), f.size()));
    i += span;
  }
  std::uniform_real_distribution<double> w(0.0, 1.0);
  for (int f = 0; f < m.num_faces(); ++f) {
    auto fv = m.face(f);
    for (size_t q = 0; q < fv.size(); ++q) m.set_weight(fv[q], fv[(q + 1) % fv.size()], w(rng));
  }
  try {
    validate(m, "fan");
  } catch (const Error&) {
    return Mesh{};
  }
  return m;
}

}  // namespace surf2d::test
