#include "shading/curve_geometry.h"

#include <algorithm>
#include <cmath>

namespace surf2d::shading {

bool is_fixed_point(const offset::Curve& curve, int i) {
  const int n = static_cast<int>(curve.points.size());
  if (!curve.closed && (i == 0 || i == n - 1)) return true;
  return i >= 0 && i < static_cast<int>(curve.corner.size()) && curve.corner[i];
}

namespace {

/// One step of cubic B-spline subdivision. `fixed` marks points that stay.
void subdivide(std::vector<Vec2>& p, std::vector<char>& fixed, bool closed) {
  const int n = static_cast<int>(p.size());
  const int edges = closed ? n : n - 1;
  std::vector<Vec2> q;
  std::vector<char> f;
  q.reserve(n + edges);
  f.reserve(n + edges);
  for (int i = 0; i < n; ++i) {
    if (fixed[i] || (!closed && (i == 0 || i == n - 1))) {
      q.push_back(p[i]);
    } else {
      const Vec2 a = p[(i + n - 1) % n], b = p[(i + 1) % n];
      q.push_back(0.125 * a + 0.75 * p[i] + 0.125 * b);
    }
    f.push_back(fixed[i]);
    if (i < edges) {
      q.push_back(0.5 * (p[i] + p[(i + 1) % n]));
      f.push_back(0);
    }
  }
  p.swap(q);
  fixed.swap(f);
}

}  // namespace

std::vector<Vec2> limit_polyline(const offset::Curve& curve, int levels) {
  std::vector<Vec2> p = curve.points;
  const int n0 = static_cast<int>(p.size());
  std::vector<char> fixed(n0);
  for (int i = 0; i < n0; ++i) fixed[i] = is_fixed_point(curve, i);
  for (int k = 0; k < levels; ++k) subdivide(p, fixed, curve.closed);
  const int n = static_cast<int>(p.size());
  std::vector<Vec2> out(n);
  for (int i = 0; i < n; ++i) {
    if (fixed[i] || (!curve.closed && (i == 0 || i == n - 1))) {
      out[i] = p[i];
    } else {
      const Vec2 a = p[(i + n - 1) % n], b = p[(i + 1) % n];
      out[i] = (1.0 / 6) * a + (4.0 / 6) * p[i] + (1.0 / 6) * b;
    }
  }
  return out;
}

int levels_for_tolerance(const offset::Curve& curve, double tolerance, int min_levels, int max_levels) {
  for (int k = min_levels; k < max_levels; ++k) {
    const std::vector<Vec2> p = limit_polyline(curve, k);
    const int n = static_cast<int>(p.size());
    double worst = 0;
    for (int i = 0; i < n; ++i) {
      if (!curve.closed && (i == 0 || i == n - 1)) continue;
      const Vec2 a = p[(i + n - 1) % n], b = p[(i + 1) % n];
      // The chord a-b misses the curve near p by about |a - 2p + b| / 4; the
      // finer polyline's chords by a quarter of that again.
      worst = std::max(worst, norm(a - 2.0 * p[i] + b) / 4);
    }
    if (worst / 4 <= tolerance) return k;
  }
  return max_levels;
}

Vec2 limit_point(const offset::Curve& curve, int i) {
  const int n = static_cast<int>(curve.points.size());
  if (is_fixed_point(curve, i)) return curve.points[i];
  const Vec2 a = curve.points[(i + n - 1) % n], b = curve.points[(i + 1) % n];
  return (1.0 / 6) * a + (4.0 / 6) * curve.points[i] + (1.0 / 6) * b;
}

}  // namespace surf2d::shading
