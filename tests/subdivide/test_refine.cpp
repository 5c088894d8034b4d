// Refinement on hand-made meshes: B-spline reproduction, the ternary step's
// geometry, Fig. 6.8's bar, creases, boundaries, errors, numbering.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "core/errors.h"
#include "subdivide/limit.h"
#include "subdivide/refine.h"
#include "subdivide/refiner.h"
#include "halfedge/validate.h"
#include "tests/meshes/meshes.h"

using namespace surf2d;
using surf2d::test::grid;

namespace {

double bspline3(double t) {
  t = std::fabs(t);
  if (t < 1) return (4 - 6 * t * t + 3 * t * t * t) / 6;
  if (t < 2) return (2 - t) * (2 - t) * (2 - t) / 6;
  return 0;
}

Color3 grey(float g) { return {g, g, g}; }

// The same bits: positions, colours and (when `faces`) the face arrays.
void expect_same_bits(const RefinedMesh& par, const RefinedMesh& ser, bool faces = true) {
  ASSERT_EQ(par.positions.size(), ser.positions.size());
  ASSERT_EQ(par.colors.size(), ser.colors.size());
  EXPECT_EQ(0, std::memcmp(par.positions.data(), ser.positions.data(), par.positions.size() * sizeof(Vec2)));
  EXPECT_EQ(0, std::memcmp(par.colors.data(), ser.colors.data(), par.colors.size() * sizeof(par.colors[0])));
  if (!faces) return;
  EXPECT_EQ(par.face_vertices, ser.face_vertices);
  EXPECT_EQ(par.face_offsets, ser.face_offsets);
}

}  // namespace

TEST(CatmullClark, RegularGridReproducesBicubicBSpline) {
  const int N = 12;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> field((N + 1) * (N + 1));
  for (auto& f : field) f = u(rng);
  Mesh m = grid(N, N, [](int, int) { return grey(0.5f); });
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  o.levels = 3;
  const Refiner r(m, o);
  const auto pos = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, 3);
  const auto val = r.evaluate(Channel::Color, field, 1, 3);
  std::vector<double> lpos(pos.size()), lval(val.size());
  r.limit(3, Channel::Position, pos, lpos, 2);
  r.limit(3, Channel::Color, val, lval, 1);
  int checked = 0;
  for (int v = 0; v < r.num_vertices(3); ++v) {
    const double x = lpos[2 * v], y = lpos[2 * v + 1];
    if (x < 4 || x > N - 4 || y < 4 || y > N - 4) continue;
    double s = 0;
    for (int j = 0; j <= N; ++j)
      for (int i = 0; i <= N; ++i) s += field[j * (N + 1) + i] * bspline3(x - i) * bspline3(y - j);
    EXPECT_NEAR(lval[v], s, 1e-12) << "at (" << x << ", " << y << ")";
    ++checked;
  }
  EXPECT_GT(checked, 1000);
  // the refined (non-limit) points at level 1 follow the B-spline refinement
  // masks, e.g. an interior vertex point is (1 6 1)x(1 6 1)/64 of its ring
  const auto l1 = r.evaluate(Channel::Color, field, 1, 1);
  auto F = [&](int i, int j) { return field[j * (N + 1) + i]; };
  const int i = 5, j = 6;
  double expect = 0;
  const double w[3] = {1, 6, 1};
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) expect += w[di + 1] * w[dj + 1] * F(i + di, j + dj) / 64;
  EXPECT_NEAR(l1[j * (N + 1) + i], expect, 1e-14);
}

TEST(CatmullClark, BoundaryIsCubicBSplineOfBoundaryPolygon) {
  Mesh m = grid(4, 3, [](int, int) { return grey(0.5f); });
  m.positions[1].y = -0.7;  // bump on the bottom boundary
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  o.levels = 2;
  const Refiner r(m, o);
  const auto p0 = Refiner::control_positions(m);
  std::vector<double> lim(p0.size());
  r.limit(0, Channel::Position, p0, lim, 2);
  // vertex 2 (bottom, between 1 and 3): crease limit (e0 + 4 v + e1) / 6
  EXPECT_NEAR(lim[2 * 2 + 1], (-0.7 + 0 + 0) / 6, 1e-14);
  EXPECT_NEAR(lim[2 * 1 + 1], 4 * -0.7 / 6, 1e-14);
  // sharp corner stays, at every level
  const auto l2 = r.evaluate(Channel::Position, p0, 2, 2);
  EXPECT_EQ(l2[0], 0.0);
  EXPECT_EQ(l2[1], 0.0);
  EXPECT_EQ(lim[0], 0.0);
  // smooth corner moves along the boundary curve
  o.corner_rule = CornerRule::Smooth;
  const Refiner rs(m, o);
  std::vector<double> lims(p0.size());
  rs.limit(0, Channel::Position, p0, lims, 2);
  EXPECT_GT(lims[0], 0.0);
  // crease limit of the corner with its boundary neighbours (1, -0.7) and (0, 1)
  EXPECT_NEAR(lims[0], 1.0 / 6, 1e-14);
  EXPECT_NEAR(lims[1], 0.3 / 6, 1e-14);
}

