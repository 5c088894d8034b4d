// Corner sharpness in the halfedge module: the native format's "corners"
// (round trip, errors naming the JSON path), validation and renumbering, the
// check report, and the boundary corners found by valence and angle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/errors.h"
#include "halfedge/analysis.h"
#include "halfedge/corners.h"
#include "halfedge/io.h"
#include "halfedge/validate.h"

using namespace surf2d;

namespace {

/// The unit square as two triangles split by the diagonal 0-2.
Mesh split_square(bool clockwise = false) {
  Mesh m;
  m.add_vertex({0, 0}, {1.f, 0.f, 0.f});
  m.add_vertex({1, 0}, {0.f, 1.f, 0.f});
  m.add_vertex({1, 1}, {0.f, 0.f, 1.f});
  m.add_vertex({0, 1}, {1.f, 1.f, 0.f});
  if (clockwise) {
    m.add_face({0, 2, 1});
    m.add_face({0, 3, 2});
  } else {
    m.add_face({0, 1, 2});
    m.add_face({0, 2, 3});
  }
  return m;
}

std::string square_json(const std::string& corners) {
  return R"({"format": "surf2d-gradient-mesh", "version": 1, "vertices": [
    {"xy": [0, 0], "rgb": "#ff0000"}, {"xy": [1, 0], "rgb": "#00ff00"},
    {"xy": [1, 1], "rgb": "#0000ff"}, {"xy": [0, 1], "rgb": "#ffff00"}],
    "faces": [[0, 1, 2], [0, 2, 3]],
    "corners": )" + corners + "}";
}

/// The ParseError message of parsing `corners` into the square, or "" when it parses.
std::string json_error(const std::string& corners) {
  try {
    (void)parse_mesh_string(square_json(corners), FileFormat::Json, "sq.gmesh.json");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(CornerFormat, RoundTripIsExact) {
  Mesh m = split_square();
  m.set_vertex_sharpness(0, kInfiniteSharpness);
  m.set_vertex_sharpness(2, 0.5);
  m.set_vertex_sharpness(3, 2.0 / 3.0);
  m.set_sharpness(0, 2, 1.5);
  validate(m, "mesh");
  const std::string text = format_mesh(m, FileFormat::Json);
  EXPECT_TRUE(has(text, R"("corners": [)")) << text;
  EXPECT_TRUE(has(text, R"({"vertex": 0, "s": "inf"})")) << text;
  Mesh back = parse_mesh_string(text, FileFormat::Json, "back.gmesh.json");
  validate(back, "back");
  EXPECT_EQ(back.corners, m.corners);  // bit-exact doubles, inf included
  EXPECT_EQ(back.sharpness, m.sharpness);
  EXPECT_EQ(format_mesh(back, FileFormat::Json), text);
  // set_vertex_sharpness(v, 0) removes the entry: nothing is written
  back.set_vertex_sharpness(0, 0);
  back.set_vertex_sharpness(2, 0);
  back.set_vertex_sharpness(3, 0);
  EXPECT_TRUE(back.corners.empty());
  EXPECT_FALSE(has(format_mesh(back, FileFormat::Json), "corners"));
}

TEST(CornerFormat, BadValuesNameTheJsonPath) {
  EXPECT_EQ(json_error(R"([{"vertex": 1, "s": 0.25}, {"vertex": 2, "s": "inf"}])"), "");
  std::string e = json_error(R"([{"vertex": 1, "s": -1}])");
  EXPECT_TRUE(has(e, "sq.gmesh.json")) << e;
  EXPECT_TRUE(has(e, "corners[0].s")) << e;
  EXPECT_TRUE(has(e, "negative")) << e;
  e = json_error(R"([{"vertex": 1, "s": 1}, {"vertex": 2, "s": "nan"}])");
  EXPECT_TRUE(has(e, "corners[1].s")) << e;
  EXPECT_TRUE(has(e, "\"nan\"")) << e;
  for (const char* wrong : {R"(true)", R"(null)", R"([1])", R"({"a": 1})"}) {
    e = json_error(std::string(R"([{"vertex": 1, "s": )") + wrong + "}]");
    EXPECT_TRUE(has(e, "corners[0].s")) << wrong << ": " << e;
    EXPECT_TRUE(has(e, "expected a corner sharpness")) << wrong << ": " << e;
  }
  e = json_error(R"([{"vertex": 9, "s": 1}])");
  EXPECT_TRUE(has(e, "corners[0].vertex")) << e;
  EXPECT_TRUE(has(e, "out of range")) << e;
  e = json_error(R"([{"vertex": 1.5, "s": 1}])");
  EXPECT_TRUE(has(e, "corners[0].vertex")) << e;
  e = json_error(R"([{"vertex": 1, "s": 1}, {"vertex": 1, "s": 2}])");
  EXPECT_TRUE(has(e, "corners[1]")) << e;
  EXPECT_TRUE(has(e, "duplicate")) << e;
  e = json_error(R"([{"vertex": 1}])");
  EXPECT_TRUE(has(e, "corners[0]")) << e;
  EXPECT_TRUE(has(e, "needs")) << e;
  e = json_error(R"([{"vertex": 1, "s": 1, "sharp": true}])");
  EXPECT_TRUE(has(e, "corners[0].sharp")) << e;
  EXPECT_TRUE(has(e, "unknown key")) << e;
  e = json_error(R"({"vertex": 1, "s": 1})");
  EXPECT_TRUE(has(e, "corners")) << e;
  EXPECT_TRUE(has(e, "expected an array")) << e;
  e = json_error(R"([3])");
  EXPECT_TRUE(has(e, "corners[0]")) << e;
  // line numbers: the error's line is the corner's
  const std::string text = square_json("[\n{\"vertex\": 1, \"s\": -2}]");
  try {
    (void)parse_mesh_string(text, FileFormat::Json, "sq.gmesh.json");
    FAIL();
  } catch (const ParseError& err) {
    EXPECT_TRUE(has(err.what(), "sq.gmesh.json:6")) << err.what();
  }
  // The crease sharpness reader shares the checks.
  const std::string crease = R"({"format": "surf2d-gradient-mesh", "version": 1, "vertices": [
    {"xy": [0, 0], "rgb": "#ff0000"}, {"xy": [1, 0], "rgb": "#00ff00"}, {"xy": [1, 1], "rgb": "#0000ff"}],
    "faces": [[0, 1, 2]], "sharpness": [{"edge": [0, 1], "s": -0.5}]})";
  try {
    (void)parse_mesh_string(crease, FileFormat::Json, "c.json");
    FAIL();
  } catch (const ParseError& err) {
    EXPECT_TRUE(has(err.what(), "sharpness[0].s")) << err.what();
    EXPECT_TRUE(has(err.what(), "negative")) << err.what();
  }
}

