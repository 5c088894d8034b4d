// Generates the sample gradient meshes examples/*.gmesh.json through
// write_mesh(). The committed JSON files are the source of truth; this program
// documents how they were made and regenerates them:
//   surf2d_make_examples examples/
// Coordinates are SVG-like (y points down), roughly 0..400 units.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "halfedge/io.h"
#include "halfedge/mesh.h"
#include "halfedge/validate.h"

namespace {

using surf2d::Color3;
using surf2d::Mesh;
using surf2d::Vec2;
constexpr double kPi = std::numbers::pi;

/// HSV (h in degrees) -> sRGB-encoded colour.
Color3 hsv(double h, double s, double v) {
  h = std::fmod(std::fmod(h, 360.0) + 360.0, 360.0) / 60.0;
  const int i = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (i) {
    case 0: r = v; g = t; b = p; break;
    case 1: r = q; g = v; b = p; break;
    case 2: r = p; g = v; b = t; break;
    case 3: r = p; g = q; b = v; break;
    case 4: r = t; g = p; b = v; break;
    default: r = v; g = p; b = q; break;
  }
  return {static_cast<float>(r), static_cast<float>(g), static_cast<float>(b)};
}

Color3 rgb(int r, int g, int b) { return {r / 255.0f, g / 255.0f, b / 255.0f}; }

Color3 mix(Color3 a, Color3 b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  return {static_cast<float>(a[0] + (b[0] - a[0]) * t), static_cast<float>(a[1] + (b[1] - a[1]) * t),
          static_cast<float>(a[2] + (b[2] - a[2]) * t)};
}

Vec2 polar(Vec2 c, double r, double angle_deg) {
  const double a = angle_deg * kPi / 180.0;
  return {c.x + r * std::cos(a), c.y + r * std::sin(a)};
}

/// 1. A regular 4x4 grid of quads with bright colours (a diagonal rainbow and
///    a white centre); a few directional weights pull colours along edges.
Mesh grid() {
  Mesh m;
  const int n = 4;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      Color3 c = hsv(18.0 + 44.0 * (i + j), 0.95, 1.0);
      if (i == 2 && j == 2) c = rgb(255, 255, 255);
      m.add_vertex({40.0 + 80.0 * i, 40.0 + 80.0 * j}, c);
    }
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) m.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  // The white centre reaches further right and down, less far up and left.
  m.set_weight(id(2, 2), id(3, 2), 1.2);
  m.set_weight(id(3, 2), id(2, 2), 0.4);
  m.set_weight(id(2, 2), id(2, 3), 1.2);
  m.set_weight(id(2, 3), id(2, 2), 0.4);
  m.set_weight(id(2, 2), id(1, 2), 0.3);
  m.set_weight(id(2, 2), id(2, 1), 0.3);
  return m;
}

/// 2. An annulus: two rings of 16 quads around a hole.
Mesh annulus() {
  Mesh m;
  const int k = 16;
  const Vec2 c{200, 200};
  const double radii[3] = {70, 125, 185};
  for (int ring = 0; ring < 3; ++ring)
    for (int i = 0; i < k; ++i) {
      const double a = 360.0 * i / k;
      Color3 col;
      if (ring == 0) col = hsv(a + 40, 0.25, 1.0);
      else if (ring == 1) col = hsv(a, 0.9, 1.0);
      else col = hsv(a - 40, 0.85, 0.45);
      m.add_vertex(polar(c, radii[ring], a - 90), col);
    }
  for (int ring = 0; ring < 2; ++ring)
    for (int i = 0; i < k; ++i) {
      const int i1 = (i + 1) % k;
      m.add_face({ring * k + i, ring * k + i1, (ring + 1) * k + i1, (ring + 1) * k + i});
    }
  return m;
}

/// 3. A decagon face surrounded by ten quads (dissertation Figure 6.2, bottom).
Mesh decagon() {
  Mesh m;
  const int k = 10;
  const Vec2 c{200, 200};
  for (int i = 0; i < k; ++i)
    m.add_vertex(polar(c, 85, 36.0 * i - 90), i % 2 ? rgb(255, 236, 120) : rgb(255, 120, 60));
  for (int i = 0; i < k; ++i)
    m.add_vertex(polar(c, 185, 36.0 * i - 90), i % 2 ? rgb(40, 90, 200) : rgb(20, 160, 170));
  std::vector<int> centre;
  for (int i = 0; i < k; ++i) centre.push_back(i);
  m.add_face(centre);
  for (int i = 0; i < k; ++i) {
    const int i1 = (i + 1) % k;
    m.add_face({i1, i, k + i, k + i1});
  }
  return m;
}