TEST(CatmullClark, SharpAndSemiSharpCreases) {
  // A vertical crease through the middle of a 4x4 grid with a kink.
  auto make = [](double s) {
    Mesh m = grid(4, 4, [](int i, int) { return grey(i < 2 ? 0.f : 1.f); });
    auto id = [](int i, int j) { return j * 5 + i; };
    m.positions[id(2, 2)].x = 2.4;
    for (int j = 0; j < 4; ++j) m.set_sharpness(id(2, j), id(2, j + 1), s);
    return m;
  };
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  o.levels = 3;
  auto centre_limit_x = [&](double s) {
    Mesh m = make(s);
    const Refiner r(m, o);
    const auto p0 = Refiner::control_positions(m);
    std::vector<double> lim(p0.size());
    r.limit(0, Channel::Position, p0, lim, 2);
    return lim[2 * 12];
  };
  const double smooth = centre_limit_x(0), half = centre_limit_x(0.5), one = centre_limit_x(1.0),
               two = centre_limit_x(2.0), sharp = centre_limit_x(kInfiniteSharpness);
  // infinitely sharp: crease limit (e0 + 4 v + e1) / 6 of the crease polygon
  EXPECT_NEAR(sharp, (2 + 4 * 2.4 + 2) / 6, 1e-12);
  EXPECT_LT(smooth, half);
  EXPECT_LT(half, one);
  EXPECT_LT(one, two);
  EXPECT_LT(two, sharp);
  // an infinitely sharp straight crease keeps its refined points on the line:
  // the bottom crease vertex (2, 1) has neighbours (2, 0) and (2, 2) = (2.4, 2)
  Mesh m = make(kInfiniteSharpness);
  m.positions[12].x = 2.0;
  const RefinedMesh rm = refine(m, o);
  int on_line = 0;
  for (int v = 0; v < rm.num_vertices(); ++v)
    if (std::fabs(rm.positions[v].x - 2.0) < 1e-12) ++on_line;
  EXPECT_GE(on_line, 4 * 8 + 1);  // every level-3 vertex of the crease polygon
}

TEST(Ternary, EdgeAndFacePointsWithUnequalWeights) {
  Mesh m = grid(2, 2, [](int, int) { return grey(0.5f); });
  // corner vertex 4 (the centre (1,1)); face 0 is (0,1,4,3): at vertex 4 the
  // next corner is 3 (0,1) and the previous one is 1 (1,0).
  const int V = 4;
  m.set_weight(V, 3, 0.3);
  m.set_weight(V, 1, 0.8);
  m.set_weight(1, V, 0.1);
  RefineOptions o;
  o.levels = 1;
  const Refiner r(m, o);
  const auto p1 = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, 1);
  const Level& L0 = r.level(0);
  // edge points: P1 = V + d/2 (W - V)
  for (int e = 0; e < L0.num_edges(); ++e)
    for (int k = 0; k < 2; ++k) {
      const int a = L0.edge_verts[2 * e + k], b = L0.edge_verts[2 * e + 1 - k];
      const double d = m.weight(a, b);
      const int id = L0.num_vertices + 2 * e + k;
      EXPECT_NEAR(p1[2 * id], m.positions[a].x + d / 2 * (m.positions[b].x - m.positions[a].x), 1e-15);
      EXPECT_NEAR(p1[2 * id + 1], m.positions[a].y + d / 2 * (m.positions[b].y - m.positions[a].y), 1e-15);
    }
  // face point of corner (face 0, vertex 4): corner index 2 of face 0
  const int c = L0.face_offsets[0] + 2;
  ASSERT_EQ(L0.face_verts[c], V);
  const int fp = L0.num_vertices + 2 * L0.num_edges() + c;
  // cell spanned from V=(1,1) towards 3=(0,1) (d1 = 0.3) and 1=(1,0) (d2 = 0.8)
  EXPECT_NEAR(p1[2 * fp], 1 - 0.3 / 2, 1e-15);
  EXPECT_NEAR(p1[2 * fp + 1], 1 - 0.8 / 2, 1e-15);
  // default weights elsewhere: face point of corner 0 of face 0 at (1/3, 1/3)
  const int fp0 = L0.num_vertices + 2 * L0.num_edges() + L0.face_offsets[0];
  EXPECT_NEAR(p1[2 * fp0], 1.0 / 3, 1e-15);
  EXPECT_NEAR(p1[2 * fp0 + 1], 1.0 / 3, 1e-15);
  r.level(1).validate();
  EXPECT_EQ(r.num_faces(1), 4 * 9);
}

