#include "distance/distance_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>

#include "core/errors.h"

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

// Every property the header promises, against brute force: stored distance ==
// exact distance to the label's segment; 0 <= d - D <= kLabelErrorBound * pixel;
// exact (d == D) within seed_radius; the label is the argmin where the
// runner-up is more than the bound further away. Returns the number of pixels
// whose label was checked.
int expect_contract(const Grid& g, const std::vector<Segment>& segs, const DistanceField& f, double seed_radius = 1.5);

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

namespace {

int expect_contract(const Grid& g, const std::vector<Segment>& segs, const DistanceField& f, double seed_radius) {
  EXPECT_EQ(f.width(), g.width);
  EXPECT_EQ(f.height(), g.height);
  const DistanceField ref = distance_transform_brute_force(g, segs);
  int checked = 0;
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      const Vec2 c = g.centre(i, j);
      const double d = f.distance_at(i, j), D = ref.distance_at(i, j);
      const int l = f.label_at(i, j);
      if (segs.empty()) {
        EXPECT_EQ(l, -1);
        EXPECT_TRUE(std::isinf(d));
        continue;
      }
      EXPECT_GE(l, 0) << i << "," << j;
      if (l < 0) return checked;
      const double tol = 1e-4 * (1 + D) + 1e-6 * g.pixel * (g.width + g.height);
      EXPECT_NEAR(d, segment_distance(segs[l], c), tol) << i << "," << j;
      EXPECT_GE(d, D - tol) << i << "," << j;
      EXPECT_LE(d, D + kLabelErrorBound * g.pixel + tol) << i << "," << j;
      if (D <= seed_radius * g.pixel - 1e-6) EXPECT_NEAR(d, D, tol) << i << "," << j;
      const int rl = ref.label_at(i, j);
      if (segs.size() > 1 && second_gap(segs, c, rl) > kLabelErrorBound * g.pixel + 1e-6) {
        EXPECT_EQ(l, rl) << i << "," << j;
        ++checked;
      }
    }
  return checked;
}

}  // namespace

TEST(DistanceField, OddSizesAndDegenerateShapes) {
  // 1 x 1, single rows and columns, odd sizes, sizes around the band height.
  std::mt19937 rng(19);
  const int sizes[][2] = {{1, 1}, {1, 37}, {53, 1}, {2, 2}, {3, 131}, {129, 3}, {31, 33}, {64, 65}, {127, 9}, {7, 200}};
  for (const auto& wh : sizes) {
    const Grid g{{1.25, -0.75}, 0.5, wh[0], wh[1]};
    const auto local = random_segments(rng, 6, g.width * g.pixel, g.height * g.pixel, 4);
    std::vector<Segment> segs = local;
    for (auto& s : segs) { s.a = s.a + g.origin; s.b = s.b + g.origin; }
    const DistanceField f = distance_transform(g, segs);
    expect_contract(g, segs, f);
    const DistanceField fs = distance_transform(g, segs, {1.5, false});
    EXPECT_EQ(f.labels(), fs.labels()) << wh[0] << "x" << wh[1];
    EXPECT_EQ(f.distances(), fs.distances()) << wh[0] << "x" << wh[1];
  }
}

TEST(DistanceField, SegmentsOutsideTheGridAndDegenerateSegments) {
  // Segments reaching beyond the grid (the working grid is grown and cropped),
  // point segments (a == b), exactly horizontal and vertical segments.
  const Grid g{{0, 0}, 1.0, 70, 45};
  std::vector<Segment> segs = {
      {{-20, -5}, {30, 20}, 0, 0, 0},   {{60, 50}, {95, 10}, 1, 0, 0}, {{35.5, 22.5}, {35.5, 22.5}, 2, 0, 0},
      {{10, 40.5}, {50, 40.5}, 3, 0, 0}, {{65.5, 3}, {65.5, 30}, 4, 0, 0}, {{12.3, 7.7}, {12.3, 7.7}, 5, 0, 0}};
  const DistanceField f = distance_transform(g, segs);
  EXPECT_GT(expect_contract(g, segs, f), g.width * g.height / 2);
  const DistanceField fs = distance_transform(g, segs, {1.5, false});
  EXPECT_EQ(f.labels(), fs.labels());
  EXPECT_EQ(f.distances(), fs.distances());
}

