#include "distance/sparse_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/errors.h"
#include "distance/distance_field.h"

using namespace surf2d;
using namespace surf2d::distance;

namespace {

std::vector<Segment> circle(Vec2 c, double r, int n, int curve) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) p.push_back(c + Vec2{r * std::cos(2 * M_PI * i / n), r * std::sin(2 * M_PI * i / n)});
  return polyline_segments(p, true, curve, 0);
}

std::vector<Segment> scene() {
  std::vector<Segment> s = circle({150, 120}, 60, 90, 0);
  auto t = circle({420, 250}, 90, 120, 1);
  s.insert(s.end(), t.begin(), t.end());
  s.push_back({{20, 380}, {580, 300}, 2, 0, 0});  // a long open line
  return s;
}

}  // namespace

TEST(SparseField, AgreesWithDenseWithinBand) {
  const auto segs = scene();
  SparseFieldOptions o;
  o.band = 30;
  o.block = 64;
  const SparseDistanceField sf(segs, o);
  const Grid g{{0, 0}, 1.0, 600, 400};
  const DistanceField df = distance_transform(g, segs);
  long in_band = 0, equal = 0;
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      const double dd = df.distance_at(i, j);
      const double exact = segment_distance(segs[nearest_segment_brute_force(segs, g.centre(i, j))], g.centre(i, j));
      if (dd < o.band - 2) {
        ++in_band;
        const int l = sf.voxel_label(i, j);
        ASSERT_GE(l, 0) << i << "," << j;
        const double sd = sf.voxel_distance(i, j);
        EXPECT_NEAR(sd, segment_distance(segs[l], g.centre(i, j)), 1e-4);
        EXPECT_GE(sd, exact - 1e-4);
        EXPECT_LE(sd, exact + kLabelErrorBound + 1e-4);
        if (std::fabs(sd - dd) < 1e-4) ++equal;
      } else if (exact > o.band + 2) {
        EXPECT_EQ(sf.voxel_label(i, j), -1);
        EXPECT_EQ(sf.voxel_distance(i, j), float(o.band));
      }
    }
  EXPECT_GT(in_band, 50000);
  EXPECT_GT(equal, 0.99 * in_band);  // the rest differ by a near-tie label, within the bound
  // Continuous queries: same answers as the dense field inside the band, "far" outside.
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> ux(1, 599), uy(1, 399);
  int checked = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 p{ux(rng), uy(rng)};
    const double d = df.distance(p);
    if (d < o.band - 2) {
      EXPECT_NEAR(sf.distance(p), d, kLabelErrorBound + 1e-9);
      EXPECT_EQ(sf.side(p), df.side(p));
      ++checked;
    } else if (d > o.band + 3) {
      EXPECT_EQ(sf.label(p), -1);
      EXPECT_EQ(sf.distance(p), o.band);
    }
  }
  EXPECT_GT(checked, 300);
}

TEST(SparseField, SerialEqualsParallel) {
  SparseFieldOptions o;
  o.band = 20;
  o.block = 32;
  const SparseDistanceField a(scene(), o);
  o.parallel = false;
  const SparseDistanceField b(scene(), o);
  ASSERT_EQ(a.active_voxels(), b.active_voxels());
  for (int j = 0; j < 400; j += 3)
    for (int i = 0; i < 600; i += 3) {
      ASSERT_EQ(a.voxel_label(i, j), b.voxel_label(i, j));
      ASSERT_EQ(a.voxel_distance(i, j), b.voxel_distance(i, j));
    }
}

TEST(SparseField, HugeCanvasStaysSparse) {
  // Two curves on a 100k x 100k canvas: only the band around them is stored.
  auto segs = circle({50000, 50000}, 200, 256, 0);
  auto t = circle({90000, 12000}, 150, 200, 1);
  segs.insert(segs.end(), t.begin(), t.end());
  SparseFieldOptions o;
  o.band = 60;
  const SparseDistanceField f(segs, o);
  const double band_area = 2 * o.band * 2 * M_PI * (200 + 150);
  EXPECT_GT(double(f.active_voxels()), 0.8 * band_area);
  EXPECT_LT(double(f.active_voxels()), 1.3 * band_area);
  EXPECT_LT(f.memory_bytes(), std::size_t(64) << 20);
  EXPECT_NEAR(f.distance({50000, 50000 + 200 + 17.3}), 17.3, 0.01);  // polygon vs circle: sagitta < 0.02
  EXPECT_EQ(f.side({50000, 50000 + 217}), -1);  // outside a counter-clockwise curve is on its right
  EXPECT_EQ(f.side({50000, 50000 + 183}), 1);
  EXPECT_EQ(f.label({10, 10}), -1);
  EXPECT_EQ(f.distance({70000, 30000}), o.band);
  EXPECT_EQ(f.far_distance(), o.band);
}

TEST(SparseField, BadOptions) {
  SparseFieldOptions o;
  o.voxel = 0;
  EXPECT_THROW(SparseDistanceField(scene(), o), ArgumentError);
  std::vector<Segment> bad = {{{0, 0}, {INFINITY, 0}, 0, 0, 0}};
  EXPECT_THROW(SparseDistanceField(bad, {}), InputError);
}
