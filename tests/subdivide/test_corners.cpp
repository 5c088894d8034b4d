// Corner sharpness (Mesh::corners, OpenSubdiv's vertex sharpness) in the
// rules, the refinement of all three schemes, the limit, the patches and the
// tessellation: a sharp corner's limit is its control vertex, the outline of
// a triangulated square stays a square, semi-sharp corners decay by one per
// Catmull-Clark step and blend as OpenSubdiv blends, serial == parallel, and
// a corner of sharpness 0 changes no bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "core/errors.h"
#include "halfedge/validate.h"
#include "subdivide/limit.h"
#include "subdivide/patches.h"
#include "subdivide/refine.h"
#include "subdivide/refiner.h"
#include "subdivide/rules.h"
#include "subdivide/tessellate.h"
#include "tests/meshes/meshes.h"

using namespace surf2d;
using surf2d::test::grid;

namespace {

Color3 grey(float g) { return {g, g, g}; }

/// The unit square as two triangles split by the diagonal 0-2: vertices 0 and
/// 2 have valence 3 (the boundary rounds off there), 1 and 3 valence 2.
/// The unit square's four corners (red, green, blue, yellow), no faces.
Mesh square_corners() {
  Mesh m;
  m.add_vertex({0, 0}, {1.f, 0.f, 0.f});
  m.add_vertex({1, 0}, {0.f, 1.f, 0.f});
  m.add_vertex({1, 1}, {0.f, 0.f, 1.f});
  m.add_vertex({0, 1}, {1.f, 1.f, 0.f});
  return m;
}

Mesh split_square() {
  Mesh m = square_corners();
  m.add_face({0, 1, 2});
  m.add_face({0, 2, 3});
  return m;
}

constexpr Scheme kSchemes[] = {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark};

/// Positions of level k and their limits.
std::vector<double> limit_positions(const Mesh& m, const RefineOptions& o, int k) {
  const Refiner r(m, o);
  const auto p = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, k);
  std::vector<double> lim(p.size());
  r.limit(k, Channel::Position, p, lim, 2);
  return lim;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

}  // namespace

// ---- rules -------------------------------------------------------------------

TEST(CornerRules, VertexSharpnessChoosesTheCornerRuleAndBlendsWhenItDecays) {
  const std::vector<double> smooth(4, 0.0);
  VertexClass c = classify_vertex(smooth, false, kInfiniteSharpness);
  EXPECT_EQ(c.parent, VertexRule::Corner);
  EXPECT_EQ(c.child, VertexRule::Corner);
  c = classify_vertex(smooth, false, 2.5);  // still > 1 at the next level
  EXPECT_EQ(c.parent, VertexRule::Corner);
  EXPECT_EQ(c.child, VertexRule::Corner);
  c = classify_vertex(smooth, false, 1.0);  // decays to 0 in one step: all corner now
  EXPECT_EQ(c.parent, VertexRule::Corner);
  EXPECT_EQ(c.child, VertexRule::Smooth);
  EXPECT_EQ(c.alpha, 1.0);
  c = classify_vertex(smooth, false, 0.25);
  EXPECT_EQ(c.parent, VertexRule::Corner);
  EXPECT_EQ(c.child, VertexRule::Smooth);
  EXPECT_EQ(c.alpha, 0.25);
  c = classify_vertex(smooth, false, 0.0);
  EXPECT_EQ(c.parent, VertexRule::Smooth);
  EXPECT_EQ(c.child, VertexRule::Smooth);
  // A boundary vertex (two infinitely sharp edges): corner -> crease.
  const std::vector<double> boundary{kInfiniteSharpness, 0.0, kInfiniteSharpness};
  c = classify_vertex(boundary, false, 0.5);
  EXPECT_EQ(c.parent, VertexRule::Corner);
  EXPECT_EQ(c.child, VertexRule::Crease);
  EXPECT_EQ(c.alpha, 0.5);
  EXPECT_EQ(c.crease[0], 0);
  EXPECT_EQ(c.crease[1], 2);
  // The transition mean counts the vertex and the edges that become smooth
  // (Sdc::Crease::ComputeFractionalWeightAtVertex): (0.5 + 0.75) / 2.
  const std::vector<double> one_semi{0.75, 0.0, 0.0, 0.0};
  c = classify_vertex(one_semi, false, 0.5);
  EXPECT_EQ(c.parent, VertexRule::Corner);
  EXPECT_EQ(c.child, VertexRule::Smooth);
  EXPECT_DOUBLE_EQ(c.alpha, 0.625);
  // Three sharp edges are a corner anyway: no blend however the vertex decays.
  const std::vector<double> three{kInfiniteSharpness, kInfiniteSharpness, kInfiniteSharpness, 0.0};
  c = classify_vertex(three, false, 0.5);
  EXPECT_EQ(c.parent, VertexRule::Corner);
  EXPECT_EQ(c.child, VertexRule::Corner);
  EXPECT_EQ(c.alpha, 1.0);
  // Weights: blend of the corner row (v) and the smooth row.
  double vw = 0;
  std::vector<double> e(4), f(4);
  vertex_point_weights(classify_vertex(smooth, false, 0.25), 4, 4, vw, e, f);
  const SmoothVertexMask sm = smooth_vertex_mask(4);
  EXPECT_DOUBLE_EQ(vw, 0.25 + 0.75 * sm.vertex);
  EXPECT_DOUBLE_EQ(e[0], 0.75 * sm.edge);
  EXPECT_DOUBLE_EQ(f[3], 0.75 * sm.face);
}

