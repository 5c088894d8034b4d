#include "distance/query.h"

#include <cmath>

namespace surf2d::distance {

double DistanceQuery::distance(Vec2 p) const {
  const int l = label(p);
  return l < 0 ? far_distance() : segment_distance(segments()[l], p);
}

Vec2 DistanceQuery::nearest_point(Vec2 p) const {
  const int l = label(p);
  return l < 0 ? p : closest_point(segments()[l], p).point;
}

Vec2 DistanceQuery::gradient(Vec2 p) const {
  const int l = label(p);
  if (l < 0) return {};
  return normalized(p - closest_point(segments()[l], p).point);
}

int DistanceQuery::side(Vec2 p) const {
  const int l = label(p);
  return l < 0 ? 0 : segment_side(segments()[l], p);
}

double DistanceQuery::signed_distance(Vec2 p) const {
  const int l = label(p);
  if (l < 0) return far_distance();
  const double d = segment_distance(segments()[l], p);
  const int s = segment_side(segments()[l], p);
  return s < 0 ? -d : d;
}

}  // namespace surf2d::distance
