// Solutions 1 and 2 on small drawings with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "offset/check.h"
#include "offset/offset.h"
#include "offset/svg.h"

using namespace surf2d;
using namespace surf2d::offset;

namespace {

OffsetResult run(const std::string& json, int solution, bool raster = false, double threshold = -1,
                 double max_angle = 90) {
  OffsetOptions o;
  o.solution = static_cast<Solution>(solution);  // the solutions' numbers, 1 or 2
  o.raster = raster;
  o.threshold = threshold;
  o.max_angle = max_angle;
  return make_control_meshes(parse_drawing(json, "test.json"), o);
}

const ControlMesh* find(const OffsetResult& r, const std::string& name) {
  for (const auto& m : r.meshes)
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace

class BothSolutions : public ::testing::TestWithParam<std::tuple<int, bool>> {};

TEST_P(BothSolutions, StraightLineGetsTheExtentOnBothSides) {
  const auto [solution, raster] = GetParam();
  const OffsetResult r = run(R"({"domain": [-50,-50,150,50], "curves": [{"name": "l",
      "points": [[0,0,10,20],[25,0,10,20],[50,0,10,20],[75,0,10,20],[100,0,10,20]]}]})", solution, raster);
  ASSERT_EQ(r.meshes.size(), 2u);
  EXPECT_TRUE(r.check.ok()) << r.check.describe();
  const ControlMesh* left = find(r, "l_left");
  const ControlMesh* right = find(r, "l_right");
  ASSERT_TRUE(left && right);
  EXPECT_EQ(left->rows, 4);
  EXPECT_EQ(left->mesh.num_faces(), 4 * 3);
  const double tol = raster ? 1.5 * 224.0 / 1024 : 1e-6;
  ASSERT_EQ(r.debug.rays.size(), 10u);
  int up = 0;
  for (const auto& ray : r.debug.rays) {
    up += ray.to.y > 0;
    EXPECT_NEAR(std::abs(ray.to.y), 10, tol) << ray.to.x << "," << ray.to.y;
    EXPECT_NEAR(ray.to.x, ray.from.x, tol);
  }
  EXPECT_EQ(up, 5);
  // the base row carries the height, the outer row z = 0
  for (int v = 0; v < left->mesh.num_vertices(); ++v)
    if (left->mesh.positions[v].y == 0) EXPECT_EQ(left->heights[v], 20);
}

TEST_P(BothSolutions, ParallelLinesStopAtTheMedialAxis) {
  const auto [solution, raster] = GetParam();
  const OffsetResult r = run(R"({"domain": [-20,-20,120,30], "curves": [
      {"name": "a", "right": {"enabled": false}, "points": [[0,0,30,1],[50,0,30,1],[100,0,30,1]]},
      {"name": "b", "left": {"enabled": false}, "points": [[0,10,30,1],[50,10,30,1],[100,10,30,1]]}]})",
                             solution, raster);
  ASSERT_EQ(r.meshes.size(), 2u);
  EXPECT_TRUE(r.check.ok()) << r.check.describe();
  const double tol = raster ? 2 * 150.0 / 1024 : 1e-6;
  ASSERT_EQ(r.debug.rays.size(), 6u);
  for (const auto& ray : r.debug.rays)
    EXPECT_LE(std::abs(ray.to.y - 5), solution == 1 ? tol : 5 + tol) << ray.to.x << "," << ray.to.y;
}