TEST(Ternary, BarInterpolatesColorsWithZeroDerivative) {
  // Fig. 6.8: a horizontal bar of 6 quads, colours alternating per column.
  auto bar = [](double d) {
    Mesh m = grid(6, 1, [](int i, int) { return grey(i % 2 ? 1.f : 0.f); }, 1.0);
    m.space = ColorSpace::SRGB;
    for (int f = 0; f < m.num_faces(); ++f) {
      auto fv = m.face(f);
      for (size_t k = 0; k < fv.size(); ++k) {
        m.set_weight(fv[k], fv[(k + 1) % 4], d);
        m.set_weight(fv[(k + 1) % 4], fv[k], d);
      }
    }
    return m;
  };
  for (double d : {0.1, 1.0}) {
    Mesh m = bar(d);
    RefineOptions o;
    o.levels = 4;
    const Refiner r(m, o);
    const auto c0 = Refiner::control_colors(m);
    std::vector<double> lim0(c0.size());
    r.limit(0, Channel::Color, c0, lim0, 3);
    for (int v = 0; v < m.num_vertices(); ++v) EXPECT_NEAR(lim0[3 * v], c0[3 * v], 1e-12);
    // zero derivative: the limit colour next to control vertex 3 (x = 3)
    // deviates quadratically in the distance h.
    double dev[2];
    for (int k = 3; k <= 4; ++k) {
      const auto ck = r.evaluate(Channel::Color, c0, 3, k);
      const auto pk = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, k);
      std::vector<double> lc(ck.size()), lp(pk.size());
      r.limit(k, Channel::Color, ck, lc, 3);
      r.limit(k, Channel::Position, pk, lp, 2);
      // neighbour of vertex 3 along the bottom boundary at level k
      const Level& L = r.level_with_adjacency(k);
      double best = 1e9;
      int nb = -1;
      for (int e : L.edges_of(3)) {
        const int o2 = L.other_vertex(e, 3);
        if (std::fabs(lp[2 * o2 + 1]) < 1e-9 && lp[2 * o2] > 3 && lp[2 * o2] < best) {
          best = lp[2 * o2];
          nb = o2;
        }
      }
      ASSERT_GE(nb, 0);
      dev[k - 3] = std::fabs(lc[3 * nb] - lc[3 * 3]) / (best - 3);
    }
    EXPECT_LE(dev[1], 0.6 * dev[0] + 1e-15) << "d=" << d;  // derivative -> 0 (a linear profile keeps the ratio 1)
  }
  // larger weights spread the colour further: at x = 3.3 on the bottom edge
  // the colour is closer to vertex 3's colour (1) for d = 1 than for d = 0.1.
  auto color_at = [&](double d, double x) {
    Mesh m = bar(d);
    RefineOptions o;
    o.levels = 5;
    o.limit = true;
    const RefinedMesh rm = refine(m, o);
    double bx = -1, bc = 0, ax = 1e9, ac = 0;
    for (int v = 0; v < rm.num_vertices(); ++v) {
      if (std::fabs(rm.positions[v].y) > 1e-9) continue;
      const double px = rm.positions[v].x;
      if (px <= x && px > bx) { bx = px; bc = rm.colors[v][0]; }
      if (px >= x && px < ax) { ax = px; ac = rm.colors[v][0]; }
    }
    return ax > bx ? bc + (ac - bc) * (x - bx) / (ax - bx) : bc;
  };
  const double near_small = color_at(0.1, 3.3), near_large = color_at(1.0, 3.3);
  EXPECT_GT(near_large, near_small);
  EXPECT_LE(near_large, 1.0 + 1e-12);
  EXPECT_GE(near_small, 0.0 - 1e-12);
}

TEST(Refine, ErrorsAreClear) {
  Mesh m = grid(2, 2, [](int, int) { return grey(0.5f); });
  RefineOptions o;
  o.levels = -1;
  EXPECT_THROW(refine(m, o), ArgumentError);
  o.levels = 30;
  try {
    refine(m, o);
    FAIL() << "expected ArgumentError";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("vertices"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fewer levels"), std::string::npos) << e.what();
  }
  // 40 levels: the counts pass 2^63 and saturate (no signed overflow; UBSan checks it)
  o.levels = 40;
  try {
    refine(m, o);
    FAIL() << "expected ArgumentError";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("over 9.2e18 vertices"), std::string::npos) << e.what();
  }
  o.levels = 1;
  Refiner r(m, o);
  Mesh other = grid(3, 2, [](int, int) { return grey(0.5f); });
  EXPECT_THROW(r.update_weights(other), ArgumentError);
  std::vector<double> small(3), out(1000);
  EXPECT_THROW(r.apply(0, Channel::Position, small, out, 2), ArgumentError);
  Mesh bad = m;
  bad.set_sharpness(0, 8, 1.0);  // not an edge
  EXPECT_THROW(refine(bad, o), InputError);
  Mesh unused = m;
  unused.add_vertex({5, 5}, grey(0.f));
  EXPECT_THROW(refine(unused, o), InputError);
  Mesh nan = m;
  nan.positions[4].x = NAN;
  EXPECT_THROW(refine(nan, o), InputError);
  Mesh repeated = m;
  repeated.add_face({0, 1, 0});
  EXPECT_THROW(refine(repeated, o), TopologyError);
  Mesh triple = m;  // edge (0, 1) in three faces
  triple.add_face({1, 0, 5});
  triple.add_face({0, 1, 7});
  EXPECT_THROW(refine(triple, o), TopologyError);
}

