#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>

#include "core/color.h"
#include "core/errors.h"
#include "gradmesh/rasterize.h"
#include "tests/meshes/refined.h"

namespace surf2d {
namespace {

using test::add_face;
using test::add_vertex;

const Color3 kCorners[4] = {{0.9f, 0.1f, 0.1f}, {0.1f, 0.8f, 0.2f}, {0.1f, 0.2f, 0.9f}, {0.95f, 0.9f, 0.1f}};

std::array<double, 3> clamp_srgb(const std::array<double, 3>& working, ColorSpace space) {
  std::array<double, 3> s = working_to_srgb(working, space);
  for (double& v : s) v = std::clamp(v, 0.0, 1.0);
  return s;
}

// Reference colour of the unit square at p: barycentric mix of the WORKING
// colours in the triangle (0 1 2) or (0 2 3), then converted to sRGB.
std::array<double, 3> square_reference(Vec2 p, ColorSpace space) {
  std::array<double, 3> w[4];
  for (int i = 0; i < 4; ++i) w[i] = srgb_to_working(kCorners[i], space);
  double l[4] = {0, 0, 0, 0};
  if (p.x >= p.y) {  // triangle (0,0) (1,0) (1,1)
    l[0] = 1 - p.x, l[1] = p.x - p.y, l[2] = p.y;
  } else {  // triangle (0,0) (1,1) (0,1)
    l[0] = 1 - p.y, l[2] = p.x, l[3] = p.y - p.x;
  }
  std::array<double, 3> mix{0, 0, 0};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) mix[k] += l[i] * w[i][k];
  return clamp_srgb(mix, space);
}

class SquareInSpace : public ::testing::TestWithParam<ColorSpace> {};

TEST_P(SquareInSpace, InterpolatesInWorkingSpaceThenConverts) {
  const ColorSpace space = GetParam();
  const RefinedMesh m = test::unit_square(space, kCorners);
  RasterOptions o;
  o.view = {0, 0, 1, 1};
  o.width = o.height = 63;  // odd: pixel 31's centre is the square's centre
  const Image img = rasterize(m, o);
  double worst = 0;
  for (int r = 0; r < 63; ++r)
    for (int c = 0; c < 63; ++c) {
      const auto px = img.at(c, r);
      ASSERT_EQ(px[3], 1.0f) << c << "," << r;  // the square fills the view
      const auto ref = square_reference(pixel_center(o.view, 63, 63, c, r), space);
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(px[k] - ref[k]));
    }
  EXPECT_LT(worst, 2e-5);
  // Corner pixels carry (approximately) the corner colours; y grows downwards,
  // so pixel (0, 0) is at vertex (0, 0) and pixel (62, 62) at vertex (1, 1).
  // (The centres are 1/126 away from the corners; the sRGB encoding is steep
  // near 0, hence the loose bound.)
  const int corner_px[4][2] = {{0, 0}, {62, 0}, {62, 62}, {0, 62}};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(img.at(corner_px[i][0], corner_px[i][1])[k], kCorners[i][k], 0.06) << i;
  // The centre lies on the diagonal: the average of corners 0 and 2 in the
  // working space. In linear and Lab that differs from the sRGB average, so
  // converting before interpolating would fail here.
  const auto centre = img.at(31, 31);
  const auto w0 = srgb_to_working(kCorners[0], space), w2 = srgb_to_working(kCorners[2], space);
  const auto expect = clamp_srgb({(w0[0] + w2[0]) / 2, (w0[1] + w2[1]) / 2, (w0[2] + w2[2]) / 2}, space);
  double naive_gap = 0;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(centre[k], expect[k], 2e-5) << k;
    naive_gap = std::max(naive_gap, std::fabs(expect[k] - (kCorners[0][k] + kCorners[2][k]) / 2.0));
  }
  if (space != ColorSpace::SRGB) EXPECT_GT(naive_gap, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Spaces, SquareInSpace,
                         ::testing::Values(ColorSpace::SRGB, ColorSpace::Linear, ColorSpace::Lab),
                         [](const auto& info) { return to_string(info.param); });

TEST(Rasterize, OutsideTransparentInsideOpaque) {
  const RefinedMesh m = test::rectangle(2, 2, 6, 6);
  RasterOptions o;
  o.view = {0, 0, 8, 8};
  o.width = o.height = 8;
  const Image img = rasterize(m, o);
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < 8; ++c) {
      const bool inside = c >= 2 && c < 6 && r >= 2 && r < 6;
      const auto px = img.at(c, r);
      if (inside) {
        EXPECT_EQ(px[3], 1.0f);
        EXPECT_NEAR(px[0], 0.2f, 1e-6);
        EXPECT_NEAR(px[2], 0.6f, 1e-6);
      } else {
        EXPECT_EQ(px[0], 0.0f);
        EXPECT_EQ(px[1], 0.0f);
        EXPECT_EQ(px[2], 0.0f);
        EXPECT_EQ(px[3], 0.0f);
      }
    }
}