/// 4. A 12-valent centre vertex: a pinwheel of twelve quads around it. The
///    centre's colour reaches further along the spokes (weight 1.1).
Mesh fan12() {
  Mesh m;
  const int k = 12;
  const Vec2 c{200, 200};
  const int centre = m.add_vertex(c, rgb(255, 255, 240));
  for (int i = 0; i < k; ++i)  // spokes
    m.add_vertex(polar(c, 110, 30.0 * i - 90), hsv(30.0 * i, 0.85, 1.0));
  for (int i = 0; i < k; ++i)  // outer vertices between spokes, pushed out and turned
    m.add_vertex(polar(c, 190, 30.0 * i - 90 + 20), hsv(30.0 * i + 15, 1.0, 0.55));
  for (int i = 0; i < k; ++i) {
    const int s0 = 1 + i, s1 = 1 + (i + 1) % k, o = 1 + k + i;
    m.add_face({centre, s0, o, s1});
    m.set_weight(centre, s0, 1.1);
    m.set_weight(s0, centre, 0.5);
  }
  return m;
}

/// 5. A concave outline: a five-pointed star of kite-shaped quads.
Mesh star() {
  Mesh m;
  const Vec2 c{200, 205};
  const int centre = m.add_vertex(c, rgb(255, 250, 205));
  for (int i = 0; i < 5; ++i) m.add_vertex(polar(c, 72, 72.0 * i - 90 + 36), rgb(255, 190, 40));  // inner corners
  for (int i = 0; i < 5; ++i) m.add_vertex(polar(c, 190, 72.0 * i - 90), rgb(230, 60, 20));       // tips
  for (int i = 0; i < 5; ++i) {
    // tip i lies between inner corners i-1 and i
    const int inner_prev = 1 + (i + 4) % 5, inner = 1 + i, tip = 6 + i;
    m.add_face({centre, inner_prev, tip, inner});
  }
  return m;
}

/// 6. Mixed face sizes: a pentagon, five quads and five triangles.
Mesh mixed() {
  Mesh m;
  const Vec2 c{200, 205};
  const int k = 5;
  for (int i = 0; i < k; ++i) m.add_vertex(polar(c, 70, 72.0 * i - 90), hsv(280 + 20 * i, 0.35, 1.0));   // p_i
  for (int i = 0; i < k; ++i) m.add_vertex(polar(c, 175, 72.0 * i - 90), hsv(72.0 * i, 0.9, 0.95));      // q_i
  for (int i = 0; i < k; ++i) m.add_vertex(polar(c, 190, 72.0 * i - 90 + 40), hsv(72.0 * i + 160, 0.8, 0.6));  // r_i
  auto p = [](int i) { return i % 5; };
  auto q = [](int i) { return 5 + i % 5; };
  auto r = [](int i) { return 10 + i % 5; };
  m.add_face({p(0), p(1), p(2), p(3), p(4)});
  for (int i = 0; i < k; ++i) {
    m.add_face({p(i + 1), p(i), q(i), r(i)});
    m.add_face({p(i + 1), r(i), q(i + 1)});
  }
  return m;
}

/// 7. Creases: three bright stripes on a blue ribbon; the left one is smooth,
///    the middle one a semi-sharp crease (1.5), the right one an infinitely
///    sharp crease. Small weights across the stripes make their profiles peaks.
Mesh creases() {
  Mesh m;
  const int nx = 8, ny = 3;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const bool stripe = i == 2 || i == 4 || i == 6;
      const double wave = 12.0 * std::sin(i * 0.8);
      Color3 col = stripe ? hsv(48 - 6 * j, 0.55, 1.0) : hsv(215 + 8 * j, 0.85, 0.55 + 0.07 * j);
      m.add_vertex({20.0 + 45.0 * i, 80.0 + 80.0 * j + wave}, col);
    }
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) m.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  // Narrow colour plateaus at the stripes (weight 0.1 across them) so the
  // profile across each stripe is a peak: rounded, firmer, or a sharp ridge.
  for (int j = 0; j <= ny; ++j)
    for (int i : {2, 4, 6}) {
      m.set_weight(id(i, j), id(i - 1, j), 0.1);
      m.set_weight(id(i, j), id(i + 1, j), 0.1);
    }
  for (int j = 0; j < ny; ++j) {
    m.set_sharpness(id(4, j), id(4, j + 1), 1.5);
    m.set_sharpness(id(6, j), id(6, j + 1), surf2d::kInfiniteSharpness);
  }
  return m;
}