TEST(DistanceField, ExactForPointFeaturesAtPixelCentres) {
  // With point features exactly at pixel centres and seed_radius = sqrt(2)/2
  // the seeds are exactly the feature pixels, so the separable EDT alone must
  // give the exact nearest feature everywhere (this checks the column and row
  // passes, not just the bound).
  std::mt19937 rng(23);
  for (int trial = 0; trial < 6; ++trial) {
    const Grid g{{0, 0}, 1.0, 37 + 29 * trial, 23 + 17 * trial};
    std::uniform_int_distribution<int> ui(0, g.width - 1), uj(0, g.height - 1);
    std::vector<Segment> segs;
    for (int k = 0; k < 3 + 4 * trial; ++k) {
      const Vec2 c = g.centre(ui(rng), uj(rng));
      segs.push_back({c, c, k, 0, k});
    }
    const DistanceField f = distance_transform(g, segs, {0.7071067811865476, trial % 2 == 0});
    const DistanceField ref = distance_transform_brute_force(g, segs);
    for (int j = 0; j < g.height; ++j)
      for (int i = 0; i < g.width; ++i) ASSERT_NEAR(f.distance_at(i, j), ref.distance_at(i, j), 1e-4) << i << "," << j;
  }
}

TEST(DistanceField, AllPixelsSeeded) {
  // Horizontal segments on every row: every pixel is within the seed radius,
  // so every pixel is exact.
  const Grid g{{0, 0}, 1.0, 41, 30};
  std::vector<Segment> segs;
  for (int j = 0; j < g.height; ++j) segs.push_back({{0.2, j + 0.3}, {40.9, j + 0.3}, j, 0, 0});
  const DistanceField f = distance_transform(g, segs);
  const DistanceField ref = distance_transform_brute_force(g, segs);
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      ASSERT_NEAR(f.distance_at(i, j), ref.distance_at(i, j), 1e-5);
      ASSERT_EQ(f.label_at(i, j), ref.label_at(i, j));
    }
}

TEST(DistanceField, LargerSeedRadius) {
  std::mt19937 rng(29);
  const Grid g{{0, 0}, 1.0, 90, 70};
  const auto segs = random_segments(rng, 12, 90, 70, 20);
  const DistanceField f = distance_transform(g, segs, {4.0, true});
  expect_contract(g, segs, f, 4.0);
}

TEST(DistanceField, NoSegments) {
  const Grid g{{0, 0}, 1.0, 13, 7};
  const DistanceField f = distance_transform(g, {});
  expect_contract(g, {}, f);
  EXPECT_EQ(f.label({3, 3}), -1);
  EXPECT_TRUE(std::isinf(f.distance({3, 3})));
}

