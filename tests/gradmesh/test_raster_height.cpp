// The one-channel one-tile path (gradmesh/raster_height.h) against the
// general rasteriser (rasterize_channels()), bit for bit, on random meshes
// of small triangles like the shading surfaces' (and on wide, thin, folded,
// degenerate and non-manifold ones), and the cases it leaves to the general path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "core/errors.h"
#include "gradmesh/raster_height.h"
#include "gradmesh/rasterize.h"
#include "tests/gradmesh/plain_mesh.h"

namespace surf2d {
namespace {

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

struct MeshSpec {
  int nx = 20, ny = 12;     ///< grid cells
  double cell = 1.6;        ///< cell size in pixels
  double jitter = 0.3;      ///< of a cell
  double fold = 0.0;        ///< probability of a vertex thrown far (folds)
  double collapse = 0.0;    ///< probability of a vertex put onto its left neighbour (degenerate triangles)
  double triangles = 0.0;   ///< probability of a cell split into two triangle faces
  double holes = 0.0;       ///< probability of a cell left out (inner boundaries)
  double duplicates = 0.0;  ///< probability of a cell drawn twice (non-manifold edges)
  double sliver = 0.0;      ///< probability of a row squeezed to a sliver (thin triangles)
  bool reversed = false;    ///< clockwise faces
};

/// A jittered grid of quads in pixel units starting at (x0, y0), one random
/// height per vertex.
PlainMesh grid_mesh(const MeshSpec& sp, double x0, double y0, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1), jit(-sp.jitter, sp.jitter), val(-20, 35);
  PlainMesh m;
  m.channels = 1;
  std::vector<double> row_y(sp.ny + 1);
  double y = y0;
  for (int j = 0; j <= sp.ny; ++j) {
    row_y[j] = y;
    y += u(rng) < sp.sliver ? sp.cell * 0.01 : sp.cell;
  }
  for (int j = 0; j <= sp.ny; ++j)
    for (int i = 0; i <= sp.nx; ++i) {
      Vec2 p{x0 + i * sp.cell + jit(rng) * sp.cell, row_y[j] + jit(rng) * sp.cell};
      if (u(rng) < sp.fold) p = p + Vec2{(u(rng) - 0.5) * 6 * sp.cell, (u(rng) - 0.5) * 6 * sp.cell};
      if (i > 0 && u(rng) < sp.collapse) p = m.positions.back();
      m.positions.push_back(p);
      m.values.push_back(val(rng));
    }
  auto v = [&](int i, int j) { return j * (sp.nx + 1) + i; };
  for (int j = 0; j < sp.ny; ++j)
    for (int i = 0; i < sp.nx; ++i) {
      if (u(rng) < sp.holes) continue;
      const int a = v(i, j), b = v(i + 1, j), c = v(i + 1, j + 1), d = v(i, j + 1);
      const int copies = u(rng) < sp.duplicates ? 2 : 1;
      for (int k = 0; k < copies; ++k) {
        if (u(rng) < sp.triangles) {
          if (sp.reversed) m.add_face({a, c, b}), m.add_face({a, d, c});
          else m.add_face({a, b, c}), m.add_face({a, c, d});
        } else if (sp.reversed) {
          m.add_face({a, d, c, b});
        } else {
          m.add_face({a, b, c, d});
        }
      }
    }
  return m;
}

/// Pixel coordinates = mesh coordinates: view [0, W] x [0, H].
RasterOptions one_tile(int W, int H) {
  RasterOptions o;
  o.view = {0, 0, static_cast<double>(W), static_cast<double>(H)};
  o.width = W, o.height = H;
  o.tile_size = 128;
  o.threads = 1;
  return o;
}

/// The height path's image, or nothing (sizes 0) when it does not apply.
ChannelImage height_path(const RasterMesh& m, const RasterOptions& o) {
  ChannelImage out;
  std::vector<float> v(static_cast<size_t>(o.width) * o.height, 12345.0f), c(v.size(), -7.0f);
  if (!rasterize_height_tile(m, o, v.data(), c.data())) return out;
  out.width = o.width, out.height = o.height, out.channels = 1;
  out.values = std::move(v);
  out.coverage = std::move(c);
  return out;
}

struct Counts {
  int covered = 0, partial = 0;
};

Counts expect_same(const PlainMesh& pm, const RasterOptions& o, const char* what) {
  const RasterMesh m = pm.view();
  EXPECT_TRUE(height_tile_applies(m, o)) << what;
  const ChannelImage general = rasterize_channels(m, o);
  // (the SSE2 column pairs, then four columns per AVX2 step where the CPU has it)
  detail::allow_raster_height_avx2(false);
  const ChannelImage pairs = height_path(m, o);
  detail::allow_raster_height_avx2(true);
  const ChannelImage fast = height_path(m, o);
  EXPECT_TRUE(same_bits(pairs.coverage, general.coverage)) << what << " (SSE2)";
  EXPECT_TRUE(same_bits(pairs.values, general.values)) << what << " (SSE2)";
  EXPECT_EQ(fast.width, general.width) << what;
  EXPECT_TRUE(same_bits(fast.coverage, general.coverage)) << what;
  EXPECT_TRUE(same_bits(fast.values, general.values)) << what;
  Counts n;
  for (size_t i = 0; i < general.coverage.size() && i < fast.values.size(); ++i) {
    n.covered += general.coverage[i] > 0;
    n.partial += general.coverage[i] > 0 && general.coverage[i] < 1;
    if (fast.values[i] != general.values[i] || fast.coverage[i] != general.coverage[i]) {
      ADD_FAILURE() << what << ": pixel " << i % o.width << "," << i / o.width << " value " << fast.values[i]
                    << " vs " << general.values[i] << ", coverage " << fast.coverage[i] << " vs "
                    << general.coverage[i];
      break;
    }
  }
  return n;
}

TEST(RasterHeight, SmallTriangleMeshesEqualTheGeneralRasteriserBitForBit) {
  // Meshes of 2-3 px triangles like the shading surfaces', inside the image
  // and reaching past its sides, with folds, degenerate and thin
  // triangles, triangle faces, holes, doubled faces and clockwise faces.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> off(-6, 10);
  int covered = 0, partial = 0;
  for (int trial = 0; trial < 60; ++trial) {
    MeshSpec sp;
    sp.nx = 10 + trial % 23, sp.ny = 8 + trial % 17;
    sp.cell = 1.2 + 0.1 * (trial % 9);
    sp.jitter = trial % 4 == 0 ? 0.45 : 0.3;
    sp.fold = trial % 5 == 1 ? 0.03 : 0.0;
    sp.collapse = trial % 6 == 2 ? 0.05 : 0.0;
    sp.triangles = trial % 3 == 0 ? 0.3 : 0.0;
    sp.holes = trial % 7 == 3 ? 0.05 : 0.0;
    sp.duplicates = trial % 8 == 5 ? 0.03 : 0.0;
    sp.sliver = trial % 9 == 4 ? 0.1 : 0.0;
    sp.reversed = trial % 2 == 1;
    const PlainMesh m = grid_mesh(sp, off(rng), off(rng), 1000 + trial);
    const int W = 20 + (trial * 7) % 100, H = 16 + (trial * 11) % 112;
    const Counts n = expect_same(m, one_tile(W, H), "small triangles");
    covered += n.covered, partial += n.partial;
  }
  EXPECT_GT(covered, 20000);
  EXPECT_GT(partial, 2000);
}

TEST(RasterHeight, WideThinAndFoldedTrianglesEqualTheGeneralRasteriserBitForBit) {
  // Triangles 6 to 60 columns wide (the general path's row spans), slivers
  // (barycentric values), and a fold over half the mesh, in other views and
  // scales (the view maps mesh to pixel coordinates).
  for (int trial = 0; trial < 24; ++trial) {
    MeshSpec sp;
    sp.nx = 3 + trial % 5, sp.ny = 2 + trial % 4;
    sp.cell = 8 + 6 * (trial % 7);
    sp.jitter = 0.35;
    sp.fold = trial % 3 == 0 ? 0.15 : 0.0;
    sp.sliver = trial % 4 == 1 ? 0.3 : 0.0;
    sp.triangles = trial % 2 == 0 ? 0.5 : 0.0;
    sp.reversed = trial % 5 == 2;
    const PlainMesh m = grid_mesh(sp, -5.0 + trial, -3.0 + 0.5 * trial, 2000 + trial);
    RasterOptions o = one_tile(64 + trial, 128 - trial);
    o.view = {-1.25 + 0.1 * trial, -2.5, 70.5 + 2 * trial, 120.0};
    expect_same(m, o, "wide");
  }
}

TEST(RasterHeight, MeshesOfTheirOwnWindowEqualTheGeneralRasteriserBitForBit) {
  // The shading surfaces' case: the image is the pixel window of the mesh's
  // bounds in a larger picture (view = the window's part of the view).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    MeshSpec sp;
    sp.nx = 20 + trial / 2, sp.ny = 4;
    sp.cell = 0.0016 + 0.0001 * trial;  // mesh units: the picture's view is [0, 1] x [0, 1.25], 800 x 1000 px
    sp.jitter = 0.3;
    sp.fold = trial % 4 == 0 ? 0.02 : 0.0;
    const PlainMesh m = grid_mesh(sp, 0.1 + 0.5 * u(rng), 0.1 + 0.9 * u(rng), 3000 + trial);
    Box2 box;
    for (Vec2 p : m.positions) box.add(p);
    const double px = 1.0 / 800, py = 1.25 / 1000;
    const int c0 = static_cast<int>(std::floor(box.x0 / px)), c1 = static_cast<int>(std::floor(box.x1 / px)) + 1;
    const int r0 = static_cast<int>(std::floor(box.y0 / py)), r1 = static_cast<int>(std::floor(box.y1 / py)) + 1;
    RasterOptions o;
    o.view = {c0 * px, r0 * py, c1 * px, r1 * py};
    o.width = c1 - c0, o.height = r1 - r0;
    o.tile_size = 128;
    o.threads = 1;
    ASSERT_LE(o.width, 128);
    expect_same(m, o, "window");
  }
}

