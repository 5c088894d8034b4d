#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "offset/check.h"

using namespace surf2d;
using namespace surf2d::offset;

namespace {

Mesh quad_mesh(std::vector<std::vector<Vec2>> faces) {
  Mesh m;
  for (const auto& f : faces) {
    std::vector<int> ids;
    for (Vec2 p : f) ids.push_back(m.add_vertex(p, {0, 0, 0}));
    m.add_face(std::span<const int>(ids.data(), ids.size()));
  }
  return m;
}
Mesh grid(int n, double x0, double y0, double s) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.add_vertex({x0 + i * s, y0 + j * s}, {0, 0, 0});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      m.add_face({a, a + 1, a + n + 2, a + n + 1});
    }
  return m;
}

// The number of overlapping triangle pairs among every face of `ms` (all
// triangles), by brute force with check_meshes()' predicate and tolerance.
size_t brute_force_overlaps(const std::vector<Mesh>& ms) {
  Box2 all;
  for (auto& m : ms)
    for (Vec2 q : m.positions) all.add(q);
  const double eps = 1e-9 * std::hypot(all.x1 - all.x0, all.y1 - all.y0);
  std::vector<std::array<Vec2, 3>> tris;
  for (auto& m : ms)
    for (int f = 0; f < m.num_faces(); ++f) {
      auto fv = m.face(f);
      tris.push_back({m.positions[fv[0]], m.positions[fv[1]], m.positions[fv[2]]});
    }
  size_t brute = 0;
  for (size_t i = 0; i < tris.size(); ++i)
    for (size_t k = i + 1; k < tris.size(); ++k) brute += triangles_overlap(tris[i], tris[k], eps);
  return brute;
}

}  // namespace

TEST(Check, AdjacentMeshesSharingEdgesAreFine) {
  const Mesh a = grid(5, 0, 0, 1), b = grid(5, 5, 0, 1), c = grid(3, 0, 5, 1.5);
  const CheckReport r = check_meshes({&a, &b, &c});
  EXPECT_TRUE(r.ok()) << r.describe();
  EXPECT_EQ(r.faces_checked, 25 + 25 + 9);
}

TEST(Check, OverlapBetweenMeshesIsCondition1AndNamesTheFaces) {
  const Mesh a = grid(2, 0, 0, 1);
  const Mesh b = quad_mesh({{{5, 5}, {6, 5}, {6, 6}, {5, 6}}, {{1.5, 1.5}, {3, 1.5}, {3, 3}, {1.5, 3}}});
  const CheckReport r = check_meshes({&a, &b});
  ASSERT_FALSE(r.ok());
  EXPECT_FALSE(r.condition1());
  EXPECT_TRUE(r.condition2());
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].kind, ProblemKind::Overlap);
  EXPECT_EQ(r.problems[0].mesh_a, 0);
  EXPECT_EQ(r.problems[0].face_a, 3);  // the top-right cell [1,2]x[1,2]
  EXPECT_EQ(r.problems[0].mesh_b, 1);
  EXPECT_EQ(r.problems[0].face_b, 1);
  const std::string text = r.describe({"A", "B"});
  EXPECT_NE(text.find("mesh 'A' face 3 overlaps mesh 'B' face 1"), std::string::npos) << text;
}

TEST(Check, FoldsAreCondition2) {
  // a face flipped against its mesh
  Mesh m = grid(3, 0, 0, 1);
  Mesh flipped = m;
  // move vertex 5 (interior (1,1)) far across: its faces flip / overlap
  flipped.positions[5] = {2.6, 2.6};
  CheckReport r = check_meshes({&flipped});
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.condition1());
  EXPECT_FALSE(r.condition2());
  // a bow-tie face
  const Mesh bow = quad_mesh({{{0, 0}, {1, 1}, {1, 0}, {0, 1}}});
  r = check_meshes({&bow});
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].kind, ProblemKind::NotSimple);
  // one face reversed
  const Mesh rev = quad_mesh({{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{2, 0}, {3, 0}, {3, 1}, {2, 1}},
                              {{4, 0}, {4, 1}, {5, 1}, {5, 0}}});
  r = check_meshes({&rev});
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].kind, ProblemKind::Flipped);
  EXPECT_EQ(r.problems[0].face_a, 2);
  // two faces of one mesh overlapping
  const Mesh self = quad_mesh({{{0, 0}, {2, 0}, {2, 2}, {0, 2}}, {{1, 1}, {3, 1}, {3, 3}, {1, 3}}});
  r = check_meshes({&self});
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].kind, ProblemKind::SelfOverlap);
}

