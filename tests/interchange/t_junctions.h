#pragma once
// Test helper for the vector export's per-face patch levels: a patch side
// that no other patch shares and that is not on the outline must be a coarse
// face's side split on the fine side (a T-junction), and then the fine sides
// must cover it exactly: each is the coarse cubic's piece over its parameter
// interval (the same curve, to rounding), and the pieces join without a gap
// from one end to the other.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/types.h"

namespace surf2d::test {

using Cubic = std::array<Vec2, 4>;

inline Vec2 cubic_at(const Cubic& c, double t) {
  const double s = 1 - t;
  const double w[4] = {s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t};
  Vec2 q{0, 0};
  for (int k = 0; k < 4; ++k) q = q + c[k] * w[k];
  return q;
}

/// The piece of c over [t0, t1] (blossoms), as control points.
inline Cubic cubic_piece(const Cubic& c, double t0, double t1) {
  auto blossom = [&](double a, double b, double d) {
    std::array<Vec2, 4> q = c;
    const double ts[3] = {a, b, d};
    for (int level = 0; level < 3; ++level)
      for (int k = 0; k < 3 - level; ++k) q[k] = q[k] * (1 - ts[level]) + q[k + 1] * ts[level];
    return q[0];
  };
  return {blossom(t0, t0, t0), blossom(t0, t0, t1), blossom(t0, t1, t1), blossom(t1, t1, t1)};
}

/// The parameter of c nearest to q (dense samples, then bisection refinement)
/// and the distance there.
inline double nearest_parameter(const Cubic& c, Vec2 q, double* dist) {
  constexpr int kN = 512;
  double best_t = 0, best = 1e300;
  for (int i = 0; i <= kN; ++i) {
    const double t = static_cast<double>(i) / kN, d = norm(cubic_at(c, t) - q);
    if (d < best) best = d, best_t = t;
  }
  for (double h = 1.0 / kN; h > 1e-15; h *= 0.5)
    for (double t : {best_t - h, best_t + h})
      if (t >= 0 && t <= 1) {
        const double d = norm(cubic_at(c, t) - q);
        if (d < best) best = d, best_t = t;
      }
  *dist = best;
  return best_t;
}

/// True when sides `pieces[k]` (k in the result `used`) cover `coarse` as
/// described above, within eps (mesh units).
inline bool covered_by_pieces(const Cubic& coarse, const std::vector<Cubic>& sides, size_t self, double eps,
                              std::vector<size_t>* used) {
  Box2 box;
  for (const Vec2& p : coarse) box.add(p);
  struct Span {
    double t0, t1;
    size_t k;
  };
  std::vector<Span> spans;
  for (size_t k = 0; k < sides.size(); ++k) {
    if (k == self) continue;
    const Cubic& s = sides[k];
    if (s[0].x < box.x0 - eps || s[0].x > box.x1 + eps || s[0].y < box.y0 - eps || s[0].y > box.y1 + eps)
      continue;
    double d0, d1;
    double t0 = nearest_parameter(coarse, s[0], &d0), t1 = nearest_parameter(coarse, s[3], &d1);
    if (d0 > eps || d1 > eps) continue;
    Cubic piece = cubic_piece(coarse, t0, t1);
    bool same = true;
    for (int i = 0; i < 4; ++i) same = same && norm(piece[i] - s[i]) <= eps;
    if (!same) continue;
    if (t0 > t1) std::swap(t0, t1);
    spans.push_back({t0, t1, k});
  }
  std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.t0 < b.t0; });
  double reached = 0;
  for (const Span& s : spans) {
    if (s.t0 > reached + 1e-9) return false;  // a gap
    reached = std::max(reached, s.t1);
  }
  if (spans.size() < 2 || reached < 1 - 1e-9) return false;
  for (const Span& s : spans) used->push_back(s.k);
  return true;
}

/// The inner patch sides seen once (`once`): which are explained (a
/// T-junction side covered by others, or a piece of one), and how many
/// T-junction sides there are.
struct OnceSides {
  std::vector<std::uint8_t> explained;
  int t_sides = 0;
  int uncovered() const {
    int n = 0;
    for (auto e : explained) n += !e;
    return n;
  }
};
inline OnceSides explain_once_sides(const std::vector<Cubic>& once, double eps) {
  OnceSides out;
  out.explained.assign(once.size(), 0);
  for (size_t k = 0; k < once.size(); ++k) {
    std::vector<size_t> pieces;
    if (!covered_by_pieces(once[k], once, k, eps, &pieces)) continue;
    ++out.t_sides;
    out.explained[k] = 1;
    for (size_t q : pieces) out.explained[q] = 1;
  }
  return out;
}

}  // namespace surf2d::test
