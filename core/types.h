#pragma once
// Small value types shared by every module.
#include <array>
#include <cmath>

namespace surf2d {

struct Vec2 {
  double x = 0, y = 0;
  friend Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
  friend Vec2 operator*(Vec2 a, double s) { return {s * a.x, s * a.y}; }
  friend bool operator==(Vec2 a, Vec2 b) = default;
};
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }

/// A colour triple. Its meaning (sRGB-encoded, linear sRGB or CIELAB) is given
/// by context: gradient meshes store sRGB-encoded values in [0,1].
using Color3 = std::array<float, 3>;

/// Axis-aligned box; empty when x0 > x1.
struct Box2 {
  double x0 = 1, y0 = 1, x1 = 0, y1 = 0;
  bool empty() const { return x0 > x1 || y0 > y1; }
  void add(Vec2 p) {
    if (empty()) { x0 = x1 = p.x; y0 = y1 = p.y; return; }
    x0 = std::fmin(x0, p.x); x1 = std::fmax(x1, p.x);
    y0 = std::fmin(y0, p.y); y1 = std::fmax(y1, p.y);
  }
};

}  // namespace surf2d