TEST(Rasterize, AlphaIsAreaCoverage) {
  // Left edge on the midline of pixel column 1, top edge on the midline of row 1.
  const RefinedMesh m = test::rectangle(1.5, 1.5, 4, 6);
  RasterOptions o;
  o.view = {0, 0, 8, 8};
  o.width = o.height = 8;
  const Image img = rasterize(m, o);
  EXPECT_EQ(img.at(1, 1)[3], 0.25f);
  for (int r = 2; r < 6; ++r) EXPECT_EQ(img.at(1, r)[3], 0.5f) << r;
  for (int c = 2; c < 4; ++c) EXPECT_EQ(img.at(c, 1)[3], 0.5f) << c;
  EXPECT_EQ(img.at(2, 2)[3], 1.0f);
  EXPECT_EQ(img.at(0, 3)[3], 0.0f);
  EXPECT_EQ(img.at(4, 3)[3], 0.0f);
  // Partially covered pixels whose centre is outside still carry the colour.
  EXPECT_NEAR(img.at(1, 3)[0], 0.2f, 1e-6);
  EXPECT_NEAR(img.at(1, 1)[1], 0.4f, 1e-6);
}

TEST(Rasterize, PartialPixelsTakeTheNearestMeshColor) {
  // Red ramps with x over [1.7, 4]; pixel column 1 (centre x = 1.5) is 30 %
  // covered and its centre lies outside: it gets the colour at x = 1.7.
  RefinedMesh m;
  m.space = ColorSpace::SRGB;
  add_vertex(m, {1.7, 1}, {0.17, 0, 0});
  add_vertex(m, {4, 1}, {0.4, 0, 0});
  add_vertex(m, {4, 6}, {0.4, 0, 0});
  add_vertex(m, {1.7, 6}, {0.17, 0, 0});
  add_face(m, {0, 1, 2, 3});
  RasterOptions o;
  o.view = {0, 0, 8, 8};
  o.width = o.height = 8;
  const Image img = rasterize(m, o);
  for (int r = 1; r < 6; ++r) {
    EXPECT_NEAR(img.at(1, r)[3], 0.3f, 1e-6) << r;
    EXPECT_NEAR(img.at(1, r)[0], 0.17f, 1e-6) << r;
    EXPECT_NEAR(img.at(2, r)[0], 0.25f, 1e-6) << r;  // centre inside: the ramp at x = 2.5
  }
}

double alpha_sum(const Image& img) {
  double s = 0;
  for (int r = 0; r < img.height; ++r)
    for (int c = 0; c < img.width; ++c) s += img.at(c, r)[3];
  return s;
}

TEST(Rasterize, AlphaSumIsAreaForRotatedPolygons) {
  // A rotated 10 x 10 grid (interior edges must cancel) ...
  const double size = 37.3, angle = 0.41;
  const RefinedMesh g = test::refined_grid(10, 20.2, 15.7, size, angle, ColorSpace::Lab,
                                   [](double u, double v) { return std::array<double, 3>{50 + 20 * u, 10 * v, -5}; });
  RasterOptions o;
  o.view = {0, 0, 80, 70};
  o.width = 160, o.height = 140;  // 2 pixels per unit
  o.tile_size = 16;
  const double px_area = size * size * 4;
  EXPECT_NEAR(alpha_sum(rasterize(g, o)), px_area, 1e-6 * px_area);

  // ... and a rotated heptagon (one face: centroid fan) with a heptagonal hole
  // of opposite orientation, as a ring of quads.
  RefinedMesh ring;
  ring.space = ColorSpace::SRGB;
  const int n = 7;
  const double cx = 41.3, cy = 33.9, R = 25.1, rin = 9.7;
  for (int i = 0; i < n; ++i) {
    const double t = 0.3 + 2 * M_PI * i / n;
    add_vertex(ring, {cx + R * std::cos(t), cy + R * std::sin(t)}, {0.5, 0.5, 0.5});
    add_vertex(ring, {cx + rin * std::cos(t), cy + rin * std::sin(t)}, {0.1, 0.2, 0.3});
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    add_face(ring, {2 * i, 2 * j, 2 * j + 1, 2 * i + 1});
  }
  const double poly = 0.5 * n * std::sin(2 * M_PI / n);
  const double ring_area = poly * (R * R - rin * rin) * 4;
  EXPECT_NEAR(alpha_sum(rasterize(ring, o)), ring_area, 1e-6 * ring_area);
  // The centre of the hole is transparent.
  const Vec2 hole = to_pixel(o.view, o.width, o.height, {cx, cy});
  EXPECT_EQ(rasterize(ring, o).at(static_cast<int>(hole.x), static_cast<int>(hole.y))[3], 0.0f);

  RefinedMesh hept;
  hept.space = ColorSpace::SRGB;
  for (int i = 0; i < n; ++i) {
    const double t = 0.3 + 2 * M_PI * i / n;
    add_vertex(hept, {cx + R * std::cos(t), cy + R * std::sin(t)}, {0.5, 0.5, 0.5});
  }
  add_face(hept, {6, 5, 4, 3, 2, 1, 0});  // clockwise: orientation does not matter
  const double hept_area = poly * R * R * 4;
  EXPECT_NEAR(alpha_sum(rasterize(hept, o)), hept_area, 1e-6 * hept_area);
}