// ---- the limit of a sharp corner ---------------------------------------------

TEST(Corners, SharpCornerLimitIsTheControlVertexInEveryScheme) {
  for (const Scheme scheme : kSchemes) {
    for (const bool interpolate : {false, true}) {
      Mesh m = split_square();
      RefineOptions o;
      o.scheme = scheme;
      o.levels = 3;
      o.interpolate_positions = interpolate;
      const std::vector<double> plain = limit_positions(m, o, 0);
      if (!interpolate) {  // without corners the valence-3 corner rounds off
        EXPECT_GT(plain[0], 1e-3) << to_string(scheme);
        EXPECT_GT(plain[1], 1e-3) << to_string(scheme);
      }
      m.set_vertex_sharpness(0, kInfiniteSharpness);
      m.set_vertex_sharpness(2, kInfiniteSharpness);
      for (int k : {0, 1, 3}) {
        const std::vector<double> lim = limit_positions(m, o, k);
        // vertices 0..3 of every level descend from the control vertices
        EXPECT_EQ(lim[0], 0.0) << to_string(scheme) << " level " << k;
        EXPECT_EQ(lim[1], 0.0) << to_string(scheme) << " level " << k;
        EXPECT_EQ(lim[4], 1.0) << to_string(scheme) << " level " << k;
        EXPECT_EQ(lim[5], 1.0) << to_string(scheme) << " level " << k;
      }
      // colours too: the corner keeps its control colour in the limit
      const Refiner r(m, o);
      const auto c0 = Refiner::control_colors(m);
      const auto c3 = r.evaluate(Channel::Color, c0, 3, 3);
      std::vector<double> lc(c3.size());
      r.limit(3, Channel::Color, c3, lc, 3);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(lc[k], c0[k], 1e-12) << to_string(scheme);
    }
  }
}

TEST(Corners, InteriorSharpVertexIsInterpolatedAndItsNeighboursAreNot) {
  Mesh m = grid(4, 4, [](int i, int j) { return grey(static_cast<float>(i + j) / 8.f); });
  auto id = [](int i, int j) { return j * 5 + i; };
  m.positions[id(2, 2)] = {2.3, 1.8};
  m.set_vertex_sharpness(id(2, 2), kInfiniteSharpness);
  for (const Scheme scheme : kSchemes) {
    RefineOptions o;
    o.scheme = scheme;
    o.levels = 2;
    const std::vector<double> lim = limit_positions(m, o, 0);
    EXPECT_EQ(lim[2 * id(2, 2)], 2.3) << to_string(scheme);
    EXPECT_EQ(lim[2 * id(2, 2) + 1], 1.8) << to_string(scheme);
    // a neighbour is still smoothed (pulled towards the moved corner)
    EXPECT_NE(lim[2 * id(2, 1)], 2.0) << to_string(scheme);
  }
}