TEST(Check, CollapsedFacesAreSkippedAndTouchingIsAllowed) {
  // vertical face (two coincident position pairs) and a triangle touching at a point
  const Mesh m = quad_mesh({{{0, 0}, {1, 0}, {1, 0}, {0, 0}}, {{0, 0}, {1, 0}, {0.5, 1}}, {{1, 0}, {1.5, -1}, {2, 0}}});
  const Mesh n = quad_mesh({{{0.5, 1}, {1.5, 1}, {1, 2}}});
  const CheckReport r = check_meshes({&m, &n});
  EXPECT_TRUE(r.ok()) << r.describe();
  EXPECT_EQ(r.faces_collapsed, 1);
  // non-convex quads sharing an edge
  const Mesh c = quad_mesh({{{0, 0}, {4, 0}, {4, 4}, {3, 1}}, {{3, 1}, {4, 4}, {0, 4}}});
  EXPECT_TRUE(check_meshes({&c}).ok()) << check_meshes({&c}).describe();
}

TEST(Check, ReportDoesNotDependOnThreadsWhenFacesMeetInSeveralTriangles) {
  // Overlapping hexagons: each face pair overlaps in several triangle pairs,
  // found in whatever order the threads run; the report must be the same.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 40);
  Mesh m;
  for (int k = 0; k < 200; ++k) {
    const Vec2 c{u(rng), u(rng)};
    std::vector<int> face;
    for (int i = 0; i < 6; ++i)
      face.push_back(m.add_vertex(c + Vec2{3 * std::cos(i * M_PI / 3), 3 * std::sin(i * M_PI / 3)}, {0, 0, 0}));
    m.add_face(face);
  }
  CheckOptions o;
  o.max_problems = 1000000;
  o.threads = 1;
  const CheckReport serial = check_meshes({&m}, o);
  ASSERT_GT(serial.problems.size(), 100u);
  for (int threads : {0, 2, 3, 0, 0}) {
    o.threads = threads;
    const CheckReport r = check_meshes({&m}, o);
    ASSERT_EQ(r.problems.size(), serial.problems.size());
    for (size_t i = 0; i < r.problems.size(); ++i) {
      ASSERT_EQ(r.problems[i].face_a, serial.problems[i].face_a) << i;
      ASSERT_EQ(r.problems[i].face_b, serial.problems[i].face_b) << i;
      ASSERT_EQ(r.problems[i].where, serial.problems[i].where) << "problem " << i << ", threads " << threads;
    }
  }
}

TEST(Check, SerialEqualsParallelOnRandomTriangles) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 100);
  std::vector<Mesh> ms(20);
  for (auto& m : ms)
    for (int k = 0; k < 50; ++k) {
      const Vec2 p{u(rng), u(rng)};
      const int a = m.add_vertex(p, {0, 0, 0});
      const int b = m.add_vertex(p + Vec2{3, 0}, {0, 0, 0});
      const int c = m.add_vertex(p + Vec2{0, 3}, {0, 0, 0});
      m.add_face({a, b, c});
    }
  std::vector<const Mesh*> ptrs;
  for (auto& m : ms) ptrs.push_back(&m);
  CheckOptions o;
  o.max_problems = 1000000;
  o.threads = 1;
  const CheckReport s = check_meshes(ptrs, o);
  o.threads = 0;
  const CheckReport p = check_meshes(ptrs, o);
  ASSERT_EQ(s.problems.size(), p.problems.size());
  // The same problems, with the same points (not only the same count).
  for (size_t i = 0; i < s.problems.size(); ++i) {
    EXPECT_EQ(s.problems[i].face_a, p.problems[i].face_a) << i;
    EXPECT_EQ(s.problems[i].face_b, p.problems[i].face_b) << i;
    EXPECT_EQ(s.problems[i].where, p.problems[i].where) << i;
  }
  EXPECT_GT(s.problems.size(), 0u);
  // brute force count of overlapping pairs with the same predicate
  EXPECT_EQ(s.problems.size(), brute_force_overlaps(ms));
}