TEST(Refine, UpdateWeightsMatchesFreshRefiner) {
  Mesh m = grid(3, 3, [](int i, int j) { return grey((i + j) % 2 ? 1.f : 0.f); });
  RefineOptions o;
  o.levels = 2;
  Refiner r(m, o);
  m.set_weight(5, 6, 0.2);
  m.set_weight(6, 5, 1.3);
  r.update_weights(m);
  const Refiner fresh(m, o);
  const auto p0 = Refiner::control_positions(m);
  EXPECT_EQ(r.evaluate(Channel::Position, p0, 2, 2), fresh.evaluate(Channel::Position, p0, 2, 2));
}

TEST(Refine, SerialEqualsParallelBitForBit) {
  std::mt19937 rng(3);
  Mesh m = grid(40, 40, [&](int, int) { return test::random_color(rng); });
  for (int f = 0; f < m.num_faces(); f += 3) m.set_weight(m.face(f)[0], m.face(f)[1], 0.3);
  validate(m, "grid");
  m.set_sharpness(41 * 20 + 5, 41 * 20 + 6, 1.5);
  for (Scheme s : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark}) {
    RefineOptions o;
    o.scheme = s;
    o.levels = 3;
    o.limit = true;
    o.threads = 1;
    const RefinedMesh ser = refine(m, o);
    for (int threads : {0, 3}) {
      o.threads = threads;
      const RefinedMesh par = refine(m, o);
      expect_same_bits(par, ser, false);
      EXPECT_GT(par.num_vertices(), 4 * 4096);
    }
  }
}

