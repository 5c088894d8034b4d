// Colour seams in the rasteriser (gradmesh/rasterize.h): a mesh whose two
// sides meet through different vertex copies (weld labels) has its seam
// pixels mixed by the exact area each side covers, and every other pixel is
// the point-sampled render's, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <vector>

#include "gradmesh/rasterize.h"
#include "tests/gradmesh/plain_mesh.h"

namespace surf2d {
namespace {

/// A two-valued mesh in pixel units over x in [2, 30], y in [2, 18]: four rows
/// of a quad left and a quad right of the seam x = seam(y), which is straight
/// between (seam(2), 2) and (seam(18), 18). Left vertices have the values
/// (1, 0), right ones (0, 1); the seam's vertices are copied, the right copies
/// welded to the left ones (a colour seam without a crease).
struct SeamMesh {
  PlainMesh mesh;
  std::vector<int> weld;
  RasterMesh view(bool welded = true) const {
    RasterMesh m = mesh.view();
    if (welded) m.weld = weld;
    return m;
  }
};

SeamMesh two_sided(double seam_top, double seam_bottom) {
  SeamMesh s;
  s.mesh.channels = 2;
  const double ys[5] = {2, 6, 10, 14, 18};
  int left_out[5], left_seam[5], right_seam[5], right_out[5];
  for (int j = 0; j < 5; ++j) {
    const double x = seam_top + (seam_bottom - seam_top) * (ys[j] - 2) / 16;
    left_out[j] = s.mesh.add_vertex({2, ys[j]}, {1, 0});
    left_seam[j] = s.mesh.add_vertex({x, ys[j]}, {1, 0});
    right_seam[j] = s.mesh.add_vertex({x, ys[j]}, {0, 1});
    right_out[j] = s.mesh.add_vertex({30, ys[j]}, {0, 1});
  }
  for (int j = 0; j < 4; ++j) {
    s.mesh.add_face({left_out[j], left_seam[j], left_seam[j + 1], left_out[j + 1]});
    s.mesh.add_face({right_seam[j], right_out[j], right_out[j + 1], right_seam[j + 1]});
  }
  for (int v = 0; v < static_cast<int>(s.mesh.positions.size()); ++v) s.weld.push_back(v);
  for (int j = 0; j < 5; ++j) s.weld[right_seam[j]] = left_seam[j];
  return s;
}

RasterOptions pixel_options(int tile = 64, int threads = 1) {
  RasterOptions o;
  o.view = {0, 0, 32, 20};  // one unit = one pixel
  o.width = 32, o.height = 20;
  o.tile_size = tile;
  o.threads = threads;
  return o;
}

bool same_bits(const ChannelImage& a, const ChannelImage& b) {
  return a.values.size() == b.values.size() && a.coverage == b.coverage &&
         std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(float)) == 0;
}

/// Checks the render of `mesh` against `left_area(col, row)`: the area of
/// pixel (col, row) left of the seam, computed by hand, or < 0 where the seam
/// does not cross the pixel. There the values must be (left, 1 - left);
/// elsewhere the point-sampled render's bits. Returns the pixels crossed.
int expect_mixed_on_seam_only(const SeamMesh& mesh, const std::function<double(int, int)>& left_area) {
  RasterOptions o = pixel_options();
  const ChannelImage mixed = rasterize_channels(mesh.view(), o);
  o.antialias_seams = false;
  const ChannelImage sampled = rasterize_channels(mesh.view(), o);
  EXPECT_EQ(mixed.coverage, sampled.coverage);  // the outline is the same
  int crossed = 0;
  for (int row = 0; row < 20; ++row)
    for (int col = 0; col < 32; ++col) {
      const float* p = mixed.pixel(col, row);
      const float* q = sampled.pixel(col, row);
      const double left = left_area(col, row);
      if (left < 0) {
        EXPECT_EQ(std::memcmp(p, q, 2 * sizeof(float)), 0) << "pixel " << col << ", " << row << " changed";
        continue;
      }
      ++crossed;
      EXPECT_EQ(mixed.coverage_at(col, row), 1.0f) << col << ", " << row;
      EXPECT_NEAR(p[0], left, 1e-6) << "pixel " << col << ", " << row;
      EXPECT_NEAR(p[1], 1 - left, 1e-6) << "pixel " << col << ", " << row;
      // The point sample is one side or the other.
      EXPECT_TRUE((q[0] == 1 && q[1] == 0) || (q[0] == 0 && q[1] == 1)) << col << ", " << row;
    }
  return crossed;
}

}  // namespace