TEST_P(BothSolutions, NestedAndClosedCurvesSatisfyConditions) {
  const auto [solution, raster] = GetParam();
  std::ostringstream js;
  js << R"({"curves": [{"closed": true, "extent": "inf", "height": 5, "points": [)";
  for (int k = 0; k < 16; ++k) js << (k ? "," : "") << "[" << 40 * std::cos(k * M_PI / 8) << "," << 30 * std::sin(k * M_PI / 8) << "]";
  js << R"(]}, {"closed": true, "extent": 12, "height": -5, "points": [)";
  for (int k = 0; k < 10; ++k) js << (k ? "," : "") << "[" << 10 * std::cos(k * M_PI / 5) << "," << 8 * std::sin(k * M_PI / 5) << "]";
  js << "]}]}";
  OffsetOptions o;
  o.solution = static_cast<Solution>(solution);  // the solutions' numbers, 1 or 2
  o.raster = raster;
  o.fix_folds = false;  // plain Solution 2 first (the fix is the default)
  // Solution 2 with an infinite extent reaches the medial axis from both
  // sides, where the chords of the two meshes cross it (Fig. 4.17c): the
  // fold detector must flag that and --fix-folds must remove it.
  const Drawing d = parse_drawing(js.str());
  OffsetResult r = make_control_meshes(d, o);
  ASSERT_EQ(r.meshes.size(), 4u);
  // The number of threads does not change the meshes.
  o.threads = 1;
  const OffsetResult serial = make_control_meshes(d, o);
  ASSERT_EQ(serial.meshes.size(), r.meshes.size());
  for (size_t i = 0; i < r.meshes.size(); ++i) {
    EXPECT_EQ(serial.meshes[i].mesh.positions, r.meshes[i].mesh.positions) << r.meshes[i].name;
    EXPECT_EQ(serial.meshes[i].mesh.face_vertices, r.meshes[i].mesh.face_vertices) << r.meshes[i].name;
  }
  EXPECT_EQ(serial.warnings, r.warnings);
  o.threads = 0;
  if (solution == 2 && !r.check.ok()) {
    ASSERT_FALSE(r.warnings.empty());
    // The library names the option, never a command-line flag.
    bool names_option = false;
    for (const std::string& w : r.warnings) {
      EXPECT_EQ(w.find("--"), std::string::npos) << w;
      names_option = names_option || w.find("OffsetOptions::fix_folds") != std::string::npos;
    }
    EXPECT_TRUE(names_option);
    o.fix_folds = true;
    r = make_control_meshes(d, o);
  }
  EXPECT_TRUE(r.check.ok()) << r.check.describe();
  EXPECT_TRUE(check_control_meshes(r.meshes).ok());
}

INSTANTIATE_TEST_SUITE_P(Offset, BothSolutions,
                         ::testing::Values(std::tuple{1, false}, std::tuple{2, false}, std::tuple{1, true},
                                           std::tuple{2, true}));

TEST(Solution1, OwnCurveHitIsHalved) {
  // a U shape without corners: rays from one arm hit the other arm of the same piece (case v)
  const OffsetResult r = run(R"({"curves": [{"name": "u", "right": {"enabled": false}, "extent": 100,
      "points": [[0,40],[0,20],[0,0],[20,0],[40,0],[40,20],[40,40]]}]})", 1);
  EXPECT_TRUE(r.check.ok()) << r.check.describe();
  bool halved = false;
  for (const auto& ray : r.debug.rays)
    if (ray.from == Vec2{0, 20}) halved = std::abs(ray.to.x - 20) < 1e-6;
  EXPECT_TRUE(halved);
}

TEST(Solution1, CornerGivesATriangleFan) {
  const std::string L = R"({"curves": [{"name": "L", "extent": 30, "height": 3, "right": {"enabled": false},
      "points": [[0,40],[0,20],{"x":0,"y":0,"corner":true},[20,0],[40,0]]}]})";
  const OffsetResult r = run(L, 1);
  EXPECT_TRUE(r.check.ok()) << r.check.describe();
  const ControlMesh* m = find(r, "L_left");
  ASSERT_TRUE(m);
  int triangles = 0;
  for (int f = 0; f < m->mesh.num_faces(); ++f) triangles += m->mesh.face_size(f) == 3;
  EXPECT_GT(triangles, 0);
  // the corner ray runs along the bisector
  bool found = false;
  for (const auto& ray : r.debug.rays)
    if (ray.tagged && ray.from == Vec2{0, 0} && norm(ray.to - ray.from) > 0) {
      const Vec2 d = (1 / norm(ray.to - ray.from)) * (ray.to - ray.from);
      found = std::abs(d.x - d.y) < 1e-9 && d.x > 0;
    }
  EXPECT_TRUE(found);
}

TEST(Solution1, ThresholdLimitsNeighbouringExtentDifferences) {
  const std::string d = R"({"curves": [{"name": "c", "right": {"enabled": false},
      "points": [[0,0,2,1],[10,0,40,1],[20,0,2,1],[30,0,40,1],[40,0,40,1],[50,0,40,1]]}]})";
  const OffsetResult r = run(d, 1, false, 5);
  EXPECT_TRUE(r.check.ok()) << r.check.describe();
  std::vector<double> len;
  for (const auto& ray : r.debug.rays) len.push_back(norm(ray.to - ray.from));
  ASSERT_EQ(len.size(), 6u);
  for (size_t k = 1; k < len.size(); ++k) EXPECT_LE(std::abs(len[k] - len[k - 1]), 5 + 1e-9);
  EXPECT_NEAR(len[1], 7, 1e-9);
}

