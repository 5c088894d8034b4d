// The baselines: the unsharp mask against a direct evaluation of Eq. 7.2, the
// fast local Laplacian against the direct algorithm of Paris et al., and
// Trentacoste et al.'s countershading leaving texture alone.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cornsweet/baselines.h"
#include "cornsweet/colour.h"
#include "cornsweet/smooth.h"
#include "core/errors.h"
#include "tests/cornsweet/synthetic.h"

using namespace surf2d;
using namespace surf2d::cornsweet;

namespace {

Plane random_smooth(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const double a = u(rng), b = u(rng), c = u(rng);
  Plane p(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      p.at(x, y) = static_cast<float>(1 + 0.5 * std::sin(0.3 * x * a + 1) * std::cos(0.2 * y * b) +
                                      0.3 * (x > w / 2 ? c : -c) + 0.05 * u(rng));
  return p;
}

/// Eq. 7.2 with C = L, evaluated directly: (1 + lambda) L - lambda G * L, the
/// Gaussian a normalised discrete kernel of radius ceil(3 sigma) with mirrored
/// borders (reflect-101).
Plane direct_unsharp(const Plane& L, double sigma, double lambda) {
  const int r = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> k(2 * r + 1);
  double s = 0;
  for (int i = -r; i <= r; ++i) s += k[i + r] = std::exp(-i * i / (2 * sigma * sigma));
  for (double& v : k) v /= s;
  auto mirror = [](int i, int n) {
    while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
    return i;
  };
  Plane out(L.width, L.height);
  for (int y = 0; y < L.height; ++y)
    for (int x = 0; x < L.width; ++x) {
      double g = 0;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
          g += k[dx + r] * k[dy + r] * L.at(mirror(x + dx, L.width), mirror(y + dy, L.height));
      const double enhanced = (1 + lambda) * L.at(x, y) - lambda * g;
      out.at(x, y) = static_cast<float>(enhanced - L.at(x, y));  // D
    }
  return out;
}

}  // namespace

TEST(Unsharp, EqualsADirectEvaluationOfEquation72) {
  const Plane L = random_smooth(48, 40, 1);
  for (double sigma : {1.0, 3.0, 6.0})
    for (double lambda : {0.5, 1.0, 2.0}) {
      const Plane a = unsharp_mask(L, sigma, lambda), b = direct_unsharp(L, sigma, lambda);
      for (std::size_t i = 0; i < a.v.size(); ++i) ASSERT_NEAR(a.v[i], b.v[i], 2e-5) << sigma << " " << lambda << " " << i;
    }
}

TEST(Unsharp, LargeSigmasStayCloseToTheDirectEvaluation) {
  const Plane L = random_smooth(160, 120, 2);
  const Plane a = unsharp_mask(L, 30, 1), b = direct_unsharp(L, 30, 1);
  double worst = 0;
  for (std::size_t i = 0; i < a.v.size(); ++i) worst = std::max(worst, double(std::abs(a.v[i] - b.v[i])));
  EXPECT_LT(worst, 0.02);  // of a range of about 2
}

TEST(LocalLaplacian, FastFilterConvergesToTheDirectAlgorithm) {
  const Plane L = random_smooth(36, 28, 3);
  LocalLaplacianOptions o;
  o.samples = 24;
  const Plane fast = local_laplacian(L, 1, o), ref = local_laplacian_reference(L, 1, o);
  double worst = 0, se = 0;
  for (std::size_t i = 0; i < fast.v.size(); ++i) {
    worst = std::max(worst, double(std::abs(fast.v[i] - ref.v[i])));
    se += std::pow(fast.v[i] - ref.v[i], 2);
  }
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(std::sqrt(se / fast.v.size()), 0.005);
  // coarser sampling is worse, as it should be
  o.samples = 6;
  const Plane coarse = local_laplacian(L, 1, o);
  double coarse_worst = 0;
  for (std::size_t i = 0; i < fast.v.size(); ++i) coarse_worst = std::max(coarse_worst, double(std::abs(coarse.v[i] - ref.v[i])));
  EXPECT_GT(coarse_worst, worst);
}

TEST(LocalLaplacian, LambdaZeroIsTheIdentityAndDetailGrows) {
  const Plane L = random_smooth(64, 64, 4);
  const Plane zero = local_laplacian(L, 0);
  for (float v : zero.v) EXPECT_NEAR(v, 0, 1e-5);
  // small detail (well below sigma_r) is amplified: the output's local contrast grows
  Plane ripple(64, 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) ripple.at(x, y) = static_cast<float>(1 + 0.02 * ((x + y) % 2));
  const Plane d = local_laplacian(ripple, 1);
  double in = 0, out = 0;
  for (int y = 8; y < 56; ++y)
    for (int x = 8; x < 55; ++x) {
      in += std::abs(ripple.at(x + 1, y) - ripple.at(x, y));
      out += std::abs(ripple.at(x + 1, y) + d.at(x + 1, y) - ripple.at(x, y) - d.at(x, y));
    }
  EXPECT_GT(out, 1.5 * in);
}

TEST(Trentacoste, CountershadesTheEdgeWithoutSharpeningTexture) {
  // a step with fine texture on both sides
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> n(-0.03, 0.03);
  const photo::Photo p = test::synthetic(200, 80, [&](double x, double) { return (x < 100 ? 0.3 : 0.65) + n(rng); });
  const LinearImage lin = linearize(p);
  const Plane t = trentacoste(lin.L, lin.lstar, 10, 1), u = unsharp_mask(lin.L, 10, 1);
  auto roughness = [](const Plane& d) {  // mean |second difference| along rows, away from the edge
    double s = 0;
    int cnt = 0;
    for (int y = 0; y < d.height; ++y)
      for (int x = 1; x + 1 < d.width; ++x)
        if (std::abs(x - 100) > 6) {
          s += std::abs(d.at(x - 1, y) - 2 * d.at(x, y) + d.at(x + 1, y));
          ++cnt;
        }
    return s / cnt;
  };
  EXPECT_LT(roughness(t), 0.2 * roughness(u));
  // both darken the dark side next to the edge and brighten the bright side
  EXPECT_LT(t.at(97, 40), -0.01);
  EXPECT_GT(t.at(103, 40), 0.01);
}

TEST(FastGlobalSmoother, FlattensNoiseButKeepsTheGuidesEdges) {
  const int W = 120, H = 60;
  std::mt19937 rng(2);
  std::normal_distribution<float> noise(0, 2);
  std::vector<float> img(W * H), out, serial;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) img[y * W + x] = (x < 60 ? 30.0f : 70.0f) + noise(rng);
  fast_global_smoother(img, 1, img, 1, out, W, H, 30, 10);
  fast_global_smoother(img, 1, img, 1, serial, W, H, 30, 10, 3, false);
  EXPECT_EQ(out, serial);
  auto stddev = [&](const std::vector<float>& v, int x0, int x1) {
    double s = 0, s2 = 0;
    int n = 0;
    for (int y = 5; y < H - 5; ++y)
      for (int x = x0; x < x1; ++x) {
        s += v[y * W + x];
        s2 += v[y * W + x] * v[y * W + x];
        ++n;
      }
    return std::sqrt(s2 / n - (s / n) * (s / n));
  };
  EXPECT_LT(stddev(out, 5, 50), 0.3 * stddev(img, 5, 50));  // the flat sides are smoothed
  double left = 0, right = 0;
  for (int y = 0; y < H; ++y) {
    left += out[y * W + 57];
    right += out[y * W + 62];
  }
  EXPECT_GT((right - left) / H, 30);  // the step of 40 stays a step (a Gaussian of the same reach would flatten it)
  std::vector<float> same;
  fast_global_smoother(img, 1, img, 1, same, W, H, 0, 10);
  EXPECT_EQ(same, img);  // lambda 0: the identity
  EXPECT_THROW(fast_global_smoother(img, 1, img, 1, same, W + 1, H, 30, 10), ArgumentError);
}