// x = 10.25 from top to bottom: column 10 is a quarter left, three quarters right.
TEST(RasterSeams, AVerticalSeamMixesItsColumnByArea) {
  EXPECT_EQ(expect_mixed_on_seam_only(two_sided(10.25, 10.25),
                                      [](int col, int row) { return col == 10 && row >= 2 && row < 18 ? 0.25 : -1.0; }),
            16);
}

// x = 8.5 + y (slope 1): in row r the seam runs from (8.5 + r, r) to
// (9.5 + r, r + 1), cutting a triangle of legs 1/2 (area 1/8) off column
// 8 + r on its right and off column 9 + r on its left.
TEST(RasterSeams, ADiagonalSeamMixesEachPixelByTheAreaEachSideCovers) {
  EXPECT_EQ(expect_mixed_on_seam_only(two_sided(10.5, 26.5),
                                      [](int col, int row) {
                                        if (row < 2 || row >= 18) return -1.0;
                                        if (col == 8 + row) return 1 - 0.125;
                                        if (col == 9 + row) return 0.125;
                                        return -1.0;
                                      }),
            32);
}

// A seam along a column boundary (x = 10) crosses no pixel: nothing changes.
TEST(RasterSeams, ASeamOnPixelBoundariesChangesNothing) {
  EXPECT_EQ(expect_mixed_on_seam_only(two_sided(10, 10), [](int, int) { return -1.0; }), 0);
  // ... and in the render the two sides meet at column 10 (all right of it).
  const ChannelImage img = rasterize_channels(two_sided(10, 10).view(), pixel_options());
  EXPECT_EQ(img.pixel(9, 10)[0], 1.0f);
  EXPECT_EQ(img.pixel(10, 10)[1], 1.0f);
}

// Without weld labels the copies are two meshes with an outline each: no
// seam, the option changes nothing (meshes without seams render as before).
TEST(RasterSeams, MeshesWithoutWeldLabelsHaveNoSeams) {
  const SeamMesh s = two_sided(10.5, 26.5);
  RasterOptions o = pixel_options();
  const ChannelImage with = rasterize_channels(s.view(false), o);
  o.antialias_seams = false;
  EXPECT_TRUE(same_bits(with, rasterize_channels(s.view(false), o)));
  // (the welded mesh does change)
  EXPECT_FALSE(same_bits(rasterize_channels(s.view(true), o), rasterize_channels(s.view(true), pixel_options())));
}

// Tiles, threads and windows do not change a bit of the seam's pixels.
TEST(RasterSeams, SameBitsWhateverTheTilesThreadsAndWindow) {
  const SeamMesh s = two_sided(10.3, 25.9);
  const ChannelImage ref = rasterize_channels(s.view(), pixel_options(64, 1));
  for (int tile : {8, 16, 1024})
    for (int threads : {1, 0}) EXPECT_TRUE(same_bits(ref, rasterize_channels(s.view(), pixel_options(tile, threads))));
  RasterOptions o = pixel_options(8, 0);
  o.window = {9, 5, 23, 17};
  const ChannelImage part = rasterize_channels(s.view(), o);
  for (int row = 5; row < 17; ++row)
    for (int col = 9; col < 23; ++col) {
      EXPECT_EQ(std::memcmp(part.pixel(col - 9, row - 5), ref.pixel(col, row), 2 * sizeof(float)), 0) << col << ", "
                                                                                                         << row;
      EXPECT_EQ(part.coverage_at(col - 9, row - 5), ref.coverage_at(col, row));
    }
}

// On the outline the seam's pixels are mixed over their covered part only:
// a seam ending on the mesh's top side at y = 2.5 (half a row covered).
TEST(RasterSeams, OnTheOutlineTheMixIsOverTheCoveredPart) {
  SeamMesh s = two_sided(10.25, 10.25);
  for (Vec2& p : s.mesh.positions)
    if (p.y == 2) p.y = 2.5;
  const ChannelImage img = rasterize_channels(s.view(), pixel_options());
  EXPECT_FLOAT_EQ(img.coverage_at(10, 2), 0.5f);
  EXPECT_NEAR(img.pixel(10, 2)[0], 0.25, 1e-6);
  EXPECT_NEAR(img.pixel(10, 2)[1], 0.75, 1e-6);
}

}  // namespace surf2d
