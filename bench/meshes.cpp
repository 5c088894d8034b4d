#include "bench/meshes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "bench/harness.h"

#include <sys/resource.h>

namespace surf2d::bench {

void reset_peak_rss() {
  // Writing 5 to clear_refs resets VmHWM (Linux >= 4.0); harmless elsewhere.
  if (std::FILE* f = std::fopen("/proc/self/clear_refs", "w")) {
    std::fputs("5", f);
    std::fclose(f);
  }
}

double peak_rss_mib() {
  if (std::FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    long kib = -1;
    while (std::fgets(line, sizeof line, f))
      if (std::sscanf(line, "VmHWM: %ld kB", &kib) == 1) break;
    std::fclose(f);
    if (kib >= 0) return static_cast<double>(kib) / 1024.0;
  }
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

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

Color3 color_at(double u, double v, Rng& rng) {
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
      m.add_vertex(p, color_at(p.x / width, p.y / height, rng));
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

}  // namespace surf2d::bench