TEST(CornerValidate, ChecksValuesAndRenumbersWithUnusedVertices) {
  Mesh m = split_square();
  m.corners[4] = 1.0;  // no such vertex
  EXPECT_THROW(validate(m, "mesh"), TopologyError);
  m = split_square();
  m.corners[1] = NAN;
  try {
    validate(m, "mesh");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_TRUE(has(e.what(), "corner sharpness of vertex 1")) << e.what();
  }
  m.corners[1] = -0.5;
  EXPECT_THROW(validate(m, "mesh"), InputError);
  // An unused vertex 1 (faces use 0, 2, 3, 4): corners follow the renumbering
  Mesh u;
  u.add_vertex({0, 0}, {0.f, 0.f, 0.f});
  u.add_vertex({5, 5}, {0.f, 0.f, 0.f});  // unused
  u.add_vertex({0, 1}, {0.f, 0.f, 0.f});
  u.add_vertex({1, 0}, {0.f, 0.f, 0.f});
  u.add_vertex({1, 1}, {0.f, 0.f, 0.f});
  u.add_face({0, 3, 4, 2});
  u.corners[1] = kInfiniteSharpness;  // on the unused vertex: dropped with it
  u.corners[4] = 0.75;
  Warnings w;
  validate(u, "u", &w);
  ASSERT_EQ(u.num_vertices(), 4);
  EXPECT_EQ(u.corners.size(), 1u);
  EXPECT_EQ(u.vertex_sharpness(3), 0.75);
  EXPECT_EQ(w.size(), 1u);
}

TEST(CornerValidate, WritersRefuseNaN) {
  Mesh m = split_square();
  m.corners[0] = NAN;
  EXPECT_THROW(format_mesh(m, FileFormat::Json), ArgumentError);
}

