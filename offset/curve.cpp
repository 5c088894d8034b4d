#include "offset/curve.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "core/errors.h"

namespace surf2d::offset {
namespace {

int wrap(int i, int n) { return ((i % n) + n) % n; }

/// Clamped uniform knot vector for `count` control points of degree p.
std::vector<double> clamped_knots(int count, int p) {
  std::vector<double> knots;
  const int interior = count - p - 1;
  for (int i = 0; i <= p; ++i) knots.push_back(0);
  for (int i = 1; i <= interior; ++i) knots.push_back(i);
  for (int i = 0; i <= p; ++i) knots.push_back(interior + 1);
  return knots;
}

/// de_boor() on accessors: ctrl(i) for i < n, knot(i); touches only the
/// p + 1 control points of u's span (binary search for the span, the same
/// span and the same arithmetic as de Boor's algorithm on the full
/// vectors): O(log n + p^2).
template <class C, class K>
Vec2 de_boor_local(C&& ctrl, int n, K&& knot, int p, double u) {
  // smallest k in [p, n-1] with k == n-1 or u < knot(k+1) (knots non-decreasing)
  int lo = p, hi = std::max(p, n - 1);
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (u >= knot(mid + 1)) lo = mid + 1;
    else hi = mid;
  }
  const int k = lo;
  std::array<Vec2, 4> d;
  for (int j = 0; j <= p; ++j) d[j] = ctrl(j + k - p);
  for (int r = 1; r <= p; ++r) {
    for (int j = p; j >= r; --j) {
      const double denom = knot(j + 1 + k - r) - knot(j + k - p);
      const double alpha = denom > 0 ? (u - knot(j + k - p)) / denom : 0.0;
      d[j] = (1.0 - alpha) * d[j - 1] + alpha * d[j];
    }
  }
  return d[p];
}

Vec2 rotate(Vec2 v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

}  // namespace

std::vector<Piece> pieces(const Curve& curve) {
  const int n = static_cast<int>(curve.points.size());
  if (curve.corner.size() != curve.points.size())
    throw ArgumentError("offset::pieces: " + std::to_string(curve.corner.size()) + " corner tags for " +
                        std::to_string(n) + " control points");
  if (n < (curve.closed ? 3 : 2))
    throw ArgumentError("offset::pieces: a " + std::string(curve.closed ? "closed" : "open") +
                        " curve needs at least " + (curve.closed ? "3" : "2") + " control points, got " +
                        std::to_string(n));
  std::vector<Piece> result;
  if (!curve.closed) {
    int start = 0;
    for (int i = 1; i < n; ++i) {
      if (i == n - 1 || curve.corner[i]) {
        result.push_back({start, i - start + 1, false});
        start = i;
      }
    }
    return result;
  }
  std::vector<int> corners;
  for (int i = 0; i < n; ++i)
    if (curve.corner[i]) corners.push_back(i);
  if (corners.empty()) return {{0, n, true}};
  for (size_t c = 0; c < corners.size(); ++c) {
    const int a = corners[c];
    const int b = c + 1 < corners.size() ? corners[c + 1] : corners[0] + n;
    result.push_back({a, b - a + 1, false});
  }
  return result;
}

CurvePoint evaluate(const Curve& curve, const Piece& piece, double t) {
  t = std::clamp(t, 0.0, 1.0);
  const int n = static_cast<int>(curve.points.size());
  if (piece.periodic) {
    const double U = t * n;
    int s = std::min(static_cast<int>(std::floor(U)), n - 1);
    const double u = U - s;
    const Vec2 p0 = curve.points[wrap(s - 1, n)], p1 = curve.points[wrap(s, n)];
    const Vec2 p2 = curve.points[wrap(s + 1, n)], p3 = curve.points[wrap(s + 2, n)];
    const double u2 = u * u, u3 = u2 * u;
    const double b0 = (1 - u) * (1 - u) * (1 - u) / 6, b1 = (3 * u3 - 6 * u2 + 4) / 6;
    const double b2 = (-3 * u3 + 3 * u2 + 3 * u + 1) / 6, b3 = u3 / 6;
    const double d0 = -(1 - u) * (1 - u) / 2, d1 = (9 * u2 - 12 * u) / 6;
    const double d2 = (-9 * u2 + 6 * u + 3) / 6, d3 = u2 / 2;
    CurvePoint r;
    r.position = b0 * p0 + b1 * p1 + b2 * p2 + b3 * p3;
    r.derivative = static_cast<double>(n) * (d0 * p0 + d1 * p1 + d2 * p2 + d3 * p3);
    return r;
  }
  // O(log count) per call: only the span's control points are touched
  // (clamped_knots(count, p)[i] computed on the fly; same values)
  const int p = std::min(3, piece.count - 1);
  const int interior = piece.count - p - 1;
  auto knot = [&](int i) -> double { return i <= p ? 0.0 : i <= p + interior ? double(i - p) : double(interior + 1); };
  auto ctrl = [&](int j) { return curve.points[wrap(piece.first + j, n)]; };
  const double L = interior + 1;
  const double u = t * L;
  CurvePoint r;
  r.position = de_boor_local(ctrl, piece.count, knot, p, u);
  // Derivative: a B-spline of degree p-1 on the trimmed knots.
  auto dctrl = [&](int j) {
    const double denom = knot(j + p + 1) - knot(j + 1);
    return denom > 0 ? (p / denom) * (ctrl(j + 1) - ctrl(j)) : Vec2{};
  };
  auto dknot = [&](int i) { return knot(i + 1); };
  r.derivative = L * (p == 1 ? dctrl(0) : de_boor_local(dctrl, piece.count - 1, dknot, p - 1, u));
  return r;
}

std::vector<PointFrame> frames(const Curve& curve) {
  const std::vector<Piece> ps = pieces(curve);
  const int n = static_cast<int>(curve.points.size());
  std::vector<PointFrame> result(n);
  std::vector<bool> seen(n, false);
  for (int k = 0; k < static_cast<int>(ps.size()); ++k) {
    const Piece& piece = ps[k];
    if (piece.periodic) {
      for (int i = 0; i < n; ++i) {
        PointFrame& f = result[i];
        f.piece = k;
        f.t = static_cast<double>(i) / n;
        const CurvePoint c = evaluate(curve, piece, f.t);
        f.on_curve = c.position;
        f.tangent = normalized(c.derivative);
        f.normal = f.normal_in = f.normal_out = perp(f.tangent);
        seen[i] = true;
      }
      continue;
    }
    const int p = std::min(3, piece.count - 1);
    const std::vector<double> knots = clamped_knots(piece.count, p);
    const double L = knots.back();
    for (int j = 0; j < piece.count; ++j) {
      const int i = wrap(piece.first + j, n);
      double g = 0;
      for (int q = 1; q <= p; ++q) g += knots[j + q];
      g /= p;
      const double t = g / L;
      const CurvePoint c = evaluate(curve, piece, t);
      const Vec2 tangent = normalized(c.derivative);
      PointFrame& f = result[i];
      const bool boundary = (j == 0 || j == piece.count - 1);
      if (!boundary) {
        f = PointFrame{k, t, c.position, tangent, perp(tangent), false, perp(tangent), perp(tangent)};
      } else if (j == 0) {
        // start of this piece: outgoing side
        if (!seen[i]) f.normal_in = perp(tangent);  // open-curve start: only one side
        f.piece = k;
        f.t = t;
        f.on_curve = c.position;
        f.normal_out = perp(tangent);
        f.is_corner = true;
      } else {
        f.normal_in = perp(tangent);
        if (!seen[i]) {
          f.piece = k;
          f.t = t;
          f.on_curve = c.position;
          f.normal_out = perp(tangent);  // open-curve end: only one side
        }
        f.is_corner = true;
      }
      seen[i] = true;
    }
  }
  for (int i = 0; i < n; ++i) {
    PointFrame& f = result[i];
    if (f.is_corner) {
      Vec2 s = f.normal_in + f.normal_out;
      if (norm(s) < 1e-9) s = rotate(f.normal_in, -std::numbers::pi / 2);  // cusp: point along the curve
      f.normal = normalized(s);
      f.tangent = Vec2{f.normal.y, -f.normal.x};
    }
    // N_i must lie strictly left of both legs of the control polygon at Q_i
    // (so -N_i lies right of both): otherwise the quads on either side of a
    // leg would be twisted for any extents. Fallback: the sum of the legs'
    // unit left normals, which always qualifies.
    const bool has_prev = curve.closed || i > 0, has_next = curve.closed || i < n - 1;
    const Vec2 q = curve.points[i];
    const Vec2 t_out = has_next ? normalized(curve.points[wrap(i + 1, n)] - q) : Vec2{};
    const Vec2 t_in = has_prev ? normalized(q - curve.points[wrap(i - 1, n)]) : Vec2{};
    Vec2 s = perp(t_out) + perp(t_in);
    if (norm(s) < 1e-9) s = perp(has_next ? t_out : t_in);
    const Vec2 bisector = normalized(s);
    // keep N_i unless it is much closer to a leg than the bisector is
    const double margin = 0.5 * (has_next ? cross(t_out, bisector) : cross(t_in, bisector));
    const bool ok = (!has_next || cross(t_out, f.normal) >= margin) && (!has_prev || cross(t_in, f.normal) >= margin);
    if (!ok) {
      f.normal = bisector;
      f.tangent = Vec2{f.normal.y, -f.normal.x};
    }
  }
  return result;
}

std::vector<Segment> sample(const Curve& curve, int curve_id, int per_span) {
  per_span = std::max(per_span, 1);
  std::vector<Segment> result;
  const std::vector<Piece> ps = pieces(curve);
  const int n = static_cast<int>(curve.points.size());
  for (int k = 0; k < static_cast<int>(ps.size()); ++k) {
    const Piece& piece = ps[k];
    const int spans = piece.periodic ? n : piece.count - std::min(3, piece.count - 1);
    const int steps = spans * per_span;
    Vec2 prev = evaluate(curve, piece, 0).position;
    const Vec2 first = prev;
    for (int s = 1; s <= steps; ++s) {
      Vec2 cur = evaluate(curve, piece, static_cast<double>(s) / steps).position;
      if (piece.periodic && s == steps) cur = first;  // close exactly
      result.push_back({prev, cur, curve_id, k, static_cast<int>(result.size())});
      prev = cur;
    }
  }
  return result;
}

std::vector<Segment> control_polygon(const Curve& curve, int curve_id) {
  std::vector<Segment> result;
  const std::vector<Piece> ps = pieces(curve);
  const int n = static_cast<int>(curve.points.size());
  for (int k = 0; k < static_cast<int>(ps.size()); ++k) {
    const Piece& piece = ps[k];
    const int edges = piece.periodic ? n : piece.count - 1;
    for (int j = 0; j < edges; ++j)
      result.push_back({curve.points[wrap(piece.first + j, n)], curve.points[wrap(piece.first + j + 1, n)],
                        curve_id, k, wrap(piece.first + j, n)});
  }
  return result;
}

}  // namespace surf2d::offset
