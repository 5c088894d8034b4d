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

Chain smooth_chain(const Chain& chain, double sigma) {
  Chain out = chain;
  const int n = static_cast<int>(chain.points.size());
  if (!(sigma > 0) || n < 3) return out;
  const int r = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> w(2 * r + 1);
  for (int k = -r; k <= r; ++k) w[k + r] = std::exp(-0.5 * k * k / (sigma * sigma));
  const bool closed = chain.closed;
  for (int i = 0; i < n; ++i) {
    if (!closed && (i == 0 || i == n - 1)) continue;  // ends stay (junctions are shared points)
    // open chains: the window shrinks symmetrically near the ends, so that
    // the ends' neighbourhoods are not pulled along the chain
    const int reach = closed ? r : std::min({r, i, n - 1 - i});
    Vec2 sum{0, 0};
    double ws = 0;
    for (int k = -reach; k <= reach; ++k) {
      const Vec2 q = chain.points[closed ? wrap(i + k, n) : i + k];
      sum = sum + w[k + r] * q;
      ws += w[k + r];
    }
    out.points[i] = (1.0 / ws) * sum;
  }
  return out;
}

void snap_points(FittedCurve& fc) {
  for (Vec2& p : fc.curve.points) p = {std::round(p.x * 256) / 256, std::round(p.y * 256) / 256};
}

void adjust_to_chain(FittedCurve& fc, const Chain& chain, int iterations) {
  const int m = static_cast<int>(fc.curve.points.size());
  if (m < 3 || iterations <= 0) return;
  for (int it = 0; it < iterations; ++it) {
    const auto fr = offset::frames(fc.curve);
    for (int k = 0; k < m; ++k) {
      if (fc.curve.corner[k] || (!fc.curve.closed && (k == 0 || k == m - 1))) continue;  // interpolated already
      // only the residual's normal part: shifts along the curve (the Greville
      // points are not where the pixels are, near clamped ends) are no error
      const Vec2 data = chain.points[fc.chain_index[k]];
      const Vec2 nrm = fr[k].normal;
      fc.curve.points[k] = fc.curve.points[k] + dot(data - fr[k].on_curve, nrm) * nrm;
    }
  }
}

FittedCurve fit_chain(const Chain& raw, const FitOptions& o) {
  const Chain chain = smooth_chain(raw, o.smoothing);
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
  // 3. corners: the 1-pixel test, with the half-spacing check (fit.h).
  // Points whose deviation is an arc's, at the densest spacing allowed, are
  // settled: not corners (the adjustment below takes the spline to them).
  const int half_min = std::max(1, smin / 2);
  std::set<int> settled;  // chain indices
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
      if (corner[k] || (!closed && (k == 0 || k == m - 1)) || settled.count(q[k])) continue;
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
    // the point of the chain between the neighbours furthest from their
    // chord: the apex, if this is a corner
    const Vec2 pa = P[prev], pb = P[next];
    const Vec2 chord_ab = pb - pa;
    const double chord_len = norm(chord_ab);
    int apex = here;
    double far = -1;
    for (int d = 1; d < g1 + g2; ++d) {
      const int i = closed ? wrap(prev + d, n) : prev + d;
      const double dist = chord_len > 0 ? std::abs(cross(chord_ab, P[i] - pa)) / chord_len : norm(P[i] - pa);
      if (dist > far) {
        far = dist;
        apex = i;
      }
    }
    // the half-spacing test at the apex: the sagitta of the pixels half the
    // (shorter) leg away on either side, each the mean of 3 pixels
    auto around = [&](int i) {
      Vec2 sum{0, 0};
      for (int d = -1; d <= 1; ++d) sum = sum + P[closed ? wrap(i + d, n) : std::clamp(i + d, 0, n - 1)];
      return (1.0 / 3) * sum;
    };
    const int la = forward_gap(prev, apex, n, closed), lb = forward_gap(apex, next, n, closed);
    const int h = std::max(1, std::min(la, lb) / 2);
    const Vec2 A = around(closed ? wrap(apex - h, n) : apex - h), B = around(closed ? wrap(apex + h, n) : apex + h);
    const Vec2 C = around(apex);
    // |A - 2C + B| / 6 is the displacement for equal legs; edge pixels are not
    // equally spaced along the edge (diagonal steps), so the legs' imbalance is
    // left out: the part normal to the chord AB, 2 sagitta / 6
    const Vec2 ab = B - A;
    const double chord = norm(ab);
    const double sagitta = chord > 0 ? std::abs(cross(ab, C - A)) / chord : norm(C - A);
    // the same measure at the current spacing, doubled back from half of it
    const double half = sagitta / 3 * (double(std::min(g1, g2)) / std::max(1, 2 * h));
    if (2 * half > o.corner_tolerance && la >= 1 && lb >= 1) {  // shrinks linearly with the spacing: a corner
      q[k] = apex;
      corner[k] = true;
      continue;
    }
    if (g1 < 2 * half_min || g2 < 2 * half_min) {  // an arc at the densest spacing
      settled.insert(here);
      continue;
    }
    // densify both sides and try again
    std::vector<std::pair<int, bool>> z;
    for (int j = 0; j < m; ++j) z.push_back({q[j], corner[j]});
    z.push_back({closed ? wrap(here - h1, n) : here - h1, false});
    z.push_back({closed ? wrap(here + h2, n) : here + h2, false});
    std::sort(z.begin(), z.end());
    z.erase(std::unique(z.begin(), z.end(), [](auto& x, auto& y) { return x.first == y.first; }), z.end());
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
  fc.junction[0] = !closed && raw.junction[0] >= 0;
  fc.junction[1] = !closed && raw.junction[1] >= 0;
  adjust_to_chain(fc, chain, o.adjust_iterations);
  snap_points(fc);
  return fc;
}

}  // namespace surf2d::cornsweet
