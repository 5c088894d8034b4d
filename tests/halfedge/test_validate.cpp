#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "halfedge/validate.h"
#include "tests/meshes/meshes.h"

using namespace surf2d;

namespace {

Mesh points(std::initializer_list<Vec2> ps) {
  Mesh m;
  for (Vec2 p : ps) m.add_vertex(p, {0.5f, 0.5f, 0.5f});
  return m;
}

// Runs validate and returns the message of the expected exception type.
template <class E>
std::string error_of(Mesh m) {
  try {
    validate(m, "test.gmesh.json");
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no exception";
  return {};
}

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

}  // namespace

TEST(Validate, IrregularMeshPasses) {
  Mesh m = test::irregular_disc();
  const Mesh before = m;
  Warnings w;
  validate(m, "mesh", &w);
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(m.positions, before.positions);
  EXPECT_EQ(m.face_vertices, before.face_vertices);
}

TEST(Validate, RandomValidMeshesPass) {
  std::mt19937 rng(42);
  for (int iter = 0; iter < 60; ++iter) {
    const int nx = 1 + rng() % 6, ny = 1 + rng() % 6;
    Mesh m = test::shuffled_grid(rng, nx, ny, iter % 2, iter % 3 == 0);
    Warnings w;
    EXPECT_NO_THROW(validate(m, "grid", &w)) << nx << "x" << ny;
    EXPECT_TRUE(w.empty());
  }
}

TEST(Validate, NoFaces) {
  Mesh m = points({{0, 0}, {1, 0}, {0, 1}});
  EXPECT_HAS(error_of<TopologyError>(m), "test.gmesh.json: the mesh has no faces");
}

TEST(Validate, NanCoordinate) {
  Mesh m = points({{0, 0}, {1, 0}, {NAN, 1}});
  m.add_face({0, 1, 2});
  const std::string e = error_of<InputError>(m);
  EXPECT_HAS(e, "vertex 2");
  EXPECT_HAS(e, "non-finite");
  Mesh inf = points({{0, 0}, {INFINITY, 0}, {0, 1}});
  inf.add_face({0, 1, 2});
  EXPECT_HAS(error_of<InputError>(inf), "vertex 1");
}

TEST(Validate, ColorOutOfRange) {
  Mesh m = points({{0, 0}, {1, 0}, {0, 1}});
  m.add_face({0, 1, 2});
  m.colors[1][2] = 1.5f;
  EXPECT_HAS(error_of<InputError>(m), "vertex 1 has colour channel 2");
  m.colors[1][2] = NAN;
  EXPECT_HAS(error_of<InputError>(m), "vertex 1");
}

TEST(Validate, IndexOutOfRange) {
  Mesh m = points({{0, 0}, {1, 0}, {0, 1}});
  m.add_face({0, 1, 7});
  const std::string e = error_of<TopologyError>(m);
  EXPECT_HAS(e, "face 0 refers to vertex 7");
  Mesh neg = points({{0, 0}, {1, 0}, {0, 1}});
  neg.add_face({0, 1, 2});
  neg.add_face({0, -1, 2});
  EXPECT_HAS(error_of<TopologyError>(neg), "face 1 refers to vertex -1");
}

TEST(Validate, TooFewAndRepeatedVertices) {
  Mesh m = points({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  m.add_face({0, 1, 2, 3});
  m.add_face({1, 2});
  EXPECT_HAS(error_of<TopologyError>(m), "face 1 has 2 vertices");
  Mesh r = points({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  r.add_face({0, 1, 1, 2});
  EXPECT_HAS(error_of<TopologyError>(r), "face 0 uses vertex 1 more than once");
}

// Faces of zero area are accepted with one warning naming them (refined nets
// have them: tests/subdivide Binary.WeightAboveOneFoldsTheNetsNotTheLimit),
// numbered as the file numbers its faces; only a mesh with no area at all is
// refused.
TEST(Validate, ZeroAreaFacesAreWarnedAbout) {
  Mesh m = points({{0, 0}, {1, 0}, {2, 0}, {0, 1}});
  m.add_face({0, 1, 3});
  m.add_face({1, 0, 2});
  {
    Mesh copy = m;
    Warnings w;
    EXPECT_NO_THROW(validate(copy, "test.obj", &w));
    ASSERT_EQ(w.size(), 1u);
    EXPECT_HAS(w[0], "test.obj: face 1 has zero area");
    EXPECT_EQ(copy.face_vertices, m.face_vertices);  // kept as it is
    Warnings w1;
    EXPECT_NO_THROW(validate(copy, "test.obj", &w1, 1));
    ASSERT_EQ(w1.size(), 1u);
    EXPECT_HAS(w1[0], "face 2 has zero area");  // numbered from 1, as OBJ does
  }
  // Coincident vertices, and many faces: one warning listing the first ten.
  Mesh many = points({{0, 0}, {1, 0}, {0, 1}});
  many.add_face({0, 1, 2});
  for (int f = 0; f < 12; ++f) {
    const int a = many.add_vertex({5, 5}, {0.5f, 0.5f, 0.5f});
    const int b = many.add_vertex({5, 5}, {0.5f, 0.5f, 0.5f});
    const int c = many.add_vertex({5, 5}, {0.5f, 0.5f, 0.5f});
    many.add_face({a, b, c});
  }
  Warnings w;
  EXPECT_NO_THROW(validate(many, "many", &w));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_HAS(w[0], "12 faces (1, 2, 3, 4, 5, 6, 7, 8, 9, 10, ...) have zero area");
  // Nothing but zero-area faces: nothing to draw, refused.
  Mesh line = points({{0, 0}, {1, 0}, {2, 0}, {3, 0}});
  line.add_face({0, 1, 2});
  line.add_face({2, 1, 3});
  EXPECT_HAS(error_of<TopologyError>(line), "every face has zero area");
  Mesh same = points({{0, 0}, {0, 0}, {0, 0}});
  same.add_face({0, 1, 2});
  EXPECT_HAS(error_of<TopologyError>(same), "every face has zero area");
  // Tiny but not degenerate faces are fine (the test is scale invariant).
  Mesh tiny = points({{0, 0}, {1e-9, 0}, {0, 1e-9}});
  tiny.add_face({0, 1, 2});
  Warnings none;
  EXPECT_NO_THROW(validate(tiny, "tiny", &none));
  EXPECT_TRUE(none.empty());
}

TEST(Validate, NonManifoldEdge) {
  Mesh m = points({{0, 0}, {1, 0}, {0.5, 1}, {0.5, -1}, {0.5, 2}});
  m.add_face({0, 1, 2});
  m.add_face({1, 0, 3});
  m.add_face({1, 0, 4});
  const std::string e = error_of<TopologyError>(m);
  EXPECT_HAS(e, "non-manifold edge (0, 1)");
  EXPECT_HAS(e, "3 faces (0, 1, 2)");
}

TEST(Validate, InconsistentOrientation) {
  Mesh m = points({{0, 0}, {1, 0}, {0.5, 1}, {0.5, -1}});
  m.add_face({0, 1, 2});
  m.add_face({0, 1, 3});
  const std::string e = error_of<TopologyError>(m);
  EXPECT_HAS(e, "faces 0 and 1");
  EXPECT_HAS(e, "edge (0, 1)");
  EXPECT_HAS(e, "orientation");
}

TEST(Validate, BowTie) {
  Mesh m = points({{0, 0}, {1, 0}, {1, 1}, {-1, 0}, {-1, -1}});
  m.add_face({0, 1, 2});
  m.add_face({0, 3, 4});
  const std::string e = error_of<TopologyError>(m);
  EXPECT_HAS(e, "vertex 0 is non-manifold (a bow-tie)");
  EXPECT_HAS(e, "2 separate fans {0}, {1}");
  // Two fans of two faces each around vertex 0.
  Mesh b = points({{0, 0}, {1, -0.5}, {1, 0.5}, {0.5, 1}, {-1, 0.5}, {-1, -0.5}, {-0.5, -1}});
  b.add_face({0, 1, 2});
  b.add_face({0, 2, 3});
  b.add_face({0, 4, 5});
  b.add_face({0, 5, 6});
  EXPECT_HAS(error_of<TopologyError>(b), "vertex 0 is non-manifold");
}

TEST(Validate, WeightsAndSharpness) {
  Mesh base = points({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  base.add_face({0, 1, 2, 3});
  Mesh m = base;
  m.set_weight(0, 2, 0.5);  // diagonal: no such edge
  EXPECT_HAS(error_of<TopologyError>(m), "weight on halfedge (0 -> 2)");
  m = base;
  m.set_weight(1, 0, 2.5);  // the boundary halfedge 1 -> 0 exists
  EXPECT_HAS(error_of<InputError>(m), "weight of halfedge (1 -> 0) is 2.5");
  m = base;
  m.set_weight(1, 0, NAN);
  EXPECT_HAS(error_of<InputError>(m), "weight of halfedge (1 -> 0)");
  m = base;
  m.set_sharpness(1, 3, 1.0);
  EXPECT_HAS(error_of<TopologyError>(m), "sharpness on edge (1, 3)");
  m = base;
  m.set_sharpness(2, 3, -1.0);
  EXPECT_HAS(error_of<InputError>(m), "sharpness of edge (2, 3) is -1");
  m = base;
  m.set_sharpness(2, 3, NAN);
  EXPECT_HAS(error_of<InputError>(m), "sharpness of edge (2, 3)");
  m = base;
  m.set_sharpness(2, 3, kInfiniteSharpness);
  m.set_weight(0, 1, 0.0);
  m.set_weight(1, 0, 2.0);
  Warnings w;
  EXPECT_NO_THROW(validate(m, "ok", &w));
  EXPECT_TRUE(w.empty());  // 0 + 2 does not fold
  // Un-normalised sharpness keys are normalised.
  m = base;
  m.sharpness[{3, 2}] = 1.5;
  validate(m, "ok");
  EXPECT_EQ(m.edge_sharpness(2, 3), 1.5);
  EXPECT_EQ(m.sharpness.count({2, 3}), 1u);
}

TEST(Validate, FoldWarning) {
  Mesh m = points({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  m.add_face({0, 1, 2, 3});
  m.set_weight(0, 1, 1.5);
  m.set_weight(1, 0, 0.8);
  m.set_weight(2, 3, 1.3);  // + default 2/3 < 2: no warning
  Warnings w;
  validate(m, "fold.json", &w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_HAS(w[0], "edge (0, 1)");
  EXPECT_HAS(w[0], "> 2");
  EXPECT_HAS(w[0], "6.3.3");
  m.set_weight(2, 3, 1.5);  // + default 2/3 > 2
  w.clear();
  validate(m, "fold.json", &w);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_HAS(w[1], "edge (2, 3)");
}

TEST(Validate, UnusedVerticesDroppedAndKeysRemapped) {
  Mesh m = points({{5, 5}, {0, 0}, {1, 0}, {7, 7}, {1, 1}, {0, 1}, {9, 9}});
  m.colors[2] = {0.1f, 0.2f, 0.3f};
  m.add_face({1, 2, 4, 5});
  m.set_weight(2, 4, 0.25);
  m.set_weight(5, 1, 1.0);
  m.set_sharpness(4, 5, kInfiniteSharpness);
  Warnings w;
  validate(m, "mesh.obj", &w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_HAS(w[0], "removed 3 unused vertices (0, 3, 6)");
  ASSERT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.positions[0], (Vec2{0, 0}));
  EXPECT_EQ(m.positions[3], (Vec2{0, 1}));
  EXPECT_EQ(m.colors[1], (Color3{0.1f, 0.2f, 0.3f}));
  EXPECT_EQ(m.face_vertices, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(m.weight(1, 2), 0.25);
  EXPECT_EQ(m.weight(3, 0), 1.0);
  EXPECT_EQ(m.weights.size(), 2u);
  EXPECT_EQ(m.edge_sharpness(2, 3), kInfiniteSharpness);
  EXPECT_EQ(m.sharpness.size(), 1u);
  validate(m, "again", &w);  // idempotent
  EXPECT_EQ(w.size(), 1u);
}

TEST(Validate, TwoComponentsAreFine) {
  Mesh m = points({{0, 0}, {1, 0}, {0, 1}, {5, 5}, {6, 5}, {6, 6}, {5, 6}});
  m.add_face({0, 1, 2});
  m.add_face({3, 4, 5, 6});
  Warnings w;
  EXPECT_NO_THROW(validate(m, "two", &w));
  EXPECT_TRUE(w.empty());
}

TEST(Validate, SizeMismatch) {
  Mesh m = points({{0, 0}, {1, 0}, {0, 1}});
  m.add_face({0, 1, 2});
  m.colors.pop_back();
  EXPECT_HAS(error_of<InputError>(m), "3 positions but 2 colours");
}
