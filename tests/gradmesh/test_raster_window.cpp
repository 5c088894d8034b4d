// The rasteriser's sub-window (gradmesh/rasterize.h: RasterOptions::window):
// every pixel of a window has the bits of the same pixel of the whole image,
// values and coverage, on meshes with overlaps (the higher face wins), folds,
// thin triangles, n-gons, partial pixels and parts outside the image, for
// several tile sizes and thread counts; the tiles handed to a sink
// (rasterize_channel_tiles()) carry the same bits; bad windows are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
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

TEST(RasterWindow, TheTilesHandedToASinkCarryRasterizeChannelsPixels) {
  // rasterize_channel_tiles(): every tile meeting the window is handed over
  // once, whole (aligned to the tile size, clipped to the image), and where
  // a pixel is drawn (drawn != 0, coverage > 0) its values and coverage are
  // rasterize_channels()'s bits; where it is not, rasterize_channels()
  // stores 0. For 1, 2, 3, 4 and 5 channels (the compiled counts and the
  // run-time one), with and without a window, on 1 and 2 threads.
  const int W = 211, H = 157;
  for (const int channels : {1, 2, 3, 4, 5}) {
    const Soup two = soup(W, H, 20 + static_cast<unsigned>(channels));
    Soup s = two;
    s.channels = channels;
    s.values.clear();
    for (std::size_t v = 0; v < two.positions.size(); ++v)
      for (int k = 0; k < channels; ++k) s.values.push_back(two.values[2 * v] * (k + 1) - two.values[2 * v + 1] * k);
    for (int k = 0; k < 4; ++k) {
      RasterOptions o;
      o.view = {0, 0, double(W), double(H)};
      o.width = W, o.height = H;
      o.tile_size = k % 2 ? 32 : 64;
      o.threads = k < 2 ? 1 : 2;
      if (k % 2) o.window = {17, 40, 150, 41 + 13 * k};
      const ChannelImage img = rasterize_channels(s.view(), o);
      const int wx0 = o.window.empty() ? 0 : o.window.x0, wy0 = o.window.empty() ? 0 : o.window.y0;
      const int wx1 = o.window.empty() ? W : o.window.x1, wy1 = o.window.empty() ? H : o.window.y1;
      std::vector<int> seen(std::size_t(W) * H, 0);
      std::vector<float> cov(std::size_t(W) * H, -1), val(std::size_t(W) * H * channels, -1);
      std::vector<std::pair<int, int>> tiles;
      std::mutex m;
      rasterize_channel_tiles(s.view(), o, [&](const ChannelTile& t) {
        {
          const std::lock_guard<std::mutex> lock(m);
          tiles.push_back({t.x0, t.y0});
          EXPECT_EQ(t.x0 % o.tile_size, 0);
          EXPECT_EQ(t.y0 % o.tile_size, 0);
          EXPECT_EQ(t.w, std::min(o.tile_size, W - t.x0));
          EXPECT_EQ(t.h, std::min(o.tile_size, H - t.y0));
          EXPECT_EQ(t.channels, channels);
        }
        for (int r = 0; r < t.h; ++r)
          for (int c = 0; c < t.w; ++c) {
            const std::size_t i = std::size_t(t.y0 + r) * W + (t.x0 + c), k2 = std::size_t(r) * t.w + c;
            ++seen[i];
            const float a = t.coverage[std::size_t(r) * t.coverage_stride + c];
            const bool on = t.drawn[k2] != 0 && a > 0;
            cov[i] = on ? a : 0;
            for (int j = 0; j < channels; ++j) val[i * channels + j] = on ? t.values[k2 * channels + j] : 0;
          }
      });
      // the tiles meeting the window, each once
      const int T = o.tile_size;
      const std::size_t want = std::size_t((wx1 + T - 1) / T - wx0 / T) * ((wy1 + T - 1) / T - wy0 / T);
      EXPECT_EQ(tiles.size(), want) << channels << " channels, case " << k;
      for (int y = wy0; y < wy1; ++y)
        for (int x = wx0; x < wx1; ++x) {
          const std::size_t i = std::size_t(y) * W + x;
          ASSERT_EQ(seen[i], 1) << channels << " channels, case " << k << ", pixel " << x << ", " << y;
          const int px = x - img.x0, py = y - img.y0;
          const float a = img.coverage_at(px, py);
          ASSERT_EQ(std::memcmp(&cov[i], &a, sizeof a), 0) << channels << " channels, case " << k << ", pixel " << x << ", " << y;
          ASSERT_EQ(std::memcmp(&val[i * channels], img.pixel(px, py), sizeof(float) * channels), 0)
              << channels << " channels, case " << k << ", pixel " << x << ", " << y;
        }
    }
  }
  // the checks of rasterize_channels()
  const Soup s = soup(50, 40, 9);
  RasterOptions o;
  o.view = {0, 0, 50, 40};
  o.width = 50, o.height = 40;
  o.window = {0, 0, 51, 10};
  EXPECT_THROW(rasterize_channel_tiles(s.view(), o, [](const ChannelTile&) {}), ArgumentError);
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
