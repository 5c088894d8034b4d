// Solution 1, step 2(b) (offset/detail/crossings.h): truncate_crossings()
// against a plain simulation of the rule it implements, on random rays.
//
// The reference below is the rule written out with no data structure: every
// live pair carries the key it was last given; each round the least queued
// (key, lo, hi) is taken; if its key is no longer its count (the crossings
// on both rays before the pair's intersection, counted afresh) it is stale
// and leaves the queue; otherwise both rays are cut at the intersection (a
// tagged ray only when both are), every pair of the two rays is re-tested
// (rays_cross(ray, partner), as the fast path does), every live pair on the
// two rays and on their partners is queued again with its count as key, and
// the pair itself is dropped. At most 4 n + 10 cuts. The fast path must give
// the same outer points bit for bit, the same number of cuts and of stale
// pops, on rays normal to random wavy curves (both sides, the concave side's
// rays crossing dozens of others, as on the curves of a drawing), random
// segments, and fans of rays through common points (many crossings at the
// same parameter: ties of counts and of parameters).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "offset/detail/crossings.h"

using namespace surf2d;
using namespace surf2d::offset::detail;

namespace {

struct RefStats {
  long truncations = 0, stale = 0;
};

RefStats reference_truncate(std::vector<Ray>& rays) {
  struct P {
    int a, b;       // a < b
    double ta, tb;  // parameters on a and on b
    bool alive = true, queued = true;
    int key = 0;
  };
  const int n = static_cast<int>(rays.size());
  std::vector<P> ps;
  for (auto [i, k] : crossing_pairs(rays)) {
    double ti = 0, tk = 0;
    if (rays_cross(rays[i], rays[k], ti, tk)) ps.push_back({i, k, ti, tk});
  }
  std::vector<std::vector<int>> on(n);
  for (int s = 0; s < static_cast<int>(ps.size()); ++s) {
    on[ps[s].a].push_back(s);
    on[ps[s].b].push_back(s);
  }
  auto param = [&](const P& p, int r) { return r == p.a ? p.ta : p.tb; };
  auto count = [&](int r, double t) {
    int c = 0;
    for (int s : on[r])
      if (ps[s].alive && param(ps[s], r) < t) ++c;
    return c;
  };
  auto current = [&](const P& p) { return count(p.a, p.ta) + count(p.b, p.tb); };
  for (P& p : ps) p.key = current(p);
  auto requeue = [&](int r) {
    for (int s : on[r])
      if (ps[s].alive) ps[s].queued = true, ps[s].key = current(ps[s]);
  };
  auto refresh = [&](int r) {
    std::vector<int> partners;
    for (int s : on[r]) {
      P& p = ps[s];
      if (!p.alive) continue;
      const int o = p.a == r ? p.b : p.a;
      partners.push_back(o);
      double tr = 0, to = 0;
      if (!rays_cross(rays[r], rays[o], tr, to)) p.alive = false;
      else if (p.a == r) p.ta = tr, p.tb = to;
      else p.ta = to, p.tb = tr;
    }
    requeue(r);
    for (int o : partners) requeue(o);
  };
  RefStats st;
  while (st.truncations < 4L * n + 10) {
    int best = -1;
    for (int s = 0; s < static_cast<int>(ps.size()); ++s)
      if (ps[s].alive && ps[s].queued &&
          (best < 0 || std::tie(ps[s].key, ps[s].a, ps[s].b) < std::tie(ps[best].key, ps[best].a, ps[best].b)))
        best = s;
    if (best < 0) break;
    P& p = ps[best];
    p.queued = false;
    if (current(p) != p.key) {
      ++st.stale;
      continue;
    }
    ++st.truncations;
    const int i = p.a, k = p.b;
    const Vec2 I = rays[i].q + p.ta * (rays[i].outer - rays[i].q);
    const bool both = rays[i].tagged && rays[k].tagged;
    if (!rays[i].tagged || both) rays[i].outer = I;
    if (!rays[k].tagged || both) rays[k].outer = I;
    refresh(i);
    refresh(k);
    ps[best].alive = false;
  }
  return st;
}

struct Rng {
  std::mt19937 g;
  explicit Rng(unsigned seed) : g(seed) {}
  double u(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  int i(int a, int b) { return std::uniform_int_distribution<int>(a, b)(g); }
};

/// Rays along the normals of a random wavy curve (a sum of sines, open or
/// closed), on both sides, with random extents: the shape of Solution 1's
/// rays on a drawing's curve. Some are tagged (corners, ends).
std::vector<Ray> curve_rays(Rng& r) {
  const int n = r.i(20, 260);
  const bool closed = r.u(0, 1) < 0.3;
  const double amp = r.u(5, 60), freq = r.i(1, 6), ext = r.u(5, 80);
  std::vector<Vec2> p(n);
  for (int j = 0; j < n; ++j) {
    const double s = double(j) / (closed ? n : n - 1);
    if (closed) {
      const double a = 2 * std::numbers::pi * s, rad = 100 + amp * std::sin(freq * a);
      p[j] = {rad * std::cos(a), rad * std::sin(a)};
    } else {
      p[j] = {300 * s, amp * std::sin(2 * std::numbers::pi * freq * s) + 0.3 * amp * std::sin(7.3 * s)};
    }
  }
  std::vector<Ray> rays;
  for (int j = 0; j < n; ++j) {
    const Vec2 a = p[j > 0 ? j - 1 : (closed ? n - 1 : 0)], b = p[j + 1 < n ? j + 1 : (closed ? 0 : n - 1)];
    const Vec2 d = b - a;
    const double len = norm(d);
    if (len == 0) continue;
    const Vec2 nrm{-d.y / len, d.x / len};
    for (double side : {1.0, -1.0}) {
      if (r.u(0, 1) < 0.1) continue;  // a disabled side now and then
      const double e = ext * r.u(0.5, 1.5);
      const bool tagged = (!closed && (j == 0 || j == n - 1)) || r.u(0, 1) < 0.03;
      rays.push_back({p[j], p[j] + (side * e) * nrm, tagged});
    }
  }
  return rays;
}

/// Random segments in a box; a few share a base or outer point.
std::vector<Ray> segment_rays(Rng& r) {
  const int n = r.i(5, 120);
  std::vector<Ray> rays;
  for (int j = 0; j < n; ++j) {
    Ray y{{r.u(0, 100), r.u(0, 100)}, {r.u(0, 100), r.u(0, 100)}, r.u(0, 1) < 0.15};
    if (j > 0 && r.u(0, 1) < 0.1) y.q = rays[r.i(0, j - 1)].q;
    if (j > 0 && r.u(0, 1) < 0.1) y.outer = rays[r.i(0, j - 1)].outer;
    rays.push_back(y);
  }
  return rays;
}

/// Rays from a circle (and from small-integer points) through a few common
/// points: many crossings at exactly the same point and parameter.
std::vector<Ray> fan_rays(Rng& r) {
  std::vector<Ray> rays;
  const int centres = r.i(1, 4);
  for (int c = 0; c < centres; ++c) {
    const Vec2 m{double(r.i(-20, 20)), double(r.i(-20, 20))};
    const int k = r.i(3, 30);
    for (int j = 0; j < k; ++j) {
      const double a = 2 * std::numbers::pi * j / k;
      const Vec2 q{m.x + 16 * std::cos(a), m.y + 16 * std::sin(a)};
      rays.push_back({q, q + r.u(1.2, 2.5) * (m - q), r.u(0, 1) < 0.1});
    }
  }
  for (int j = r.i(0, 40); j > 0; --j)  // grid segments: collinear and concurrent crossings
    rays.push_back({{double(r.i(-30, 30)), double(r.i(-30, 30))}, {double(r.i(-30, 30)), double(r.i(-30, 30))}, false});
  return rays;
}

bool same_bits(const std::vector<Ray>& a, const std::vector<Ray>& b) {
  for (size_t j = 0; j < a.size(); ++j)
    if (!(a[j].outer.x == b[j].outer.x && a[j].outer.y == b[j].outer.y)) return false;
  return true;
}

}  // namespace

TEST(Crossings, PairsAreEveryCrossingPair) {
  Rng r(7);
  for (int trial = 0; trial < 150; ++trial) {
    const int kind = trial % 3;
    const std::vector<Ray> rays = kind == 0 ? curve_rays(r) : kind == 1 ? segment_rays(r) : fan_rays(r);
    std::set<std::pair<int, int>> brute;
    for (int i = 0; i < static_cast<int>(rays.size()); ++i)
      for (int k = i + 1; k < static_cast<int>(rays.size()); ++k) {
        double a = 0, b = 0;
        if (rays_cross(rays[i], rays[k], a, b) || rays_cross(rays[k], rays[i], b, a)) brute.insert({i, k});
      }
    const auto found = crossing_pairs(rays);
    const std::set<std::pair<int, int>> got(found.begin(), found.end());
    EXPECT_EQ(got.size(), found.size()) << "trial " << trial << ": a pair reported twice";
    EXPECT_EQ(got, brute) << "trial " << trial;
  }
}

TEST(Crossings, TruncationEqualsThePlainRule) {
  Rng r(2026);
  long pairs = 0, truncations = 0, stale = 0, ties = 0;
  int max_bound = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int kind = trial % 3;
    std::vector<Ray> fast = kind == 0 ? curve_rays(r) : kind == 1 ? segment_rays(r) : fan_rays(r);
    std::vector<Ray> ref = fast;
    const TruncationStats st = truncate_crossings(fast);
    const RefStats rs = reference_truncate(ref);
    ASSERT_TRUE(same_bits(fast, ref)) << "trial " << trial << " (kind " << kind << ", " << fast.size() << " rays)";
    ASSERT_EQ(st.truncations, rs.truncations) << "trial " << trial;
    ASSERT_EQ(st.stale, rs.stale) << "trial " << trial;
    pairs += st.pairs;
    truncations += st.truncations;
    stale += st.stale;
    max_bound = std::max(max_bound, st.bound);
    for (size_t a = 0; a < fast.size(); ++a)  // rays ending at the same point
      for (size_t b = a + 1; b < fast.size(); ++b) ties += fast[a].outer == fast[b].outer && fast[a].outer != fast[a].q;
  }
  std::printf("[          ] %ld crossing pairs, %ld truncations, %ld stale pops, %ld shared end points, "
              "bound C up to %d\n",
              pairs, truncations, stale, ties, max_bound);
  // the inputs reach every path: stale pops (the drop of a pair still
  // crossing by rounding), candidate bounds above 0, shared end points
  EXPECT_GT(stale, 0);
  EXPECT_GT(max_bound, 0);
  EXPECT_GT(ties, 0);
  EXPECT_GT(truncations, 1000);
}

// What the rule achieves: with no tagged rays and the cap not reached, no
// two rays cross any more except at an end point (parameters within 1e-9 of
// 1, where a pair dropped at its intersection still meets by rounding).
TEST(Crossings, UntaggedRaysNoLongerCross) {
  Rng r(11);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Ray> rays = trial % 2 ? curve_rays(r) : segment_rays(r);
    for (Ray& y : rays) y.tagged = false;
    const TruncationStats st = truncate_crossings(rays);
    if (st.truncations >= 4L * static_cast<long>(rays.size()) + 10) continue;
    for (size_t i = 0; i < rays.size(); ++i)
      for (size_t k = i + 1; k < rays.size(); ++k) {
        double a = 0, b = 0;
        if (rays_cross(rays[i], rays[k], a, b))
          EXPECT_TRUE(a > 1 - 1e-9 || b > 1 - 1e-9) << "trial " << trial << ": rays " << i << " and " << k
                                                    << " still cross at " << a << ", " << b;
      }
  }
}
