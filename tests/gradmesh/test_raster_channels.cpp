// The N-channel rasteriser (gradmesh/rasterize.h: rasterize_channels) on
// plain polygon meshes: values are interpolated per channel independently,
// coverage equals the colour path's alpha, and the colour path is one use.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <random>
#include <vector>

#include "core/errors.h"
#include "gradmesh/rasterize.h"
#include "tests/gradmesh/plain_mesh.h"
#include "tests/meshes/transform.h"

namespace surf2d {
namespace {

/// A jittered n x n grid over [0, n]^2 with a mix of quads, triangles and a
/// hexagon row, `channels` random values per vertex in [lo, hi].
PlainMesh mixed_mesh(int n, int channels, unsigned seed, double lo = -3, double hi = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.25, 0.25), val(lo, hi);
  PlainMesh m;
  m.channels = channels;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      m.positions.push_back({i + jitter(rng), j + jitter(rng)});
      for (int c = 0; c < channels; ++c) m.values.push_back(val(rng));
    }
  auto v = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (j == n / 2 && i + 1 < n && i % 2 == 0) {  // a hexagon over two cells
        m.add_face({v(i, j), v(i + 1, j), v(i + 2, j), v(i + 2, j + 1), v(i + 1, j + 1), v(i, j + 1)});
        ++i;
      } else if ((i + j) % 3 == 0) {
        m.add_face({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
        m.add_face({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
      } else {
        m.add_face({v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
      }
    }
  return m;
}

RasterOptions options_for(int n, int w, int h) {
  RasterOptions o;
  o.view = {-0.7, -0.6, n + 0.5, n + 0.8};
  o.width = w, o.height = h;
  o.tile_size = 32;
  return o;
}

// Channel c of m on its own (a 1-channel mesh).
PlainMesh channel_of(const PlainMesh& m, int c) {
  PlainMesh one = m;
  one.channels = 1;
  one.values.clear();
  for (size_t v = 0; v < m.positions.size(); ++v) one.values.push_back(m.values[v * m.channels + c]);
  return one;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(RasterChannels, EachChannelIsIndependentOfTheOthers) {
  // Seven channels (the run-time width kernel) give, channel by channel, the
  // same bits as each channel rasterised alone (the 1-channel kernel).
  const PlainMesh m = mixed_mesh(12, 7, 3);
  const RasterOptions o = options_for(12, 97, 83);
  const ChannelImage all = rasterize_channels(m.view(), o);
  ASSERT_EQ(all.channels, 7);
  ASSERT_EQ(all.values.size(), 97u * 83u * 7u);
  for (int c = 0; c < 7; ++c) {
    const PlainMesh one = channel_of(m, c);
    const ChannelImage single = rasterize_channels(one.view(), o);
    ASSERT_TRUE(same_bits(single.coverage, all.coverage)) << c;
    for (size_t p = 0; p < single.coverage.size(); ++p)
      ASSERT_EQ(single.values[p], all.values[p * 7 + c]) << "channel " << c << " pixel " << p;
  }
}

TEST(RasterChannels, StrideSelectsChannelsOfAnInterleavedBuffer) {
  // Channels 2..4 of a width-6 buffer, viewed with stride 6, equal the same
  // values packed with stride 3.
  const PlainMesh wide = mixed_mesh(9, 6, 5);
  PlainMesh packed = wide;
  packed.channels = 3;
  packed.values.clear();
  for (size_t v = 0; v < wide.positions.size(); ++v)
    for (int c = 2; c < 5; ++c) packed.values.push_back(wide.values[v * 6 + c]);
  RasterMesh view = wide.view();
  view.values = wide.values.data() + 2;
  view.channels = 3;
  view.stride = 6;
  const RasterOptions o = options_for(9, 64, 70);
  const ChannelImage a = rasterize_channels(view, o), b = rasterize_channels(packed.view(), o);
  EXPECT_TRUE(same_bits(a.values, b.values));
  EXPECT_TRUE(same_bits(a.coverage, b.coverage));
}

TEST(RasterChannels, ColorPathIsTheThreeChannelResultConverted) {
  // In the sRGB working space with values inside [0,1] the conversion is the
  // identity, so the colour image is the 3-channel image bit for bit and its
  // alpha is the coverage.
  const PlainMesh m = mixed_mesh(10, 3, 9, 0.0, 1.0);
  const RasterOptions o = options_for(10, 120, 101);
  const ChannelImage ch = rasterize_channels(m.view(), o);
  const Image img = rasterize(m.view(), ColorSpace::SRGB, o);
  int covered = 0, partial = 0;
  for (int r = 0; r < o.height; ++r)
    for (int c = 0; c < o.width; ++c) {
      const float* px = img.pixel(c, r);
      const float* v = ch.pixel(c, r);
      ASSERT_EQ(px[3], ch.coverage_at(c, r)) << c << "," << r;
      for (int k = 0; k < 3; ++k) ASSERT_EQ(px[k], v[k]) << c << "," << r;
      covered += ch.coverage_at(c, r) > 0;
      partial += ch.coverage_at(c, r) > 0 && ch.coverage_at(c, r) < 1;
    }
  EXPECT_GT(covered, 9000);
  EXPECT_GT(partial, 300);
  // The RefinedMesh entry point is the same call on its colours.
  RefinedMesh rm;
  rm.space = ColorSpace::SRGB;
  rm.positions = m.positions;
  for (size_t v = 0; v < m.positions.size(); ++v)
    rm.colors.push_back({m.values[3 * v], m.values[3 * v + 1], m.values[3 * v + 2]});
  rm.face_offsets = m.face_offsets;
  rm.face_vertices = m.face_vertices;
  EXPECT_TRUE(same_bits(rasterize(rm, o).pixels, img.pixels));
}

TEST(RasterChannels, LinearHeightIsReproducedExactlyUpToFloatRounding) {
  // A height field h = 0.3 x - 1.7 y + 5 is linear on every triangle, so the
  // interpolated image equals it at every fully covered pixel centre.
  PlainMesh m = mixed_mesh(8, 1, 11);
  for (size_t v = 0; v < m.positions.size(); ++v) {
    // Hexagons are split around their centroid (vertex average): linear too.
    m.values[v] = 0.3 * m.positions[v].x - 1.7 * m.positions[v].y + 5;
  }
  const RasterOptions o = options_for(8, 150, 140);
  const ChannelImage img = rasterize_channels(m.view(), o);
  double worst = 0;
  int inside = 0;
  for (int r = 0; r < o.height; ++r)
    for (int c = 0; c < o.width; ++c) {
      if (img.coverage_at(c, r) < 1) continue;
      const Vec2 p = pixel_center(o.view, o.width, o.height, c, r);
      worst = std::max(worst, std::fabs(img.pixel(c, r)[0] - (0.3 * p.x - 1.7 * p.y + 5)));
      ++inside;
    }
  EXPECT_GT(inside, 10000);
  EXPECT_LT(worst, 1e-5);  // |h| <= 15: float rounding of the vertex values and weights
}

TEST(RasterChannels, UncoveredPixelsAreZeroAndSerialEqualsParallel) {
  const PlainMesh m = mixed_mesh(15, 2, 13);
  RasterOptions o = options_for(15, 211, 187);
  o.view = {-3, -4, 18, 17};  // the mesh does not fill the view
  o.threads = 1;
  const ChannelImage a = rasterize_channels(m.view(), o);
  o.threads = 0;
  const ChannelImage b = rasterize_channels(m.view(), o);
  o.threads = 3;
  o.tile_size = 128;
  const ChannelImage c = rasterize_channels(m.view(), o);
  EXPECT_TRUE(same_bits(a.values, b.values));
  EXPECT_TRUE(same_bits(a.coverage, b.coverage));
  EXPECT_TRUE(same_bits(a.values, c.values));
  EXPECT_TRUE(same_bits(a.coverage, c.coverage));
  int outside = 0;
  for (size_t p = 0; p < a.coverage.size(); ++p) {
    if (a.coverage[p] > 0) continue;
    ++outside;
    ASSERT_EQ(a.values[2 * p], 0.0f);
    ASSERT_EQ(a.values[2 * p + 1], 0.0f);
  }
  EXPECT_GT(outside, 5000);
}

TEST(RasterChannels, OneTileImagesEqualManyTilesBitForBit) {
  // An image no larger than a tile bins its triangles without per-tile
  // counts (the shading surfaces' windows): the same pixels as small tiles,
  // with the mesh reaching past every side of the image (triangles whose
  // box misses it are left out of the list, those near it kept for the
  // nearest-point pass) and with a sub-window.
  const PlainMesh m = mixed_mesh(15, 3, 29);
  for (const auto& view : {View{2.5, 3.5, 11.2, 9.8}, View{-3, -4, 18, 17}, View{-0.7, -0.6, 15.5, 15.8}}) {
    RasterOptions o = options_for(15, 97, 83);
    o.view = view;
    o.tile_size = 8;
    o.threads = 1;
    const ChannelImage many = rasterize_channels(m.view(), o);
    int covered = 0;
    for (float c : many.coverage) covered += c > 0;
    EXPECT_GT(covered, 1000);
    for (const int threads : {1, 2}) {
      o.tile_size = 128;
      o.threads = threads;
      const ChannelImage one = rasterize_channels(m.view(), o);
      EXPECT_TRUE(same_bits(one.values, many.values)) << threads;
      EXPECT_TRUE(same_bits(one.coverage, many.coverage)) << threads;
      o.window = {11, 7, 80, 60};
      const ChannelImage part = rasterize_channels(m.view(), o);
      o.window = {};
      for (int r = 0; r < part.height; ++r)
        for (int c = 0; c < part.width; ++c) {
          ASSERT_EQ(std::memcmp(part.pixel(c, r), many.pixel(11 + c, 7 + r), 3 * sizeof(float)), 0) << c << "," << r;
          ASSERT_EQ(part.coverage_at(c, r), many.coverage_at(11 + c, 7 + r));
        }
    }
  }
}

TEST(RasterChannels, ThreeChannelKernelEqualsTheOneChannelKernelOnRunsOfEveryLength) {
  // The 3-channel kernel (SSE2) writes runs of 4 or more pixels 4 at a time,
  // the last group ending at the run's end (overlapping the one before),
  // runs under 4 pixels as one masked group, and the pixels of triangles
  // under 6 columns wide (tested at every column) as one blended vector
  // each; the 1-channel kernel one value at a time. Channel by channel they agree bit for bit, on meshes
  // whose triangles are 1..~40 pixels wide (runs of every length and
  // remainder), in a view the mesh does not fill (pixels left alone stay 0).
  for (const int n : {6, 30, 90}) {
    const PlainMesh m = mixed_mesh(n, 3, 17 + n);
    RasterOptions o = options_for(n, 173, 149);
    o.view = {-2.0, -1.5, n + 1.7, n + 2.1};
    const ChannelImage all = rasterize_channels(m.view(), o);
    int partial_runs = 0;
    for (int c = 0; c < 3; ++c) {
      const PlainMesh one = channel_of(m, c);
      const ChannelImage single = rasterize_channels(one.view(), o);
      ASSERT_TRUE(same_bits(single.coverage, all.coverage)) << n << " " << c;
      for (size_t p = 0; p < single.coverage.size(); ++p) {
        ASSERT_EQ(single.values[p], all.values[p * 3 + c]) << n << ": channel " << c << " pixel " << p;
        if (all.coverage[p] == 0) ASSERT_EQ(all.values[p * 3 + c], 0.0f) << n << ": pixel " << p;
      }
    }
    for (size_t p = 0; p < all.coverage.size(); ++p) partial_runs += all.coverage[p] > 0 && all.coverage[p] < 1;
    EXPECT_GT(partial_runs, 100) << n;
  }
}

TEST(RasterChannels, ColorImageTilesWriteEveryPixelOfTheirOwn) {
  // rasterize() does not clear its image: each tile writes all of its
  // pixels. rasterize_into() an image pre-filled with garbage (NaN, 7, -0)
  // gives the same bits as into zeros and as rasterize(), whatever the tile
  // size and threads, for a mesh with holes that does not fill the view;
  // an image of another size is replaced.
  PlainMesh full = mixed_mesh(14, 3, 21, 0.0, 1.0), m = full;
  m.face_offsets = {0};
  m.face_vertices.clear();
  for (int f = 0; f + 1 < static_cast<int>(full.face_offsets.size()); ++f) {
    if (f % 7 == 3) continue;  // holes
    m.face_vertices.insert(m.face_vertices.end(), full.face_vertices.begin() + full.face_offsets[f],
                           full.face_vertices.begin() + full.face_offsets[f + 1]);
    m.face_offsets.push_back(static_cast<int>(m.face_vertices.size()));
  }
  for (const ColorSpace space : {ColorSpace::SRGB, ColorSpace::Lab}) {
    RasterOptions o = options_for(14, 203, 157);
    o.view = {-3, -2, 17, 16};
    o.threads = 1;
    const Image ref = rasterize(m.view(), space, o);
    int uncovered = 0, covered = 0;
    for (int r = 0; r < o.height; ++r)
      for (int c = 0; c < o.width; ++c) {
        const float* px = ref.pixel(c, r);
        if (px[3] == 0) {
          ++uncovered;
          for (int k = 0; k < 3; ++k) ASSERT_EQ(px[k], 0.0f) << c << "," << r;
        } else {
          ++covered;
        }
      }
    EXPECT_GT(uncovered, 10000);
    EXPECT_GT(covered, 10000);
    for (const int tile : {8, 32, 64})
      for (const int threads : {1, 2}) {
        o.tile_size = tile, o.threads = threads;
        Image zeros(o.width, o.height);
        rasterize_into(m.view(), space, o, zeros);
        Image garbage = Image::uninitialized(o.width, o.height, 1);
        const float junk[3] = {std::nanf(""), 7.0f, -0.0f};
        for (size_t i = 0; i < garbage.pixels.size(); ++i) garbage.pixels[i] = junk[i % 3];
        const float* before = garbage.pixels.data();
        rasterize_into(m.view(), space, o, garbage);
        EXPECT_EQ(garbage.pixels.data(), before) << "the image of the right size is reused";
        EXPECT_TRUE(same_bits(zeros.pixels, ref.pixels)) << tile << " " << threads;
        EXPECT_TRUE(same_bits(garbage.pixels, ref.pixels)) << tile << " " << threads;
      }
    Image other(5, 9);
    rasterize_into(m.view(), space, o, other);
    EXPECT_EQ(other.width, o.width);
    EXPECT_EQ(other.height, o.height);
    EXPECT_TRUE(same_bits(other.pixels, ref.pixels));
  }
}

TEST(RasterChannels, NgonCentroidTakesTheAverage) {
  PlainMesh m;
  m.channels = 2;
  const int n = 7;
  double avg[2] = {0, 0};
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    const double a = 10.0 * i, b = -3.0 + i * i;
    m.add_vertex({5 + 4 * std::cos(t), 5 + 4 * std::sin(t)}, {a, b});
    avg[0] += a / n, avg[1] += b / n;
  }
  m.add_face({0, 1, 2, 3, 4, 5, 6});
  RasterOptions o;
  o.view = {0.5, 0.5, 9.5, 9.5};
  o.width = o.height = 9;  // pixel 4's centre is (5, 5), the centroid
  const ChannelImage img = rasterize_channels(m.view(), o);
  EXPECT_FLOAT_EQ(img.pixel(4, 4)[0], static_cast<float>(avg[0]));
  EXPECT_FLOAT_EQ(img.pixel(4, 4)[1], static_cast<float>(avg[1]));
}

TEST(RasterChannels, NonFiniteValueHidesOnlyItsFaces) {
  PlainMesh m;
  m.channels = 1;
  m.add_vertex({0, 0}, {1});
  m.add_vertex({4, 0}, {1});
  m.add_vertex({4, 4}, {1});
  m.add_vertex({0, 4}, {1});
  m.add_vertex({8, 0}, {std::nan("")});
  m.add_vertex({8, 4}, {2});
  m.add_face({0, 1, 2, 3});
  m.add_face({1, 4, 5, 2});
  RasterOptions o;
  o.view = {0, 0, 8, 4};
  o.width = 8, o.height = 4;
  const ChannelImage img = rasterize_channels(m.view(), o);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 8; ++c) {
      EXPECT_EQ(img.coverage_at(c, r), c < 4 ? 1.0f : 0.0f) << c << "," << r;
      EXPECT_EQ(img.pixel(c, r)[0], c < 4 ? 1.0f : 0.0f) << c << "," << r;
    }
}

TEST(RasterChannels, ScaledAndTranslatedCopiesGiveTheSameImage) {
  // The mesh and the view placed together (scaled by 1e8, by 1e-8, moved far
  // from the origin) give the same image up to rounding: the pixel
  // coordinates are computed from differences to the view origin, so their
  // error is ~eps * (placed magnitude / pixel size) (~1e-8 pixel here).
  // Coverage then agrees to 1e-6; values (in [-3, 7]) to 1e-5 (float
  // interpolation; a pixel centre on a shared edge may switch triangles, but
  // the two interpolate the same value there).
  const PlainMesh m = mixed_mesh(12, 2, 21);
  const RasterOptions o = options_for(12, 113, 97);
  const ChannelImage ref = rasterize_channels(m.view(), o);
  for (const test::Placement& t : test::placements()) {
    PlainMesh moved = m;
    moved.positions = test::placed(m.positions, t);
    RasterOptions po = o;
    const Vec2 lo = t.apply({o.view.x0, o.view.y0}), hi = t.apply({o.view.x1, o.view.y1});
    po.view = {lo.x, lo.y, hi.x, hi.y};
    const ChannelImage img = rasterize_channels(moved.view(), po);
    double cov = 0, val = 0;
    size_t exact = 0;
    for (size_t p = 0; p < ref.coverage.size(); ++p) {
      cov = std::max(cov, static_cast<double>(std::fabs(ref.coverage[p] - img.coverage[p])));
      for (int c = 0; c < 2; ++c) val = std::max(val, static_cast<double>(std::fabs(ref.values[2 * p + c] - img.values[2 * p + c])));
      exact += ref.coverage[p] == img.coverage[p] && ref.values[2 * p] == img.values[2 * p] &&
               ref.values[2 * p + 1] == img.values[2 * p + 1];
    }
    EXPECT_LE(cov, 1e-6) << t.name;
    EXPECT_LE(val, 1e-5) << t.name;
    std::cout << "[ info ] " << t.name << ": coverage within " << cov << ", values within " << val << ", "
              << exact << " of " << ref.coverage.size() << " pixels identical\n";
  }
}

TEST(RasterChannels, RejectsBadInputNamingIt) {
  PlainMesh m = mixed_mesh(2, 2, 1);
  RasterOptions o = options_for(2, 8, 8);
  auto message = [&](const RasterMesh& view) -> std::string {
    try {
      rasterize_channels(view, o);
    } catch (const ArgumentError& e) {
      return e.what();
    }
    return "no throw";
  };
  RasterMesh v = m.view();
  v.channels = 0;
  EXPECT_NE(message(v).find("0 channels"), std::string::npos) << message(v);
  v.channels = kMaxRasterChannels + 1;
  EXPECT_NE(message(v).find("channels"), std::string::npos);
  v = m.view();
  v.stride = 1;
  EXPECT_NE(message(v).find("stride 1"), std::string::npos) << message(v);
  v = m.view();
  v.values = nullptr;
  EXPECT_NE(message(v).find("no values"), std::string::npos) << message(v);
  PlainMesh bad = m;
  bad.face_vertices[1] = 999;
  EXPECT_NE(message(bad.view()).find("vertex 999"), std::string::npos) << message(bad.view());
  EXPECT_NE(message(bad.view()).find("face 0"), std::string::npos) << message(bad.view());
  // A colour image needs exactly 3 channels.
  EXPECT_THROW(rasterize(m.view(), ColorSpace::Lab, o), ArgumentError);
}

}  // namespace
}  // namespace surf2d
