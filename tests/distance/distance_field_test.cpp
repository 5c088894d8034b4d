#include "distance/distance_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "halfedge/errors.h"

using namespace surf2d;
using namespace surf2d::distance;

namespace {

std::vector<Segment> random_segments(std::mt19937& rng, int n, double w, double h, double max_len) {
  std::uniform_real_distribution<double> ux(0, w), uy(0, h), ul(-max_len, max_len);
  std::vector<Segment> s;
  for (int i = 0; i < n; ++i) {
    const Vec2 a{ux(rng), uy(rng)};
    s.push_back({a, a + Vec2{ul(rng), ul(rng)}, i % 3, i % 2, i});
  }
  return s;
}

double second_gap(const std::vector<Segment>& segs, Vec2 p, int best) {
  const double d0 = segment_distance(segs[best], p);
  double d1 = INFINITY;
  for (std::size_t i = 0; i < segs.size(); ++i)
    if (int(i) != best) d1 = std::min(d1, segment_distance(segs[i], p));
  return d1 - d0;
}

}  // namespace

TEST(DistanceField, MatchesBruteForceWithinBound) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    const double pixel = trial % 2 ? 0.5 : 1.0;
    Grid g{{-3.0, 2.0}, pixel, 40 + 7 * trial, 33 + 5 * trial};
    const auto segs = random_segments(rng, 3 + trial, g.width * pixel, g.height * pixel, 15);
    std::vector<Segment> shifted = segs;
    for (auto& s : shifted) { s.a = s.a + g.origin; s.b = s.b + g.origin; }
    const DistanceField f = distance_transform(g, shifted);
    const DistanceField ref = distance_transform_brute_force(g, shifted);
    int checked_labels = 0;
    for (int j = 0; j < g.height; ++j)
      for (int i = 0; i < g.width; ++i) {
        const double d = f.distance_at(i, j), D = ref.distance_at(i, j);
        const int l = f.label_at(i, j);
        ASSERT_GE(l, 0);
        // Stored value is the exact distance to the labelled segment.
        EXPECT_NEAR(d, segment_distance(shifted[l], g.centre(i, j)), 1e-4 * (1 + d));
        EXPECT_GE(d, D - 1e-4 * (1 + D)) << i << "," << j;
        EXPECT_LE(d, D + kLabelErrorBound * pixel + 1e-4 * (1 + D)) << i << "," << j;
        if (D <= 1.5 * pixel - 1e-6) EXPECT_NEAR(d, D, 1e-4 * (1 + D));
        const int rl = ref.label_at(i, j);
        if (second_gap(shifted, g.centre(i, j), rl) > kLabelErrorBound * pixel + 1e-6) {
          EXPECT_EQ(l, rl) << i << "," << j;
          ++checked_labels;
        }
      }
    EXPECT_GT(checked_labels, g.width * g.height / 2);
  }
}

TEST(DistanceField, MostPixelsExact) {
  // The bound is a worst case; in practice nearly all pixels are exact.
  std::mt19937 rng(11);
  Grid g{{0, 0}, 1.0, 120, 90};
  const auto segs = random_segments(rng, 10, 120, 90, 30);
  const DistanceField f = distance_transform(g, segs), ref = distance_transform_brute_force(g, segs);
  int exact = 0, small = 0;
  double sum = 0, mx = 0;
  for (std::size_t k = 0; k < f.distances().size(); ++k) {
    const double e = f.distances()[k] - ref.distances()[k];
    if (std::fabs(e) < 1e-3) ++exact;
    if (e < 0.1) ++small;
    sum += e;
    mx = std::max(mx, e);
  }
  const double n = double(f.distances().size());
  printf("exact %.4f  <0.1px %.4f  mean err %.5f px  max %.4f px\n", exact / n, small / n, sum / n, mx);
  EXPECT_GT(exact, 0.97 * n);
  EXPECT_GT(small, 0.99 * n);
  EXPECT_LT(sum / n, 0.01);
}

TEST(DistanceField, SerialEqualsParallel) {
  std::mt19937 rng(3);
  Grid g{{0, 0}, 1.0, 517, 301};
  const auto segs = random_segments(rng, 200, 517, 301, 40);
  const DistanceField a = distance_transform(g, segs, {1.5, true});
  const DistanceField b = distance_transform(g, segs, {1.5, false});
  EXPECT_EQ(a.labels(), b.labels());
  EXPECT_EQ(a.distances(), b.distances());
}

TEST(DistanceField, QueriesAreExactFromLabels) {
  std::vector<Segment> segs = {{{10, 10}, {50, 10}, 0, 0, 0}, {{10, 40}, {50, 40}, 1, 0, 0}};
  Grid g{{0, 0}, 1.0, 60, 50};
  const DistanceField f = distance_transform(g, segs);
  // Off-centre query points: distances exact (not interpolated).
  EXPECT_NEAR(f.distance({30.3, 17.7}), 7.7, 1e-12);
  EXPECT_EQ(f.label({30.3, 17.7}), 0);
  EXPECT_EQ(f.label({30.3, 33.1}), 1);
  EXPECT_NEAR(f.distance({55.0, 10.0}), 5.0, 1e-12);
  const Vec2 gr = f.gradient({30.3, 17.7});
  EXPECT_NEAR(gr.x, 0, 1e-12);
  EXPECT_NEAR(gr.y, 1, 1e-12);
  EXPECT_EQ(f.side({30, 17}), 1);   // left of (10,10)->(50,10) is +y
  EXPECT_EQ(f.side({30, 5}), -1);
  EXPECT_NEAR(f.signed_distance({30, 5}), -5, 1e-12);
  EXPECT_EQ(f.label({-1, 5}), -1);
  EXPECT_TRUE(std::isinf(f.distance({-1, 5})));
}

TEST(DistanceField, BadInputThrows) {
  Grid g{{0, 0}, 1.0, 10, 10};
  std::vector<Segment> bad = {{{0, 0}, {NAN, 1}, 0, 0, 0}};
  try {
    distance_transform(g, bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("segment 0"), std::string::npos);
  }
  EXPECT_THROW(distance_transform(Grid{{0, 0}, 1.0, 0, 10}, {}), ArgumentError);
  EXPECT_THROW(distance_transform(g, {}, {0.5, true}), ArgumentError);
  const DistanceField empty = distance_transform(g, {});
  EXPECT_EQ(empty.label_at(3, 3), -1);
}
