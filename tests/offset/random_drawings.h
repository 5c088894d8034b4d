#pragma once
// Random non-crossing drawings for the offset property tests: closed
// B-splines (star-like shapes), open ones (random walks), spirals, nested
// shapes, narrow regions (two close parallel walks, thin rings), junctions of
// three curves at a shared end point, with random corners, enabled sides,
// heights, end styles and some slope curves. Each drawing is validated
// (rejection sampling), so none has crossing curves.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "offset/drawing.h"

namespace surf2d::offset::testing {

enum ShapeKind { kClosed, kOpen, kSpiral, kNested, kNarrowPair, kNarrowRing, kJunction, kShapeKinds };
inline const char* shape_name(int k) {
  static const char* names[] = {"closed", "open", "spiral", "nested", "narrow pair", "narrow ring", "junction"};
  return names[k];
}

struct Gen {
  std::mt19937 rng;
  std::array<int, kShapeKinds> made{};  ///< shapes of the drawings returned so far, per kind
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
    if (u(0, 1) < 0.08) c.kind = CurveKind::Slope;
    return c;
  }
  std::vector<Vec2> star(Vec2 c, double R, int n, double a, int k, double ph, bool cw, bool jitter = true) {
    std::vector<Vec2> p;
    for (int j = 0; j < n; ++j) {
      const double t = (cw ? -1 : 1) * 2 * std::numbers::pi * j / n;
      const double r = R * (1 + a * std::sin(k * t + ph)) * (jitter ? u(0.9, 1.0) : 1.0);
      p.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
    }
    return p;
  }
  std::vector<Vec2> star(Vec2 c, double R, int n) {
    const double a = u(0, 0.35);
    const int k = i(2, 5);
    const double ph = u(0, 6.3);
    return star(c, R, n, a, k, ph, u(0, 1) < 0.5);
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
    const double turns = u(1.5, 3.0), ph = u(0, 6.3);
    const bool cw = u(0, 1) < 0.5;
    for (int j = 0; j < n; ++j) {
      const double t = 0.5 + 2 * turns * std::numbers::pi * j / n;
      const double ang = (cw ? -1 : 1) * t + ph;
      p.push_back({c.x + (a + b * t) * std::cos(ang), c.y + (a + b * t) * std::sin(ang)});
    }
    if (u(0, 1) < 0.5) std::reverse(p.begin(), p.end());
    return p;
  }

  /// A random drawing of 1-4 shapes that do not cross (rejection sampling).
  Drawing drawing() {
    for (;;) {
      Drawing d;
      d.domain = {0, 0, 200, 200};
      std::array<int, kShapeKinds> kinds{};
      const int shapes = i(1, 4);
      for (int s = 0; s < shapes; ++s) {
        const Vec2 c{u(40, 160), u(40, 160)};
        const int kind = i(0, kShapeKinds - 1);
        ++kinds[kind];
        switch (kind) {
          case kClosed: d.curves.push_back(curve(star(c, u(10, 40), i(6, 18)), true)); break;
          case kOpen: d.curves.push_back(curve(walk(c, u(5, 15), i(3, 14)), false)); break;
          case kSpiral: d.curves.push_back(curve(spiral(c, u(2, 5), u(2, 4), i(12, 30)), false)); break;
          case kNested: {
            const double R = u(25, 45);
            d.curves.push_back(curve(star(c, R, i(8, 16)), true));
            d.curves.push_back(curve(star(c, R * u(0.2, 0.45), i(5, 10)), true));
            break;
          }
          case kNarrowPair: {  // two close parallel walks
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
          case kNarrowRing: {  // two concentric closed curves a small gap apart
            const double R = u(15, 40), gap = u(0.5, 4), a = u(0, 0.3), ph = u(0, 6.3);
            const int k = i(2, 4), n = i(8, 20);
            const bool cw = u(0, 1) < 0.5;
            d.curves.push_back(curve(star(c, R, n, a, k, ph, cw, false), true));
            d.curves.push_back(curve(star(c, R - gap, n, a, k, ph, u(0, 1) < 0.5 ? cw : !cw, false), true));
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
      for (int k = 0; k < kShapeKinds; ++k) made[k] += kinds[k];
      return d;
    }
  }
};

}  // namespace surf2d::offset::testing