// refine() writes its finest Catmull-Clark level with a kernel of its own
// (subdivide/detail/catmark_output.h: face points first into a scratch
// buffer, then the outputs in index order, block by block). Every value must
// be the same bits as the Refiner's per-level evaluation (apply_catmark,
// subdivide/evaluate.h) of the same level, on meshes with n-gons, holes,
// boundaries, sharp and semi-sharp creases, corners and both corner rules,
// at levels 1-3 (level 1: the parent is the control mesh, with n-gons), and
// serial == parallel on a mesh large enough to be cut into many blocks.
TEST(Refine, FinestLevelKernelMatchesPerLevelEvaluationBitForBit) {
  std::mt19937 rng(17);
  std::vector<Mesh> meshes;
  for (int i = 0; i < 60; ++i) {
    Mesh m = i % 3 == 0 ? test::random_fan_mesh(rng) : test::random_grid_mesh(rng, 2 + rng() % 6, 1 + rng() % 5);
    if (m.num_faces() == 0) continue;
    if (i % 2 == 1) test::add_creases(m);
    if (i % 4 == 1) m.set_vertex_sharpness(m.face(0)[0], i % 8 == 1 ? 1.5 : kInfiniteSharpness);
    meshes.push_back(std::move(m));
  }
  meshes.push_back(test::creased_grid(9, 7, 5, true));
  meshes.push_back(test::irregular_mesh(12, 100.0, 2));
  ASSERT_GT(meshes.size(), 30u);
  int checked = 0;
  for (size_t mi = 0; mi < meshes.size(); ++mi) {
    const Mesh& m = meshes[mi];
    for (int levels = 1; levels <= 3; ++levels) {
      RefineOptions o;
      o.scheme = Scheme::CatmullClark;
      o.levels = levels;
      o.corner_rule = mi % 2 ? CornerRule::Sharp : CornerRule::Smooth;
      o.threads = 1;
      const RefinedMesh rm = refine(m, o);
      const Refiner r(m, o);
      const auto p = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, levels);
      const auto c = r.evaluate(Channel::Color, Refiner::control_colors(m), 3, levels);
      ASSERT_EQ(rm.positions.size() * 2, p.size()) << "mesh " << mi << " levels " << levels;
      ASSERT_EQ(rm.colors.size() * 3, c.size()) << "mesh " << mi << " levels " << levels;
      ASSERT_EQ(0, std::memcmp(rm.positions.data(), p.data(), p.size() * sizeof(double)))
          << "mesh " << mi << " levels " << levels;
      ASSERT_EQ(0, std::memcmp(rm.colors.data(), c.data(), c.size() * sizeof(double)))
          << "mesh " << mi << " levels " << levels;
      const auto fo = r.face_offsets(levels);
      const auto fv = r.face_vertices(levels);
      ASSERT_TRUE(std::equal(fo.begin(), fo.end(), rm.face_offsets.begin(), rm.face_offsets.end()));
      ASSERT_TRUE(std::equal(fv.begin(), fv.end(), rm.face_vertices.begin(), rm.face_vertices.end()));
      // The Refiner's tables of levels >= 1 take their neighbours from the
      // split (refine_quad with neighbours): the same as looking them up.
      for (int k = 1; k < levels; ++k) {
        const CatmarkTable& t = r.catmark_table(k);
        const CatmarkTable u = build_catmark_table(r.level(k), o.corner_rule);
        ASSERT_TRUE(std::equal(t.neighbours.begin(), t.neighbours.end(), u.neighbours.begin(), u.neighbours.end()))
            << "mesh " << mi << " level " << k;
        ASSERT_TRUE(std::equal(t.rule_index.begin(), t.rule_index.end(), u.rule_index.begin(), u.rule_index.end()));
        ASSERT_EQ(t.edge_t.size(), u.edge_t.size());
        ASSERT_EQ(0, std::memcmp(t.edge_t.data(), u.edge_t.data(), t.edge_t.size() * sizeof(double)));
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 90);
  // Serial == parallel, many blocks of 16384 rows (about 640k vertices).
  Mesh big = test::creased_grid(100, 100, 9, true);
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  o.levels = 3;
  o.threads = 1;
  const RefinedMesh ser = refine(big, o);
  ASSERT_GT(ser.num_vertices(), 32 * 16384);
  for (int threads : {0, 2, 3}) {
    o.threads = threads;
    const RefinedMesh par = refine(big, o);
    expect_same_bits(par, ser);
  }
}

// refine(control, options) builds a one-shot Refiner (subdivide/refiner.h):
// when its last two steps are Catmull-Clark quad splits it never builds the
// next-to-last level's topology and evaluates the last step from the level
// before (detail/catmark_output.h: the fused step). Its output (positions,
// colours, faces) must be the same bits as the public Refiner's full levels
// (refine(Refiner&&), and the per-level evaluate()), for every scheme, on
// meshes with n-gons, holes, boundaries, sharp and semi-sharp creases that
// are still semi-sharp at the fused level, corner sharpness, both corner
// rules, limit projection; and serial == 2 and 3 threads.
TEST(Refine, FusedLastStepMatchesPerLevelEvaluationBitForBit) {
  std::mt19937 rng(29);
  std::vector<Mesh> meshes;
  const double sharp[] = {kInfiniteSharpness, 2.5, 1.5, 0.5, 1.25, 3.4};
  for (int i = 0; i < 48; ++i) {
    Mesh m = i % 3 == 0 ? test::random_fan_mesh(rng) : test::random_grid_mesh(rng, 2 + rng() % 6, 1 + rng() % 5);
    if (m.num_faces() == 0) continue;
    if (i % 2 == 1) {  // every fourth edge, sharpness in turn (some still semi-sharp two levels down)
      int n = 0;
      for (int f = 0; f < m.num_faces(); ++f) {
        auto fv = m.face(f);
        for (size_t k = 0; k < fv.size(); ++k, ++n)
          if (n % 4 == 0) m.set_sharpness(fv[k], fv[(k + 1) % fv.size()], sharp[(n / 4) % 6]);
      }
    }
    if (i % 4 == 1) m.set_vertex_sharpness(m.face(0)[0], i % 8 == 1 ? 2.5 : kInfiniteSharpness);
    if (i % 6 == 3) m.set_vertex_sharpness(m.face(m.num_faces() - 1)[1], 1.5);
    meshes.push_back(std::move(m));
  }
  meshes.push_back(test::creased_grid(9, 7, 5, true));
  meshes.push_back(test::irregular_mesh(12, 100.0, 2));
  ASSERT_GT(meshes.size(), 25u);
  struct Case {
    Scheme scheme;
    int levels;
  };
  const Case cases[] = {{Scheme::CatmullClark, 2}, {Scheme::CatmullClark, 3}, {Scheme::Ternary, 3},
                        {Scheme::Binary, 4}, {Scheme::Binary, 3}};
  int checked = 0;
  for (size_t mi = 0; mi < meshes.size(); ++mi) {
    const Mesh& m = meshes[mi];
    for (const Case& cs : cases) {
      RefineOptions o;
      o.scheme = cs.scheme;
      o.levels = cs.levels;
      o.corner_rule = mi % 2 ? CornerRule::Sharp : CornerRule::Smooth;
      o.interpolate_positions = mi % 3 == 2;
      o.threads = 1;
      const std::string where = "mesh " + std::to_string(mi) + " " + to_string(cs.scheme) + " levels " +
                                std::to_string(cs.levels);
      RefinedMesh one;
      try {
        one = refine(m, o);
      } catch (const InputError&) {  // (a singular limit system for catmull-clark + interpolation)
        continue;
      }
      const RefinedMesh full = refine(Refiner(m, o), m);
      ASSERT_EQ(one.positions.size(), full.positions.size()) << where;
      ASSERT_EQ(0, std::memcmp(one.positions.data(), full.positions.data(), one.positions.size() * sizeof(Vec2)))
          << where;
      ASSERT_EQ(0, std::memcmp(one.colors.data(), full.colors.data(), one.colors.size() * sizeof(one.colors[0])))
          << where;
      ASSERT_EQ(one.face_offsets, full.face_offsets) << where;
      ASSERT_EQ(one.face_vertices, full.face_vertices) << where;
      const Refiner r(m, o);
      const auto p = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, cs.levels);
      const auto c = r.evaluate(Channel::Color, Refiner::control_colors(m), 3, cs.levels);
      ASSERT_EQ(one.positions.size() * 2, p.size()) << where;
      ASSERT_EQ(0, std::memcmp(one.positions.data(), p.data(), p.size() * sizeof(double))) << where;
      ASSERT_EQ(0, std::memcmp(one.colors.data(), c.data(), c.size() * sizeof(double))) << where;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  // Serial == parallel, many blocks of 16384 rows, every scheme.
  Mesh big = test::creased_grid(60, 60, 9, true);
  big.set_sharpness(61 * 30 + 10, 61 * 30 + 11, 2.5);
  for (const Case& cs : {Case{Scheme::CatmullClark, 3}, Case{Scheme::Ternary, 3}, Case{Scheme::Binary, 4}}) {
    RefineOptions o;
    o.scheme = cs.scheme;
    o.levels = cs.levels;
    o.threads = 1;
    const RefinedMesh ser = refine(big, o);
    ASSERT_GT(ser.num_vertices(), 12 * 16384);
    for (int threads : {2, 3}) {
      o.threads = threads;
      const RefinedMesh par = refine(big, o);
      expect_same_bits(par, ser);
    }
  }
}

TEST(Refine, SchemeNamesRoundTrip) {
  for (Scheme s : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark})
    EXPECT_EQ(parse_scheme(to_string(s)), s);
  EXPECT_FALSE(parse_scheme("loop").has_value());
}

TEST(Refine, ToMeshRoundTripsColorsAndFaces) {
  Mesh m = grid(2, 1, [](int i, int) { return Color3{i * 0.5f, 0.2f, 0.9f}; });
  RefineOptions o;
  o.levels = 0;
  const RefinedMesh rm = refine(m, o);
  const Mesh back = to_mesh(rm);
  EXPECT_EQ(back.face_vertices, m.face_vertices);
  for (int v = 0; v < m.num_vertices(); ++v)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(back.colors[v][c], m.colors[v][c], 1e-6);
}

TEST(Binary, SecondStepPointsLineUpOnAStraightCell) {
  // One unit square (0,1,2,3) counter-clockwise from the origin.
  Mesh m;
  m.add_vertex({0, 0}, grey(0.f));
  m.add_vertex({1, 0}, grey(1.f));
  m.add_vertex({1, 1}, grey(0.f));
  m.add_vertex({0, 1}, grey(1.f));
  m.add_face({0, 1, 2, 3});
  m.set_weight(0, 1, 0.3);
  m.set_weight(0, 3, 0.4);
  m.set_weight(1, 2, 0.4);
  m.set_weight(1, 0, 0.7);
  RefineOptions o;
  o.scheme = Scheme::Binary;
  o.levels = 2;
  const Refiner r(m, o);
  const auto p2 = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, 2);
  const Level& L0 = r.level(0);
  const Level& L1 = r.level(1);
  const int V1 = L1.num_vertices, E0 = L0.num_edges(), E1 = L1.num_edges();
  auto at = [&](int id) { return Vec2{p2[2 * id], p2[2 * id + 1]}; };
  // face points of the level-1 quads at corners 0 and 1 (bilinear rule)
  EXPECT_NEAR(at(V1 + E1 + 0).x, 0.15, 1e-15);
  EXPECT_NEAR(at(V1 + E1 + 0).y, 0.2, 1e-15);
  EXPECT_NEAR(at(V1 + E1 + 1).x, 0.65, 1e-15);
  EXPECT_NEAR(at(V1 + E1 + 1).y, 0.2, 1e-15);
  // edge point on M(e_0) - C at the mean weight towards the other edges: in line
  EXPECT_NEAR(at(V1 + 2 * E0 + 0).x, 0.5, 1e-15);
  EXPECT_NEAR(at(V1 + 2 * E0 + 0).y, 0.2, 1e-15);
  // edge point on the half 0 - M(e_0): (1 - d) V + d M with d = 0.3
  const int e0 = L0.face_edges[0];
  const int half = 2 * e0 + (L0.edge_verts[2 * e0] == 0 ? 0 : 1);
  EXPECT_NEAR(at(V1 + half).x, 0.15, 1e-15);
  EXPECT_NEAR(at(V1 + half).y, 0.0, 1e-15);
  // colours: the half takes vertex 0's colour, the M - C edge point M's (the average)
  const auto c2 = r.evaluate(Channel::Color, Refiner::control_colors(m), 3, 2);
  const auto c0 = Refiner::control_colors(m);
  EXPECT_NEAR(c2[3 * (V1 + half)], c0[0], 1e-12);
  EXPECT_NEAR(c2[3 * (V1 + 2 * E0)], 0.5 * (c0[0] + c0[3]), 1e-12);
  r.level(2).validate();
}