TEST(Solution1, BarrierStopsRays) {
  const OffsetResult r = run(R"({"barriers": [[[-10,3],[60,3]]], "curves": [{"right": {"enabled": false},
      "points": [[0,0,10,1],[25,0,10,1],[50,0,10,1]]}]})", 1);
  for (const auto& ray : r.debug.rays) EXPECT_LE(ray.to.y, 3 + 1e-9);
}

TEST(Rows, ShadingProfileFollowsTheShapeAttributes) {
  const OffsetResult r = run(R"({"curves": [{"right": {"enabled": false}, "alpha2": 0.8, "beta2": 0.25,
      "alpha3": 0.1, "beta3": 0.5, "points": [[0,0,8,10],[20,0,8,10],[40,0,8,10]]}]})", 1);
  ASSERT_EQ(r.meshes.size(), 1u);
  const ControlMesh& m = r.meshes[0];
  // rows of the column at x = 20: y = 0 (z 10), 2 (z 8), 4 (z 1), 8 (z 0)
  const std::vector<std::pair<double, double>> expect = {{0, 10}, {2, 8}, {4, 1}, {8, 0}};
  for (auto [y, z] : expect) {
    bool found = false;
    for (int v = 0; v < m.mesh.num_vertices(); ++v)
      if (norm(m.mesh.positions[v] - Vec2{20, y}) < 1e-9) found = std::abs(m.heights[v] - z) < 1e-9;
    EXPECT_TRUE(found) << y;
  }
}

TEST(Rows, CornsweetProfileIsARightAngle) {
  const OffsetResult r = run(R"({"profile": "cornsweet", "curves": [{"right": {"enabled": false}, "weight": 0.8,
      "points": [[0,0,8,10],[20,0,8,10],[40,0,8,10]]}]})", 1);
  ASSERT_EQ(r.meshes.size(), 1u);
  const ControlMesh& m = r.meshes[0];
  EXPECT_EQ(m.rows, 3);
  EXPECT_EQ(m.mesh.num_vertices(), 9);
  int w = 0;
  for (int v = 0; v < m.mesh.num_vertices(); ++v) {
    if (m.weights[v] != 1) {
      ++w;
      EXPECT_EQ(m.weights[v], 0.8);
      EXPECT_EQ(m.heights[v], 0);
      EXPECT_EQ(m.mesh.positions[v].y, 0);  // below P_{i,1}
    }
  }
  EXPECT_EQ(w, 3);
  EXPECT_TRUE(r.check.ok());
  EXPECT_EQ(r.check.faces_collapsed, 2);  // the vertical row-1/row-2 faces
}

TEST(Solution2, RasterEndRaysFollowTheExactDirection) {
  // An open curve at an angle to the pixel grid with sharp ends: beyond the
  // end points the distance surface is a cone, where the 8-neighbour
  // hill-climb runs diagonally (45-degree artefacts). The end rays of the
  // raster solution must follow the exact ones (the normal there).
  const std::string json = R"({"domain": [-60,-60,60,60], "curves": [{"name": "c", "points": [
      [-30,-12,12,5],[-10,-2,12,5],[10,4,12,5],[30,16,12,5]]}]})";
  const OffsetResult exact = run(json, 2, false);
  const OffsetResult raster = run(json, 2, true);
  ASSERT_TRUE(raster.check.ok()) << raster.check.describe();
  int ends = 0;
  for (const auto& re : exact.debug.rays) {
    if (!(re.from == Vec2{-30, -12} || re.from == Vec2{30, 16})) continue;
    for (const auto& rr : raster.debug.rays) {
      if (!(rr.from == re.from) || dot(rr.to - rr.from, re.to - re.from) <= 0) continue;
      ++ends;
      const Vec2 a = rr.to - rr.from, b = re.to - re.from;
      const double angle = std::acos(std::clamp(dot(a, b) / (norm(a) * norm(b)), -1.0, 1.0)) * 180 / M_PI;
      EXPECT_LT(angle, 3.0) << "end ray at (" << re.from.x << ", " << re.from.y << ")";
      EXPECT_NEAR(norm(a), 12, 0.5);
      EXPECT_NEAR(norm(b), 12, 1e-6);
    }
  }
  EXPECT_EQ(ends, 4);  // both ends, both sides
}

