// The quad split's derived adjacency (refine_quad with adjacency) against the
// generic builder (build_vertex_adjacency on the child's faces and edges), and
// the Catmull-Clark kernel that writes xy and colour to two buffers against
// the one-buffer kernel, and the packed (SSE2) widths 2, 3 and 5 against the
// generic runtime-width loop: the fast paths must give the same arrays and bits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "subdivide/evaluate.h"
#include "subdivide/level.h"
#include "subdivide/refine_quad.h"
#include "subdivide/stencils.h"
#include "tests/meshes/meshes.h"

using namespace surf2d;

namespace {

Level control_level(const Mesh& m) {
  Level L{.num_vertices = m.num_vertices(), .face_offsets = m.face_offsets, .face_verts = m.face_vertices};
  build_adjacency(L);
  return L;
}

// Control meshes with n-gons, triangles, holes, fans (valence up to 20),
// boundaries of every kind, shuffled numbering and both orientations.
std::vector<Mesh> meshes() {
  std::vector<Mesh> out;
  out.push_back(test::irregular_disc());
  out.push_back(test::irregular_mesh(12, 100.0, 5));
  out.push_back(test::jittered_grid(7, 5, 10.0, 8.0, 3));
  std::mt19937 rng(11);
  out.push_back(test::shuffled_grid(rng, 6, 5, true, false));
  out.push_back(test::shuffled_grid(rng, 5, 4, false, true));
  for (int i = 0; out.size() < 16 && i < 60; ++i) {
    Mesh m = i % 2 ? test::random_fan_mesh(rng) : test::random_grid_mesh(rng, 2 + i % 4, 2 + i % 3);
    if (m.num_faces() > 0) out.push_back(std::move(m));
  }
  return out;
}

void expect_same_vertex_adjacency(const Level& derived, const Level& generic, const std::string& where) {
  EXPECT_EQ(derived.vert_edge_offsets, generic.vert_edge_offsets) << where;
  EXPECT_EQ(derived.vert_edges, generic.vert_edges) << where;
  EXPECT_EQ(derived.vert_face_offsets, generic.vert_face_offsets) << where;
  EXPECT_EQ(derived.vert_faces, generic.vert_faces) << where;
  EXPECT_EQ(derived.vert_boundary, generic.vert_boundary) << where;
}

}  // namespace