TEST(RasterHeight, LeavesEverythingElseToTheGeneralPath) {
  MeshSpec sp;
  const PlainMesh m = grid_mesh(sp, 2, 2, 5);
  const RasterOptions o = one_tile(40, 30);
  ASSERT_TRUE(height_tile_applies(m.view(), o));
  std::vector<float> v(40 * 30, 9.0f), c(40 * 30, 9.0f);
  auto untouched = [&] {
    for (size_t i = 0; i < v.size(); ++i)
      if (v[i] != 9.0f || c[i] != 9.0f) return false;
    return true;
  };
  {  // larger than a tile
    RasterOptions big = one_tile(129, 30);
    EXPECT_FALSE(height_tile_applies(m.view(), big));
    big = one_tile(40, 30);
    big.tile_size = 16;
    EXPECT_FALSE(rasterize_height_tile(m.view(), big, v.data(), c.data()));
  }
  {  // a sub-window
    RasterOptions w = o;
    w.window = {1, 1, 20, 20};
    EXPECT_FALSE(rasterize_height_tile(m.view(), w, v.data(), c.data()));
  }
  {  // two channels
    PlainMesh two = m;
    two.channels = 2;
    two.values.resize(two.values.size() * 2, 1.0);
    EXPECT_FALSE(rasterize_height_tile(two.view(), o, v.data(), c.data()));
  }
  {  // a non-finite position, a non-finite value
    PlainMesh bad = m;
    bad.positions[3].x = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(rasterize_height_tile(bad.view(), o, v.data(), c.data()));
    bad = m;
    bad.values[5] = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(rasterize_height_tile(bad.view(), o, v.data(), c.data()));
  }
  {  // a pentagon; a face with a vertex out of range
    PlainMesh five = m;
    five.add_face({0, 1, 2, 23, 22});
    EXPECT_FALSE(rasterize_height_tile(five.view(), o, v.data(), c.data()));
    PlainMesh out = m;
    out.add_face({0, 1, 100000});
    EXPECT_FALSE(rasterize_height_tile(out.view(), o, v.data(), c.data()));
    EXPECT_THROW(rasterize_channels(out.view(), o), ArgumentError);
  }
  EXPECT_TRUE(untouched());
  {  // bad options throw as the general path does
    RasterOptions bad = o;
    bad.view = {0, 0, 0, 10};
    EXPECT_THROW(rasterize_height_tile(m.view(), bad, v.data(), c.data()), ArgumentError);
  }
}

}  // namespace
}  // namespace surf2d
