#pragma once
// Synthetic photographs and edge chains for the cornsweet tests.
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "cornsweet/edges.h"
#include "photo/photo.h"

namespace surf2d::test {

/// A grey or RGB 8-bit photo whose encoded value at pixel centre (x+.5, y+.5) is f(x, y).
inline photo::Photo synthetic(int w, int h, const std::function<double(double, double)>& f, int channels = 3,
                              int depth = 8) {
  photo::Photo p = photo::make_photo(w, h, channels, depth);
  const int max = depth == 16 ? 65535 : 255;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c)
        p.pixel(x, y)[c] = static_cast<float>(photo::to_code(static_cast<float>(f(x + 0.5, y + 0.5)), depth)) / max;
  return p;
}

/// A vertical step: `a` left of x0, `b` right of it.
inline photo::Photo step_photo(int w, int h, double x0, double a, double b) {
  return synthetic(w, h, [=](double x, double) { return x < x0 ? a : b; });
}

/// A pixel chain along a parametric curve c(t), t in [0, 1], one point per
/// pixel of arc length, each point perturbed by Gaussian noise (sigma) and
/// rounded to a pixel centre.
inline cornsweet::Chain noisy_chain(const std::function<Vec2(double)>& c, double length, bool closed, double sigma,
                                    unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, sigma);
  cornsweet::Chain ch;
  ch.closed = closed;
  const int n = static_cast<int>(std::round(length));
  for (int i = 0; i < n + (closed ? 0 : 1); ++i) {
    const Vec2 p = c(double(i) / n);
    const Vec2 q{std::floor(p.x + (sigma > 0 ? noise(rng) : 0)) + 0.5, std::floor(p.y + (sigma > 0 ? noise(rng) : 0)) + 0.5};
    if (!ch.points.empty() && ch.points.back() == q) continue;
    ch.points.push_back(q);
  }
  if (closed && ch.points.size() > 1 && ch.points.front() == ch.points.back()) ch.points.pop_back();
  return ch;
}

}  // namespace surf2d::test