TEST(Special, EndPointAtACornerOfAnotherCurveSatisfiesConditionsWithSolution1) {
  // the supported form of a T-junction: 'a' ends at a tagged corner of 'b'
  const OffsetResult r = run(R"({"domain": [-20,-60,120,80], "curves": [
      {"name": "b", "points": [[0,0,30,5],[25,0,30,5],{"x": 50, "y": 0, "corner": true,
        "left": {"extent": 30, "height": 5}, "right": {"extent": 30, "height": 5}},[75,0,30,5],[100,0,30,5]]},
      {"name": "a", "points": [[50,0,30,5],[50,20,30,5],[50,40,30,5]]}]})", 1);
  EXPECT_EQ(r.meshes.size(), 4u);
  EXPECT_TRUE(r.check.ok()) << r.check.describe();
  EXPECT_EQ(r.safety_net_columns, 0);
}

TEST(Special, FadedEndsGiveTriangles) {
  const OffsetResult r = run(R"({"curves": [{"ends": "fade", "right": {"enabled": false},
      "points": [[0,0,8,10],[20,0,8,10],[40,0,8,10],[60,0,8,10]]}]})", 2);
  ASSERT_EQ(r.meshes.size(), 1u);
  const ControlMesh& m = r.meshes[0];
  int tri = 0;
  for (int f = 0; f < m.mesh.num_faces(); ++f) tri += m.mesh.face_size(f) == 3;
  EXPECT_EQ(tri, 2 * 3);  // each end: one triangle per row pair
  EXPECT_TRUE(r.check.ok());
}

TEST(Special, SlopeCurveSharesTheBaseRow) {
  const OffsetResult r = run(R"({"curves": [{"kind": "slope", "extent": 8, "left": {"height": 10}, "right": {"height": 20},
      "points": [[0,0],[20,0],[40,0]]}]})", 2);
  ASSERT_EQ(r.meshes.size(), 1u);
  const ControlMesh& m = r.meshes[0];
  EXPECT_EQ(m.side, 2);
  EXPECT_EQ(m.mesh.num_vertices(), 3 + 2 * 3 * 3);
  for (int v = 0; v < m.mesh.num_vertices(); ++v)
    if (m.mesh.positions[v].y == 0) EXPECT_EQ(m.heights[v], 15);
  EXPECT_TRUE(r.check.ok());
}

TEST(Special, JunctionMergesMeshesWithAgreeingHeights) {
  const std::string same = R"({"curves": [
      {"name": "a", "height": 5, "extent": 6, "points": [[0,0],[20,0],[40,0]]},
      {"name": "b", "height": 7, "extent": 6, "points": [[40,0],[60,5],[80,0]]}]})";
  const OffsetResult r = run(same, 2);
  EXPECT_EQ(r.meshes.size(), 2u);  // a_left+b_left and a_right+b_right
  EXPECT_TRUE(r.check.ok()) << r.check.describe();
  bool merged = false;
  for (const auto& m : r.meshes) merged = merged || m.name.find('+') != std::string::npos;
  EXPECT_TRUE(merged);
  // at the junction the height is the average
  for (const auto& m : r.meshes)
    for (int v = 0; v < m.mesh.num_vertices(); ++v)
      if (m.mesh.positions[v] == Vec2{40, 0}) EXPECT_EQ(m.heights[v], 6);

  const std::string opposite = R"({"curves": [
      {"name": "a", "height": 5, "extent": 6, "points": [[0,0],[20,0],[40,0]]},
      {"name": "b", "height": -7, "extent": 6, "points": [[40,0],[60,5],[80,0]]}]})";
  const OffsetResult q = run(opposite, 2);
  EXPECT_EQ(q.meshes.size(), 4u);
  EXPECT_TRUE(q.check.ok()) << q.check.describe();
  for (const auto& m : q.meshes)
    for (int v = 0; v < m.mesh.num_vertices(); ++v)
      if (m.mesh.positions[v] == Vec2{40, 0}) EXPECT_EQ(m.heights[v], 0);
}

TEST(Special, HighCurvaturePointsGetExtraColumns) {
  const std::string v = R"({"curves": [{"left": {"enabled": false}, "extent": 10, "height": 1,
      "points": [[0,30],[10,5],[12,0],[14,5],[24,30]]}]})";
  const OffsetResult with = run(v, 2, false, -1, 45);
  const OffsetResult without = run(v, 2, false, -1, 180);
  EXPECT_GT(with.debug.rays.size(), without.debug.rays.size());
  EXPECT_TRUE(with.check.ok()) << with.check.describe();
}

