#include <gtest/gtest.h>

#include <random>

#include "halfedge/analysis.h"
#include "halfedge/validate.h"
#include "tests/meshes/meshes.h"

using namespace surf2d;

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST(Analysis, IrregularDisc) {
  Mesh m = test::irregular_disc();
  m.set_weight(0, 1, 1.5);
  m.set_weight(1, 0, 1.0);
  m.set_weight(4, 5, 0.5);
  m.set_sharpness(0, 1, kInfiniteSharpness);
  m.set_sharpness(1, 2, 0.5);
  m.set_sharpness(2, 9, 0.0);
  const MeshReport r = analyze(m);
  EXPECT_EQ(r.vertices, 12);
  EXPECT_EQ(r.faces, 6);
  EXPECT_EQ(r.edges, 17);  // a disc: V - E + F = 1
  EXPECT_EQ(r.euler_characteristic, 1);
  EXPECT_EQ(r.boundary_edges, 2 * 17 - (3 * 4 + 5 + 2 * 3));
  EXPECT_EQ(r.face_sizes, (std::map<int, int>{{3, 2}, {4, 3}, {5, 1}}));
  EXPECT_EQ(r.non_quad_faces, 3);
  ASSERT_EQ(r.boundary_loops.size(), 1u);
  EXPECT_EQ(r.boundary_loops[0], 11);
  EXPECT_EQ(r.components, 1);
  // Valences: vertex 4 is interior (edges to 1, 3, 5, 7); 1, 2 and 5 are boundary vertices of valence 4.
  int total = 0, sum = 0;
  for (const auto& [n, c] : r.valences) {
    total += c;
    sum += n * c;
  }
  EXPECT_EQ(total, 12);
  EXPECT_EQ(sum, 2 * r.edges);
  EXPECT_EQ(r.valences.at(4), 4);  // vertices 1, 2, 4 and 5
  EXPECT_EQ(r.irregular_vertices, 3);  // 1, 2 and 5 (boundary, valence 4)
  EXPECT_EQ(r.custom_weights, 3);
  EXPECT_EQ(r.folding_edges, (std::vector<std::pair<int, int>>{{0, 1}}));
  EXPECT_EQ(r.sharp_edges, 1);
  EXPECT_EQ(r.semi_sharp_edges, 1);
  const std::string text = format_report(r);
  EXPECT_HAS(text, "vertices 12, edges 17 (11 on the boundary), faces 6");
  EXPECT_HAS(text, "boundary loops: 1 (vertices: 11)");
  EXPECT_HAS(text, "(0, 1)");
}

TEST(Analysis, GridAnnulusAndComponents) {
  // 3x3 grid without its centre quad: an annulus, chi = 0, two boundary loops.
  Mesh m;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) m.add_vertex({double(i), double(j)}, {0.5f, 0.5f, 0.5f});
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      if (!(i == 1 && j == 1)) m.add_face({j * 4 + i, j * 4 + i + 1, (j + 1) * 4 + i + 1, (j + 1) * 4 + i});
  // A separate triangle.
  const int a = m.add_vertex({10, 0}, {1, 1, 1}), b = m.add_vertex({11, 0}, {1, 1, 1}), c = m.add_vertex({10, 1}, {1, 1, 1});
  m.add_face({a, b, c});
  validate(m, "annulus");
  const MeshReport r = analyze(m);
  EXPECT_EQ(r.components, 2);
  EXPECT_EQ(r.euler_characteristic, 0 + 1);  // annulus + disc
  ASSERT_EQ(r.boundary_loops.size(), 3u);
  std::vector<int> loops = r.boundary_loops;
  std::sort(loops.begin(), loops.end());
  EXPECT_EQ(loops, (std::vector<int>{3, 4, 12}));
  // Boundary vertices of valence 2 (corners, the triangle's vertices) and 3
  // are regular; the 4 corners of the hole have valence 4 on the boundary.
  EXPECT_EQ(r.irregular_vertices, 4);
}

TEST(Analysis, RegularGridHasNoIrregularVertices) {
  std::mt19937 rng(5);
  Mesh m = test::shuffled_grid(rng, 4, 3, false, false);
  const MeshReport r = analyze(m);
  EXPECT_EQ(r.irregular_vertices, 0);
  EXPECT_EQ(r.faces, 12);
  EXPECT_EQ(r.vertices, 20);
  EXPECT_EQ(r.edges, 4 * 4 + 5 * 3);
  EXPECT_EQ(r.valences.at(4), 6);
  EXPECT_EQ(r.valences.at(3), 10);
  EXPECT_EQ(r.valences.at(2), 4);
  EXPECT_EQ(r.boundary_loops, (std::vector<int>{14}));
}