TEST(CornerReport, CheckCountsCorners) {
  Mesh m = split_square();
  EXPECT_FALSE(has(format_report(analyze(m)), "corners:"));  // unchanged without corners
  m.set_vertex_sharpness(0, kInfiniteSharpness);
  m.set_vertex_sharpness(2, 1.5);
  const MeshReport r = analyze(m);
  EXPECT_EQ(r.sharp_corners, 1);
  EXPECT_EQ(r.semi_sharp_corners, 1);
  EXPECT_TRUE(has(format_report(r), "corners: 1 sharp, 1 semi-sharp vertices")) << format_report(r);
}

TEST(BoundaryCorners, ValenceTwoAndAngleBelowTheThreshold) {
  for (const bool cw : {false, true}) {
    const Mesh m = split_square(cw);
    EXPECT_NEAR(boundary_angle_degrees(m, 0), 90.0, 1e-12);
    EXPECT_NEAR(boundary_angle_degrees(m, 1), 90.0, 1e-12);
    EXPECT_EQ(find_boundary_corners(m, 0), (std::vector<int>{1, 3}));  // valence 2 only
    EXPECT_EQ(find_boundary_corners(m, 90), (std::vector<int>{1, 3}));  // "below": 90 is not below 90
    EXPECT_EQ(find_boundary_corners(m, 135), (std::vector<int>{0, 1, 2, 3}));
  }
  // An L of three unit squares: the reflex vertex (270 degrees) and the
  // straight-side vertices (180) are corners only for a large threshold.
  Mesh l;
  const double pts[8][2] = {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}, {0, 2}, {1, 2}};
  for (const auto& p : pts) l.add_vertex({p[0], p[1]}, {0.5f, 0.5f, 0.5f});
  l.add_face({0, 1, 4, 3});
  l.add_face({1, 2, 5, 4});
  l.add_face({3, 4, 7, 6});
  validate(l, "L");
  EXPECT_NEAR(boundary_angle_degrees(l, 4), 270.0, 1e-12);
  EXPECT_NEAR(boundary_angle_degrees(l, 1), 180.0, 1e-12);
  EXPECT_EQ(find_boundary_corners(l, 135), (std::vector<int>{0, 2, 5, 6, 7}));
  EXPECT_EQ(find_boundary_corners(l, 181), (std::vector<int>{0, 1, 2, 3, 5, 6, 7}));
  EXPECT_EQ(find_boundary_corners(l, 360), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_THROW(find_boundary_corners(l, -1), ArgumentError);
  EXPECT_THROW(find_boundary_corners(l, 361), ArgumentError);
  EXPECT_THROW(find_boundary_corners(l, NAN), ArgumentError);
}

TEST(BoundaryCorners, MarkingKeepsLargerSharpnessAndCountsChanges) {
  Mesh m = split_square();
  m.set_vertex_sharpness(1, kInfiniteSharpness);
  m.set_vertex_sharpness(0, 0.5);
  EXPECT_EQ(mark_boundary_corners(m, 135), 3);  // 0 raised, 2 and 3 new, 1 already inf
  for (int v = 0; v < 4; ++v) EXPECT_EQ(m.vertex_sharpness(v), kInfiniteSharpness) << v;
  EXPECT_EQ(mark_boundary_corners(m, 135), 0);  // idempotent
  Mesh s = split_square();
  s.set_vertex_sharpness(3, 4.0);
  EXPECT_EQ(mark_boundary_corners(s, 0, 2.0), 1);  // vertex 1 gets 2; vertex 3 keeps its 4
  EXPECT_EQ(s.vertex_sharpness(1), 2.0);
  EXPECT_EQ(s.vertex_sharpness(3), 4.0);
  EXPECT_THROW(mark_boundary_corners(s, 90, -1.0), ArgumentError);
  EXPECT_THROW(mark_boundary_corners(s, 90, NAN), ArgumentError);
}

TEST(BoundaryCorners, InteriorVerticesAreNeverCorners) {
  Mesh m;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) m.add_vertex({static_cast<double>(i), static_cast<double>(j)}, {0.f, 0.f, 0.f});
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) m.add_face({j * 3 + i, j * 3 + i + 1, (j + 1) * 3 + i + 1, (j + 1) * 3 + i});
  validate(m, "grid");
  const std::vector<int> all = find_boundary_corners(m, 360);
  EXPECT_EQ(all.size(), 8u);
  EXPECT_TRUE(std::find(all.begin(), all.end(), 4) == all.end());
}
