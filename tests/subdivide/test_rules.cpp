// Catmull-Clark masks and their classification (subdivide/rules.h).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "subdivide/rules.h"
#include "subdivide/ternary_rules.h"

using namespace surf2d;

namespace {

double mask_sum(const VertexClass& vc, int n_edges, int n_faces, double* vertex_out = nullptr) {
  double v = 0;
  std::vector<double> e(n_edges), f(n_faces);
  vertex_point_weights(vc, n_edges, n_faces, v, e, f);
  if (vertex_out) *vertex_out = v;
  return v + std::accumulate(e.begin(), e.end(), 0.0) + std::accumulate(f.begin(), f.end(), 0.0);
}

}  // namespace

TEST(Rules, SmoothMaskSumsToOneForValence3To12) {
  for (int n = 3; n <= 12; ++n) {
    std::vector<double> s(n, 0.0);
    const VertexClass vc = classify_vertex(s, false);
    EXPECT_EQ(vc.parent, VertexRule::Smooth);
    double v = 0;
    EXPECT_NEAR(mask_sum(vc, n, n, &v), 1.0, 1e-15) << "valence " << n;
    EXPECT_NEAR(v, (n - 2.0) / n, 1e-15);
    const SmoothVertexMask m = smooth_vertex_mask(n);
    EXPECT_NEAR(m.vertex + n * m.edge + n * m.face, 1.0, 1e-15);
  }
  // regular: 1/2 v + 1/16 per neighbour and per face point (Fig. 6.3)
  const SmoothVertexMask m4 = smooth_vertex_mask(4);
  EXPECT_DOUBLE_EQ(m4.vertex, 0.5);
  EXPECT_DOUBLE_EQ(m4.edge, 1.0 / 16);
}

TEST(Rules, DartUsesSmoothRule) {
  std::vector<double> s{kInfiniteSharpness, 0, 0, 0, 0};
  const VertexClass vc = classify_vertex(s, false);
  EXPECT_EQ(vc.parent, VertexRule::Smooth);
  EXPECT_EQ(vc.child, VertexRule::Smooth);
}

TEST(Rules, CreaseMaskIsRefinementRule) {
  std::vector<double> s{kInfiniteSharpness, 0, kInfiniteSharpness, 0};
  const VertexClass vc = classify_vertex(s, false);
  EXPECT_EQ(vc.parent, VertexRule::Crease);
  EXPECT_EQ(vc.child, VertexRule::Crease);
  double v;
  std::vector<double> e(4), f(4);
  vertex_point_weights(vc, 4, 4, v, e, f);
  EXPECT_DOUBLE_EQ(v, 0.75);  // not OpenMesh's limit mask 2/3
  EXPECT_DOUBLE_EQ(e[0], 0.125);
  EXPECT_DOUBLE_EQ(e[2], 0.125);
  EXPECT_DOUBLE_EQ(e[1], 0.0);
  EXPECT_DOUBLE_EQ(f[0], 0.0);
  EXPECT_NEAR(mask_sum(vc, 4, 4), 1.0, 1e-15);
  // boundary vertex: two infinitely sharp boundary edges, 3 edges, 2 faces
  std::vector<double> b{kInfiniteSharpness, 0, kInfiniteSharpness};
  EXPECT_NEAR(mask_sum(classify_vertex(b, false), 3, 2), 1.0, 1e-15);
}

