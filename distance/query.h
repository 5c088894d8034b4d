#pragma once
// The common query interface of the dense (raster) and sparse (OpenVDB
// narrow-band) distance fields. Implementations only answer label(p): which
// segment is nearest. Everything else is computed exactly from that segment,
// so distance, gradient and side are exact wherever the label is right (see
// each implementation for when it is).
#include <vector>

#include "core/types.h"
#include "distance/segment.h"

namespace surf2d::distance {

class DistanceQuery {
 public:
  virtual ~DistanceQuery() = default;

  /// The segments the field was built from; labels index into this vector.
  virtual const std::vector<Segment>& segments() const = 0;
  /// Index of the nearest segment to p, or -1 where the field has no
  /// information (outside bounds(), or beyond the narrow band).
  virtual int label(Vec2 p) const = 0;
  /// Region where label() can be >= 0 (world units).
  virtual Box2 bounds() const = 0;
  /// What distance() returns where label() is -1: +infinity for the dense
  /// field, the band width for the sparse one ("far").
  virtual double far_distance() const = 0;

  /// Exact distance from p to segments()[label(p)], or far_distance().
  double distance(Vec2 p) const;
  /// Closest point on the labelled segment; p itself where label(p) is -1.
  Vec2 nearest_point(Vec2 p) const;
  /// Unit gradient of the distance surface: (p - nearest_point(p)) / distance,
  /// pointing away from the nearest segment. {0,0} where label(p) is -1 or p
  /// lies on the segment. At the medial axis it is that of the chosen segment.
  Vec2 gradient(Vec2 p) const;
  /// Side of the labelled segment p is on: +1 left of its direction a -> b,
  /// -1 right, 0 on its line, at a == b, or where label(p) is -1.
  int side(Vec2 p) const;
  /// side(p) * distance(p) (distance(p) where side is 0).
  double signed_distance(Vec2 p) const;
};

}  // namespace surf2d::distance