TEST(Corners, OutlineOfATriangulatedSquareStaysASquare) {
  // With corners at the two valence-3 vertices, every boundary vertex of every
  // level, and its limit, lies on the square's sides; without, the outline
  // cuts the corners.
  for (const Scheme scheme : kSchemes) {
    for (const bool corners : {false, true}) {
      Mesh m = split_square();
      if (corners) {
        m.set_vertex_sharpness(0, kInfiniteSharpness);
        m.set_vertex_sharpness(2, kInfiniteSharpness);
      }
      RefineOptions o;
      o.scheme = scheme;
      o.levels = 5;
      const Refiner r(m, o);
      const auto p = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, 5);
      std::vector<double> lim(p.size());
      r.limit(5, Channel::Position, p, lim, 2);
      const Level& L = r.level_with_adjacency(5);
      double worst = 0;  // largest distance of a boundary limit point from the square's outline
      int boundary = 0;
      for (int v = 0; v < L.num_vertices; ++v) {
        if (!L.vert_boundary[v]) continue;
        ++boundary;
        const double x = lim[2 * v], y = lim[2 * v + 1];
        worst = std::max(worst, std::min({std::fabs(x), std::fabs(y), std::fabs(1 - x), std::fabs(1 - y)}));
      }
      EXPECT_GT(boundary, 100);
      if (corners) EXPECT_LT(worst, 1e-12) << to_string(scheme);
      else EXPECT_GT(worst, 1e-2) << to_string(scheme);
    }
  }
}

// ---- semi-sharp corners --------------------------------------------------------

TEST(Corners, SemiSharpnessDecaysByOnePerCatmullClarkStep) {
  Mesh m = grid(4, 4, [](int, int) { return grey(0.5f); });
  auto id = [](int i, int j) { return j * 5 + i; };
  m.positions[id(2, 2)] = {2.3, 1.8};
  m.set_vertex_sharpness(id(2, 2), 2.5);
  {
    RefineOptions o;
    o.scheme = Scheme::CatmullClark;
    o.levels = 4;
    const Refiner r(m, o);
    EXPECT_EQ(r.level(0).vertex_sharpness(id(2, 2)), 2.5);
    EXPECT_EQ(r.level(1).vertex_sharpness(id(2, 2)), 1.5);
    EXPECT_EQ(r.level(2).vertex_sharpness(id(2, 2)), 0.5);
    EXPECT_TRUE(r.level(3).vert_sharpness.empty());  // all decayed: the empty form
  }
  {
    // The special steps do not consume sharpness (they are no Catmull-Clark steps).
    RefineOptions o;
    o.scheme = Scheme::Ternary;
    o.levels = 3;
    const Refiner t(m, o);
    EXPECT_EQ(t.level(1).vertex_sharpness(id(2, 2)), 2.5);
    EXPECT_EQ(t.level(2).vertex_sharpness(id(2, 2)), 1.5);
    o.scheme = Scheme::Binary;
    const Refiner b(m, o);
    EXPECT_EQ(b.level(2).vertex_sharpness(id(2, 2)), 2.5);
    EXPECT_EQ(b.level(3).vertex_sharpness(id(2, 2)), 1.5);
  }
}

TEST(Corners, SharpnessOneKeepsTheVertexForOneLevelThenSmooths) {
  Mesh base = grid(4, 4, [](int, int) { return grey(0.5f); });
  auto id = [](int i, int j) { return j * 5 + i; };
  const int v = id(2, 2);
  base.positions[v] = {2.3, 1.8};
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  o.levels = 3;
  auto vertex_point = [&](double s, int k) {
    Mesh m = base;
    m.set_vertex_sharpness(v, s);
    const Refiner r(m, o);
    const auto p = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, k);
    return std::pair{p[2 * v], p[2 * v + 1]};
  };
  // s = 1: the first step keeps the vertex exactly (alpha = 1), the second
  // smooths it (the sharpness is 0 at level 1); s = inf keeps it at every level
  EXPECT_EQ(vertex_point(1.0, 1), std::pair(2.3, 1.8));
  EXPECT_NE(vertex_point(1.0, 2), std::pair(2.3, 1.8));
  EXPECT_EQ(vertex_point(kInfiniteSharpness, 2), std::pair(2.3, 1.8));
  // s = 0.5 blends corner and smooth halves at step 0 (alpha = 0.5)
  const auto smooth = vertex_point(0.0, 1), half = vertex_point(0.5, 1);
  EXPECT_NEAR(half.first, 0.5 * 2.3 + 0.5 * smooth.first, 1e-15);
  EXPECT_NEAR(half.second, 0.5 * 1.8 + 0.5 * smooth.second, 1e-15);
  // the limit moves monotonically towards the vertex as the sharpness grows
  auto limit_x = [&](double s) {
    Mesh m = base;
    m.set_vertex_sharpness(v, s);
    return limit_positions(m, o, 0)[2 * v];
  };
  const double l0 = limit_x(0), l05 = limit_x(0.5), l1 = limit_x(1), l2 = limit_x(2), linf = limit_x(kInfiniteSharpness);
  EXPECT_LT(l0, l05);
  EXPECT_LT(l05, l1);
  EXPECT_LT(l1, l2);
  EXPECT_LT(l2, linf);
  EXPECT_EQ(linf, 2.3);
}

