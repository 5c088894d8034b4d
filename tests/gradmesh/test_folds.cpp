#include <gtest/gtest.h>

#include <cstring>

#include "gradmesh/folds.h"
#include "gradmesh/rasterize.h"
#include "tests/meshes/refined.h"

namespace surf2d {
namespace {

using test::add_face;
using test::add_vertex;

// A 4 x 4 grid of quads, each split into two triangles (32 refined faces);
// face `flip` has its vertex order reversed, so it alone is oriented against
// the rest.
RefinedMesh triangle_grid(int flip_face) {
  RefinedMesh m;
  m.space = ColorSpace::SRGB;
  m.level = 2;
  const int n = 4;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) add_vertex(m, {1.0 * i, 1.0 * j}, {0.25 * i, 0.25 * j, 0.5});
  int f = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      if (f++ == flip_face) add_face(m, {a, c, b}); else add_face(m, {a, b, c});
      if (f++ == flip_face) add_face(m, {a, d, c}); else add_face(m, {a, c, d});
    }
  return m;
}

TEST(Folds, ConsistentMeshHasNone) {
  const RefinedMesh m = triangle_grid(-1);
  EXPECT_EQ(majority_orientation(m), 1);
  EXPECT_TRUE(detect_folds(m).empty());
  EXPECT_EQ(fold_warning(m, {}), "");
}

TEST(Folds, FlippedTriangleIsDetectedAndNamed) {
  const RefinedMesh m = triangle_grid(13);
  const std::vector<int> folds = detect_folds(m);
  EXPECT_EQ(folds, std::vector<int>{13});
  const std::string w = fold_warning(m, folds);
  EXPECT_NE(w.find("1 of 32 refined faces (level 2)"), std::string::npos) << w;
  EXPECT_NE(w.find("face 13 at ("), std::string::npos) << w;
  // Face 13 is the second triangle of quad (2, 1): centroid (7/3, 5/3).
  EXPECT_NE(w.find("(2.33333, 1.66667)"), std::string::npos) << w;

  // Attribution to the control face containing the centroid.
  Mesh control;
  for (int j = 0; j <= 1; ++j)
    for (int i = 0; i <= 2; ++i) control.add_vertex({2.0 * i, 4.0 * j}, {0, 0, 0});
  control.add_face({0, 1, 4, 3});
  control.add_face({1, 2, 5, 4});
  EXPECT_EQ(locate_control_face(control, {2.33, 1.67}), 1);
  EXPECT_EQ(locate_control_face(control, {0.5, 1}), 0);
  EXPECT_EQ(locate_control_face(control, {-3, 1}), 0);  // outside: nearest
  // The face count does not match a refinement of `control`: attribution by
  // location.
  EXPECT_TRUE(control_faces_of(control, Scheme::Ternary, m).empty());
  const std::string wc = fold_warning(m, folds, &control);
  EXPECT_NE(wc.find("near control face 1"), std::string::npos) << wc;
}

TEST(Folds, ControlFaceNumberingFollowsSubdivideBlocks) {
  // Control: a triangle and a quad. Ternary level 1: 7 + 9 faces; level 2:
  // 27 + 36; Catmull-Clark level 2: 12 + 16.
  Mesh control;
  for (Vec2 p : {Vec2{0, 0}, Vec2{1, 0}, Vec2{1, 1}, Vec2{0, 1}, Vec2{2, 0}}) control.add_vertex(p, {0, 0, 0});
  control.add_face({1, 4, 2});
  control.add_face({0, 1, 2, 3});
  auto fake = [](int faces, int level) {
    RefinedMesh r;
    r.level = level;
    r.positions.assign(3, Vec2{});
    r.colors.assign(3, {0, 0, 0});
    for (int f = 0; f < faces; ++f) add_face(r, {0, 1, 2});
    return r;
  };
  std::vector<int> t1 = control_faces_of(control, Scheme::Ternary, fake(16, 1));
  ASSERT_EQ(t1.size(), 16u);
  EXPECT_EQ(t1[6], 0);
  EXPECT_EQ(t1[7], 1);
  const std::vector<int> t2 = control_faces_of(control, Scheme::Ternary, fake(63, 2));
  ASSERT_EQ(t2.size(), 63u);
  EXPECT_EQ(t2[26], 0);
  EXPECT_EQ(t2[27], 1);
  const std::vector<int> c2 = control_faces_of(control, Scheme::CatmullClark, fake(28, 2));
  ASSERT_EQ(c2.size(), 28u);
  EXPECT_EQ(c2[11], 0);
  EXPECT_EQ(c2[12], 1);
  EXPECT_TRUE(control_faces_of(control, Scheme::CatmullClark, fake(27, 2)).empty());
  EXPECT_EQ(folded_control_faces(control, Scheme::Ternary, fake(63, 2), {3, 30, 40}), (std::vector<int>{0, 1}));
  const std::string w = fold_warning(fake(63, 2), {30}, &control, 5, Scheme::Ternary);
  EXPECT_NE(w.find("in 1 control face:"), std::string::npos) << w;
  EXPECT_NE(w.find("face 30 at (0, 0) in control face 1"), std::string::npos) << w;
}

TEST(Folds, OppositeMajorityAndDegenerateFaces) {
  RefinedMesh m = triangle_grid(-1);
  // Reverse every face: the majority flips, still no folds.
  for (int f = 0; f < m.num_faces(); ++f)
    std::swap(m.face_vertices[m.face_offsets[f] + 1], m.face_vertices[m.face_offsets[f] + 2]);
  EXPECT_EQ(majority_orientation(m), -1);
  EXPECT_TRUE(detect_folds(m).empty());
  // A zero-area face is reported.
  const int a = add_vertex(m, {10, 10}, {0, 0, 0}), b = add_vertex(m, {11, 10}, {0, 0, 0}),
            c = add_vertex(m, {12, 10}, {0, 0, 0});
  add_face(m, {a, b, c});
  EXPECT_EQ(detect_folds(m), std::vector<int>{32});
}

TEST(Folds, ConcaveQuadWhoseFanTriangleFlips) {
  // An arrowhead quad: positive area overall, but the fan triangle (v0 v2 v3)
  // is reversed, so the rasteriser's triangles overlap.
  RefinedMesh m = triangle_grid(-1);
  const int a = add_vertex(m, {20, 20}, {0, 0, 0}), b = add_vertex(m, {24, 20}, {0, 0, 0}),
            c = add_vertex(m, {21, 21}, {0, 0, 0}), d = add_vertex(m, {20, 24}, {0, 0, 0});
  add_face(m, {a, b, c, d});  // c is reflex; fan from a: (a b c), (a c d) both positive
  EXPECT_TRUE(detect_folds(m).empty());
  m.face_offsets.pop_back();
  m.face_vertices.resize(m.face_offsets.back());
  add_face(m, {b, c, d, a});  // same polygon, fan from b: (b c d) is reversed
  EXPECT_EQ(detect_folds(m), std::vector<int>{32});
}

TEST(Folds, FoldedMeshStillRastersDeterministically) {
  const RefinedMesh m = triangle_grid(13);
  RasterOptions o;
  o.view = {-0.5, -0.5, 4.5, 4.5};
  o.width = o.height = 50;
  o.tile_size = 8;
  o.serial = true;
  const Image a = rasterize(m, o);
  o.serial = false;
  const Image b = rasterize(m, o);
  EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)));
}

}  // namespace
}  // namespace surf2d
