// Property tests over random non-crossing curve sets (closed and open
// B-splines, narrow regions, spirals, nested shapes, corners, junctions):
// Solution 1 satisfies Conditions 1 and 2 for any extents; Solution 2 does for
// extents below the local feature size, and flags (warns about) every fold
// it produces otherwise, which --fix-folds removes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "offset/check.h"
#include "offset/offset.h"

using namespace surf2d;
using namespace surf2d::offset;

namespace {

struct Gen {
  std::mt19937 rng;
  explicit Gen(unsigned seed) : rng(seed) {}
  double u(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  int i(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }

  DrawingCurve curve(std::vector<Vec2> pts, bool closed) {
    DrawingCurve c;
    c.curve.points = std::move(pts);
    c.curve.closed = closed;
    c.curve.corner.assign(c.curve.points.size(), false);
    const int n = static_cast<int>(c.curve.points.size());
    for (int k = closed ? 0 : 1; k < (closed ? n : n - 1); ++k) c.curve.corner[k] = u(0, 1) < 0.1;
    for (int s = 0; s < 2; ++s) {
      c.attributes[s].resize(n);
      c.enabled[s] = u(0, 1) < 0.85;
      for (auto& a : c.attributes[s]) a.height = u(-20, 20);
    }
    if (!c.enabled[0] && !c.enabled[1]) c.enabled[0] = true;
    c.ends = u(0, 1) < 0.5 ? EndStyle::Fade : EndStyle::Sharp;
    return c;
  }
  std::vector<Vec2> star(Vec2 c, double R, int n) {
    std::vector<Vec2> p;
    const double a = u(0, 0.35), k = i(2, 5), ph = u(0, 6.3);
    const bool cw = u(0, 1) < 0.5;
    for (int j = 0; j < n; ++j) {
      const double t = (cw ? -1 : 1) * 2 * M_PI * j / n;
      const double r = R * (1 + a * std::sin(k * t + ph)) * u(0.9, 1.0);
      p.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
    }
    return p;
  }
  std::vector<Vec2> walk(Vec2 start, double step, int n) {
    std::vector<Vec2> p{start};
    double ang = u(0, 6.3);
    for (int j = 1; j < n; ++j) {
      ang += u(-0.9, 0.9);
      p.push_back(p.back() + step * u(0.5, 1.5) * Vec2{std::cos(ang), std::sin(ang)});
    }
    return p;
  }
  std::vector<Vec2> spiral(Vec2 c, double a, double b, int n) {
    std::vector<Vec2> p;
    for (int j = 0; j < n; ++j) {
      const double t = 0.5 + 4 * M_PI * j / n;
      p.push_back({c.x + (a + b * t) * std::cos(t), c.y + (a + b * t) * std::sin(t)});
    }
    return p;
  }

  /// A random drawing of a few shapes that do not cross (rejection sampling).
  Drawing drawing() {
    for (;;) {
      Drawing d;
      d.domain = {0, 0, 200, 200};
      const int shapes = i(1, 4);
      for (int s = 0; s < shapes; ++s) {
        const Vec2 c{u(40, 160), u(40, 160)};
        switch (i(0, 5)) {
          case 0: d.curves.push_back(curve(star(c, u(10, 40), i(6, 18)), true)); break;
          case 1: d.curves.push_back(curve(walk(c, u(5, 15), i(3, 14)), false)); break;
          case 2: d.curves.push_back(curve(spiral(c, u(2, 5), u(2, 4), i(12, 30)), false)); break;
          case 3: {  // nested
            const double R = u(25, 45);
            d.curves.push_back(curve(star(c, R, i(8, 16)), true));
            d.curves.push_back(curve(star(c, R * u(0.2, 0.45), i(5, 10)), true));
            break;
          }
          case 4: {  // narrow region: two close parallel walks
            std::vector<Vec2> a = walk(c, u(6, 12), i(4, 10)), b;
            const double gap = u(0.5, 4);
            for (size_t k = 0; k < a.size(); ++k) {
              const Vec2 t = k + 1 < a.size() ? a[k + 1] - a[k] : a[k] - a[k - 1];
              const Vec2 nrm = (1 / norm(t)) * Vec2{-t.y, t.x};
              b.push_back(a[k] + gap * nrm);
            }
            d.curves.push_back(curve(a, false));
            d.curves.push_back(curve(b, false));
            break;
          }
          default: {  // junction of 3 curves at c
            const double a0 = u(0, 6.3);
            for (int k = 0; k < 3; ++k) {
              std::vector<Vec2> w{c};
              const double ang = a0 + k * 2.09 + u(-0.5, 0.5);
              for (int j = 1; j < i(3, 6); ++j)
                w.push_back(c + (j * u(8, 12)) * Vec2{std::cos(ang + 0.1 * j), std::sin(ang + 0.1 * j)});
              if (u(0, 1) < 0.5) std::reverse(w.begin(), w.end());
              d.curves.push_back(curve(w, false));
            }
          }
        }
      }
      bool ok = true;
      for (const auto& c : d.curves)
        for (Vec2 p : c.curve.points) ok = ok && p.x > 1 && p.y > 1 && p.x < 199 && p.y < 199;
      if (!ok) continue;
      try {
        validate_drawing(d);
      } catch (const InputError&) {
        continue;
      }
      return d;
    }
  }
};

/// Distance from p to the nearest control-polygon segment not incident to it.
double feature_size(const Drawing& d, int curve, int point) {
  const Vec2 p = d.curves[curve].curve.points[point];
  double best = INFINITY;
  for (size_t c = 0; c < d.curves.size(); ++c)
    for (const auto& s : control_polygon(d.curves[c].curve, static_cast<int>(c))) {
      if (s.a == p || s.b == p) continue;
      best = std::min(best, distance::segment_distance(s, p));
    }
  return best;
}

std::string dump(const Drawing& d) { return drawing_to_json(d); }

}  // namespace

TEST(Properties, Solution1SatisfiesConditionsForAnyExtents) {
  for (int raster = 0; raster < 2; ++raster) {
    const int runs = raster ? 40 : 400;
    int fixed = 0;
    for (int k = 0; k < runs; ++k) {
      Gen g(1000 + k + 100000 * raster);
      Drawing d = g.drawing();
      for (auto& c : d.curves)
        for (int s = 0; s < 2; ++s)
          for (auto& a : c.attributes[s]) a.extent = g.u(0, 1) < 0.2 ? INFINITY : g.u(0, 150);
      OffsetOptions o;
      o.solution = 1;
      o.raster = raster;
      o.pixel = 0.5;
      o.threshold = g.u(0, 1) < 0.5 ? g.u(2, 30) : -1;
      const OffsetResult r = make_control_meshes(d, o);
      // an independent re-check of the output
      const CheckReport check = check_control_meshes(r.meshes);
      ASSERT_TRUE(check.ok()) << "run " << k << " raster " << raster << "\n"
                              << check.describe() << dump(d);
      for (const auto& w : r.warnings) fixed += w.find("shrank") != std::string::npos;
    }
    std::cout << "[ info ] Solution 1 (" << (raster ? "raster" : "exact") << "): " << fixed << " of " << runs
              << " drawings needed the safety-net shrink\n";
  }
}

TEST(Properties, Solution2SatisfiesConditionsBelowTheLocalFeatureSize) {
  for (int raster = 0; raster < 2; ++raster) {
    const int runs = raster ? 40 : 400;
    unsigned seed = 5000 + 100000 * raster;
    for (int k = 0; k < runs; ++k) {
      Gen g(seed++);
      Drawing d = g.drawing();
      // Local feature size at Q_i: the distance to the nearest segment not
      // incident to Q_i, and, at a turn of the control polygon by the angle
      // theta between its legs, sin(theta / 2) times the shorter leg (there
      // the medial axis leaves Q_i along the bisector and the distance grows
      // only by sin(theta / 2) per unit length).
      double e = INFINITY;
      for (size_t c = 0; c < d.curves.size(); ++c) {
        const Curve& cv = d.curves[c].curve;
        const int n = static_cast<int>(cv.points.size());
        for (int i = 0; i < n; ++i) {
          e = std::min(e, 0.3 * feature_size(d, static_cast<int>(c), i));
          auto turn = [&](Vec2 a, Vec2 b) {
            const double theta = std::acos(std::clamp(dot(a, b) / (norm(a) * norm(b)), -1.0, 1.0));
            e = std::min(e, 0.3 * std::sin(theta / 2) * std::min(norm(a), norm(b)));
          };
          if (cv.closed || (i > 0 && i < n - 1)) {
            turn(cv.points[(i + n - 1) % n] - cv.points[i], cv.points[(i + 1) % n] - cv.points[i]);
            continue;
          }
          // a junction: the angles between this end's leg and the other curves' legs there
          const Vec2 leg = (i == 0 ? cv.points[1] : cv.points[n - 2]) - cv.points[i];
          for (size_t c2 = 0; c2 < d.curves.size(); ++c2) {
            const Curve& o = d.curves[c2].curve;
            const int m = static_cast<int>(o.points.size());
            if (c2 == c || o.closed) continue;
            if (o.points[0] == cv.points[i]) turn(leg, o.points[1] - o.points[0]);
            if (o.points[m - 1] == cv.points[i]) turn(leg, o.points[m - 2] - o.points[m - 1]);
          }
        }
      }
      // the raster variant resolves nothing below a few pixels (0.5 here)
      if (raster && e < 2.0) {
        --k;
        continue;
      }
      for (auto& c : d.curves)
        for (int s = 0; s < 2; ++s)
          for (auto& a : c.attributes[s]) a.extent = e;
      OffsetOptions o;
      o.solution = 2;
      o.raster = raster;
      o.pixel = 0.5;
      o.max_angle = 180;
      const OffsetResult r = make_control_meshes(d, o);
      const CheckReport check = check_control_meshes(r.meshes);
      ASSERT_TRUE(check.ok()) << "run " << k << " raster " << raster << " e " << e << "\n"
                              << check.describe() << dump(d);
    }
  }
}

TEST(Properties, Solution2FlagsItsFoldsAndFixesThem) {
  int flagged = 0;
  for (int k = 0; k < 150; ++k) {
    Gen g(9000 + k);
    Drawing d = g.drawing();
    for (auto& c : d.curves)
      for (int s = 0; s < 2; ++s)
        for (auto& a : c.attributes[s]) a.extent = g.u(0, 80);
    OffsetOptions o;
    o.solution = 2;
    const OffsetResult r = make_control_meshes(d, o);
    const CheckReport check = check_control_meshes(r.meshes);
    if (!check.ok()) {
      ++flagged;
      bool warned = false;
      for (const auto& w : r.warnings) warned = warned || w.find("fold/overlap") != std::string::npos;
      EXPECT_TRUE(warned) << "run " << k;
      EXPECT_FALSE(r.check.ok());
      o.fix_folds = true;
      const OffsetResult f = make_control_meshes(d, o);
      ASSERT_TRUE(check_control_meshes(f.meshes).ok()) << "run " << k << "\n"
                                                       << check_control_meshes(f.meshes).describe() << dump(d);
    } else {
      EXPECT_TRUE(r.check.ok());
    }
  }
  std::cout << "[ info ] Solution 2 with random extents: " << flagged << " of 150 drawings folded (flagged)\n";
}