// The open bug of session 7 (issue 10): grid.gmesh.json refined with the
// binary scheme to level 3 has a face of exactly zero area. Its cause is the
// dissertation's rule, not a slip: in §6.3.2 the binary weights lie in [0, 1]
// and the edge point on the half V-M is (1 - d) V + d M, so a weight of 1.2
// (the grid's, valid for the ternary scheme's [0, 2]) puts it past the
// midpoint M: the level-2 net folds ("folding can therefore occur for
// directional colour weights above 1"), the first Catmull-Clark step leaves a
// column of zero width at the fold line, the next one none, and the limit
// surface (which the fold test samples) does not fold at all. So refined nets
// may legitimately degenerate and the readers must take them back
// (validate() warns), as the level-2 net with its inverted faces always was.
// Even a weight of exactly 1 degenerates the level-2 net.
TEST(Binary, WeightAboveOneFoldsTheNetsNotTheLimit) {
  // The 4 x 4 grid of examples/grid.gmesh.json (cells of 80, from 0) with its weights.
  Mesh m = grid(4, 4, [](int i, int j) { return grey(static_cast<float>((i + j) % 2)); }, 80.0);
  m.set_weight(12, 7, 0.3);
  m.set_weight(12, 11, 0.3);
  m.set_weight(12, 13, 1.2);
  m.set_weight(12, 17, 1.2);
  m.set_weight(13, 12, 0.4);
  m.set_weight(17, 12, 0.4);
  auto signed_areas = [](const std::vector<Vec2>& p, const std::vector<int>& offsets, const std::vector<int>& verts) {
    std::vector<double> a;
    for (size_t f = 0; f + 1 < offsets.size(); ++f) {
      double s = 0;
      for (int k = offsets[f]; k < offsets[f + 1]; ++k) {
        const int n = k + 1 < offsets[f + 1] ? k + 1 : offsets[f];
        s += cross(p[verts[k]], p[verts[n]]);
      }
      a.push_back(s / 2);
    }
    return a;
  };
  auto count = [](const std::vector<double>& a, auto pred) {
    return std::count_if(a.begin(), a.end(), pred);
  };
  RefineOptions o;
  o.scheme = Scheme::Binary;
  o.levels = 2;
  const RefinedMesh l2 = refine(m, o);
  // On the edge 12 (160, 160) - 13 (240, 160): M at x = 200, the edge point
  // of the half 12-M at 160 + 1.2 * 40 = 208, past M.
  const Refiner r(m, o);
  const Level& L0 = r.level(0);
  int e = -1;
  for (int k = 0; k < L0.num_edges(); ++k)
    if (std::min(L0.edge_verts[2 * k], L0.edge_verts[2 * k + 1]) == 12 &&
        std::max(L0.edge_verts[2 * k], L0.edge_verts[2 * k + 1]) == 13)
      e = k;
  ASSERT_GE(e, 0);
  const int V1 = r.level(1).num_vertices, half = 2 * e + (L0.edge_verts[2 * e] == 12 ? 0 : 1);
  EXPECT_DOUBLE_EQ(l2.positions[V1 + half].x, 208.0);
  EXPECT_DOUBLE_EQ(l2.positions[m.num_vertices() + e].x, 200.0);  // M, the level-1 edge point
  const auto a2 = signed_areas(l2.positions, l2.face_offsets, l2.face_vertices);
  EXPECT_GT(count(a2, [](double a) { return a < 0; }), 0) << "the level-2 net folds";
  // Level 3: faces of exactly zero area (x = 204 = (208 + 200) / 2 =
  // (208 + 6 * 200 + 224) / 8 at all four corners) and none inverted.
  o.levels = 3;
  const RefinedMesh l3 = refine(m, o);
  const auto a3 = signed_areas(l3.positions, l3.face_offsets, l3.face_vertices);
  EXPECT_GT(count(a3, [](double a) { return a == 0; }), 0);
  EXPECT_EQ(count(a3, [](double a) { return a < 0; }), 0);
  const Mesh net3 = to_mesh(l3);
  int zero = -1;
  for (int f = 0; f < net3.num_faces() && zero < 0; ++f)
    if (face_has_zero_area(net3, f)) zero = f;
  ASSERT_GE(zero, 0);
  for (int v : net3.face(zero)) EXPECT_DOUBLE_EQ(net3.positions[v].x, 204.0);
  // The net reads back: validate() accepts it and names the face.
  Mesh copy = net3;
  Warnings warnings;
  EXPECT_NO_THROW(validate(copy, "net", &warnings));
  bool named = false;
  for (const std::string& w : warnings) named |= w.find(std::to_string(zero)) != std::string::npos && w.find("zero area") != std::string::npos;
  EXPECT_TRUE(named);
  // Level 4 and the limit of level 3 are positively oriented everywhere.
  o.levels = 4;
  const RefinedMesh l4 = refine(m, o);
  EXPECT_EQ(count(signed_areas(l4.positions, l4.face_offsets, l4.face_vertices), [](double a) { return a <= 0; }), 0);
  o.levels = 3;
  o.limit = true;
  const RefinedMesh lim = refine(m, o);
  EXPECT_EQ(count(signed_areas(lim.positions, lim.face_offsets, lim.face_vertices), [](double a) { return a <= 0; }), 0);
  // A weight of exactly 1 (inside the binary range [0, 1] of §6.3.2) puts the
  // edge point on M: the level-2 net has zero-area faces, none inverted.
  o.limit = false;
  m.set_weight(12, 13, 1.0);
  m.set_weight(12, 17, 1.0);
  o.levels = 2;
  const auto a1 = [&] {
    const RefinedMesh rm = refine(m, o);
    return signed_areas(rm.positions, rm.face_offsets, rm.face_vertices);
  }();
  EXPECT_GT(count(a1, [](double a) { return a == 0; }), 0);
  EXPECT_EQ(count(a1, [](double a) { return a < 0; }), 0);
  // Below 1 no net degenerates.
  m.set_weight(12, 13, 0.9);
  m.set_weight(12, 17, 0.9);
  for (int levels : {2, 3}) {
    o.levels = levels;
    const RefinedMesh ok = refine(m, o);
    EXPECT_EQ(count(signed_areas(ok.positions, ok.face_offsets, ok.face_vertices), [](double a) { return a <= 0; }), 0)
        << levels;
  }
}

