#include "tests/meshes/meshes.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <span>

#include "core/errors.h"
#include "halfedge/validate.h"

namespace surf2d::test {

Color3 random_colour(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.f, 1.f);
  return {u(rng), u(rng), u(rng)};
}

Mesh irregular_disc() {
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

Mesh shuffled_grid(std::mt19937& rng, int nx, int ny, bool split, bool clockwise) {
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

Mesh random_grid_mesh(std::mt19937& rng, int nx, int ny, const std::vector<Color3>& palette) {
  std::uniform_real_distribution<double> u(0, 1);
  Mesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      Color3 c = palette.empty() ? random_colour(rng) : palette[rng() % palette.size()];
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

Mesh random_fan_mesh(std::mt19937& rng, const std::vector<Color3>& palette) {
  std::uniform_int_distribution<int> kd(6, 20);
  const int k = kd(rng);
  const bool closed = rng() % 2 == 0;
  Mesh m;
  auto col = [&] { return palette.empty() ? random_colour(rng) : palette[rng() % palette.size()]; };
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

void add_creases(Mesh& m) {
  int n = 0;
  const double s[] = {kInfiniteSharpness, 1.5, 0.5};
  for (int f = 0; f < m.num_faces(); ++f) {
    auto fv = m.face(f);
    for (size_t k = 0; k < fv.size(); ++k, ++n)
      if (n % 5 == 0)
        m.sharpness[{std::min(fv[k], fv[(k + 1) % fv.size()]), std::max(fv[k], fv[(k + 1) % fv.size()])}] =
            s[(n / 5) % 3];
  }
}

Mesh creased_grid(int nx, int ny, unsigned seed, bool creases) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Mesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      m.add_vertex({i + 0.3 * (u(rng) - 0.5), j + 0.3 * (u(rng) - 0.5)},
                   Color3{float(u(rng)), float(u(rng)), float(u(rng))});
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (i == nx - 1 && j == 0) {  // one pair of triangles: extraordinary vertices
        m.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        m.add_face({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        m.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  for (int f = 0; f < m.num_faces(); ++f) {
    auto fv = m.face(f);
    for (size_t k = 0; k < fv.size(); ++k) m.set_weight(fv[k], fv[(k + 1) % fv.size()], 0.3 + 0.7 * u(rng));
  }
  if (creases) {
    const int x = nx / 2;
    for (int j = 1; j < ny - 1; ++j) m.sharpness[{id(x, j), id(x, j + 1)}] = kInfiniteSharpness;
    const int y = ny / 2;
    for (int i = 1; i < nx - 1; ++i) m.sharpness[{id(i, y), id(i + 1, y)}] = i % 2 ? 1.5 : 0.5;
  }
  validate(m, "grid");
  return m;
}

// ---- benchmark meshes ---------------------------------------------------------

namespace {

// splitmix64: tiny, portable and deterministic across standard libraries.
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0,1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
};

Color3 colour_at(double u, double v, Rng& rng) {
  auto channel = [&](double phase) {
    double c = 0.5 + 0.35 * std::sin(6.0 * u + phase) * std::cos(5.0 * v - phase) + rng.uniform(-0.1, 0.1);
    return static_cast<float>(std::clamp(c, 0.0, 1.0));
  };
  return {channel(0.0), channel(2.1), channel(4.2)};
}

// (nx+1) x (ny+1) jittered vertices, row-major (index j*(nx+1)+i).
void add_grid_vertices(Mesh& m, int nx, int ny, double width, double height, Rng& rng) {
  double hx = width / nx, hy = height / ny;
  m.positions.reserve(static_cast<size_t>(nx + 1) * (ny + 1));
  m.colors.reserve(m.positions.capacity());
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      Vec2 p{(i + rng.uniform(-0.2, 0.2)) * hx, (j + rng.uniform(-0.2, 0.2)) * hy};
      m.add_vertex(p, colour_at(p.x / width, p.y / height, rng));
    }
}

}  // namespace

Mesh jittered_grid(int nx, int ny, double width, double height, std::uint64_t seed) {
  Rng rng{seed};
  Mesh m;
  add_grid_vertices(m, nx, ny, width, height, rng);
  auto v = [&](int i, int j) { return j * (nx + 1) + i; };
  m.face_offsets.reserve(static_cast<size_t>(nx) * ny + 1);
  m.face_vertices.reserve(static_cast<size_t>(nx) * ny * 4);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) m.add_face({v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
  return m;
}

Mesh irregular_mesh(int n, double width, std::uint64_t seed) {
  Rng rng{seed};
  Mesh grid;
  add_grid_vertices(grid, n, n, width, width, rng);
  auto v = [&](int i, int j) { return j * (n + 1) + i; };
  std::vector<char> used(static_cast<size_t>(n) * n, 0);
  auto cell = [&](int i, int j) -> char& { return used[static_cast<size_t>(j) * n + i]; };
  std::vector<std::vector<int>> faces;

  // Central 4x4 block -> a fan of 16 triangles around its middle vertex.
  int c0 = n / 2 - 2;
  for (int j = c0; j < c0 + 4; ++j)
    for (int i = c0; i < c0 + 4; ++i) cell(i, j) = 1;
  std::vector<int> loop;  // counter-clockwise boundary of the block
  for (int i = c0; i < c0 + 4; ++i) loop.push_back(v(i, c0));
  for (int j = c0; j < c0 + 4; ++j) loop.push_back(v(c0 + 4, j));
  for (int i = c0 + 4; i > c0; --i) loop.push_back(v(i, c0 + 4));
  for (int j = c0 + 4; j > c0; --j) loop.push_back(v(c0, j));
  int centre = v(c0 + 2, c0 + 2);
  for (size_t k = 0; k < loop.size(); ++k) faces.push_back({centre, loop[k], loop[(k + 1) % loop.size()]});

  // Merges start at column i of row j; never above another merge start (that
  // would leave an interior valence-2 vertex) nor in the first or last row
  // (boundary valence-2 vertex).
  std::vector<char> merge_prev(n, 0), merge_row(n, 0);
  for (int j = 0; j < n; ++j) {
    std::fill(merge_row.begin(), merge_row.end(), 0);
    for (int i = 0; i < n; ++i) {
      if (cell(i, j)) continue;
      double r = rng.uniform();
      bool can_merge = j > 0 && j < n - 1 && i + 1 < n && !cell(i + 1, j) && !merge_prev[i];
      cell(i, j) = 1;
      if (r < 0.08) {
        if ((i + j) % 2) {
          faces.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
          faces.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
        } else {
          faces.push_back({v(i, j), v(i + 1, j), v(i, j + 1)});
          faces.push_back({v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
        }
      } else if (r < 0.16 && can_merge) {
        cell(i + 1, j) = 1;
        merge_row[i] = 1;
        faces.push_back({v(i, j), v(i + 1, j), v(i + 2, j), v(i + 2, j + 1), v(i + 1, j + 1), v(i, j + 1)});
      } else if (r < 0.22 && can_merge) {
        cell(i + 1, j) = 1;
        merge_row[i] = 1;
        faces.push_back({v(i, j), v(i + 1, j), v(i + 2, j + 1), v(i + 1, j + 1), v(i, j + 1)});
        faces.push_back({v(i + 1, j), v(i + 2, j), v(i + 2, j + 1)});
      } else {
        faces.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
      }
    }
    std::swap(merge_prev, merge_row);
  }

  // Drop the vertices the fan left unreferenced and renumber.
  std::vector<int> remap(grid.positions.size(), -1);
  for (auto& f : faces)
    for (int x : f) remap[x] = 0;
  Mesh m;
  for (size_t k = 0; k < remap.size(); ++k)
    if (remap[k] == 0) remap[k] = m.add_vertex(grid.positions[k], grid.colors[k]);
  for (auto& f : faces) {
    for (int& x : f) x = remap[x];
    m.add_face(std::span<const int>(f.data(), f.size()));
  }
  return m;
}

std::string face_size_summary(const Mesh& m) {
  std::map<int, int> count;
  for (int f = 0; f < m.num_faces(); ++f) ++count[m.face_size(f)];
  std::string s;
  for (auto [size, c] : count) {
    if (!s.empty()) s += ' ';
    s += std::to_string(size) + "-gons:" + std::to_string(c);
  }
  return s;
}


Mesh smooth_grid(int n, double size, std::uint64_t seed) {
  Rng rng{seed};
  Mesh m;
  const double cell = size / n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool border = i == 0 || j == 0 || i == n || j == n;
      const double jx = border ? 0 : (rng.uniform() - 0.5) * 0.4 * cell;
      const double jy = border ? 0 : (rng.uniform() - 0.5) * 0.4 * cell;
      const double u = double(i) / n, v = double(j) / n;
      auto ch = [&](double phase) {
        return static_cast<float>(std::clamp(0.5 + 0.4 * std::sin(7 * u + phase) * std::cos(6 * v - phase), 0.0, 1.0));
      };
      m.add_vertex({i * cell + jx, j * cell + jy}, {ch(0), ch(2.1), ch(4.2)});
    }
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) m.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return m;
}

}  // namespace surf2d::test
