#include "cornsweet/fit.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "distance/segment.h"

namespace surf2d::cornsweet {
namespace {

int wrap(int i, int n) { return ((i % n) + n) % n; }

/// Index distance from a to b going forward (closed: modulo n).
int forward_gap(int a, int b, int n, bool closed) { return closed ? wrap(b - a, n) : b - a; }

}  // namespace

double my_curvature(const std::vector<Vec2>& p, int i, bool closed) {
  const int n = static_cast<int>(p.size());
  if (n < 3 || (!closed && (i <= 0 || i >= n - 1))) return 0;
  const Vec2 a = p[wrap(i - 1, n)], b = p[i], c = p[wrap(i + 1, n)];
  const double dx = c.x - a.x, dy = c.y - a.y;
  const double ddx = a.x - 2 * b.x + c.x, ddy = a.y - 2 * b.y + c.y;
  const double den = std::pow(dx * dx + dy * dy, 1.5);
  if (den == 0) return 0;
  return 4 * (dx * ddy - dy * ddx) / den;
}

double my_displacement(const std::vector<Vec2>& p, int i, bool closed) {
  const int n = static_cast<int>(p.size());
  if (n < 3 || (!closed && (i <= 0 || i >= n - 1))) return 0;
  const Vec2 a = p[wrap(i - 1, n)], b = p[i], c = p[wrap(i + 1, n)];
  return std::hypot(a.x / 6 - b.x / 3 + c.x / 6, a.y / 6 - b.y / 3 + c.y / 6);
}

double distance_to_chain(const Chain& chain, Vec2 p, int a, int b) {
  const auto& pts = chain.points;
  const int n = static_cast<int>(pts.size());
  double best = HUGE_VAL;
  if (n == 1) return norm(p - pts[0]);
  const int len = chain.closed ? wrap(b - a, n) : std::max(0, b - a);
  for (int k = 0; k < len; ++k) {
    const int i = chain.closed ? wrap(a + k, n) : a + k;
    const int j = chain.closed ? wrap(i + 1, n) : i + 1;
    if (j >= n) break;
    distance::Segment s;
    s.a = pts[i];
    s.b = pts[j];
    best = std::min(best, distance::segment_distance(s, p));
  }
  if (len == 0) best = norm(p - pts[wrap(a, n)]);
  return best;
}

FittedCurve fit_chain(const Chain& chain, const FitOptions& o) {
  const auto& P = chain.points;
  const int n = static_cast<int>(P.size());
  const bool closed = chain.closed && n >= 3;
  const int smin = std::max(1, o.min_spacing), smax = std::max(smin, o.max_spacing);
  std::vector<int> q;  // chain indices of the control points, sorted
  // 1. high curvature / displacement pixels, best first, spaced >= smin
  struct Cand {
    double score;
    int i;
  };
  std::vector<Cand> cand;
  for (int i = 0; i < n; ++i) {
    const double c = std::abs(my_curvature(P, i, closed)), d = my_displacement(P, i, closed);
    if (c > o.curvature && d > o.displacement) cand.push_back({c * d, i});
  }
  std::stable_sort(cand.begin(), cand.end(), [](const Cand& a, const Cand& b) { return a.score > b.score; });
  std::set<int> chosen;
  if (!closed) {
    chosen.insert(0);
    chosen.insert(n - 1);
  }
  auto far_enough = [&](int i) {
    for (int j : chosen) {
      const int d = closed ? std::min(wrap(i - j, n), wrap(j - i, n)) : std::abs(i - j);
      if (d < smin && !(!closed && (j == 0 || j == n - 1) && n <= smin)) return false;
    }
    return true;
  };
  for (const Cand& c : cand)
    if (far_enough(c.i)) chosen.insert(c.i);
  if (closed && chosen.empty()) chosen.insert(0);
  q.assign(chosen.begin(), chosen.end());
  // 2. gaps above smax get their middle pixel, recursively
  auto fill_gaps = [&](int limit) {
    for (bool again = true; again;) {
      again = false;
      std::vector<int> next;
      const int m = static_cast<int>(q.size());
      for (int k = 0; k < m; ++k) {
        next.push_back(q[k]);
        if (!closed && k == m - 1) break;
        const int a = q[k], b = q[wrap(k + 1, m)];
        const int gap = m == 1 ? n : forward_gap(a, b, n, closed);
        if (gap > limit) {
          next.push_back(closed ? wrap(a + (gap + 1) / 2, n) : a + (gap + 1) / 2);
          again = true;
        }
      }
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      q = std::move(next);
    }
  };
  fill_gaps(smax);
  if (closed)  // a closed curve needs three control points
    while (static_cast<int>(q.size()) < 3 && static_cast<int>(q.size()) < n) fill_gaps(std::max(1, n / 3 - 1));
  if (!closed && q.size() < 2) q = {0, n - 1};

  FittedCurve fc;
  fc.curve.closed = closed;
  std::vector<bool> corner;
  corner.assign(q.size(), false);
  // 3. corners: the 1-pixel test, with the half-spacing check (fit.h)
  const int half_min = std::max(1, smin / 2);
  for (int round = 0; round < 4 * n + 8; ++round) {
    fc.curve.points.clear();
    for (int i : q) fc.curve.points.push_back(P[i]);
    fc.curve.corner = corner;
    const int m = static_cast<int>(q.size());
    if (m < 3) break;
    const auto fr = offset::frames(fc.curve);
    int worst = -1;
    double worst_d = o.corner_tolerance;
    for (int k = 0; k < m; ++k) {
      if (corner[k] || (!closed && (k == 0 || k == m - 1))) continue;
      const int a = q[wrap(k - 1, m)], b = q[wrap(k + 1, m)];
      const double d = distance_to_chain(chain, fr[k].on_curve, a, b);
      if (d > worst_d) {
        worst_d = d;
        worst = k;
      }
    }
    if (worst < 0) break;
    const int k = worst;
    const int prev = q[wrap(k - 1, m)], here = q[k], next = q[wrap(k + 1, m)];
    const int g1 = forward_gap(prev, here, n, closed), g2 = forward_gap(here, next, n, closed);
    const int h1 = g1 / 2, h2 = g2 / 2;
    const Vec2 A = P[closed ? wrap(here - h1, n) : here - h1], B = P[closed ? wrap(here + h2, n) : here + h2];
    const Vec2 C = P[here];
    const double half = std::hypot(A.x - 2 * C.x + B.x, A.y - 2 * C.y + B.y) / 6;
    const bool can_densify = g1 >= 2 * half_min && g2 >= 2 * half_min;
    if (2 * half > o.corner_tolerance || !can_densify) {
      corner[k] = true;
      continue;
    }
    // densify both sides and try again
    std::vector<int> nq;
    std::vector<bool> nc;
    for (int j = 0; j < m; ++j) {
      if (j == k) {
        nq.push_back(closed ? wrap(here - h1, n) : here - h1);
        nc.push_back(false);
      }
      nq.push_back(q[j]);
      nc.push_back(corner[j]);
      if (j == k) {
        nq.push_back(closed ? wrap(here + h2, n) : here + h2);
        nc.push_back(false);
      }
    }
    // keep the order along the chain (closed chains may wrap at index 0)
    std::vector<std::pair<int, bool>> z;
    for (std::size_t j = 0; j < nq.size(); ++j) z.push_back({nq[j], nc[j]});
    std::sort(z.begin(), z.end());
    z.erase(std::unique(z.begin(), z.end(), [](auto& a, auto& b) { return a.first == b.first; }), z.end());
    q.clear();
    corner.clear();
    for (auto& [i, c] : z) {
      q.push_back(i);
      corner.push_back(c);
    }
  }
  fc.curve.points.clear();
  for (int i : q) fc.curve.points.push_back(P[i]);
  fc.curve.corner = corner;
  fc.curve.corner.resize(q.size(), false);
  fc.chain_index = q;
  return fc;
}

}  // namespace surf2d::cornsweet