TEST(Solution2, FoldsFromDifferentExtentsAreDetectedAndFixed) {
  // Fig. 4.17(a): very different neighbouring extents on a concave bend
  const std::string d = R"({"curves": [{"right": {"enabled": false}, "height": 1,
      "points": [[0,0,2,1],[10,0,60,1],[20,0,2,1],[22,1,60,1],[24,3,2,1],[25,6,60,1]]}]})";
  OffsetOptions o;
  o.solution = Solution::Particles;
  o.fix_folds = false;  // plain Solution 2 first (the fix is the default)
  const Drawing dr = parse_drawing(d);
  const OffsetResult r = make_control_meshes(dr, o);
  if (!r.check.ok()) {
    EXPECT_FALSE(r.warnings.empty());
  }
  o.fix_folds = true;
  const OffsetResult f = make_control_meshes(dr, o);
  EXPECT_TRUE(f.check.ok()) << f.check.describe();
}

TEST(Solution2, OnAssembledSeesTheFirstMeshesAndReassembledNamesTheOnesTheFoldFixChanged) {
  // The folding bend of the test above (its left side shrinks in the fold
  // fix's rounds) and, far from it, a straight curve that never folds.
  const std::string d = R"({"curves": [{"right": {"enabled": false}, "height": 1,
      "points": [[0,0,2,1],[10,0,60,1],[20,0,2,1],[22,1,60,1],[24,3,2,1],[25,6,60,1]]},
      {"extent": 3, "height": 1, "points": [[0,300],[20,300],[40,300]]}]})";
  const Drawing dr = parse_drawing(d);
  for (int threads : {1, 2}) {
    OffsetOptions o;
    o.solution = Solution::Particles;
    o.threads = threads;
    const OffsetResult plain = make_control_meshes(dr, o);
    int calls = 0;
    std::vector<ControlMesh> first;
    o.on_assembled = [&](const std::vector<ControlMesh>& meshes) {
      ++calls;
      first = meshes;
    };
    const OffsetResult r = make_control_meshes(dr, o);
    EXPECT_EQ(calls, 1);
    // the same result as without the callback
    EXPECT_EQ(control_meshes_to_json(r.meshes), control_meshes_to_json(plain.meshes));
    EXPECT_EQ(r.warnings, plain.warnings);
    EXPECT_GT(r.safety_net_columns, 0);  // (the premise: the fold fix shrank columns)
    ASSERT_EQ(first.size(), r.meshes.size());
    ASSERT_EQ(r.reassembled.size(), r.meshes.size());
    int reassembled = 0, kept = 0;
    for (size_t k = 0; k < r.meshes.size(); ++k) {
      const ControlMesh &a = first[k], &b = r.meshes[k];
      const bool same = a.mesh.positions == b.mesh.positions && a.mesh.face_offsets == b.mesh.face_offsets &&
                        a.mesh.face_vertices == b.mesh.face_vertices && a.heights == b.heights &&
                        control_meshes_to_json({a}) == control_meshes_to_json({b});
      if (r.reassembled[k]) {
        ++reassembled;
        EXPECT_FALSE(same) << b.name << ": reassembled, yet the same as first assembled";
      } else {
        ++kept;
        EXPECT_TRUE(same) << b.name << ": not reassembled, yet not the mesh first assembled";
      }
    }
    EXPECT_GE(reassembled, 1);
    EXPECT_GE(kept, 1);
  }
}

TEST(Output, ObjHasOneGroupPerMeshAndZHeights) {
  const OffsetResult r = run(R"({"curves": [[[0,0,5,3],[10,0,5,3],[20,0,5,3]]]})", 2);
  const std::string obj = control_meshes_to_obj(r.meshes);
  EXPECT_NE(obj.find("o curve0_left\n"), std::string::npos);
  EXPECT_NE(obj.find("o curve0_right\n"), std::string::npos);
  EXPECT_NE(obj.find("v 10 0 3\n"), std::string::npos) << obj;
  const auto path = std::filesystem::path(SURF2D_BINARY_DIR) / "offset_test_out.json";
  write_control_meshes(r.meshes, path);
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("surf2d-control-meshes"), std::string::npos);
  std::filesystem::remove(path);
  const std::string svg = debug_svg(parse_drawing(R"({"curves": [[[0,0,5,3],[10,0,5,3],[20,0,5,3]]]})"), r);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("id=\"curve0_left\""), std::string::npos);
}