TEST(CatmullClark, DartLimitIsExactAcrossLevels) {
  // One infinitely sharp interior edge: both its ends are darts.
  Mesh m = grid(6, 6, [](int, int) { return grey(0.5f); });
  auto id = [](int i, int j) { return j * 7 + i; };
  m.set_sharpness(id(2, 3), id(3, 3), kInfiniteSharpness);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> field(m.num_vertices());
  for (auto& f : field) f = u(rng);
  for (Scheme s : {Scheme::CatmullClark, Scheme::Ternary}) {
    RefineOptions o;
    o.scheme = s;
    o.levels = 4;
    const Refiner r(m, o);
    const auto all = r.evaluate_all(Channel::Color, field, 1);
    std::vector<std::vector<double>> lim(5);
    for (int k = 0; k <= 4; ++k) {
      lim[k].resize(all[k].size());
      r.limit(k, Channel::Color, all[k], lim[k], 1);
    }
    for (int k = 0; k < 4; ++k)
      for (int v : {id(2, 3), id(3, 3)}) EXPECT_NEAR(lim[k][v], lim[k + 1][v], 1e-12) << to_string(s) << " " << k;
    if (s == Scheme::CatmullClark) {
      // the plain smooth mask would give a different value at a dart
      const Level& L = r.level(2);
      RowBuilder row;
      const int v = id(2, 3);
      const SmoothLimitMask sm = smooth_limit_mask(L.vert_valence(v));
      double smooth = sm.vertex * all[2][v];
      for (int e : L.edges_of(v)) smooth += sm.edge * all[2][L.other_vertex(e, v)];
      for (int f : L.faces_of(v)) {
        double c = 0;
        for (int w : L.face(f)) c += all[2][w];
        smooth += sm.centroid * c / L.face_size(f);
      }
      EXPECT_GT(std::fabs(smooth - lim[2][v]), 1e-6);
    }
  }
}