TEST(Rules, CornerMaskKeepsVertex) {
  std::vector<double> s{kInfiniteSharpness, kInfiniteSharpness, kInfiniteSharpness, 0};
  const VertexClass vc = classify_vertex(s, false);
  EXPECT_EQ(vc.parent, VertexRule::Corner);
  double v;
  EXPECT_NEAR(mask_sum(vc, 4, 4, &v), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(v, 1.0);
  std::vector<double> two{kInfiniteSharpness, kInfiniteSharpness};
  const VertexClass corner = classify_vertex(two, true);
  EXPECT_EQ(corner.parent, VertexRule::Corner);
  EXPECT_EQ(classify_vertex(two, false).parent, VertexRule::Crease);
}

TEST(Rules, SemiSharpBlendsSumToOne) {
  for (double s : {0.25, 0.5, 1.5}) {
    for (int n = 3; n <= 8; ++n) {
      std::vector<double> sh(n, 0.0);
      sh[0] = s;
      sh[n / 2] = s;
      const VertexClass vc = classify_vertex(sh, false);
      EXPECT_EQ(vc.parent, VertexRule::Crease);
      if (s <= 1) {
        EXPECT_EQ(vc.child, VertexRule::Smooth);
        EXPECT_DOUBLE_EQ(vc.alpha, s);
      } else {
        EXPECT_EQ(vc.child, VertexRule::Crease);  // 1.5 -> 0.5 is still sharp at the next level
      }
      double v;
      EXPECT_NEAR(mask_sum(vc, n, n, &v), 1.0, 1e-14) << "s=" << s << " n=" << n;
      const double expect_v = s <= 1 ? s * 0.75 + (1 - s) * (n - 2.0) / n : 0.75;
      EXPECT_NEAR(v, expect_v, 1e-14);
    }
    const double t = edge_sharp_fraction(s);
    EXPECT_DOUBLE_EQ(t, std::min(s, 1.0));
  }
  // a semi-sharp corner of three edges with mixed sharpness
  std::vector<double> sh{0.5, 2.0, 3.0, 0.0, 0.0};
  const VertexClass vc = classify_vertex(sh, false);
  EXPECT_EQ(vc.parent, VertexRule::Corner);
  EXPECT_EQ(vc.child, VertexRule::Crease);
  EXPECT_DOUBLE_EQ(vc.alpha, 0.5);
  EXPECT_NEAR(mask_sum(vc, 5, 5), 1.0, 1e-15);
}

TEST(Rules, LimitMasksSumToOne) {
  for (int n = 3; n <= 12; ++n) {
    const SmoothLimitMask m = smooth_limit_mask(n);
    EXPECT_NEAR(m.vertex + n * m.edge + n * m.centroid, 1.0, 1e-15);
    const QuadLimitMask q = smooth_limit_mask_quads(n);
    EXPECT_NEAR(q.vertex + n * q.edge + n * q.diagonal, 1.0, 1e-15);
    // the centroid form equals the quad form on quads: centroid = (v + e_j + e_j+1 + d_j) / 4
    EXPECT_NEAR(m.vertex + n * m.centroid / 4, q.vertex, 1e-15);
    EXPECT_NEAR(m.edge + 2 * m.centroid / 4, q.edge, 1e-15);
    EXPECT_NEAR(m.centroid / 4, q.diagonal, 1e-15);
  }
  EXPECT_NEAR(kCreaseLimitVertex + 2 * kCreaseLimitNeighbour, 1.0, 1e-15);
  // regular quad limit mask is the tensor product of (1, 4, 1) / 6
  const QuadLimitMask q4 = smooth_limit_mask_quads(4);
  EXPECT_NEAR(q4.vertex, 16.0 / 36, 1e-15);
  EXPECT_NEAR(q4.edge, 4.0 / 36, 1e-15);
  EXPECT_NEAR(q4.diagonal, 1.0 / 36, 1e-15);
}

TEST(Rules, FacePointBilinearWeights) {
  for (double d1 : {0.0, 0.3, 2.0 / 3, 1.0, 1.5})
    for (double d2 : {0.0, 0.1, 0.8, 1.0}) {
      const BilinearWeights b = face_point_weights(d1, d2);
      EXPECT_NEAR(b.v + b.e1 + b.e2 + b.c, 1.0, 1e-15);
      // on the unit cell V=(0,0), E1=(1/2,0), E2=(0,1/2), C=(1/2,1/2): F = (d1/2, d2/2)
      EXPECT_NEAR(0.5 * b.e1 + 0.5 * b.c, d1 / 2, 1e-15);
      EXPECT_NEAR(0.5 * b.e2 + 0.5 * b.c, d2 / 2, 1e-15);
    }
  EXPECT_DOUBLE_EQ(edge_point_near_weight(2.0 / 3), 2.0 / 3);  // default weight: thirds
}
