#include "interchange/bicubic_slopes.h"

#include <cmath>

namespace surf2d {
namespace {

// The slopes along one line of corners: values c[0..n], the distances d[k]
// between corner k and k + 1; s[k] gets the slope at corner k.
void line_slopes(const std::vector<double>& c, const std::vector<double>& d, std::vector<double>& s) {
  const size_t n = c.size() - 1;
  s.assign(c.size(), 0.0);
  for (size_t k = 1; k < n; ++k) {
    const double lm = d[k - 1], lp = d[k];
    if (!(lm > 0 && lp > 0)) continue;
    const double before = (c[k] - c[k - 1]) / lm, after = (c[k + 1] - c[k]) / lp;
    const bool extremum = (c[k - 1] > c[k] && c[k] < c[k + 1]) || (c[k - 1] < c[k] && c[k] > c[k + 1]);
    if (extremum) continue;
    double slope = 0.5 * (before + after);
    if (std::abs(slope) > std::abs(3 * before)) slope = 3 * before;
    if (std::abs(slope) > std::abs(3 * after)) slope = 3 * after;
    s[k] = slope;
  }
  // The ends after the inside (they use their neighbour's slope); the last
  // end after the first, which is its neighbour when n = 1.
  s[0] = d[0] > 0 ? 2 * (c[1] - c[0]) / d[0] - s[1] : 0.0;
  s[n] = d[n - 1] > 0 ? 2 * (c[n] - c[n - 1]) / d[n - 1] - s[n - 1] : 0.0;
}

}  // namespace

BicubicSlopes bicubic_slopes(int rows, int columns, const std::vector<Vec2>& points, const std::vector<Color3>& colors) {
  const int R = rows + 1, C = columns + 1;
  BicubicSlopes out;
  out.columns = C;
  out.u.assign(static_cast<size_t>(R) * C, {0, 0, 0});
  out.v.assign(static_cast<size_t>(R) * C, {0, 0, 0});
  auto at = [&](int i, int j) { return static_cast<size_t>(i) * C + j; };
  std::vector<double> c, d, s;
  for (int ch = 0; ch < 3; ++ch) {
    for (int i = 0; i < R && C > 1; ++i) {  // along each row
      c.assign(C, 0);
      d.assign(C - 1, 0);
      for (int j = 0; j < C; ++j) c[j] = colors[at(i, j)][ch];
      for (int j = 0; j + 1 < C; ++j) d[j] = norm(points[at(i, j + 1)] - points[at(i, j)]);
      line_slopes(c, d, s);
      for (int j = 0; j < C; ++j) out.u[at(i, j)][ch] = s[j];
    }
    for (int j = 0; j < C && R > 1; ++j) {  // along each column
      c.assign(R, 0);
      d.assign(R - 1, 0);
      for (int i = 0; i < R; ++i) c[i] = colors[at(i, j)][ch];
      for (int i = 0; i + 1 < R; ++i) d[i] = norm(points[at(i + 1, j)] - points[at(i, j)]);
      line_slopes(c, d, s);
      for (int i = 0; i < R; ++i) out.v[at(i, j)][ch] = s[i];
    }
  }
  return out;
}

}  // namespace surf2d
