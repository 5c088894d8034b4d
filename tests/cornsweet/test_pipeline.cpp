// The whole pipeline on synthetic photographs: a step edge, a disk and a
// square give Cornsweet profiles on the correct sides that fall to no change
// at the extent; nothing clips, even next to white and black at large lambda
// (unlike the unsharp mask); textureness raises the profile on a textured
// side; no pixel across an edge is changed and no right-side pixel is left
// unpainted; serial == parallel.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cornsweet/baselines.h"
#include "cornsweet/cornsweet.h"
#include "cornsweet/measures.h"
#include "tests/cornsweet/synthetic.h"

using namespace surf2d;
using namespace surf2d::cornsweet;

namespace {

Options with(double lambda, double sigma) {
  Options o;
  o.surface.lambda = lambda;
  o.surface.extent = sigma;
  return o;
}

double dL(const Result& r, const photo::Photo& in, int x, int y) {
  (void)in;
  const LinearImage out = linearize(r.output);
  return out.L.at(x, y) - r.image.L.at(x, y);
}

}  // namespace

TEST(Pipeline, StepEdgeGetsACornsweetProfileOnTheCorrectSides) {
  const photo::Photo p = test::step_photo(240, 120, 120, 0.3, 0.6);
  const double sigma = 50;
  const Result r = enhance(p, with(1, sigma));
  ASSERT_GE(r.curves.curves.size(), 1u);
  const LinearImage out = linearize(r.output);
  for (int y = 30; y < 90; y += 10) {
    // next to the edge: darker on the dark side, brighter on the bright side
    EXPECT_LT(out.L.at(117, y) - r.image.L.at(117, y), -0.05) << y;
    EXPECT_GT(out.L.at(122, y) - r.image.L.at(122, y), 0.05) << y;
    // the profile falls monotonically with the distance from the edge ...
    for (int x = 117; x > 120 - sigma; --x)  // (outside the anti-aliased band, 118..121)
      EXPECT_LE(std::abs(out.L.at(x - 1, y) - r.image.L.at(x - 1, y)), std::abs(out.L.at(x, y) - r.image.L.at(x, y)) + 1e-4);
    for (int x = 122; x < 120 + sigma; ++x)
      EXPECT_LE(std::abs(out.L.at(x + 1, y) - r.image.L.at(x + 1, y)), std::abs(out.L.at(x, y) - r.image.L.at(x, y)) + 1e-4);
    // ... and is no change at all beyond the extent: the samples are the input's
    for (int x = 0; x < 240; ++x)
      if (std::abs(x + 0.5 - 120) > sigma + 1)
        for (int c = 0; c < 3; ++c) ASSERT_EQ(r.output.pixel(x, y)[c], p.pixel(x, y)[c]) << x << "," << y;
  }
  // the height at the edge is log10(1 + lambda) times the textureness (in [1, 1.2])
  double peak = 0;
  for (const auto& s : r.surfaces)
    for (double z : s.z) peak = std::max(peak, std::abs(z));
  EXPECT_GE(peak, std::log10(2.0) - 1e-9);
  EXPECT_LE(peak, 1.2 * std::log10(2.0) * (1 + 1e-7));  // (T is a float plane: its top is 1.2f)
}

TEST(Pipeline, DiskIsBrightenedInsideDarkenedOutsideAndLevelsOutAtTheCentre) {
  const double R = 45;
  const photo::Photo p = test::synthetic(200, 200, [&](double x, double y) { return std::hypot(x - 100, y - 100) < R ? 0.7 : 0.25; });
  const Result r = enhance(p, with(1, HUGE_VAL));
  const LinearImage out = linearize(r.output);
  for (int k = 0; k < 16; ++k) {
    const double a = k * M_PI / 8;
    const int xi = static_cast<int>(100 + (R - 3) * std::cos(a)), yi = static_cast<int>(100 + (R - 3) * std::sin(a));
    const int xo = static_cast<int>(100 + (R + 3) * std::cos(a)), yo = static_cast<int>(100 + (R + 3) * std::sin(a));
    EXPECT_GT(out.L.at(xi, yi) - r.image.L.at(xi, yi), 0.03) << k;
    EXPECT_LT(out.L.at(xo, yo) - r.image.L.at(xo, yo), -0.03) << k;
  }
  // inside, the profiles reach as far as the shape allows: the centre, where they end
  EXPECT_LT(std::abs(r.depth.D.at(100, 100)), 0.01);
  EXPECT_GT(r.depth.D.at(100, 100 - 20), 0.0);
}