TEST(DistanceField, IntoReusesAndMatches) {
  std::mt19937 rng(31);
  const Grid g{{0, 0}, 1.0, 150, 110}, g2{{0, 0}, 1.0, 60, 80};
  const auto segs = random_segments(rng, 40, 150, 110, 25);
  const auto segs2 = random_segments(rng, 10, 60, 80, 25);
  const DistanceField ref = distance_transform(g, segs), ref2 = distance_transform(g2, segs2);
  DistanceField f;
  distance_transform_into(f, g, segs);  // empty -> allocates
  EXPECT_EQ(f.labels(), ref.labels());
  EXPECT_EQ(f.distances(), ref.distances());
  const float* data = f.distances().data();
  distance_transform_into(f, g, segs2, {1.5, false});  // same size: reuses the arrays
  EXPECT_EQ(f.distances().data(), data);
  EXPECT_EQ(f.segments().size(), segs2.size());
  expect_contract(g, segs2, f);
  distance_transform_into(f, g2, segs2);  // other size
  EXPECT_EQ(f.width(), 60);
  EXPECT_EQ(f.labels(), ref2.labels());
  EXPECT_EQ(f.distances(), ref2.distances());
  distance_transform_into(f, g2, {});  // reuse, no segments
  expect_contract(g2, {}, f);
  // Bad input: throws before touching the field.
  std::vector<Segment> bad = {{{0, 0}, {NAN, 1}, 0, 0, 0}};
  distance_transform_into(f, g, segs);
  EXPECT_THROW(distance_transform_into(f, g, bad), InputError);
  EXPECT_THROW(distance_transform_into(f, g, segs, {0.5, true}), ArgumentError);
  EXPECT_EQ(f.labels(), ref.labels());
  EXPECT_EQ(f.distances(), ref.distances());
}

TEST(DistanceField, SerialEqualsParallelLarge) {
  // Several bands per thread and a grown working grid (segments leave the grid).
  std::mt19937 rng(37);
  const Grid g{{0, 0}, 0.75, 640, 480};
  auto segs = random_segments(rng, 400, 480, 360, 30);
  segs.push_back({{-30, -20}, {500, 400}, 9, 0, 0});
  const DistanceField a = distance_transform(g, segs, {1.5, true});
  const DistanceField b = distance_transform(g, segs, {1.5, false});
  EXPECT_EQ(a.labels(), b.labels());
  EXPECT_EQ(a.distances(), b.distances());
  // Spot-check the contract on a sub-sample against brute force.
  for (int j = 0; j < g.height; j += 37)
    for (int i = 0; i < g.width; i += 41) {
      const Vec2 c = g.centre(i, j);
      const int rl = nearest_segment_brute_force(segs, c);
      const double D = segment_distance(segs[rl], c), d = a.distance_at(i, j);
      EXPECT_GE(d, D - 1e-3);
      EXPECT_LE(d, D + kLabelErrorBound * g.pixel + 1e-3);
      EXPECT_NEAR(d, segment_distance(segs[a.label_at(i, j)], c), 1e-3);
    }
}

namespace {

// Point features at pixel centres with seed_radius sqrt(2)/2: the seeds are
// exactly the feature pixels, so the stored distance must equal brute force
// everywhere and the label must be the nearest feature wherever it is unique.
void expect_exact_nearest_feature(const Grid& g, const std::vector<Segment>& segs, const DistanceField& f) {
  const DistanceField ref = distance_transform_brute_force(g, segs);
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      ASSERT_NEAR(f.distance_at(i, j), ref.distance_at(i, j), 1e-4 * (1 + ref.distance_at(i, j))) << i << "," << j;
      if (second_gap(segs, g.centre(i, j), ref.label_at(i, j)) > 1e-3) ASSERT_EQ(f.label_at(i, j), ref.label_at(i, j));
    }
}

std::vector<Segment> point_features(const Grid& g, const std::vector<std::pair<int, int>>& at) {
  std::vector<Segment> segs;
  for (std::size_t k = 0; k < at.size(); ++k) {
    const Vec2 c = g.centre(at[k].first, at[k].second);
    segs.push_back({c, c, int(k), 0, int(k)});
  }
  return segs;
}

// Runs fn with SURF2D_EDT_ISA set to each kernel path in turn (a CPU without
// a path runs the widest it has instead), restoring the variable afterwards.
template <class Fn>
void for_each_isa(const Fn& fn) {
  const char* old = std::getenv("SURF2D_EDT_ISA");
  const std::string saved = old ? old : "";
  for (const char* isa : {"scalar", "avx2", "avx512"}) {
    setenv("SURF2D_EDT_ISA", isa, 1);
    fn(std::string(isa));
  }
  if (old) setenv("SURF2D_EDT_ISA", saved.c_str(), 1);
  else unsetenv("SURF2D_EDT_ISA");
}

}  // namespace

