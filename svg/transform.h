#pragma once
// 2D affine transforms as SVG writes them: matrix(a b c d e f) maps
// (x, y) to (a x + c y + e, b x + d y + f). `transform` attributes are lists
// of matrix(), translate(), scale(), rotate(), skewX() and skewY(), applied
// right to left ("translate(10) scale(2)" scales first).
#include <string>
#include <string_view>

#include "core/types.h"

namespace surf2d::svg {

struct Transform {
  double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;

  Vec2 apply(Vec2 p) const { return {a * p.x + c * p.y + e, b * p.x + d * p.y + f}; }
  /// The linear part only (directions, tangents).
  Vec2 apply_vector(Vec2 v) const { return {a * v.x + c * v.y, b * v.x + d * v.y}; }
  double determinant() const { return a * d - b * c; }
  /// sqrt(|det|): how lengths scale on average (stroke widths).
  double mean_scale() const;
  /// The largest factor by which the transform stretches any length (the
  /// larger singular value of the linear part).
  double max_scale() const;
  bool is_identity() const { return a == 1 && b == 0 && c == 0 && d == 1 && e == 0 && f == 0; }
  /// Throws ArgumentError when the determinant is 0 or not finite.
  Transform inverse() const;

  static Transform translate(double tx, double ty = 0) { return {1, 0, 0, 1, tx, ty}; }
  static Transform scale(double sx, double sy) { return {sx, 0, 0, sy, 0, 0}; }
  /// Rotation by `degrees` (positive: from +x towards +y, clockwise on screen)
  /// about (cx, cy).
  static Transform rotate(double degrees, double cx = 0, double cy = 0);
  static Transform skew_x(double degrees);
  static Transform skew_y(double degrees);

  /// l * r applies r first, then l.
  friend Transform operator*(const Transform& l, const Transform& r) {
    return {l.a * r.a + l.c * r.b, l.b * r.a + l.d * r.b, l.a * r.c + l.c * r.d,
            l.b * r.c + l.d * r.d, l.a * r.e + l.c * r.f + l.e, l.b * r.e + l.d * r.f + l.f};
  }
  friend bool operator==(const Transform&, const Transform&) = default;
};

/// Parses a `transform` attribute (SVG 1.1 grammar, which SVG 2 keeps):
/// functions separated by white space and/or commas, arguments by commas
/// and/or white space; "translate(tx)" means ty = 0, "scale(s)" sy = s,
/// "rotate(a cx cy)" rotates about (cx, cy). An empty or all-blank value is
/// the identity. Throws SyntaxError naming the position and what was
/// expected for anything else (unknown function, wrong argument count,
/// missing parenthesis, non-finite numbers).
Transform parse_transform(std::string_view text);

/// "matrix(a b c d e f)" with shortest round-trip numbers.
std::string to_string(const Transform& t);

}  // namespace surf2d::svg