TEST(Check, ReportIsTheSameInEveryRunWhenFacePairsOverlapInManyPlaces) {
  // Pairs of overlapping 48-gons: each face pair overlaps in many triangle
  // pairs, found in whatever order the parallel broad phase meets them; the
  // report (each pair once, with its point) must not depend on that order.
  std::vector<Mesh> ms(2);
  for (int d = 0; d < 40; ++d) {
    const Vec2 c{40.0 * (d % 8), 40.0 * (d / 8)};
    for (int k = 0; k < 2; ++k) {
      std::vector<int> ids;
      for (int i = 0; i < 48; ++i) {
        const double a = 2 * M_PI * i / 48;
        ids.push_back(ms[k].add_vertex(c + Vec2{10 * std::cos(a) + 6 * k, 10 * std::sin(a) + 2 * k}, {0, 0, 0}));
      }
      ms[k].add_face(std::span<const int>(ids.data(), ids.size()));
    }
  }
  const std::vector<const Mesh*> ptrs{&ms[0], &ms[1]};
  CheckOptions o;
  o.max_problems = 1000000;
  o.threads = 1;
  const CheckReport s = check_meshes(ptrs, o);
  ASSERT_EQ(s.problems.size(), 40u);  // one Overlap per disc pair
  for (const Problem& p : s.problems) {
    EXPECT_EQ(p.kind, ProblemKind::Overlap);
    EXPECT_EQ(p.face_a, p.face_b);
  }
  o.threads = 0;
  for (int run = 0; run < 30; ++run) {
    const CheckReport p = check_meshes(ptrs, o);
    ASSERT_EQ(p.problems.size(), s.problems.size());
    for (std::size_t i = 0; i < s.problems.size(); ++i) {
      EXPECT_EQ(p.problems[i].face_a, s.problems[i].face_a);
      EXPECT_EQ(p.problems[i].where, s.problems[i].where) << "run " << run << ", problem " << i;
    }
    EXPECT_EQ(p.describe(), s.describe());
  }
}