/// 8. An L-shaped outline (concave corner) with a warm-to-cool gradient and
///    directional weights that keep the concave corner's colour tight.
Mesh lshape() {
  Mesh m;
  // A 4x4 vertex grid minus the top-right 2x2 block of vertices: an L of 5 quads.
  const double s = 110;
  auto col = [](int i, int j) { return hsv(345.0 - 25.0 * (i + (3 - j)), 0.75, 0.95); };
  std::vector<std::vector<int>> id(4, std::vector<int>(4, -1));
  for (int j = 0; j <= 3; ++j)
    for (int i = 0; i <= 3; ++i) {
      if (i >= 2 && j <= 1) continue;  // cut-out block (top right)
      id[i][j] = m.add_vertex({35.0 + s * i, 35.0 + s * j}, col(i, j));
    }
  // The L: the left column of cells and the bottom row; the concave corner is vertex (1, 2).
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      if (id[i][j] < 0 || id[i + 1][j] < 0 || id[i + 1][j + 1] < 0 || id[i][j + 1] < 0) continue;
      m.add_face({id[i][j], id[i + 1][j], id[i + 1][j + 1], id[i][j + 1]});
    }
  const int corner = id[1][2];
  m.colors[corner] = rgb(255, 245, 150);  // bright accent at the concave corner
  for (int to : {id[0][2], id[1][1], id[2][2], id[1][3]}) m.set_weight(corner, to, 0.35);
  return m;
}

/// 9. A flower: a polar mesh of 48 sectors and 6 rings (288 faces) whose
///    outer rings are shaped into eight petals by radius modulation; a green
///    heart, a yellow centre and pink petals with darker seams between them.
Mesh flower() {
  Mesh m;
  const Vec2 c{200, 200};
  const int sectors = 48, rings = 6, petals = 8;
  const double R = 190;
  const int centre = m.add_vertex(c, rgb(120, 150, 30));
  // Ring colours from the heart outwards, for the petal mid-line and the seam.
  const Color3 mid_line[rings] = {rgb(250, 215, 40), rgb(255, 185, 30), rgb(255, 235, 225),
                                  rgb(250, 160, 200), rgb(240, 95, 165), rgb(215, 40, 120)};
  const Color3 seam[rings] = {rgb(245, 200, 30), rgb(240, 150, 20), rgb(235, 190, 200),
                              rgb(215, 100, 160), rgb(185, 45, 120), rgb(140, 20, 85)};
  for (int ring = 1; ring <= rings; ++ring) {
    const double t = static_cast<double>(ring) / rings;
    for (int s = 0; s < sectors; ++s) {
      const double angle = 360.0 * s / sectors;
      const double phase = std::fmod(angle * petals / 360.0, 1.0);         // 0 at a seam, 0.5 mid-petal
      const double petal = std::pow(std::sin(kPi * phase), 0.8);           // 0 at seams, 1 mid-petal
      // Notches between the petals deepen linearly outwards from t = 0.35, which
      // keeps the radius increasing along every spoke (no inverted faces).
      const double depth = std::max(0.0, (t - 0.35) / 0.65);
      const double radius = R * (t - 0.42 * depth * (1.0 - petal));
      const Color3 col = mix(seam[ring - 1], mid_line[ring - 1], petal);
      m.add_vertex(polar(c, radius, angle - 90), col);
    }
  }
  auto id = [&](int ring, int s) { return 1 + (ring - 1) * sectors + (s % sectors); };
  for (int s = 0; s < sectors; ++s) m.add_face({centre, id(1, s), id(1, s + 1)});
  for (int ring = 1; ring < rings; ++ring)
    for (int s = 0; s < sectors; ++s) m.add_face({id(ring, s), id(ring + 1, s), id(ring + 1, s + 1), id(ring, s + 1)});
  // Semi-sharp seams between the petals in the outer rings.
  for (int p = 0; p < petals; ++p) {
    const int s = p * sectors / petals;
    for (int ring = 3; ring < rings; ++ring) m.set_sharpness(id(ring, s), id(ring + 1, s), 1.0);
  }
  return m;
}

struct Example {
  const char* name;
  std::function<Mesh()> make;
};

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : ".";
  const Example examples[] = {
      {"grid", grid},     {"annulus", annulus}, {"decagon", decagon}, {"fan12", fan12},     {"star", star},
      {"mixed", mixed},   {"creases", creases}, {"lshape", lshape},   {"flower", flower},
  };
  try {
    for (const auto& e : examples) {
      Mesh mesh = e.make();
      for (Vec2& p : mesh.positions) p = {std::round(p.x * 1000) / 1000, std::round(p.y * 1000) / 1000};
      surf2d::Warnings warnings;
      surf2d::validate(mesh, e.name, &warnings);
      for (const auto& w : warnings) std::fprintf(stderr, "%s: warning: %s\n", e.name, w.c_str());
      const auto path = dir / (std::string(e.name) + ".gmesh.json");
      surf2d::write_mesh(mesh, path);
      std::printf("%s: %d vertices, %d faces\n", path.string().c_str(), mesh.num_vertices(), mesh.num_faces());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "surf2d_make_examples: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
