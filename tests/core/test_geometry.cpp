#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/face_triangles.h"
#include "core/geometry.h"

using namespace surf2d;

TEST(Geometry, OrientationAndAreas) {
  EXPECT_GT(orient({0, 0}, {1, 0}, {0, 1}), 0);
  EXPECT_EQ(orientation({0, 0}, {1, 0}, {0, 1}), 1);
  EXPECT_EQ(orientation({0, 0}, {0, 1}, {1, 0}), -1);
  EXPECT_EQ(orientation({0, 0}, {1, 1}, {2, 2}), 0);
  EXPECT_EQ(sign_of(std::nan("")), 0);
  const std::vector<Vec2> square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(signed_area2(square), 8);
  const std::vector<Vec2> cw(square.rbegin(), square.rend());
  EXPECT_DOUBLE_EQ(signed_area2(cw), -8);
  // Indexed: the same polygon through an index list, in any rotation.
  const std::vector<Vec2> pts = {{9, 9}, {2, 2}, {0, 0}, {0, 2}, {2, 0}};
  const std::vector<int> face = {2, 4, 1, 3};
  EXPECT_DOUBLE_EQ(signed_area2(pts, face), 8);
  const std::vector<int> rotated = {1, 3, 2, 4};
  EXPECT_DOUBLE_EQ(signed_area2(pts, rotated), 8);
  EXPECT_EQ(signed_area2(std::vector<Vec2>{}), 0);
}

TEST(Geometry, SegmentContactCases) {
  Vec2 w;
  EXPECT_EQ(segment_contact({0, 0}, {2, 2}, {0, 2}, {2, 0}, &w), SegmentContact::Proper);
  EXPECT_NEAR(w.x, 1, 1e-15);
  EXPECT_NEAR(w.y, 1, 1e-15);
  EXPECT_EQ(segment_contact({0, 0}, {1, 0}, {0, 1}, {1, 1}), SegmentContact::None);
  EXPECT_EQ(segment_contact({0, 0}, {2, 0}, {1, 0}, {1, 1}, &w), SegmentContact::Touch);  // T junction
  EXPECT_EQ(w, (Vec2{1, 0}));
  EXPECT_EQ(segment_contact({0, 0}, {1, 0}, {1, 0}, {1, 1}), SegmentContact::Touch);  // shared end point
  EXPECT_EQ(segment_contact({0, 0}, {2, 0}, {1, 0}, {3, 0}), SegmentContact::Overlap);
  EXPECT_EQ(segment_contact({0, 0}, {1, 0}, {1, 0}, {3, 0}), SegmentContact::Touch);  // collinear, one point
  EXPECT_EQ(segment_contact({0, 0}, {1, 0}, {2, 0}, {3, 0}), SegmentContact::None);   // collinear, apart
  // A single point inside the other segment's bounding box but off it.
  EXPECT_EQ(segment_contact({1, 1}, {1, 1}, {0, 0}, {2, 3}), SegmentContact::None);
  EXPECT_EQ(segment_contact({0, 0}, {2, 3}, {1, 1}, {1, 1}), SegmentContact::None);
  EXPECT_EQ(segment_contact({1, 1}, {1, 1}, {0, 0}, {2, 2}), SegmentContact::Touch);
  // Symmetric in the two segments and in their directions (degenerate ones too).
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> c(0, 4);
  for (int i = 0; i < 2000; ++i) {
    const Vec2 a{double(c(rng)), double(c(rng))}, b{double(c(rng)), double(c(rng))};
    const Vec2 p{double(c(rng)), double(c(rng))}, q{double(c(rng)), double(c(rng))};
    const SegmentContact k = segment_contact(a, b, p, q);
    EXPECT_EQ(k, segment_contact(p, q, a, b));
    EXPECT_EQ(k, segment_contact(b, a, q, p));
  }
}

TEST(Geometry, SegmentHitAndLineIntersection) {
  auto t = segment_hit({0, 0}, {4, 0}, {1, -1}, {1, 1});
  ASSERT_TRUE(t);
  EXPECT_DOUBLE_EQ(*t, 0.25);
  EXPECT_FALSE(segment_hit({0, 0}, {4, 0}, {5, -1}, {5, 1}));
  t = segment_hit({0, 0}, {4, 0}, {2, 0}, {6, 0});  // collinear overlap: first shared point
  ASSERT_TRUE(t);
  EXPECT_DOUBLE_EQ(*t, 0.5);
  const auto h = line_intersection({0, 0}, {1, 0}, {3, -2}, {0, 1});
  ASSERT_TRUE(h);
  EXPECT_DOUBLE_EQ(h->t, 3);
  EXPECT_DOUBLE_EQ(h->u, 2);
  EXPECT_FALSE(line_intersection({0, 0}, {1, 0}, {0, 1}, {2, 0}));  // parallel
  EXPECT_FALSE(line_intersection({0, 0}, {0, 0}, {0, 1}, {2, 0}));  // zero direction
}