// The fold fix checks again after moving a few columns, with a CheckCache
// that retests only the pairs with a moved face: the reports equal a fresh
// check's (problems, points, counts), whatever moved, also when a move grows
// the bounding box (then everything is tested again).
TEST(Check, CachedChecksEqualFreshChecks) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0, 40), jitter(-1.5, 1.5), u01(0, 1);
  std::vector<Mesh> ms(12);
  for (auto& m : ms)
    for (int k = 0; k < 15; ++k) {
      const Vec2 c{u(rng), u(rng)};
      std::vector<int> face;
      for (int i = 0; i < 4; ++i)
        face.push_back(m.add_vertex(c + Vec2{2 * std::cos(i * M_PI / 2), 2 * std::sin(i * M_PI / 2)}, {0, 0, 0}));
      m.add_face(face);
    }
  std::vector<const Mesh*> ptrs;
  for (auto& m : ms) ptrs.push_back(&m);
  CheckOptions o;
  o.max_problems = 1000000;
  for (int threads : {1, 2}) {
    o.threads = threads;
    CheckCache cache;
    int compared = 0;
    for (int round = 0; round < 12; ++round) {
      if (round == 3) {
        // a face of mesh 0 made self-intersecting: a per-mesh problem, which
        // the rounds after this one that leave mesh 0 alone take from the cache
        Mesh& m = ms[0];
        const auto f = m.face(0);
        std::swap(m.positions[f[0]], m.positions[f[1]]);
      }
      if (round == 9) {
        // mesh 1's faces change but not its positions (a face's vertices
        // rotated): its cached part must not be taken
        Mesh& m = ms[1];
        std::rotate(m.face_vertices.begin(), m.face_vertices.begin() + 1, m.face_vertices.begin() + 4);
      }
      if (round > 0) {
        // move a few vertices (round 6: one far out, so the box grows)
        for (int k = 0; k < 3; ++k) {
          Mesh& m = ms[rng() % ms.size()];
          Vec2& p = m.positions[rng() % m.positions.size()];
          p = round == 6 && k == 0 ? Vec2{-30, 70} : p + Vec2{jitter(rng), jitter(rng)};
        }
      }
      const CheckReport cached = check_meshes(ptrs, o, &cache);
      const CheckReport fresh = check_meshes(ptrs, o);
      ASSERT_EQ(cached.problems.size(), fresh.problems.size()) << "round " << round;
      for (size_t i = 0; i < fresh.problems.size(); ++i) {
        const Problem &a = cached.problems[i], &b = fresh.problems[i];
        ASSERT_EQ(static_cast<int>(a.kind), static_cast<int>(b.kind)) << "round " << round << ", problem " << i;
        ASSERT_EQ(a.mesh_a, b.mesh_a);
        ASSERT_EQ(a.face_a, b.face_a);
        ASSERT_EQ(a.mesh_b, b.mesh_b);
        ASSERT_EQ(a.face_b, b.face_b);
        ASSERT_EQ(a.where, b.where) << "round " << round << ", problem " << i;
      }
      EXPECT_EQ(cached.faces_checked, fresh.faces_checked);
      EXPECT_EQ(cached.faces_collapsed, fresh.faces_collapsed);
      compared += static_cast<int>(fresh.problems.size());
    }
    EXPECT_GT(compared, 50);  // (the premise: overlaps to find)
  }
  // (the premise of round 3: the self-intersecting face is reported)
  bool not_simple = false;
  for (const Problem& p : check_meshes(ptrs, o).problems) not_simple = not_simple || p.kind == ProblemKind::NotSimple;
  EXPECT_TRUE(not_simple);
}

// The broad phase counts triangles into a dense grid unless the grid would be
// much larger than its entries (then it hashes the cells): both must find
// every overlapping pair (against a brute-force count with the same
// predicate), serial and parallel alike. Two clusters of small triangles far
// apart make the grid sparse (hashed); one cluster makes it dense.
TEST(Check, DenseAndHashedBroadPhasesFindEveryOverlap) {
  for (const double apart : {0.0, 1e5}) {
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(0, 60);
    std::vector<Mesh> ms(12);
    for (size_t mi = 0; mi < ms.size(); ++mi)
      for (int k = 0; k < 40; ++k) {
        const Vec2 p = Vec2{u(rng), u(rng)} + (mi % 2 ? apart : 0.0) * Vec2{1, 1};
        const int a = ms[mi].add_vertex(p, {0, 0, 0});
        const int b = ms[mi].add_vertex(p + Vec2{2.5, 0.3}, {0, 0, 0});
        const int c = ms[mi].add_vertex(p + Vec2{0.2, 2.5}, {0, 0, 0});
        ms[mi].add_face({a, b, c});
      }
    std::vector<const Mesh*> ptrs;
    for (auto& m : ms) ptrs.push_back(&m);
    const size_t brute = brute_force_overlaps(ms);
    ASSERT_GT(brute, 20u) << apart;
    CheckOptions o;
    o.max_problems = 1000000;
    std::vector<Problem> first;
    for (int threads : {1, 2, 0}) {
      o.threads = threads;
      const CheckReport r = check_meshes(ptrs, o);
      EXPECT_EQ(r.problems.size(), brute) << "apart " << apart << ", " << threads << " threads";
      if (threads == 1) {
        first = r.problems;
        continue;
      }
      ASSERT_EQ(r.problems.size(), first.size());
      for (size_t i = 0; i < first.size(); ++i) {
        EXPECT_EQ(r.problems[i].mesh_a, first[i].mesh_a) << i;
        EXPECT_EQ(r.problems[i].face_a, first[i].face_a) << i;
        EXPECT_EQ(r.problems[i].mesh_b, first[i].mesh_b) << i;
        EXPECT_EQ(r.problems[i].face_b, first[i].face_b) << i;
        EXPECT_EQ(r.problems[i].where, first[i].where) << i;
      }
    }
  }
}