TEST(Corners, SemiSharpBoundaryCornerBlendsCornerAndCrease) {
  Mesh m = split_square();
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  o.levels = 1;
  auto level1 = [&](double s) {
    Mesh c = m;
    c.set_vertex_sharpness(0, s);
    const Refiner r(c, o);
    return r.evaluate(Channel::Position, Refiner::control_positions(c), 2, 1);
  };
  const auto crease = level1(0), corner = level1(kInfiniteSharpness), semi = level1(0.25);
  EXPECT_EQ(corner[0], 0.0);
  EXPECT_EQ(corner[1], 0.0);
  // crease rule 3/4 v + 1/8 (e0 + e1) with neighbours (1, 0) and (0, 1)
  EXPECT_DOUBLE_EQ(crease[0], 0.125);
  EXPECT_DOUBLE_EQ(crease[1], 0.125);
  EXPECT_DOUBLE_EQ(semi[0], 0.75 * crease[0]);
  EXPECT_DOUBLE_EQ(semi[1], 0.75 * crease[1]);
}

// ---- no corners: no change ---------------------------------------------------------

TEST(Corners, ZeroSharpnessChangesNoBit) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 4; ++trial) {
    const Mesh plain = test::random_grid_mesh(rng, 6, 5);
    if (plain.num_faces() == 0) continue;
    Mesh zeros = plain;
    for (int v = 0; v < zeros.num_vertices(); v += 3) zeros.corners[v] = 0.0;  // explicit zeros
    for (const Scheme scheme : kSchemes) {
      RefineOptions o;
      o.scheme = scheme;
      o.levels = 3;
      o.limit = true;
      const RefinedMesh a = refine(plain, o), b = refine(zeros, o);
      ASSERT_EQ(a.positions.size(), b.positions.size());
      EXPECT_EQ(0, std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(Vec2)));
      EXPECT_EQ(0, std::memcmp(a.colors.data(), b.colors.data(), a.colors.size() * sizeof(a.colors[0])));
      EXPECT_EQ(a.face_vertices, b.face_vertices);
    }
  }
}

// As in OpenSubdiv, sharpness 10 and more is infinitely sharp: a crease and a
// corner of 10, 12.5 and 2^34 give the very bits of "inf" (refinement and
// limit), and a sharpness beyond the int range no longer overflows the count
// of refinement steps (a fuzz finding: UBSan, refiner_apply.cpp).
TEST(Corners, SharpnessOfTenOrMoreIsInfinite) {
  Mesh base = square_corners();  // the unit square as a fan around an interior vertex 4, with a crease 1-4
  base.add_vertex({0.5, 0.3}, {0.2f, 0.4f, 0.6f});
  base.add_face({0, 1, 4});
  base.add_face({1, 2, 4});
  base.add_face({2, 3, 4});
  base.add_face({3, 0, 4});
  auto with = [&](double s) {
    Mesh m = base;
    m.sharpness[{1, 4}] = s;
    m.corners[4] = s;
    m.corners[0] = 0.5;  // (and a semi-sharp corner, so the limit refines ceil(s) more levels)
    return m;
  };
  for (const Scheme scheme : kSchemes) {
    SCOPED_TRACE(static_cast<int>(scheme));
    RefineOptions o;
    o.scheme = scheme;
    o.levels = 2;
    o.limit = true;
    const RefinedMesh inf = refine(with(kInfiniteSharpness), o);
    for (const double s : {10.0, 12.5, 17179869184.25}) {
      const RefinedMesh r = refine(with(s), o);
      ASSERT_EQ(r.positions.size(), inf.positions.size()) << s;
      EXPECT_EQ(0, std::memcmp(r.positions.data(), inf.positions.data(), r.positions.size() * sizeof(Vec2))) << s;
      EXPECT_EQ(0, std::memcmp(r.colors.data(), inf.colors.data(), r.colors.size() * sizeof(r.colors[0]))) << s;
      EXPECT_TRUE(same_bits(limit_positions(with(s), o, 1), limit_positions(with(kInfiniteSharpness), o, 1))) << s;
    }
    if (scheme != Scheme::CatmullClark) continue;
    // below 10: still semi-sharp (it differs from inf)
    const RefinedMesh below = refine(with(1.5), o);
    EXPECT_NE(0, std::memcmp(below.positions.data(), inf.positions.data(), below.positions.size() * sizeof(Vec2)));
  }
}

