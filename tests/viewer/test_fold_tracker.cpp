// The viewer's local fold tracking equals gradmesh's detect_folds() after
// every change: faces folding and unfolding, degenerate faces, and a flip of
// the majority orientation (which re-tests everything).
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <vector>

#include "edits/mesh_file.h"
#include "gradmesh/folds.h"
#include "subdivide/level.h"
#include "subdivide/refine.h"
#include "viewer/fold_tracker.h"

namespace surf2d {
namespace {

std::vector<int> as_vector(const std::set<int>& s) { return {s.begin(), s.end()}; }

Level topology_of(const RefinedMesh& m) {
  Level L;
  L.num_vertices = m.num_vertices();
  L.face_offsets = m.face_offsets;
  L.face_verts = m.face_vertices;
  build_adjacency(L);
  return L;
}

TEST(FoldTracker, LocalUpdatesEqualAFullDetection) {
  const auto file = read_mesh_with_edits(std::filesystem::path(SURF2D_SOURCE_DIR) / "examples" / "grid.gmesh.json");
  RefineOptions o;
  o.levels = 2;
  RefinedMesh m = refine(file.mesh, o);
  const Level L = topology_of(m);
  viewer::FoldTracker t;
  t.reset(m.positions, m.face_offsets, m.face_vertices);
  EXPECT_EQ(as_vector(t.folds()), detect_folds(m));
  EXPECT_EQ(t.orientation(), majority_orientation(m));

  auto change = [&](std::vector<int> vs, auto&& f) {
    for (int v : vs) m.positions[v] = f(m.positions[v]);
    const bool changed_before = !t.folds().empty();
    const std::vector<int> before = as_vector(t.folds());
    const bool reported = t.update(m.positions, m.face_offsets, m.face_vertices, L.vert_face_offsets, L.vert_faces, vs);
    const std::vector<int> want = detect_folds(m);
    EXPECT_EQ(as_vector(t.folds()), want);
    EXPECT_EQ(reported, before != want) << changed_before;
    EXPECT_EQ(t.orientation(), majority_orientation(m));
  };
  // Fold: push an interior vertex far over its neighbours, then back.
  const int v = m.num_vertices() / 2;
  const Vec2 home = m.positions[v];
  change({v}, [&](Vec2 p) { return p + Vec2{40, 25}; });
  EXPECT_FALSE(t.folds().empty());
  change({v}, [&](Vec2) { return home; });
  EXPECT_TRUE(t.folds().empty());
  // Degenerate: collapse a face's vertices onto one point.
  const auto f0 = L.face(5);
  std::vector<int> face(f0.begin(), f0.end());
  const Vec2 at = m.positions[face[0]];
  change(face, [&](Vec2) { return at; });
  EXPECT_FALSE(t.folds().empty());
  // Majority flip: mirror every vertex (all faces change orientation).
  std::vector<int> all(m.num_vertices());
  for (int i = 0; i < m.num_vertices(); ++i) all[i] = i;
  const int before = t.orientation();
  change(all, [](Vec2 p) { return Vec2{-p.x, p.y}; });
  EXPECT_EQ(t.orientation(), -before);
  // Repeated and unordered ids are fine.
  change({v, v, 3, 1}, [](Vec2 p) { return p + Vec2{0.5, -0.25}; });
}

}  // namespace
}  // namespace surf2d
