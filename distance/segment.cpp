#include "distance/segment.h"

#include <algorithm>

#include <cmath>
#include <string>

#include "core/errors.h"

namespace surf2d::distance {

ClosestPoint closest_point(const Segment& s, Vec2 p) {
  const Vec2 d = s.b - s.a;
  const double len2 = dot(d, d);
  if (!(len2 > 0)) return {0, s.a};
  double t = dot(p - s.a, d) / len2;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return {t, s.a + t * d};
}

double segment_distance(const Segment& s, Vec2 p) { return norm(p - closest_point(s, p).point); }

int segment_side(const Segment& s, Vec2 p) {
  const double c = cross(s.b - s.a, p - s.a);
  return c > 0 ? 1 : (c < 0 ? -1 : 0);
}

std::vector<Segment> polyline_segments(const std::vector<Vec2>& p, bool closed, int curve, int piece) {
  if (p.size() < 2)
    throw ArgumentError("polyline_segments: need at least 2 points, got " + std::to_string(p.size()));
  std::vector<Segment> out;
  const std::size_t n = p.size(), m = closed ? n : n - 1;
  out.reserve(m);
  for (std::size_t i = 0; i < m; ++i) out.push_back({p[i], p[(i + 1) % n], curve, piece, int(i)});
  return out;
}

void validate_segments(const std::vector<Segment>& segments) {
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    if (!std::isfinite(s.a.x) || !std::isfinite(s.a.y) || !std::isfinite(s.b.x) || !std::isfinite(s.b.y))
      throw InputError("distance: segment " + std::to_string(i) + " (curve " + std::to_string(s.curve) +
                       ", piece " + std::to_string(s.piece) + ") has a non-finite coordinate; "
                       "remove NaN/infinite points from the curve samples");
  }
}

int nearest_segment_brute_force(const std::vector<Segment>& segments, Vec2 p) {
  int best = -1;
  double bd = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Vec2 q = closest_point(segments[i], p).point;
    const double d = dot(p - q, p - q);
    if (best < 0 || d < bd) { best = int(i); bd = d; }
  }
  return best;
}

bool clip_to_box(const Box2& b, Vec2& p, Vec2& q, bool* cut_p, bool* cut_q) {
  double t0 = 0, t1 = 1;
  const Vec2 d = q - p;
  const double pp[4] = {-d.x, d.x, -d.y, d.y};
  const double qq[4] = {p.x - b.x0, b.x1 - p.x, p.y - b.y0, b.y1 - p.y};
  for (int k = 0; k < 4; ++k) {
    if (pp[k] == 0) {
      if (qq[k] < 0) return false;
    } else {
      const double t = qq[k] / pp[k];
      if (pp[k] < 0) t0 = std::max(t0, t);
      else t1 = std::min(t1, t);
    }
  }
  if (t0 > t1) return false;
  if (cut_p) *cut_p = t0 > 0;
  if (cut_q) *cut_q = t1 < 1;
  // An end that is not cut stays bit for bit (p + 1 * (q - p) need not be q):
  // callers compare it with the unclipped end (VoronoiDiagram's edges keep
  // their vertex only then), whichever way the segment runs.
  const Vec2 np = t0 > 0 ? p + t0 * d : p, nq = t1 < 1 ? p + t1 * d : q;
  p = np;
  q = nq;
  return true;
}

}  // namespace surf2d::distance