// ---- serial == parallel ------------------------------------------------------------

TEST(Corners, SerialAndParallelAgreeBitForBit) {
  Mesh m = test::creased_grid(24, 16, 5, /*creases=*/true);  // with sharp and semi-sharp creases too
  ASSERT_GT(m.num_faces(), 0);
  const double values[] = {kInfiniteSharpness, 0.5, 1.0, 2.75};
  for (int v = 0; v < m.num_vertices(); v += 7) m.set_vertex_sharpness(v, values[(v / 7) % 4]);
  for (const Scheme scheme : kSchemes) {
    RefineOptions o;
    o.scheme = scheme;
    o.levels = 3;
    o.limit = true;
    o.threads = 1;
    const RefinedMesh serial = refine(m, o);
    for (int threads : {0, 3}) {
      o.threads = threads;
      const RefinedMesh par = refine(m, o);
      ASSERT_EQ(serial.positions.size(), par.positions.size());
      EXPECT_EQ(0, std::memcmp(serial.positions.data(), par.positions.data(), serial.positions.size() * sizeof(Vec2)))
          << to_string(scheme) << " threads " << threads;
      EXPECT_EQ(0, std::memcmp(serial.colors.data(), par.colors.data(), serial.colors.size() * sizeof(serial.colors[0])))
          << to_string(scheme) << " threads " << threads;
    }
  }
}

// ---- errors ---------------------------------------------------------------------------

TEST(Corners, RefinerRefusesBadCornerSharpness) {
  Mesh m = split_square();
  RefineOptions o;
  m.corners[7] = kInfiniteSharpness;  // no such vertex
  try {
    Refiner r(m, o);
    FAIL() << "accepted a corner on vertex 7";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 7"), std::string::npos) << e.what();
  }
  m.corners.clear();
  m.corners[1] = -1.0;
  EXPECT_THROW(Refiner(m, o), InputError);
  m.corners[1] = NAN;
  EXPECT_THROW(Refiner(m, o), InputError);
}

// The limit of semi-sharp features refines ceil(s) more levels: where that is
// too large for the mesh, the refusal is bad input that names the sharpness
// and what to do (not "use fewer levels", which the caller did not ask for).
TEST(Corners, TooDeepSemiSharpLimitIsBadInputNamingTheSharpness) {
  Mesh m = test::smooth_grid(60, 60.0, 5);
  ASSERT_EQ(m.num_faces(), 3600);
  m.corners[m.face_vertices[m.face_offsets[m.num_faces() / 2]]] = 9.5;  // 10 more levels of 3,600 faces: too many
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  const Refiner r(m, o);
  const auto p = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, 0);
  std::vector<double> lim(p.size());
  try {
    r.limit(0, Channel::Position, p, lim, 2);
    FAIL() << "a 10-level limit of 3,600 faces was attempted";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("sharpness up to 9.5"), std::string::npos) << w;
    EXPECT_NE(w.find("10 more refinement levels"), std::string::npos) << w;
    EXPECT_NE(w.find("\"inf\""), std::string::npos) << w;
  }
}

// ---- local updates and the limit subset ------------------------------------------------

