#include "svg/transform.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/errors.h"
#include "svg/detail/scan.h"

namespace surf2d::svg {

double Transform::mean_scale() const { return std::sqrt(std::fabs(determinant())); }

double Transform::max_scale() const {
  // Largest singular value of [[a c] [b d]].
  const double p = a * a + b * b + c * c + d * d;
  const double det = determinant();
  const double q = std::sqrt(std::fmax(0.0, p * p / 4 - det * det));
  return std::sqrt(p / 2 + q);
}

Transform Transform::inverse() const {
  const double det = determinant();
  if (!(det != 0) || !std::isfinite(det))
    throw ArgumentError("transform " + to_string(*this) + " is not invertible (determinant " + std::to_string(det) +
                        ")");
  const double ia = d / det, ib = -b / det, ic = -c / det, id = a / det;
  return {ia, ib, ic, id, -(ia * e + ic * f), -(ib * e + id * f)};
}

Transform Transform::rotate(double degrees, double cx, double cy) {
  const double r = degrees * std::numbers::pi / 180;
  double cs = std::cos(r), sn = std::sin(r);
  // Exact values at multiples of 90 degrees (no 6e-17 residues).
  if (std::fmod(degrees, 90.0) == 0) {
    cs = std::round(cs);
    sn = std::round(sn);
  }
  const Transform rot{cs, sn, -sn, cs, 0, 0};
  if (cx == 0 && cy == 0) return rot;
  return translate(cx, cy) * rot * translate(-cx, -cy);
}

Transform Transform::skew_x(double degrees) {
  return {1, 0, std::tan(degrees * std::numbers::pi / 180), 1, 0, 0};
}
Transform Transform::skew_y(double degrees) {
  return {1, std::tan(degrees * std::numbers::pi / 180), 0, 1, 0, 0};
}

Transform parse_transform(std::string_view text) {
  detail::Scanner sc{text};
  Transform result;
  bool first = true;
  while (true) {
    if (!first) sc.skip_separator();
    if (sc.at_end()) break;
    first = false;
    const std::size_t name_at = sc.i;
    while (sc.i < text.size() && ((text[sc.i] >= 'a' && text[sc.i] <= 'z') || (text[sc.i] >= 'A' && text[sc.i] <= 'Z')))
      ++sc.i;
    const std::string name(text.substr(name_at, sc.i - name_at));
    int min_args = 0, max_args = 0;
    if (name == "matrix") min_args = max_args = 6;
    else if (name == "translate" || name == "scale") min_args = 1, max_args = 2;
    else if (name == "rotate") min_args = 1, max_args = 3;
    else if (name == "skewX" || name == "skewY") min_args = max_args = 1;
    else
      throw SyntaxError("expected matrix, translate, scale, rotate, skewX or skewY at character " +
                            std::to_string(name_at + 1) + " in '" + detail::excerpt(text, name_at) + "'",
                        name_at);
    sc.skip_space();
    if (sc.peek() != '(')
      throw SyntaxError("expected '(' after " + name + " at character " + std::to_string(sc.i + 1), sc.i);
    ++sc.i;
    double v[6] = {};
    int n = 0;
    while (true) {
      sc.skip_space();
      if (sc.peek() == ')') break;
      if (n > 0) sc.skip_separator();
      if (n == max_args)
        throw SyntaxError(name + "() takes at most " + std::to_string(max_args) + " numbers; more at character " +
                              std::to_string(sc.i + 1),
                          sc.i);
      v[n++] = sc.expect_number("a number or ')' in " + name + "()");
    }
    if (n < min_args || (name == "rotate" && n == 2))
      throw SyntaxError(name + "() needs " +
                            (name == "rotate" ? std::string("1 or 3 numbers (angle [cx cy])")
                             : min_args == max_args ? std::to_string(min_args) + " numbers"
                                                    : std::to_string(min_args) + " or " + std::to_string(max_args) +
                                                          " numbers") +
                            ", got " + std::to_string(n) + " (at character " + std::to_string(sc.i + 1) + ")",
                        sc.i);
    ++sc.i;  // ')'
    Transform t;
    if (name == "matrix") t = {v[0], v[1], v[2], v[3], v[4], v[5]};
    else if (name == "translate") t = Transform::translate(v[0], n > 1 ? v[1] : 0);
    else if (name == "scale") t = Transform::scale(v[0], n > 1 ? v[1] : v[0]);
    else if (name == "rotate") t = Transform::rotate(v[0], n > 1 ? v[1] : 0, n > 1 ? v[2] : 0);
    else if (name == "skewX") t = Transform::skew_x(v[0]);
    else t = Transform::skew_y(v[0]);
    result = result * t;
  }
  return result;
}

std::string to_string(const Transform& t) {
  std::ostringstream os;
  os.precision(17);
  os << "matrix(" << t.a << ' ' << t.b << ' ' << t.c << ' ' << t.d << ' ' << t.e << ' ' << t.f << ')';
  return os.str();
}

}  // namespace surf2d::svg