TEST(Pipeline, SquareCornersAreFoundAndEnhancedWithoutHoles) {
  const photo::Photo p = test::synthetic(180, 180, [](double x, double y) { return (x > 40 && x < 140 && y > 40 && y < 140) ? 0.65 : 0.2; });
  const Result r = enhance(p, with(1, 30));
  ASSERT_EQ(r.curves.curves.size(), 1u);
  int corners = 0;
  const auto& fc = r.curves.curves[0];
  for (std::size_t k = 0; k < fc.curve.points.size(); ++k)
    if (fc.curve.corner[k]) {
      ++corners;
      const Vec2 q = fc.curve.points[k];
      const double d = std::min({norm(q - Vec2{40, 40}), norm(q - Vec2{140, 40}), norm(q - Vec2{140, 140}), norm(q - Vec2{40, 140})});
      EXPECT_LT(d, 4) << q.x << "," << q.y;
    }
  EXPECT_EQ(corners, 4);
  // inside, within 2..12 px of the edge (off the anti-aliased band), every pixel is brightened
  for (int y = 43; y < 138; ++y)
    for (int x = 43; x < 138; ++x) {
      const double d = std::min({x + 0.5 - 40, 140 - x - 0.5, y + 0.5 - 40, 140 - y - 0.5});
      if (d >= 2 && d <= 12) ASSERT_GT(r.depth.D.at(x, y), 0) << "hole at " << x << "," << y;
    }
}

TEST(Pipeline, NoPixelAcrossTheEdgeIsChanged) {
  // a slanted, wavy edge: the fitted curve differs from the edge pixels by up to a pixel
  const auto edge = [](double y) { return 100 + 0.3 * y + 3 * std::sin(y / 9); };
  const photo::Photo p = test::synthetic(240, 160, [&](double x, double y) { return x < edge(y) ? 0.25 : 0.7; });
  const Result r = enhance(p, with(1.5, 40));
  long long across = 0, holes = 0;
  for (int y = 5; y < 155; ++y)
    for (int x = 0; x < 240; ++x) {
      const double d = x + 0.5 - edge(y + 0.5);  // signed horizontal distance, > 0 on the bright side
      const float D = r.depth.D.at(x, y);
      if (std::abs(d) <= 2) continue;  // the anti-aliased band
      if ((d < 0 && D > 0) || (d > 0 && D < 0)) ++across;
      if (std::abs(d) <= 8 && D == 0) ++holes;
    }
  EXPECT_EQ(across, 0);
  EXPECT_EQ(holes, 0);
}

TEST(Pipeline, NothingClipsNextToWhiteAndBlackEvenAtLargeLambda) {
  for (double lambda : {1.0, 4.0, 9.0}) {
    const photo::Photo p = test::step_photo(200, 100, 100, 0.03, 0.97);
    const Result r = enhance(p, with(lambda, 40));
    const SideMap sides = side_map(r.curves.curves, r.network, 200, 100);
    const Measures m = measure(p, r.image, r.output, r.curves.curves, sides, 40);
    EXPECT_EQ(m.clipped_pixels, 0) << lambda;
    EXPECT_GT(m.contrast_gain, 1.0) << lambda;  // and the edge still gains contrast
    // the unsharp mask at the same lambda clips
    const Plane u = unsharp_mask(r.image.L, 40 / 3.0, lambda);
    const Measures mu = measure(p, r.image, apply_log_gain(p, r.image, u), r.curves.curves, sides, 40);
    EXPECT_GT(mu.clipped_pixels, 0) << lambda;
  }
}

