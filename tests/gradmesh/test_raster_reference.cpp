// The rasteriser (gradmesh/rasterize.h) against a plain per-pixel reference:
// for every pixel centre, the highest-index triangle whose inclusive edge
// test holds (the edge functions written as the rasteriser documents them:
// canonical from the lower vertex index, negated for clockwise triangles)
// gives the value by its barycentric weights, in double. The rasteriser
// scan-converts row spans, tests exactly only near edges and interpolates
// each triangle's plane in float, so it must choose the same triangle at
// every centre (including centres exactly on edges and vertices) and agree
// in value to float rounding. Triangles have their own vertices with their
// own values, so a centre given to the wrong triangle shows as an error of
// order 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "gradmesh/rasterize.h"

namespace surf2d {
namespace {

struct Soup {
  std::vector<Vec2> positions;
  std::vector<double> values;  // one per vertex
  std::vector<int> face_offsets{0}, face_vertices;

  void add_triangle(Vec2 a, Vec2 b, Vec2 c, std::mt19937& rng) {
    std::uniform_real_distribution<double> val(-2, 5);
    for (Vec2 p : {a, b, c}) {
      face_vertices.push_back(static_cast<int>(positions.size()));
      positions.push_back(p);
      values.push_back(val(rng));
    }
    face_offsets.push_back(static_cast<int>(face_vertices.size()));
  }
  RasterMesh view() const {
    RasterMesh m;
    m.positions = positions;
    m.values = values.data();
    m.channels = 1;
    m.face_offsets = face_offsets;
    m.face_vertices = face_vertices;
    return m;
  }
};

// An n x n grid of unit cells, each split into two triangles (alternating
// diagonals), every other vertex jittered (the others stay on the lattice),
// plus `extra` random triangles on top (overlaps, folds, slivers).
Soup soup(int n, int extra, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3), pos(0, n);
  std::vector<Vec2> lattice;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool move = (i + 2 * j) % 3 == 0 && i > 0 && j > 0 && i < n && j < n;
      lattice.push_back({i + (move ? jitter(rng) : 0.0), j + (move ? jitter(rng) : 0.0)});
    }
  auto at = [&](int i, int j) { return lattice[j * (n + 1) + i]; };
  Soup s;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec2 a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if ((i + j) % 2 == 0) {
        s.add_triangle(a, b, c, rng);
        s.add_triangle(a, c, d, rng);
      } else {
        s.add_triangle(a, b, d, rng);
        s.add_triangle(b, c, d, rng);
      }
    }
  for (int k = 0; k < extra; ++k) {
    const Vec2 a{pos(rng), pos(rng)};
    if (k % 3 == 0)  // a sliver: the third point nearly on the first edge
      s.add_triangle(a, {a.x + 3, a.y + 1}, {a.x + 1.5, a.y + 0.5 + 0.01 * jitter(rng)}, rng);
    else
      s.add_triangle(a, {pos(rng), pos(rng)}, {pos(rng), pos(rng)}, rng);
  }
  return s;
}

struct Edge {
  double a, b, c;
};
Edge canonical_edge(Vec2 pi, Vec2 pj, int i, int j, double sign) {
  const bool flip = j < i;
  const Vec2 p = flip ? pj : pi, q = flip ? pi : pj;
  Edge e{-(q.y - p.y), q.x - p.x, 0};
  e.c = -(e.a * p.x + e.b * p.y);
  const double m = flip ? -sign : sign;
  return {e.a * m, e.b * m, e.c * m};
}