TEST(QuadSplit, DerivedVertexAdjacencyEqualsTheGenericBuilder) {
  int checked = 0;
  for (const Mesh& m : meshes()) {
    Level P = control_level(m);
    for (int level = 1; level <= 3; ++level) {
      Level L = refine_quad(P, true, SharpnessUpdate::Decrement);
      ASSERT_NO_THROW(L.validate());
      Level G = L;  // the generic builder on the same faces and edges
      build_vertex_adjacency(G);
      const std::string where = "mesh " + std::to_string(checked) + " level " + std::to_string(level);
      expect_same_vertex_adjacency(L, G, where);
      // No creases: the child's sharpness is 0 inside and +inf on the boundary, as the builder sets it.
      ASSERT_EQ(L.edge_sharpness.size(), G.edge_sharpness.size()) << where;
      for (size_t e = 0; e < L.edge_sharpness.size(); ++e)
        ASSERT_EQ(L.edge_sharpness[e], G.edge_sharpness[e]) << where << " edge " << e;
      P = std::move(L);
    }
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(QuadSplit, FacesWithoutAdjacencyEqualTheFacesWithIt) {
  int all_quad_parents = 0;
  for (const Mesh& m : meshes()) {
    Level P = control_level(m);
    P.vert_sharpness.assign(static_cast<size_t>(P.num_vertices), 0.0);
    P.vert_sharpness[0] = 2.5;  // corner sharpness passes to the vertex point either way
    for (int level = 1; level <= 3; ++level) {
      all_quad_parents += P.all_quads();
      const Level faces_only = refine_quad(P, false, SharpnessUpdate::Decrement);
      Level full = refine_quad(P, true, SharpnessUpdate::Decrement);
      EXPECT_EQ(faces_only.num_vertices, full.num_vertices);
      EXPECT_EQ(faces_only.face_offsets, full.face_offsets);
      EXPECT_EQ(faces_only.face_verts, full.face_verts);
      EXPECT_EQ(faces_only.vert_sharpness, full.vert_sharpness);
      EXPECT_FALSE(faces_only.has_adjacency());
      P = std::move(full);
    }
  }
  EXPECT_GT(all_quad_parents, 20);  // levels 1 and 2 of every mesh: the generated path
}

TEST(QuadSplit, CreaseSharpnessPassesToBothHalves) {
  Mesh m = test::creased_grid(6, 5, 4, true);
  Level P = control_level(m);
  for (const auto& [key, s] : m.sharpness) {
    for (int e : P.edges_of(key.first))
      if (P.other_vertex(e, key.first) == key.second && !P.is_boundary_edge(e)) P.edge_sharpness[e] = s;
  }
  const Level L = refine_quad(P, true, SharpnessUpdate::Decrement);
  Level G = L;
  build_vertex_adjacency(G);
  expect_same_vertex_adjacency(L, G, "creased grid");
  int sharp_halves = 0;
  for (int e = 0; e < P.num_edges(); ++e) {
    const double want = P.is_boundary_edge(e) ? INFINITY : child_sharpness(P.edge_sharpness[e], SharpnessUpdate::Decrement);
    EXPECT_EQ(L.edge_sharpness[2 * e], want) << "edge " << e;
    EXPECT_EQ(L.edge_sharpness[2 * e + 1], want) << "edge " << e;
    sharp_halves += !P.is_boundary_edge(e) && want > 0;
  }
  EXPECT_GT(sharp_halves, 0);  // the 1.5 creases keep 0.5
  for (int c = 0; c < P.num_corners(); ++c) EXPECT_EQ(L.edge_sharpness[2 * P.num_edges() + c], 0.0);
}

TEST(QuadSplit, SplitDestinationKernelIsBitIdenticalToTheInterleavedOne) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (const Mesh& m : meshes()) {
    Level P = control_level(m);
    // Semi-sharp and sharp interior edges so crease, corner and blended rules run too.
    for (int e = 0; e < P.num_edges(); e += 5)
      if (!P.is_boundary_edge(e)) P.edge_sharpness[e] = (e / 5) % 3 == 0 ? INFINITY : (e / 5) % 3 == 1 ? 1.5 : 0.4;
    for (int step = 0; step < 2; ++step) {
      const CatmarkTable T = build_catmark_table(P, step == 0 ? CornerRule::Sharp : CornerRule::Smooth);
      const Level L = refine_quad(P, true, SharpnessUpdate::Decrement);
      std::vector<double> src(5 * static_cast<size_t>(P.num_vertices));
      for (double& x : src) x = u(rng);
      std::vector<double> dst5(5 * static_cast<size_t>(L.num_vertices)), xy(2 * static_cast<size_t>(L.num_vertices)),
          rgb(3 * static_cast<size_t>(L.num_vertices)), xy1(xy.size()), rgb1(rgb.size());
      apply_catmark(P, T, src.data(), 5, dst5.data(), 5, 5, 1);
      apply_catmark_split(P, T, src.data(), 5, xy.data(), rgb.data(), 1);
      apply_catmark(P, T, src.data(), 5, xy1.data(), 2, 2, 1);
      apply_catmark(P, T, src.data() + 2, 5, rgb1.data(), 3, 3, 1);
      for (int v = 0; v < L.num_vertices; ++v) {
        ASSERT_EQ(std::memcmp(&dst5[5 * static_cast<size_t>(v)], &xy[2 * static_cast<size_t>(v)], 16), 0) << v;
        ASSERT_EQ(std::memcmp(&dst5[5 * static_cast<size_t>(v) + 2], &rgb[3 * static_cast<size_t>(v)], 24), 0) << v;
      }
      EXPECT_EQ(std::memcmp(xy.data(), xy1.data(), 8 * xy.size()), 0);
      EXPECT_EQ(std::memcmp(rgb.data(), rgb1.data(), 8 * rgb.size()), 0);
      // The widths with packed (SSE2) rows (5, 3, 2) against the generic
      // runtime-width loop (width 6: the same five channels and one more).
      std::vector<double> src6(6 * static_cast<size_t>(P.num_vertices)), dst6(6 * static_cast<size_t>(L.num_vertices));
      for (int v = 0; v < P.num_vertices; ++v) {
        for (int k = 0; k < 5; ++k) src6[6 * static_cast<size_t>(v) + k] = src[5 * static_cast<size_t>(v) + k];
        src6[6 * static_cast<size_t>(v) + 5] = u(rng);
      }
      apply_catmark(P, T, src6.data(), 6, dst6.data(), 6, 6, 1);
      std::vector<double> c3(3 * static_cast<size_t>(L.num_vertices)), c2(2 * static_cast<size_t>(L.num_vertices));
      apply_catmark(P, T, src.data(), 5, c3.data(), 3, 3, 1);
      apply_catmark(P, T, src.data() + 3, 5, c2.data(), 2, 2, 1);
      for (int v = 0; v < L.num_vertices; ++v) {
        const double* g = &dst6[6 * static_cast<size_t>(v)];
        ASSERT_EQ(std::memcmp(g, &dst5[5 * static_cast<size_t>(v)], 40), 0) << "width 5, vertex " << v;
        ASSERT_EQ(std::memcmp(g, &c3[3 * static_cast<size_t>(v)], 24), 0) << "width 3, vertex " << v;
        ASSERT_EQ(std::memcmp(g + 3, &c2[2 * static_cast<size_t>(v)], 16), 0) << "width 2, vertex " << v;
      }
      P = L;
    }
  }
}
