#include "svg/path.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/errors.h"
#include "svg/detail/scan.h"

namespace surf2d::svg {
namespace {

bool is_command(char c) {
  switch (c) {
    case 'M': case 'm': case 'L': case 'l': case 'H': case 'h': case 'V': case 'v': case 'C': case 'c':
    case 'S': case 's': case 'Q': case 'q': case 'T': case 't': case 'A': case 'a': case 'Z': case 'z':
      return true;
    default:
      return false;
  }
}

char upper(char c) { return c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c; }

}  // namespace

Cubic line_cubic(Vec2 a, Vec2 b, SegmentSource source) {
  Cubic c;
  c.p0 = a;
  c.p1 = a + (1.0 / 3) * (b - a);
  c.p2 = a + (2.0 / 3) * (b - a);
  c.p3 = b;
  c.source = source;
  return c;
}

Vec2 evaluate(const Cubic& c, double t) {
  const double s = 1 - t;
  return (s * s * s) * c.p0 + (3 * s * s * t) * c.p1 + (3 * s * t * t) * c.p2 + (t * t * t) * c.p3;
}
Vec2 derivative(const Cubic& c, double t) {
  const double s = 1 - t;
  return (3 * s * s) * (c.p1 - c.p0) + (6 * s * t) * (c.p2 - c.p1) + (3 * t * t) * (c.p3 - c.p2);
}
Vec2 second_derivative(const Cubic& c, double t) {
  return (6 * (1 - t)) * (c.p2 - 2.0 * c.p1 + c.p0) + (6 * t) * (c.p3 - 2.0 * c.p2 + c.p1);
}

bool Path::empty() const { return segment_count() == 0; }
int Path::segment_count() const {
  int n = 0;
  for (const auto& s : subpaths) n += static_cast<int>(s.segments.size());
  return n;
}

std::vector<Cubic> arc_to_cubics(Vec2 from, double rx, double ry, double x_axis_rotation, bool large_arc,
                                 bool sweep, Vec2 to, double segment_degrees) {
  if (from == to) return {};
  rx = std::fabs(rx);
  ry = std::fabs(ry);
  if (rx == 0 || ry == 0) return {line_cubic(from, to, SegmentSource::Arc)};
  if (!(segment_degrees > 0 && segment_degrees <= 90))
    throw ArgumentError("arc_to_cubics: segment_degrees must be in (0, 90], got " + std::to_string(segment_degrees));
  const double phi = std::fmod(x_axis_rotation, 360.0) * std::numbers::pi / 180;
  const double cs = std::cos(phi), sn = std::sin(phi);
  // Step 1: (x1', y1').
  const double dx = (from.x - to.x) / 2, dy = (from.y - to.y) / 2;
  const double x1 = cs * dx + sn * dy, y1 = -sn * dx + cs * dy;
  // Radii correction (F.6.6): scale up when no ellipse fits.
  double lambda = (x1 / rx) * (x1 / rx) + (y1 / ry) * (y1 / ry);
  if (lambda > 1) {
    const double k = std::sqrt(lambda);
    rx *= k;
    ry *= k;
    lambda = 1;
  }
  // Step 2: (cx', cy'); (1 - lambda) / lambda is the spec's radicand divided
  // through by rx^2 ry^2 (no overflow for huge radii).
  double coef = std::sqrt(std::fmax(0.0, (1 - lambda) / lambda));
  if (large_arc == sweep) coef = -coef;
  const double cxp = coef * (rx * y1 / ry), cyp = coef * -(ry * x1 / rx);
  // Step 3: centre.
  const Vec2 centre{cs * cxp - sn * cyp + (from.x + to.x) / 2, sn * cxp + cs * cyp + (from.y + to.y) / 2};
  // Step 4: angles.
  const Vec2 u{(x1 - cxp) / rx, (y1 - cyp) / ry}, v{(-x1 - cxp) / rx, (-y1 - cyp) / ry};
  const double theta1 = std::atan2(u.y, u.x);
  double dtheta = std::atan2(cross(u, v), dot(u, v));
  if (!sweep && dtheta > 0) dtheta -= 2 * std::numbers::pi;
  if (sweep && dtheta < 0) dtheta += 2 * std::numbers::pi;
  // Radii or coordinates so extreme that the arithmetic overflows (inf / inf):
  // no arc can be drawn; the spec's out-of-range rule draws a line.
  if (!std::isfinite(dtheta) || !std::isfinite(theta1) || !std::isfinite(centre.x) || !std::isfinite(centre.y))
    return {line_cubic(from, to, SegmentSource::Arc)};
  const double max_step = segment_degrees * std::numbers::pi / 180;
  const int n = std::max(1, static_cast<int>(std::ceil(std::fabs(dtheta) / max_step - 1e-9)));
  const double step = dtheta / n;
  const double k = 4.0 / 3 * std::tan(step / 4);
  auto map = [&](double ux, double uy) {  // unit-circle point -> ellipse
    const double ex = rx * ux, ey = ry * uy;
    return Vec2{centre.x + cs * ex - sn * ey, centre.y + sn * ex + cs * ey};
  };
  std::vector<Cubic> out;
  out.reserve(n);
  for (int s = 0; s < n; ++s) {
    const double a0 = theta1 + s * step, a1 = theta1 + (s + 1) * step;
    const double c0 = std::cos(a0), s0 = std::sin(a0), c1 = std::cos(a1), s1 = std::sin(a1);
    Cubic c;
    c.source = SegmentSource::Arc;
    c.p0 = s == 0 ? from : out.back().p3;
    c.p1 = map(c0 - k * s0, s0 + k * c0);
    c.p2 = map(c1 + k * s1, s1 - k * c1);
    c.p3 = s == n - 1 ? to : map(c1, s1);
    out.push_back(c);
  }
  return out;
}

Path parse_path_data(std::string_view d, const PathOptions& options) {
  detail::Scanner sc{d};
  Path path;
  Vec2 p = options.start, start = options.start;
  bool have_subpath = false;  // a subpath is open for segments
  char cmd = 0, prev = 0;
  Vec2 last_cubic_ctrl, last_quad_ctrl;
  int command_index = -1;
  const bool implicit = options.implicit_start;

  auto open_subpath = [&] {
    if (!have_subpath) {
      path.subpaths.push_back(Subpath{p, {}, false});
      start = p;
      have_subpath = true;
    }
  };
  auto add = [&](Cubic c) {
    open_subpath();
    c.command = command_index;
    path.subpaths.back().segments.push_back(c);
  };
  auto num = [&](const char* what) {
    sc.skip_separator();
    return sc.expect_number(std::string(what) + " for " + quoted_text(std::string(1, cmd)));
  };
  auto point = [&](bool rel, const char* what) {
    const double x = num(what);
    const double y = num(what);
    return rel ? Vec2{p.x + x, p.y + y} : Vec2{x, y};
  };
  // The first control point of S / T: the reflection of the previous
  // segment's last control point when that segment was a curve of the same
  // kind (`full` / `smooth`), else the current point.
  auto reflected = [&](char full, char smooth, Vec2 last) {
    const char pu = upper(prev);
    return (pu == full || pu == smooth) ? 2.0 * p - last : p;
  };

  bool first = true;
  while (!sc.at_end()) {
    const char c = sc.peek();
    if (is_command(c)) {
      cmd = c;
      ++sc.i;
    } else if (cmd == 0 || upper(cmd) == 'Z') {
      if (cmd == 0)
        throw SyntaxError("path data must begin with a command (M or m), found '" + detail::excerpt(d, sc.i) +
                              "' at character " + std::to_string(sc.i + 1),
                          sc.i);
      // Numbers after Z, or a stray character.
      if (!sc.number_length(sc.i))
        throw SyntaxError("unexpected " + quoted_text(std::string(1, c)) + " at character " + std::to_string(sc.i + 1) +
                              "; path commands are M L H V C S Q T A Z (and lower case)",
                          sc.i);
      throw SyntaxError("a number after " + quoted_text(std::string(1, cmd)) + " at character " + std::to_string(sc.i + 1) +
                            " (Z takes no numbers; start the next subpath with M)",
                        sc.i);
    } else if (sc.number_length(sc.i) == 0 && c != ',') {
      throw SyntaxError("unexpected " + quoted_text(std::string(1, c)) + " at character " + std::to_string(sc.i + 1) +
                            "; path commands are M L H V C S Q T A Z (and lower case)",
                        sc.i);
    }
    // Otherwise: an implicit repetition of `cmd` ("L 1 2, 3 4"); the first
    // number read skips one comma.
    if (first && upper(cmd) != 'M' && !implicit)
      throw SyntaxError("path data must begin with M or m, not " + quoted_text(std::string(1, cmd)), 0);
    first = false;
    ++command_index;
    const bool rel = cmd >= 'a' && cmd <= 'z';
    const char up = upper(cmd);
    switch (up) {
      case 'M': {
        p = point(rel, "x, y");
        have_subpath = false;
        open_subpath();
        cmd = rel ? 'l' : 'L';  // further pairs are lines
        break;
      }
      case 'Z': {
        if (have_subpath) {
          if (!(p == start)) add(line_cubic(p, start, SegmentSource::Close));
          path.subpaths.back().closed = true;
        }
        p = start;
        have_subpath = false;
        break;
      }
      case 'L': {
        const Vec2 q = point(rel, "x, y");
        add(line_cubic(p, q));
        p = q;
        break;
      }
      case 'H': {
        const double x = num("x");
        const Vec2 q{rel ? p.x + x : x, p.y};
        add(line_cubic(p, q));
        p = q;
        break;
      }
      case 'V': {
        const double y = num("y");
        const Vec2 q{p.x, rel ? p.y + y : y};
        add(line_cubic(p, q));
        p = q;
        break;
      }
      case 'C':
      case 'S': {
        const Vec2 c1 = up == 'C' ? point(rel, "x1, y1") : reflected('C', 'S', last_cubic_ctrl);
        const Vec2 c2 = point(rel, "x2, y2");
        const Vec2 q = point(rel, "x, y");
        Cubic seg{p, c1, c2, q, SegmentSource::Cubic, 0};
        add(seg);
        last_cubic_ctrl = c2;
        p = q;
        break;
      }
      case 'Q':
      case 'T': {
        const Vec2 c1 = up == 'Q' ? point(rel, "x1, y1") : reflected('Q', 'T', last_quad_ctrl);
        const Vec2 q = point(rel, "x, y");
        Cubic seg{p, p + (2.0 / 3) * (c1 - p), q + (2.0 / 3) * (c1 - q), q, SegmentSource::Quadratic, 0};
        add(seg);
        last_quad_ctrl = c1;
        p = q;
        break;
      }
      case 'A': {
        const double rx = num("rx");
        const double ry = num("ry");
        const double rot = num("x-axis-rotation");
        sc.skip_separator();
        const bool large = sc.expect_flag("the large-arc flag");
        sc.skip_separator();
        const bool sw = sc.expect_flag("the sweep flag");
        const Vec2 q = point(rel, "x, y");
        for (const Cubic& seg : arc_to_cubics(p, rx, ry, rot, large, sw, q, options.arc_segment_degrees)) add(seg);
        p = q;
        break;
      }
      default:
        break;
    }
    prev = cmd;  // after M this is L / l: neither reflects a control point
  }
  return path;
}

Path rect_path(double x, double y, double w, double h, double rx, double ry) {
  Path path;
  Subpath s;
  auto line = [&](Vec2 a, Vec2 b) {
    if (!(a == b)) s.segments.push_back(line_cubic(a, b));
  };
  if (rx <= 0 || ry <= 0) {
    const Vec2 a{x, y}, b{x + w, y}, c{x + w, y + h}, e{x, y + h};
    s.start = a;
    line(a, b);
    line(b, c);
    line(c, e);
    line(e, a);
  } else {
    auto arc = [&](Vec2 a, Vec2 b) {
      for (Cubic c : arc_to_cubics(a, rx, ry, 0, false, true, b)) s.segments.push_back(c);
    };
    const Vec2 p0{x + rx, y}, p1{x + w - rx, y}, p2{x + w, y + ry}, p3{x + w, y + h - ry}, p4{x + w - rx, y + h},
        p5{x + rx, y + h}, p6{x, y + h - ry}, p7{x, y + ry};
    s.start = p0;
    line(p0, p1);
    arc(p1, p2);
    line(p2, p3);
    arc(p3, p4);
    line(p4, p5);
    arc(p5, p6);
    line(p6, p7);
    arc(p7, p0);
  }
  for (std::size_t k = 0; k < s.segments.size(); ++k) s.segments[k].command = static_cast<int>(k);
  s.closed = true;
  path.subpaths.push_back(std::move(s));
  return path;
}

Path ellipse_path(double cx, double cy, double rx, double ry) {
  Path path;
  Subpath s;
  const Vec2 p[4] = {{cx + rx, cy}, {cx, cy + ry}, {cx - rx, cy}, {cx, cy - ry}};
  s.start = p[0];
  for (int k = 0; k < 4; ++k) {
    auto arc = arc_to_cubics(p[k], rx, ry, 0, false, true, p[(k + 1) % 4]);
    for (Cubic c : arc) {
      c.command = k;
      s.segments.push_back(c);
    }
  }
  s.closed = true;
  path.subpaths.push_back(std::move(s));
  return path;
}

Path polyline_path(const std::vector<Vec2>& points, bool closed) {
  Path path;
  if (points.empty()) return path;
  Subpath s;
  s.start = points[0];
  for (std::size_t k = 1; k < points.size(); ++k) {
    Cubic c = line_cubic(points[k - 1], points[k]);
    c.command = static_cast<int>(k);
    s.segments.push_back(c);
  }
  if (closed) {
    if (!(points.back() == points[0])) {
      Cubic c = line_cubic(points.back(), points[0], SegmentSource::Close);
      c.command = static_cast<int>(points.size());
      s.segments.push_back(c);
    }
    s.closed = true;
  }
  path.subpaths.push_back(std::move(s));
  return path;
}

Subpath transformed(const Subpath& sub, const Transform& t) {
  Subpath out = sub;
  out.start = t.apply(sub.start);
  for (Cubic& c : out.segments) {
    c.p0 = t.apply(c.p0);
    c.p1 = t.apply(c.p1);
    c.p2 = t.apply(c.p2);
    c.p3 = t.apply(c.p3);
  }
  return out;
}

Path transformed(const Path& path, const Transform& t) {
  Path out;
  out.subpaths.reserve(path.subpaths.size());
  for (const auto& s : path.subpaths) out.subpaths.push_back(transformed(s, t));
  return out;
}

namespace {

/// Adds the extrema of one coordinate of a cubic to `lo`, `hi`.
void extrema(double a, double b, double c, double d, double& lo, double& hi) {
  lo = std::fmin(lo, std::fmin(a, d));
  hi = std::fmax(hi, std::fmax(a, d));
  // Derivative / 3: (b - a)(1-t)^2 + 2 (c - b)(1-t) t + (d - c) t^2 = A t^2 + B t + C.
  const double A = (b - a) - 2 * (c - b) + (d - c), B = 2 * ((c - b) - (b - a)), C = b - a;
  auto at = [&](double t) {
    if (t > 0 && t < 1) {
      const double s = 1 - t;
      const double v = s * s * s * a + 3 * s * s * t * b + 3 * s * t * t * c + t * t * t * d;
      lo = std::fmin(lo, v);
      hi = std::fmax(hi, v);
    }
  };
  if (std::fabs(A) < 1e-300) {
    if (B != 0) at(-C / B);
    return;
  }
  const double disc = B * B - 4 * A * C;
  if (disc < 0) return;
  const double sq = std::sqrt(disc);
  const double q = -0.5 * (B + (B < 0 ? -sq : sq));
  at(q / A);
  if (q != 0) at(C / q);
}

}  // namespace

Box2 bounds(const Path& path) {
  Box2 box;
  for (const auto& s : path.subpaths)
    for (const Cubic& c : s.segments) {
      double x0 = c.p0.x, x1 = c.p0.x, y0 = c.p0.y, y1 = c.p0.y;
      extrema(c.p0.x, c.p1.x, c.p2.x, c.p3.x, x0, x1);
      extrema(c.p0.y, c.p1.y, c.p2.y, c.p3.y, y0, y1);
      box.add({x0, y0});
      box.add({x1, y1});
    }
  return box;
}

double signed_area(const Subpath& sub) {
  // Area = 1/2 closed integral of (x y' - y x') dt; per cubic the integrand
  // is a polynomial of degree 5, which 3-point Gauss-Legendre integrates exactly.
  static const double node[3] = {0.5 - 0.5 * std::sqrt(0.6), 0.5, 0.5 + 0.5 * std::sqrt(0.6)};
  static const double weight[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
  double area = 0;
  for (const Cubic& c : sub.segments)
    for (int k = 0; k < 3; ++k) {
      const Vec2 p = evaluate(c, node[k]), dp = derivative(c, node[k]);
      area += weight[k] * cross(p, dp);
    }
  // Closing line (exact for a line: x y' - y x' is constant).
  const Vec2 a = sub.end(), b = sub.start;
  area += cross(a, b - a);
  return area / 2;
}

namespace {

void flatten_cubic(const Cubic& c, double tol, int depth, std::vector<Vec2>& out) {
  // Flatness: the curve stays within 3/4 of the control points' largest
  // distance from the chord.
  const Vec2 chord = c.p3 - c.p0;
  const double len = norm(chord);
  double dist;
  if (len > 0) {
    dist = std::fmax(std::fabs(cross(chord, c.p1 - c.p0)), std::fabs(cross(chord, c.p2 - c.p0))) / len;
    // Control points beyond the ends also bulge the curve.
    const double t1 = dot(c.p1 - c.p0, chord) / (len * len), t2 = dot(c.p2 - c.p0, chord) / (len * len);
    if (t1 < 0 || t1 > 1 || t2 < 0 || t2 > 1) dist = std::fmax(dist, std::fmax(norm(c.p1 - c.p0), norm(c.p2 - c.p3)));
  } else {
    dist = std::fmax(norm(c.p1 - c.p0), norm(c.p2 - c.p0));
  }
  if (depth >= 24 || 0.75 * dist <= tol) {
    out.push_back(c.p3);
    return;
  }
  // de Casteljau split at 1/2.
  const Vec2 a = 0.5 * (c.p0 + c.p1), b = 0.5 * (c.p1 + c.p2), e = 0.5 * (c.p2 + c.p3);
  const Vec2 ab = 0.5 * (a + b), be = 0.5 * (b + e), m = 0.5 * (ab + be);
  flatten_cubic(Cubic{c.p0, a, ab, m, c.source, c.command}, tol, depth + 1, out);
  flatten_cubic(Cubic{m, be, e, c.p3, c.source, c.command}, tol, depth + 1, out);
}

}  // namespace

std::vector<Vec2> flatten(const Subpath& sub, double tolerance) {
  if (!(tolerance > 0)) throw ArgumentError("flatten: tolerance must be > 0");
  std::vector<Vec2> out{sub.start};
  for (const Cubic& c : sub.segments) flatten_cubic(c, tolerance, 0, out);
  return out;
}

std::string to_path_data(const Path& path) {
  std::ostringstream os;
  os.precision(17);
  bool first = true;
  for (const auto& s : path.subpaths) {
    if (!first) os << ' ';
    first = false;
    os << 'M' << s.start.x << ' ' << s.start.y;
    for (const Cubic& c : s.segments)
      os << " C" << c.p1.x << ' ' << c.p1.y << ' ' << c.p2.x << ' ' << c.p2.y << ' ' << c.p3.x << ' ' << c.p3.y;
    if (s.closed) os << " Z";
  }
  return os.str();
}

std::vector<double> parse_number_list(std::string_view text) {
  detail::Scanner sc{text};
  std::vector<double> out;
  while (!sc.at_end()) {
    if (!out.empty()) sc.skip_separator();
    out.push_back(sc.expect_number("a number"));
  }
  return out;
}

}  // namespace surf2d::svg