TEST(Rasterize, NgonFanUsesCentroidColor) {
  RefinedMesh m;
  m.space = ColorSpace::Linear;
  const int n = 6;
  double avg[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    const std::array<double, 3> c{0.1 * i, 0.9 - 0.1 * i, (i % 2) * 0.5};
    add_vertex(m, {5 + 4 * std::cos(t), 5 + 4 * std::sin(t)}, c);
    for (int k = 0; k < 3; ++k) avg[k] += c[k] / n;
  }
  add_face(m, {0, 1, 2, 3, 4, 5});
  RasterOptions o;
  o.view = {0.5, 0.5, 9.5, 9.5};
  o.width = o.height = 9;   // pixel 4's centre is (5, 5), the centroid
  const Image img = rasterize(m, o);
  const auto px = img.at(4, 4);
  const auto ref = clamp_srgb({avg[0], avg[1], avg[2]}, ColorSpace::Linear);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(px[k], ref[k], 2e-5);
}

RefinedMesh perturbed_grid(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3), col(0, 1);
  RefinedMesh m = test::refined_grid(n, 0, 0, n, 0.2, ColorSpace::Lab, [&](double, double) {
    return srgb_to_working({static_cast<float>(col(rng)), static_cast<float>(col(rng)), static_cast<float>(col(rng))},
                           ColorSpace::Lab);
  });
  for (auto& p : m.positions) p = p + Vec2{jitter(rng) * 0.5, jitter(rng) * 0.5};
  return m;
}

// 331 x 257 (tiles of 16 that do not divide it), on one thread.
RasterOptions serial_options(const RefinedMesh& m) {
  RasterOptions o;
  o.view = default_view(m);
  o.width = 331, o.height = 257;
  o.tile_size = 16;
  o.threads = 1;
  return o;
}

TEST(Rasterize, SerialEqualsParallelBitForBit) {
  const RefinedMesh m = perturbed_grid(60, 7);
  RasterOptions o = serial_options(m);
  const Image a = rasterize(m, o);
  for (int threads : {0, 2, 3}) {  // all cores, and arenas of 2 and 3 threads
    o.threads = threads;
    const Image b = rasterize(m, o);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float))) << threads;
  }
  // The tile size does not change the picture either.
  o.tile_size = 64;
  const Image d = rasterize(m, o);
  EXPECT_EQ(0, std::memcmp(a.pixels.data(), d.pixels.data(), a.pixels.size() * sizeof(float)));
}