TEST(Pipeline, TexturenessRaisesTheProfileOnATexturedSide) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> n(-0.04, 0.04);
  const photo::Photo flat = test::step_photo(240, 120, 120, 0.3, 0.6);
  const photo::Photo textured = test::synthetic(240, 120, [&](double x, double) { return x < 120 ? 0.3 + n(rng) : 0.6; });
  auto side_height = [](const Result& r, int side_sign) {
    double s = 0;
    int cnt = 0;
    for (const auto& sf : r.surfaces)
      for (std::size_t i = 0; i < sf.z.size(); ++i)
        if (sf.z_raw[i] * side_sign > 0) {
          s += std::abs(sf.z_raw[i]);
          ++cnt;
        }
    return cnt ? s / cnt : 0.0;
  };
  Options o = with(1, 40);
  o.edges.min_length = 60;  // keep the texture from producing edges of its own
  const Result a = enhance(flat, o), b = enhance(textured, o);
  // the dark (textured) side has negative heights
  EXPECT_GT(side_height(b, -1), 1.05 * side_height(a, -1));
  EXPECT_NEAR(side_height(b, +1), side_height(a, +1), 0.02);
}

TEST(Pipeline, SerialEqualsParallelAndLambdaZeroIsTheIdentity) {
  const photo::Photo p = test::synthetic(160, 120, [](double x, double y) { return (std::hypot(x - 70, y - 60) < 35 || (x > 110 && y > 30)) ? 0.6 : 0.2; });
  Options par = with(1, HUGE_VAL), ser = par, three = par;
  ser.threads = 1;
  three.threads = 3;  // an arena of 3 (core/parallel.h)
  const Result a = enhance(p, par), b = enhance(p, ser), c = enhance(p, three);
  ASSERT_EQ(a.output.samples.size(), b.output.samples.size());
  ASSERT_EQ(c.output.samples.size(), b.output.samples.size());
  for (std::size_t i = 0; i < a.output.samples.size(); ++i) {
    ASSERT_EQ(a.output.samples[i], b.output.samples[i]) << i;
    ASSERT_EQ(c.output.samples[i], b.output.samples[i]) << i;
  }
  EXPECT_EQ(a.depth.D.v, b.depth.D.v);
  EXPECT_EQ(c.depth.D.v, b.depth.D.v);
  // the stages in between too (edges, the rendered owner and coverage)
  EXPECT_EQ(a.edges.v, b.edges.v);
  EXPECT_EQ(c.edges.v, b.edges.v);
  EXPECT_EQ(a.depth.owner, b.depth.owner);
  EXPECT_EQ(a.depth.coverage.v, b.depth.coverage.v);
  EXPECT_GT(a.edges.count(), 100u);
  Options bad = par;
  bad.threads = -1;
  EXPECT_THROW(enhance(p, bad), ArgumentError);
  const Result z = enhance(p, with(0, HUGE_VAL));
  EXPECT_EQ(z.output.samples, p.samples);
}

TEST(Pipeline, UserEdgeMaskReplacesTheDetector) {
  const photo::Photo p = test::step_photo(200, 100, 100, 0.3, 0.6);
  Mask m(200, 100);
  for (int y = 0; y < 100; ++y) m.at(60, y) = 1;  // an edge where the image has none: enhanced all the same
  UserEdges ue;
  ue.mask = &m;
  const Result r = enhance(p, with(1, 20), ue);
  ASSERT_EQ(r.curves.curves.size(), 1u);
  EXPECT_NE(r.depth.D.at(58, 50), 0);
  EXPECT_EQ(r.depth.D.at(100, 50), 0);  // the image's own edge is not used
  Mask wrong(50, 50);
  ue.mask = &wrong;
  EXPECT_THROW(enhance(p, with(1, 20), ue), ArgumentError);
}
