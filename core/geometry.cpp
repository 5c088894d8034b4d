#include "core/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace surf2d {
namespace {

template <class At>
double shoelace(size_t n, const At& at) {
  double a = 0;
  for (size_t i = 0; i < n; ++i) a += cross(at(i), at((i + 1) % n));
  return a;
}

// Even-odd crossings of the ray from p towards +x.
template <class At>
bool even_odd(Vec2 p, size_t n, const At& at) {
  bool inside = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = at(i), b = at(j);
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

// Ericson's test of the region of vertex q (b or c) and then of edge a-q:
// s_own, s_other are p - q projected on the edge to q and on the other edge,
// t_own, t_other the same for p - a. `edge` gets the edge's barycentric
// numerator (Ericson's vc for b, vb for c).
struct Region {
  enum { None, Vertex, Edge } kind;
  double t;  ///< Edge: the weight of q
};
Region vertex_or_edge(double s_own, double s_other, double t_own, double t_other, double& edge) {
  if (s_own >= 0 && s_other <= s_own) return {Region::Vertex, 1};
  edge = t_own * s_other - s_own * t_other;
  if (edge <= 0 && t_own >= 0 && s_own <= 0) return {Region::Edge, t_own / (t_own - s_own)};
  return {Region::None, 0};
}

}  // namespace

double closest_point_on_triangle(Vec2 p, Vec2 a, Vec2 b, Vec2 c, double w[3]) {
  const Vec2 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  auto finish = [&](double u, double v, double x) {  // weights of a, b, c
    w[0] = u, w[1] = v, w[2] = x;
    const Vec2 q = u * a + v * b + x * c;
    return dot(p - q, p - q);
  };
  if (d1 <= 0 && d2 <= 0) return finish(1, 0, 0);
  const Vec2 bp = p - b, cp = p - c;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp), d5 = dot(ab, cp), d6 = dot(ac, cp);
  double vc = 0, vb = 0;
  const Region rb = vertex_or_edge(d3, d4, d1, d2, vc);
  if (rb.kind == Region::Vertex) return finish(0, 1, 0);
  if (rb.kind == Region::Edge) return finish(1 - rb.t, rb.t, 0);
  const Region rc = vertex_or_edge(d6, d5, d2, d1, vb);
  if (rc.kind == Region::Vertex) return finish(0, 0, 1);
  if (rc.kind == Region::Edge) return finish(1 - rc.t, 0, rc.t);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double x = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return finish(0, 1 - x, x);
  }
  const double denom = va + vb + vc;
  if (!(denom != 0)) {  // degenerate triangle: nearest vertex
    double best = std::numeric_limits<double>::infinity(), bw[3] = {1, 0, 0};
    const Vec2 vs[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      const double d = dot(p - vs[k], p - vs[k]);
      if (d < best) best = d, bw[0] = k == 0, bw[1] = k == 1, bw[2] = k == 2;
    }
    return finish(bw[0], bw[1], bw[2]);
  }
  const double v = vb / denom, x = vc / denom;
  return finish(1 - v - x, v, x);
}

double signed_area2(std::span<const Vec2> polygon) {
  return shoelace(polygon.size(), [&](size_t i) { return polygon[i]; });
}

double signed_area2(std::span<const Vec2> points, std::span<const int> index) {
  return shoelace(index.size(), [&](size_t i) { return points[index[i]]; });
}

bool point_in_polygon(Vec2 p, std::span<const Vec2> polygon) {
  return !polygon.empty() && even_odd(p, polygon.size(), [&](size_t i) { return polygon[i]; });
}

bool point_in_polygon(Vec2 p, std::span<const Vec2> points, std::span<const int> index) {
  return !index.empty() && even_odd(p, index.size(), [&](size_t i) { return points[index[i]]; });
}

double distance2_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  double t = len2 > 0 ? dot(p - a, ab) / len2 : 0;
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  const Vec2 q = a + t * ab;
  return dot(p - q, p - q);
}

SegmentContact segment_contact(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Vec2* where) {
  return segment_contact_with(orientation, a, b, c, d, where);
}

std::optional<double> segment_hit(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const Vec2 r = b - a, s = d - c;
  const double den = cross(r, s);
  const Vec2 ac = c - a;
  if (std::abs(den) < 1e-300) {
    if (std::abs(cross(ac, r)) > 1e-12 * (norm(r) * norm(ac) + 1e-300)) return std::nullopt;
    const double rr = dot(r, r);
    if (rr == 0) return std::nullopt;
    double t0 = dot(ac, r) / rr, t1 = dot(d - a, r) / rr;
    if (t0 > t1) std::swap(t0, t1);
    if (t1 < 0 || t0 > 1) return std::nullopt;
    return std::max(t0, 0.0);
  }
  const double t = cross(ac, s) / den, u = cross(ac, r) / den;
  if (t < 0 || t > 1 || u < 0 || u > 1) return std::nullopt;
  return t;
}

}  // namespace surf2d