TEST(Corners, LocalLimitIsExactAtSharpCornersAndRefusedAtSemiSharpOnes) {
  Mesh m = grid(6, 6, [](int i, int j) { return grey(static_cast<float>(i * j) / 36.f); });
  m.set_vertex_sharpness(7 * 3 + 3, kInfiniteSharpness);
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  o.levels = 2;
  {
    const Refiner r(m, o);
    ASSERT_TRUE(r.has_local_limit(2, Channel::Position));
    const auto p = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, 2);
    std::vector<double> full(p.size()), sub(p.size(), -1.0);
    r.limit(2, Channel::Position, p, full, 2);
    std::vector<int> verts;
    for (int v = 0; v < r.num_vertices(2); v += 5) verts.push_back(v);
    verts.push_back(7 * 3 + 3);
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    r.limit_subset(2, Channel::Position, verts, p, sub, 2);
    for (int v : verts) {
      EXPECT_EQ(sub[2 * v], full[2 * v]);
      EXPECT_EQ(sub[2 * v + 1], full[2 * v + 1]);
    }
    EXPECT_EQ(full[2 * (7 * 3 + 3)], 3.0);
  }
  m.set_vertex_sharpness(7 * 3 + 3, 3.5);  // still 1.5 at level 2: not local
  const Refiner r(m, o);
  EXPECT_FALSE(r.has_local_limit(2, Channel::Position));
}

// ---- patches and the feature-adaptive tessellation ---------------------------------------

TEST(Corners, FacesAtASharpVertexAreNotRegularPatches) {
  Mesh plain = grid(6, 6, [](int, int) { return grey(0.5f); });
  const int v = 7 * 3 + 3;
  Mesh sharp = plain;
  sharp.set_vertex_sharpness(v, kInfiniteSharpness);
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  o.levels = 1;
  const Refiner rp(plain, o), rs(sharp, o);
  auto inexact_faces = [&](const Refiner& r) {
    const Level& L = r.level_with_adjacency(1);
    std::vector<int> out;
    for (int f = 0; f < L.num_faces(); ++f)
      if (!is_exact_patch(L, f, o.corner_rule)) out.push_back(f);
    return out;
  };
  const std::vector<int> before = inexact_faces(rp), with = inexact_faces(rs);
  // the 4 level-1 faces at the vertex become irregular; the others stay as they were
  EXPECT_EQ(with.size(), before.size() + 4);
  const Level& L = rs.level_with_adjacency(1);
  for (int f : L.faces_of(v)) {
    EXPECT_TRUE(std::find(with.begin(), with.end(), f) != with.end()) << f;
    EXPECT_TRUE(std::find(before.begin(), before.end(), f) == before.end()) << f;
  }
  // The tessellation puts its vertex v at the control vertex and refines the faces around it.
  const auto values = rs.evaluate(Channel::Position, Refiner::control_positions(sharp), 2, 1);
  TessellateOptions t;
  t.threads = 1;
  const LimitTessellation tess = tessellate_limit(L, values.data(), 2, t);
  EXPECT_EQ(tess.positions[v].x, 3.0);
  EXPECT_EQ(tess.positions[v].y, 3.0);
  EXPECT_GE(tess.refined_faces, 4);
  t.threads = 0;
  const LimitTessellation par = tessellate_limit(L, values.data(), 2, t);
  ASSERT_EQ(par.positions.size(), tess.positions.size());
  EXPECT_EQ(0, std::memcmp(par.positions.data(), tess.positions.data(), tess.positions.size() * sizeof(Vec2)));
}

TEST(Corners, TessellationOfASemiSharpCornerIsDeepEnough) {
  Mesh m = grid(6, 6, [](int, int) { return grey(0.5f); });
  const int v = 7 * 3 + 3;
  m.positions[v] = {3.4, 2.7};
  m.set_vertex_sharpness(v, 2.5);
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  o.levels = 1;
  const Refiner r(m, o);
  const Level& L = r.level_with_adjacency(1);
  const auto values = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, 1);
  TessellateOptions t;
  t.max_spacing = 1e9;  // only the features decide the rates
  t.position_tolerance = t.boundary_tolerance = 1e9;
  t.value_tolerance = 1e9;
  const std::vector<GridRate> rates = tessellation_rates(L, values.data(), 2, t);
  for (int f : L.faces_of(v)) {  // ceil(1.5) at level 1, in both directions
    EXPECT_GE(rates[f].u, 2) << f;
    EXPECT_GE(rates[f].v, 2) << f;
  }
  // (The tessellation's own vertex at v comes from the level's patch corners,
  // which treat a semi-sharp feature as sharp, as for semi-sharp creases.)
}