// The band loop's scratch is kept per thread between calls
// (detail/raster_tiles.h): whatever ran before on the thread -- another
// size and tile size, a render from inside a sink (the scratch is in use
// then), a sink that threw halfway -- the pixels stay the same.
TEST(Rasterize, ScratchKeptBetweenCallsChangesNoPixel) {
  const RefinedMesh m = perturbed_grid(60, 7);
  RasterOptions o = serial_options(m);
  const Image a = rasterize(m, o);
  auto same = [&](const Image& b) {
    return b.pixels.size() == a.pixels.size() &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
  };
  RasterOptions wide = o;
  wide.width = 977, wide.height = 100, wide.tile_size = 64;
  const Image w = rasterize(m, wide);
  EXPECT_GT(w.at(500, 50)[3], 0.0f);
  EXPECT_TRUE(same(rasterize(m, o)));

  // A render inside a sink, while this thread's scratch is in use.
  // The outer render's tiles are checked against rasterize_channels() too.
  const RasterMesh rm = raster_mesh(m);
  const ChannelImage ref = rasterize_channels(rm, wide);
  int tiles = 0, nested_same = 0;
  long long checked = 0, wrong = 0;
  rasterize_channel_tiles(rm, wide, [&](const ChannelTile& t) {
    if (tiles++ % 5 == 0) nested_same += same(rasterize(m, o)) ? 1 : -1000;
    for (int r = 0; r < t.h && t.y0 + r < wide.height; ++r)
      for (int c = 0; c < t.w && t.x0 + c < wide.width; ++c) {
        const float cov = t.coverage[r * t.coverage_stride + c];
        const bool drawn = t.drawn[r * t.w + c] != 0 && cov > 0;
        ++checked;
        if (cov != ref.coverage_at(t.x0 + c, t.y0 + r)) ++wrong;
        if (drawn && std::memcmp(t.values + (r * t.w + c) * 3, ref.pixel(t.x0 + c, t.y0 + r), 3 * sizeof(float)) != 0)
          ++wrong;
      }
  });
  EXPECT_GT(tiles, 0);
  EXPECT_EQ(nested_same, (tiles + 4) / 5);
  EXPECT_EQ(checked, static_cast<long long>(wide.width) * wide.height);
  EXPECT_EQ(wrong, 0);
  EXPECT_TRUE(same(rasterize(m, o)));

  // A sink that throws after the first tile (the band's coverage was taken).
  EXPECT_THROW(rasterize_channel_tiles(rm, wide, [](const ChannelTile&) { throw std::runtime_error("stop"); }),
               std::runtime_error);
  EXPECT_TRUE(same(rasterize(m, o)));
  const ChannelImage c1 = rasterize_channels(rm, o);
  RasterOptions two = o;
  two.threads = 2;
  const ChannelImage c2 = rasterize_channels(rm, two);
  EXPECT_EQ(c1.values, c2.values);
  EXPECT_EQ(c1.coverage, c2.coverage);
}

TEST(Rasterize, InteriorOfTriangulatedMeshHasNoCracks) {
  // Every pixel whose square lies well inside the jittered grid is opaque and
  // coloured (shared edges are evaluated identically by both triangles).
  const RefinedMesh m = perturbed_grid(40, 3);
  RasterOptions o;
  o.view = {5, 5, 30, 30};  // inside the mesh
  o.width = o.height = 400;
  const Image img = rasterize(m, o);
  for (int r = 0; r < img.height; ++r)
    for (int c = 0; c < img.width; ++c) ASSERT_EQ(img.at(c, r)[3], 1.0f) << c << "," << r;
}

TEST(Rasterize, ConstantColorRendersConstant) {
  RefinedMesh m = perturbed_grid(12, 11);
  for (auto& c : m.colors) c = {62.0, 21.0, -33.0};
  m.space = ColorSpace::Lab;
  RasterOptions o;
  o.view = default_view(m);
  o.width = 200, o.height = 180;
  const Image img = rasterize(m, o);
  const float* ref = nullptr;
  int partial = 0;
  for (int r = 0; r < img.height; ++r)
    for (int c = 0; c < img.width; ++c) {
      const float* p = img.pixel(c, r);
      if (p[3] == 0) continue;
      if (p[3] < 1) ++partial;
      if (!ref) ref = p;
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(p[k], ref[k], 2e-6) << c << "," << r;
    }
  ASSERT_NE(ref, nullptr);
  EXPECT_GT(partial, 100);  // the boundary pixels took part
}

TEST(Rasterize, LinearRampIsLinearAtAnyZoom) {
  // Red = x / 10 over [0,10]^2 in the sRGB working space.
  const RefinedMesh m = test::refined_grid(8, 0, 0, 10, 0.0, ColorSpace::SRGB,
                                   [](double u, double v) { return std::array<double, 3>{u, 0.5, v}; });
  for (const View& v : {View{-0.5, -0.5, 10.5, 10.5}, View{3.1, 2.2, 3.6, 2.5}, View{7.25, 1.0, 7.2501, 1.0001}}) {
    RasterOptions o;
    o.view = v;
    o.width = 200, o.height = 120;
    const Image img = rasterize(m, o);
    for (int r = 0; r < img.height; ++r)
      for (int c = 0; c < img.width; ++c) {
        const auto px = img.at(c, r);
        if (px[3] < 1) continue;
        const Vec2 p = pixel_center(v, o.width, o.height, c, r);
        ASSERT_NEAR(px[0], p.x / 10, 1.0 / 255) << c << "," << r;
        ASSERT_NEAR(px[2], p.y / 10, 1.0 / 255) << c << "," << r;
        ASSERT_NEAR(px[0], p.x / 10, 1e-5) << c << "," << r;  // much better than needed
      }
  }
}

