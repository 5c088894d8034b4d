// The rasteriser's sub-window (gradmesh/rasterize.h: RasterOptions::window):
// every pixel of a window has the bits of the same pixel of the whole image,
// values and coverage, on meshes with overlaps (the higher face wins), folds,
// thin triangles, n-gons, partial pixels and parts outside the image, for
// several tile sizes and thread counts; bad windows are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "gradmesh/rasterize.h"
#include "tests/gradmesh/plain_mesh.h"

namespace surf2d {
namespace {

using Soup = PlainMesh;

/// Adds a face of new vertices at `pts` with random values in [-2, 5).
void add_face(Soup& s, const std::vector<Vec2>& pts, std::mt19937& rng) {
  std::uniform_real_distribution<double> val(-2, 5);
  std::vector<int> ids;
  for (const Vec2& p : pts) {
    std::vector<double> v(s.channels);
    for (double& x : v) x = val(rng);
    ids.push_back(static_cast<int>(s.positions.size()));
    s.positions.push_back(p);
    s.values.insert(s.values.end(), v.begin(), v.end());
  }
  s.face_vertices.insert(s.face_vertices.end(), ids.begin(), ids.end());
  s.face_offsets.push_back(static_cast<int>(s.face_vertices.size()));
}

/// A strip of quads sharing vertices (a real mesh: interior edges, an
/// outline), bent back over itself (folds), plus loose overlapping
/// triangles, quads, thin slivers and pentagons, some reaching outside the
/// [0, W] x [0, H] image.
Soup soup(int W, int H, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-0.1 * W, 1.1 * W), uy(-0.1 * H, 1.1 * H), u01(0, 1), size(2, 40);
  Soup s;
  s.channels = 2;
  // the strip: two rows of vertices along a curve that turns back
  const int n = 40;
  const int first = 0;
  for (int i = 0; i <= n; ++i) {
    const double t = double(i) / n, a = 5.5 * t;
    const Vec2 c{0.5 * W + 0.35 * W * std::cos(a) * t, 0.5 * H + 0.35 * H * std::sin(a) * (1 - 0.5 * t)};
    for (int k = 0; k < 2; ++k) {
      s.positions.push_back({c.x + (k ? 9.3 : -7.1) * std::cos(a), c.y + (k ? 8.7 : -6.4) * std::sin(a)});
      s.values.push_back(u01(rng) * 3), s.values.push_back(u01(rng) - 0.5);
    }
  }
  for (int i = 0; i < n; ++i) {
    const int a = first + 2 * i;
    s.face_vertices.insert(s.face_vertices.end(), {a, a + 2, a + 3, a + 1});
    s.face_offsets.push_back(static_cast<int>(s.face_vertices.size()));
  }
  for (int f = 0; f < 60; ++f) {
    const Vec2 c{ux(rng), uy(rng)};
    const double r = size(rng);
    const int kind = f % 5;
    const int corners = kind == 3 ? 5 : kind == 2 ? 4 : 3;
    std::vector<Vec2> pts;
    for (int k = 0; k < corners; ++k) {
      const double a = 2 * M_PI * (k + 0.3 * u01(rng)) / corners;
      pts.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
    }
    if (kind == 4) pts = {c, {c.x + 3 * r, c.y + 0.05 * r}, {c.x + 2.9 * r, c.y + 0.11 * r}};  // a sliver
    if (kind == 1 && f % 2) std::swap(pts[0], pts[1]);  // the other orientation: folded
    add_face(s, pts, rng);
  }
  return s;
}

bool same_pixels(const ChannelImage& whole, const ChannelImage& part, std::string* where) {
  for (int y = 0; y < part.height; ++y)
    for (int x = 0; x < part.width; ++x) {
      const int X = part.x0 + x, Y = part.y0 + y;
      const float a = whole.coverage_at(X, Y), b = part.coverage_at(x, y);
      const bool values_equal = std::memcmp(whole.pixel(X, Y), part.pixel(x, y), sizeof(float) * whole.channels) == 0;
      if (std::memcmp(&a, &b, sizeof a) != 0 || !values_equal) {
        *where = "pixel (" + std::to_string(X) + ", " + std::to_string(Y) + ")";
        return false;
      }
    }
  return true;
}

TEST(RasterWindow, EveryWindowHasTheBitsOfTheWholeImage) {
  const int W = 211, H = 157;
  long long partial = 0, overlapped_windows = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Soup s = soup(W, H, seed);
    for (int tile : {8, 32, 64}) {
      RasterOptions o;
      o.view = {0, 0, double(W), double(H)};
      o.width = W, o.height = H;
      o.tile_size = tile;
      o.threads = seed % 2 ? 1 : 2;
      const ChannelImage whole = rasterize_channels(s.view(), o);
      for (float c : whole.coverage) partial += c > 0 && c < 1;
      std::mt19937 rng(seed * 100 + tile);
      for (int k = 0; k < 25; ++k) {
        RasterOptions w = o;
        std::uniform_int_distribution<int> ux(0, W - 1), uy(0, H - 1);
        int x0 = ux(rng), x1 = ux(rng), y0 = uy(rng), y1 = uy(rng);
        if (x0 > x1) std::swap(x0, x1);
        if (y0 > y1) std::swap(y0, y1);
        if (k == 0) x0 = 0, y0 = 0, x1 = W, y1 = H;              // the whole image as a window
        if (k == 1) x0 = W - 1, y0 = H - 1, x1 = W, y1 = H;      // the last pixel
        if (k == 2) x0 = tile - 1, x1 = tile + 1, y0 = 0, y1 = H;  // across a tile border
        w.window = {x0, y0, x1 + (k > 2), y1 + (k > 2)};
        w.threads = k % 2 ? 2 : 1;
        const ChannelImage part = rasterize_channels(s.view(), w);
        ASSERT_EQ(part.x0, w.window.x0);
        ASSERT_EQ(part.y0, w.window.y0);
        ASSERT_EQ(part.width, w.window.x1 - w.window.x0);
        ASSERT_EQ(part.height, w.window.y1 - w.window.y0);
        ASSERT_EQ(part.values.size(), std::size_t(part.width) * part.height * 2);
        std::string where;
        EXPECT_TRUE(same_pixels(whole, part, &where))
            << "seed " << seed << ", tile " << tile << ", window " << k << ": " << where;
        long long drawn = 0;
        for (float c : part.coverage) drawn += c > 0;
        overlapped_windows += drawn > 0;
      }
    }
  }
  // the meshes did exercise partial pixels, and most windows saw some mesh
  EXPECT_GT(partial, 1000);
  EXPECT_GT(overlapped_windows, 200);
}

TEST(RasterWindow, BadWindowsAreRefused) {
  const Soup s = soup(50, 40, 9);
  RasterOptions o;
  o.view = {0, 0, 50, 40};
  o.width = 50, o.height = 40;
  for (RasterOptions::Window w : {RasterOptions::Window{-1, 0, 10, 10}, RasterOptions::Window{0, 0, 51, 10},
                                  RasterOptions::Window{5, 5, 5, 10}, RasterOptions::Window{0, 30, 10, 41},
                                  RasterOptions::Window{8, 2, 3, 9}}) {
    o.window = w;
    try {
      rasterize_channels(s.view(), o);
      ADD_FAILURE() << "window " << w.x0 << " " << w.y0 << " " << w.x1 << " " << w.y1 << " accepted";
    } catch (const ArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find("0 <= x0 < x1 <= width"), std::string::npos) << e.what();
    }
  }
  // the colour paths draw whole images only
  Soup c = s;
  c.channels = 3;
  c.values.assign(c.positions.size() * 3, 0.5);
  o.window = {0, 0, 10, 10};
  EXPECT_THROW(rasterize(c.view(), ColorSpace::Linear, o), ArgumentError);
}

}  // namespace
}  // namespace surf2d