TEST(Geometry, PointInPolygonAndDistance) {
  // A concave L.
  const std::vector<Vec2> L = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}};
  EXPECT_TRUE(point_in_polygon({0.5, 0.5}, L));
  EXPECT_TRUE(point_in_polygon({0.5, 2.5}, L));
  EXPECT_FALSE(point_in_polygon({2, 2}, L));
  EXPECT_FALSE(point_in_polygon({-1, 0.5}, L));
  EXPECT_FALSE(point_in_polygon({0.5, 0.5}, std::vector<Vec2>{}));
  const std::vector<Vec2> pts(L.rbegin(), L.rend());  // indexed, reversed orientation
  const std::vector<int> idx = {5, 4, 3, 2, 1, 0};
  EXPECT_TRUE(point_in_polygon({0.5, 0.5}, pts, idx));
  EXPECT_FALSE(point_in_polygon({2, 2}, pts, idx));
  EXPECT_DOUBLE_EQ(distance2_to_segment({1, 1}, {0, 0}, {2, 0}), 1);
  EXPECT_DOUBLE_EQ(distance2_to_segment({3, 1}, {0, 0}, {2, 0}), 2);
  EXPECT_DOUBLE_EQ(distance2_to_segment({3, 4}, {0, 0}, {0, 0}), 25);
}

TEST(FaceTriangles, CoverTheFaceOnceAndKeepItsOrientation) {
  // For n = 3..9 on a convex polygon: the triangles' areas sum to the face's,
  // each is counter-clockwise, and face edge i lies in face_edge_triangle(n, i).
  for (int n = 3; n <= 9; ++n) {
    std::vector<Vec2> p(n);
    for (int i = 0; i < n; ++i) p[i] = {std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n)};
    Vec2 c{0, 0};
    for (Vec2 q : p) c = c + q;
    c = (1.0 / n) * c;
    EXPECT_EQ(face_uses_centroid(n), n >= 5);
    double sum = 0;
    std::vector<int> edge_seen(n, 0);
    for (int t = 0; t < face_triangle_count(n); ++t) {
      int k[3];
      face_triangle_corners(n, t, k);
      Vec2 v[3];
      for (int j = 0; j < 3; ++j) {
        ASSERT_TRUE(k[j] >= -1 && k[j] < n);
        if (k[j] < 0) {
          ASSERT_TRUE(face_uses_centroid(n));
        }
        v[j] = k[j] < 0 ? c : p[k[j]];
      }
      const double a = orient(v[0], v[1], v[2]);
      EXPECT_GT(a, 0) << n << " " << t;
      sum += a;
      for (int j = 0; j < 3; ++j) {
        const int from = k[j], to = k[(j + 1) % 3];
        if (from >= 0 && to == (from + 1) % n) {
          ++edge_seen[from];
          EXPECT_EQ(face_edge_triangle(n, from), t) << n << " edge " << from;
        }
      }
    }
    EXPECT_NEAR(sum, signed_area2(p), 1e-12) << n;
    for (int i = 0; i < n; ++i) EXPECT_EQ(edge_seen[i], 1) << n << " edge " << i;
  }
}

TEST(Geometry, ClosestPointOnTriangleIsTheNearestPoint) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-2, 3);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)}, c{u(rng), u(rng)}, p{u(rng), u(rng)};
    double w[3];
    const double d2 = closest_point_on_triangle(p, a, b, c, w);
    // Barycentric weights of a point of the closed triangle, at that distance.
    EXPECT_NEAR(w[0] + w[1] + w[2], 1, 1e-12);
    for (double x : w) EXPECT_GE(x, -1e-12);
    const Vec2 q = w[0] * a + w[1] * b + w[2] * c;
    EXPECT_NEAR(dot(p - q, p - q), d2, 1e-12);
    // No sampled point of the triangle is nearer.
    double best = 1e300;
    for (int i = 0; i <= 60; ++i)
      for (int j = 0; i + j <= 60; ++j) {
        const Vec2 s = (1 - (i + j) / 60.0) * a + (i / 60.0) * b + (j / 60.0) * c;
        best = std::min(best, dot(p - s, p - s));
      }
    EXPECT_LE(d2, best + 1e-12);
  }
  // Inside: distance 0 and the point's own weights; degenerate: the nearest vertex.
  double w[3];
  EXPECT_EQ(closest_point_on_triangle({0.25, 0.25}, {0, 0}, {1, 0}, {0, 1}, w), 0);
  EXPECT_NEAR(w[1], 0.25, 1e-15);
  EXPECT_NEAR(w[2], 0.25, 1e-15);
  EXPECT_DOUBLE_EQ(closest_point_on_triangle({5, 1}, {1, 1}, {1, 1}, {1, 1}, w), 16);
}