// Compares rasterize_channels() with the reference at every pixel whose
// centre lies in a triangle and whose coverage is positive; returns the
// number of such pixels.
int compare_with_reference(const Soup& s, const RasterOptions& o) {
  const ChannelImage img = rasterize_channels(s.view(), o);
  const double sx = o.width / (o.view.x1 - o.view.x0), sy = o.height / (o.view.y1 - o.view.y0);
  std::vector<Vec2> pix(s.positions.size());
  for (size_t v = 0; v < pix.size(); ++v)
    pix[v] = {(s.positions[v].x - o.view.x0) * sx, (s.positions[v].y - o.view.y0) * sy};
  const int ntri = static_cast<int>(s.face_offsets.size()) - 1;
  int compared = 0;
  double worst = 0;
  for (int r = 0; r < o.height; ++r)
    for (int col = 0; col < o.width; ++col) {
      const double x = col + 0.5, y = r + 0.5;
      double ref = 0;
      bool found = false;
      for (int t = 0; t < ntri; ++t) {
        const int* v = s.face_vertices.data() + 3 * t;
        const Vec2 a = pix[v[0]], b = pix[v[1]], c = pix[v[2]];
        const double area2 = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if (!(area2 != 0)) continue;
        const double sg = area2 < 0 ? -1.0 : 1.0;
        const Edge e0 = canonical_edge(b, c, v[1], v[2], sg), e1 = canonical_edge(c, a, v[2], v[0], sg),
                   e2 = canonical_edge(a, b, v[0], v[1], sg);
        const double w0 = e0.a * x + (e0.b * y + e0.c), w1 = e1.a * x + (e1.b * y + e1.c),
                     w2 = e2.a * x + (e2.b * y + e2.c);
        if (w0 < 0 || w1 < 0 || w2 < 0 || !(w0 + w1 + w2 > 0)) continue;
        const double sum = w0 + w1 + w2;
        ref = (w0 * static_cast<float>(s.values[v[0]]) + w1 * static_cast<float>(s.values[v[1]]) +
               w2 * static_cast<float>(s.values[v[2]])) / sum;
        found = true;
      }
      if (!found || !(img.coverage_at(col, r) > 0)) continue;
      ++compared;
      const double got = img.pixel(col, r)[0];
      worst = std::max(worst, std::fabs(got - ref));
      EXPECT_NEAR(got, ref, 2e-5) << "pixel " << col << "," << r;
      if (std::fabs(got - ref) > 2e-5) return compared;  // one report is enough
    }
  std::cout << "[ info ] " << compared << " pixels, largest difference " << worst << "\n";
  return compared;
}

TEST(RasterReference, SameTriangleAndValueAtEveryCentre) {
  // 4 pixels per unit with the lattice on pixel centres (x = 4 i + 1/2):
  // many centres lie exactly on edges and vertices.
  const int n = 12;
  const Soup s = soup(n, 20, 5);
  RasterOptions o;
  o.view = {-0.125, -0.125, n - 0.125 + 1, n - 0.125 + 1};
  o.width = o.height = 4 * (n + 1);
  o.tile_size = 16;
  EXPECT_GT(compare_with_reference(s, o), 1500);
  o.tile_size = 8;  // tile boundaries elsewhere, several threads: the same
  o.threads = 3;
  EXPECT_GT(compare_with_reference(s, o), 1500);
}

TEST(RasterReference, NarrowAndWideTrianglesAlike) {
  // Triangles whose box is under 6 columns are tested exactly at every column
  // (no row spans, no branches); wider ones by their spans. Cells of 1 to 9
  // pixels give both kinds (and tiles cutting wide ones into narrow pieces):
  // with 1, 2, 4 and 8 the lattice lies exactly on pixel centres (edges and
  // vertices through them); the others are offset (a lattice point a rounding
  // error off a centre row is outside by the bounding box but on the edge by
  // the rounded edge test, where this reference and the rasteriser differ).
  const int n = 8;
  const Soup s = soup(n, 10, 41);
  for (int px : {1, 2, 3, 4, 5, 6, 7, 8, 9}) {
    RasterOptions o;
    const bool exact = (px & (px - 1)) == 0;
    const double off = exact ? 0.5 / px : 0.37;
    o.view = {-off, -off, n + 1 - off, n + 1 - off};
    o.width = o.height = px * (n + 1);
    o.tile_size = px % 2 ? 8 : 32;
    EXPECT_GT(compare_with_reference(s, o), px * px * n * n / 2) << px << " pixels per cell";
  }
}

TEST(RasterReference, NonSquarePixelsAndOddSizes) {
  const int n = 9;
  const Soup s = soup(n, 12, 17);
  RasterOptions o;
  o.view = {-0.3, -0.7, n + 0.4, n + 0.2};
  o.width = 71, o.height = 113;
  o.tile_size = 32;
  EXPECT_GT(compare_with_reference(s, o), 5000);
}

TEST(RasterReference, DeepZoomWithVerticesFarOutside) {
  // A window of 1/500 of a unit: vertices lie ~1e4..1e5 pixels away and a few
  // edges cross the picture.
  const int n = 6;
  const Soup s = soup(n, 6, 29);
  RasterOptions o;
  o.view = {2.999, 3.0005, 3.001, 3.0025};
  o.width = 64, o.height = 64;
  o.tile_size = 16;
  EXPECT_GT(compare_with_reference(s, o), 3000);
}

}  // namespace
}  // namespace surf2d