TEST(Rasterize, ZoomReRendersTheVectors) {
  // A sub-window rendered at the same pixel size equals the matching region
  // of the full render (same pixel centres, evaluated from the mesh).
  const RefinedMesh m = perturbed_grid(20, 5);
  RasterOptions full;
  full.view = {0, 0, 20, 20};
  full.width = full.height = 400;
  const Image big = rasterize(m, full);
  RasterOptions sub;
  sub.view = {5, 7.5, 10, 12.5};  // pixels 100..199, 150..249 of the full render
  sub.width = sub.height = 100;
  const Image small = rasterize(m, sub);
  for (int r = 0; r < 100; ++r)
    for (int c = 0; c < 100; ++c)
      for (int k = 0; k < 4; ++k) ASSERT_NEAR(small.at(c, r)[k], big.at(c + 100, r + 150)[k], 1e-4) << c << "," << r;
}

TEST(Rasterize, HigherFaceIndexWinsWhereFacesOverlap) {
  RefinedMesh m;
  m.space = ColorSpace::SRGB;
  for (int f = 0; f < 2; ++f) {
    const std::array<double, 3> col = f == 0 ? std::array<double, 3>{1, 0, 0} : std::array<double, 3>{0, 0, 1};
    const double dx = f * 2.0;
    const int a = add_vertex(m, {1 + dx, 1}, col), b = add_vertex(m, {6 + dx, 1}, col),
              c = add_vertex(m, {6 + dx, 6}, col), d = add_vertex(m, {1 + dx, 6}, col);
    add_face(m, {a, b, c, d});
  }
  RasterOptions o;
  o.view = {0, 0, 10, 10};
  o.width = o.height = 10;
  const Image img = rasterize(m, o);
  EXPECT_NEAR(img.at(4, 3)[2], 1.0f, 1e-6);  // overlap: face 1 (blue)
  EXPECT_NEAR(img.at(4, 3)[0], 0.0f, 1e-6);
  EXPECT_EQ(img.at(4, 3)[3], 1.0f);  // winding 2 clamps to full coverage
  EXPECT_NEAR(img.at(1, 3)[0], 1.0f, 1e-6);  // face 0 only
  EXPECT_NEAR(img.at(7, 3)[2], 1.0f, 1e-6);  // face 1 only
}

TEST(Rasterize, RejectsBadInput) {
  RasterOptions o;
  o.view = {0, 0, 1, 1};
  o.width = o.height = 4;
  RefinedMesh two = test::rectangle(0, 0, 1, 1);
  two.face_vertices = {0, 1};
  two.face_offsets = {0, 2};
  EXPECT_THROW(rasterize(two, o), ArgumentError);
  RefinedMesh out_of_range = test::rectangle(0, 0, 1, 1);
  out_of_range.face_vertices[2] = 17;
  try {
    rasterize(out_of_range, o);
    FAIL() << "no throw";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 17"), std::string::npos) << e.what();
  }
  const RefinedMesh ok = test::rectangle(0, 0, 1, 1);
  RasterOptions bad = o;
  bad.width = 0;
  EXPECT_THROW(rasterize(ok, bad), ArgumentError);
  bad = o;
  bad.view = {1, 0, 0, 1};
  EXPECT_THROW(rasterize(ok, bad), ArgumentError);
  bad = o;
  bad.tile_size = 3;
  EXPECT_THROW(rasterize(ok, bad), ArgumentError);
  bad.tile_size = 48;  // not a power of two
  EXPECT_THROW(rasterize(ok, bad), ArgumentError);
  // Non-finite vertices: their faces are skipped, nothing crashes.
  RefinedMesh nan_mesh = test::rectangle(0, 0, 1, 1);
  nan_mesh.positions[1].x = std::nan("");
  const Image img = rasterize(nan_mesh, o);
  EXPECT_EQ(alpha_sum(img), 0.0);
}

TEST(Rasterize, MeshFarOutsideAndHugeZoom) {
  const RefinedMesh m = test::rectangle(-1e6, -1e6, 1e6, 1e6);
  RasterOptions o;
  o.view = {-0.5, -0.5, 0.5, 0.5};
  o.width = o.height = 32;
  const Image in = rasterize(m, o);
  EXPECT_EQ(alpha_sum(in), 32.0 * 32.0);
  o.view = {5e6, 5e6, 5e6 + 1, 5e6 + 1};
  EXPECT_EQ(alpha_sum(rasterize(m, o)), 0.0);
}

}  // namespace
}  // namespace surf2d