TEST(DistanceField, FarPixelsExactBeyondTheRowWindow) {
  // The row pass scans at most 112 columns each way and hands the pixels it
  // cannot settle to the envelope; after a mostly-unsettled row whole rows go
  // to the envelope (with a probe every 8th row). Features hundreds of pixels
  // apart exercise all of it, with settled and unsettled pixels in one row.
  const Grid g{{0, 0}, 1.0, 640, 170};
  const auto segs = point_features(g, {{5, 5}, {20, 160}, {630, 80}, {300, 3}, {301, 3}, {90, 90}});
  for (bool par : {true, false}) {
    const DistanceField f = distance_transform(g, segs, {0.7071067811865476, par});
    expect_exact_nearest_feature(g, segs, f);
  }
  // A single feature: every row but the nearest few is unsettled.
  const auto one = point_features(g, {{611, 7}});
  expect_exact_nearest_feature(g, one, distance_transform(g, one, {0.7071067811865476, true}));
}

TEST(DistanceField, EveryKernelPathGivesTheSameResult) {
  // The AVX-512, AVX2 and scalar kernels (seeding, row pass, exact
  // distances) promise identical output bit for bit, and the envelope and the
  // windowed row pass the same tie rule. Drawings: dense random segments,
  // far-apart point features (envelope fallback), segments outside the grid.
  std::mt19937 rng(37);
  struct Case {
    Grid g;
    std::vector<Segment> segs;
    double radius;
  };
  std::vector<Case> cases;
  cases.push_back({Grid{{0, 0}, 1.0, 301, 263}, random_segments(rng, 400, 301, 263, 6), 1.5});
  {
    const Grid g{{0, 0}, 1.0, 640, 170};
    cases.push_back({g, point_features(g, {{5, 5}, {20, 160}, {630, 80}, {300, 3}, {301, 3}, {90, 90}}), 0.7071067811865476});
  }
  {
    auto segs = random_segments(rng, 60, 260, 140, 40);
    segs.push_back({{-30, -10}, {40, 70}, 9, 0, 0});
    cases.push_back({Grid{{0, 0}, 0.5, 400, 230}, segs, 2.0});
  }
  // Ties: features on a regular lattice give many equidistant pixels.
  {
    const Grid g{{0, 0}, 1.0, 200, 120};
    std::vector<std::pair<int, int>> at;
    for (int y = 4; y < 120; y += 20)
      for (int x = 3; x < 200; x += 14) at.push_back({x, y});
    cases.push_back({g, point_features(g, at), 0.7071067811865476});
  }
  for (std::size_t c = 0; c < cases.size(); ++c) {
    std::vector<std::int32_t> ref_lab;
    std::vector<float> ref_dist;
    for_each_isa([&](const std::string& isa) {
      for (bool par : {false, true}) {
        const DistanceField f = distance_transform(cases[c].g, cases[c].segs, {cases[c].radius, par});
        if (ref_lab.empty()) {
          ref_lab = f.labels();
          ref_dist = f.distances();
          continue;
        }
        EXPECT_EQ(f.labels(), ref_lab) << "case " << c << ", " << isa << (par ? " parallel" : " serial");
        EXPECT_EQ(f.distances(), ref_dist) << "case " << c << ", " << isa << (par ? " parallel" : " serial");
      }
    });
    if (cases[c].radius < 1) expect_exact_nearest_feature(cases[c].g, cases[c].segs,
                                                           DistanceField(cases[c].g, cases[c].segs, ref_dist, ref_lab));
    else expect_contract(cases[c].g, cases[c].segs, DistanceField(cases[c].g, cases[c].segs, ref_dist, ref_lab),
                         cases[c].radius);
  }
}
