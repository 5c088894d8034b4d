// Robustness of reading and offsetting: inputs found by fuzzing `surf2d
// offset` (numeric range, ragged masks, duplicate keys, absurd extents, points
// on the domain edge) give a clear InputError or a clean result.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/errors.h"
#include "offset/check.h"
#include "offset/control_mesh.h"
#include "offset/offset.h"
#include "parse_error.h"

using namespace surf2d;
using namespace surf2d::offset;

namespace {

using test::input_error;

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

OffsetResult run(const std::string& json, int solution, bool raster = false) {
  OffsetOptions o;
  o.solution = static_cast<Solution>(solution);  // the solutions' numbers, 1 or 2
  o.raster = raster;
  return make_control_meshes(parse_drawing(json, "test.json"), o);
}

}  // namespace

TEST(DrawingRange, RejectsCoordinatesTooFarFromTheOrigin) {
  const std::string e = input_error(R"([[[0,0,10,20],[1e300,5,10,20],[-1e300,0,10,20]]])");
  EXPECT_TRUE(has(e, "d.json: $.curves[0].points[1]")) << e;
  EXPECT_TRUE(has(e, "too far from the origin")) << e;
  // small but far away: rounding would swallow it
  const std::string f = input_error(R"([[[1e12,0,1,2],[1e12,1e-3,1,2],[1.000000000001e12,0,1,2]]])");
  EXPECT_TRUE(has(f, "translate it nearer the origin")) << f;
}

TEST(DrawingRange, RejectsDrawingsAndDomainsTooSmallForTheTolerances) {
  std::string e = input_error(R"([[[0,0,1e-300,20],[4e-300,5e-301,1e-300,20],[8e-300,0,1e-300,20]]])");
  EXPECT_TRUE(has(e, "$.curves: the control points span only")) << e;
  EXPECT_TRUE(has(e, "scale the drawing up")) << e;
  e = input_error(R"({"domain":[0,0,1e-9,1e-9],"curves":[[[0,0,10,20],[1e-10,5e-10,10,20],[8e-10,0,10,20]]]})");
  EXPECT_TRUE(has(e, "span only")) << e;  // the curves are checked first
  e = input_error(R"({"domain":[0,0,1e-7,1e-7],"curves":[[[0,0,10,20],[1e-10,5e-7,10,20],[2e-6,0,10,20]]]})");
  EXPECT_TRUE(has(e, "outside the domain") || has(e, "$.domain")) << e;
  e = input_error(R"([[[0,0],[50,0],[50,1e-9],[100,0]]])");
  EXPECT_TRUE(has(e, "$.curves[0].points[2]: lies only")) << e;
}

TEST(DrawingRange, RejectsADomainFarLargerThanTheCurves) {
  const std::string e =
      input_error(R"({"domain":[-1e300,-1e300,1e300,1e300],"curves":[[[0,0,10,20],[40,5,10,20],[80,0,10,20]]]})");
  EXPECT_TRUE(has(e, "$.domain")) << e;
  const std::string f =
      input_error(R"({"domain":[-1e9,-1e9,1e9,1e9],"curves":[[[0,0,10,20],[40,5,10,20],[80,0,10,20]]]})");
  EXPECT_TRUE(has(f, "times the size of the curves")) << f;
  // 1e4 times is fine
  EXPECT_NO_THROW(parse_drawing(R"({"domain":[-4e5,-4e5,4e5,4e5],"curves":[[[0,0,10,20],[40,5,10,20],[80,0,10,20]]]})"));
}

TEST(DrawingRange, RaggedBarrierMaskRowsAreRejected) {
  const std::string e = input_error(
      R"({"barrier_mask":{"origin":[0,0],"pixel_size":4,"rows":["..##","..#"]},"curves":[[[0,0,10,20],[40,5,10,20],[80,0,10,20]]]})");
  EXPECT_TRUE(has(e, "$.barrier_mask.rows[1]: has 3 pixels, rows[0] has 4")) << e;
}

TEST(DrawingRange, HugeBarrierMaskIsRejectedBeforeConverting) {
  const std::string row(4097, '.');
  std::string rows;
  for (int i = 0; i < 4097; ++i) rows += std::string(i ? "," : "") + "\"" + row + "\"";
  const std::string e = input_error(R"({"barrier_mask":{"rows":[)" + rows +
                                    R"(]},"curves":[[[0,0,10,20],[40,5,10,20],[80,0,10,20]]]})");
  EXPECT_TRUE(has(e, "$.barrier_mask.rows: 4097 rows of 4097 pixels are too many")) << e;
}

TEST(DrawingRange, DuplicateKeysAreRejectedWithTheirPath) {
  std::string e =
      input_error(R"({"curves": [[[0,0,10,20],[40,5,10,20],[80,0,10,20]]], "curves": [[[0,0],[1,1]]]})");
  EXPECT_TRUE(has(e, "$.curves: duplicate key")) << e;
  e = input_error(
      R"({"curves": [[[0,60],[9,61]], {"closed": true, "closed": false, "points": [[0,0],[40,5],[80,0]]}]})");
  EXPECT_TRUE(has(e, "$.curves[1].closed: duplicate key")) << e;
  e = input_error(R"([{"points": [{"x": 0, "y": 0, "left": {"extent": 1, "extent": 2}}, [5, 5]]}])");
  EXPECT_TRUE(has(e, "$[0].points[0].left.extent: duplicate key")) << e;
  // the same key in different objects is fine
  EXPECT_NO_THROW(parse_drawing(R"([{"name": "a", "points": [[0,0],[5,0]]}, {"name": "b", "points": [[0,9],[5,9]]}])"));
}

TEST(OffsetRange, BadOptionsNameTheFunctionAndTheOption) {
  const Drawing d = parse_drawing(R"([[[0,0,10,1],[40,5,10,1],[80,0,10,1]]])", "test.json");
  auto message = [&](const OffsetOptions& o) {
    try {
      make_control_meshes(d, o);
    } catch (const ArgumentError& e) {
      return std::string(e.what());
    }
    return std::string("no ArgumentError");
  };
  OffsetOptions o;
  o.solution = static_cast<Solution>(3);  // e.g. an unchecked integer from a caller's own option parsing
  std::string e = message(o);
  EXPECT_TRUE(has(e, "make_control_meshes: options.solution must be Solution::Rays (1) or Solution::Particles (2), got 3"))
      << e;
  EXPECT_FALSE(has(e, "--")) << "a library message names no command-line flag: " << e;
  for (double angle : {0.0, -5.0, std::nan("")}) {
    OffsetOptions a;
    a.max_angle = angle;
    e = message(a);
    EXPECT_TRUE(has(e, "make_control_meshes: options.max_angle must be > 0 degrees")) << angle << ": " << e;
  }
  // Both solutions by name give meshes.
  for (Solution s : {Solution::Rays, Solution::Particles}) {
    OffsetOptions ok;
    ok.solution = s;
    EXPECT_EQ(make_control_meshes(d, ok).meshes.size(), 2u) << static_cast<int>(s);
  }
}

TEST(OffsetRange, HugeFiniteExtentsActAsInfinite) {
  for (int solution : {1, 2}) {
    const OffsetResult huge = run(R"([[[0,0,1e300,20],[40,5,1e300,20],[80,0,1e300,20]]])", solution);
    const OffsetResult inf = run(R"([[[0,0,"inf",20],[40,5,"inf",20],[80,0,"inf",20]]])", solution);
    EXPECT_TRUE(huge.check.ok()) << solution;
    EXPECT_EQ(huge.domain.x0, inf.domain.x0);
    EXPECT_EQ(huge.domain.x1, inf.domain.x1);
    EXPECT_EQ(huge.domain.y1, inf.domain.y1);
    ASSERT_EQ(huge.meshes.size(), inf.meshes.size());
    for (size_t m = 0; m < huge.meshes.size(); ++m) {
      ASSERT_EQ(huge.meshes[m].mesh.num_vertices(), inf.meshes[m].mesh.num_vertices());
      for (int v = 0; v < huge.meshes[m].mesh.num_vertices(); ++v) {
        EXPECT_EQ(huge.meshes[m].mesh.positions[v].x, inf.meshes[m].mesh.positions[v].x);
        EXPECT_EQ(huge.meshes[m].mesh.positions[v].y, inf.meshes[m].mesh.positions[v].y);
      }
    }
  }
}

TEST(OffsetRange, ControlPointsOnTheDomainEdgeGiveCleanMeshes) {
  // an open curve ending on the domain's bottom edge (found by fuzzing)
  const std::string json = R"({"domain": [0, 0, 400, 240], "curves": [
    {"name": "u", "right": {"enabled": false}, "points": [[177.063,58.541,6,15],[170.66,72.15,70,15],
      [161.073,83.738,6,15],[148.905,92.578,70,15],[134.921,98.115,6,15],[120,100,70,15],[105.079,98.115,6,15],
      [91.095,92.578,70,15],[78.927,83.738,6,15],[69.34,72.15,70,15],[62.937,0,6,15]]}]})";
  for (int solution : {1, 2})
    for (bool raster : {false, true}) {
      OffsetResult r;
      ASSERT_NO_THROW(r = run(json, solution, raster)) << solution << raster;
      // Solution 1 guarantees Conditions 1-2 (containment); Solution 2 only with --fix-folds
      if (solution == 1) EXPECT_TRUE(r.check.ok()) << raster;
      EXPECT_EQ(r.meshes.size(), 1u);
    }
}

TEST(OffsetRange, EndPointOnACornerOfAnotherCurveInRasterMode) {
  // a stem ending at a tagged corner of a bar (found by fuzzing --raster)
  const std::string json = R"({"domain": [-20, -60, 120, 80], "curves": [
    {"name": "bar", "points": [[0, 0, 30, 5], [25, 0, 30, 5],
      {"x": 50, "y": 0, "corner": true, "left": {"extent": 30, "height": 5}, "right": {"extent": 30, "height": 5}},
      [75, 0, 30, 5], [100, 0, 30, 5]]},
    {"name": "stem", "points": [[50, 0, 30, 5], [50, 20, 30, 5], [50, 40, 30, 5]]}]})";
  for (int solution : {1, 2})
    for (bool raster : {false, true}) {
      OffsetResult r;
      ASSERT_NO_THROW(r = run(json, solution, raster)) << solution << raster;
      EXPECT_EQ(r.meshes.size(), 4u);
    }
}

TEST(CheckReport, DescribePrintsCoordinatesCompactly) {
  CheckReport r;
  r.problems.push_back({ProblemKind::Flipped, 0, 3, -1, -1, Vec2{1e300, -2.5}});
  const std::string s = r.describe({"m"});
  EXPECT_TRUE(has(s, "(1e+300, -2.5)")) << s;
  EXPECT_LT(s.size(), 200u) << s;
}

#include <random>

#include "distance/segment.h"
#include "distance/voronoi.h"
#include "offset/curve.h"

TEST(Scaling, VoronoiDistanceIsTheBruteForceMinimum) {
  // the grid-accelerated distance() used by both solutions' exact traces
  std::vector<distance::Segment> segs;
  for (int i = 0; i + 1 < 400; ++i) segs.push_back({{double(i), double((i % 2) * 3)}, {double(i + 1), double(((i + 1) % 2) * 3)}, 0, 0, i});
  for (int i = 0; i + 1 < 50; ++i) segs.push_back({{i * 8.0, 40.0 + (i % 3)}, {(i + 1) * 8.0, 40.0 + ((i + 1) % 3)}, 1, 0, i});
  const distance::VoronoiDiagram vd(segs);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-500, 900), uy(-400, 450);
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p{ux(rng), uy(rng)};
    double best = std::numeric_limits<double>::infinity();
    for (const auto& s : segs) best = std::min(best, distance::segment_distance(s, p));
    ASSERT_NEAR(vd.distance(p), best, 1e-9 * (1 + best)) << p.x << " " << p.y;
  }
}

TEST(Scaling, LongOpenCurveEvaluatesLikeTheFullDeBoor) {
  // evaluate() touches only the span's control points: compare with the
  // uniform cubic B-spline formula in the interior of a long open curve
  Curve c;
  for (int i = 0; i < 3000; ++i) c.points.push_back({double(i), double((i * 7919) % 13)});
  c.corner.assign(c.points.size(), false);
  const Piece piece = pieces(c).front();
  const double L = 3000 - 3;  // interior knots + 1
  for (int span = 3; span < 2990; span += 97) {
    for (double f : {0.0, 0.25, 0.5, 0.9}) {
      const double u = span + f;
      const CurvePoint p = evaluate(c, piece, u / L);
      const int s = span;  // knot span [s, s+1]: control points s .. s+3 (uniform interior)
      const double b0 = (1 - f) * (1 - f) * (1 - f) / 6, b1 = (3 * f * f * f - 6 * f * f + 4) / 6;
      const double b2 = (-3 * f * f * f + 3 * f * f + 3 * f + 1) / 6, b3 = f * f * f / 6;
      const Vec2 want = b0 * c.points[s] + b1 * c.points[s + 1] + b2 * c.points[s + 2] + b3 * c.points[s + 3];
      EXPECT_NEAR(p.position.x, want.x, 1e-9 * 3000);
      EXPECT_NEAR(p.position.y, want.y, 1e-9 * 3000);
    }
  }
}

TEST(Scaling, LongZigZagGivesCleanSolution1Meshes) {
  std::string json = "[[";
  for (int i = 0; i < 1500; ++i) json += std::string(i ? "," : "") + "[" + std::to_string(i) + "," + std::to_string((i % 2) * 3) + ",2,5]";
  json += "]]";
  const OffsetResult r = run(json, 1);
  EXPECT_TRUE(r.check.ok());
  EXPECT_EQ(r.meshes.size(), 2u);
  EXPECT_EQ(r.safety_net_columns, 0);
}

// Fuzz findings (fuzz/regressions/control_meshes, fuzz/regressions/drawing):
// an OBJ group name that is not UTF-8 could be read but not written back as
// JSON (nlohmann refuses such strings); a curve name with a control
// character reached messages raw.
TEST(OffsetRange, ControlMeshNamesMustBeUtf8AndCurveNamesArePrintedSafely) {
  const std::string obj = "o good\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\no \xff\xfe_name\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 4 5 6\n";
  try {
    (void)parse_control_meshes(obj, "meshes.obj");
    FAIL() << "an invalid UTF-8 name was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("meshes.obj:6"), std::string::npos) << m;
    EXPECT_NE(m.find("'\\xff\\xfe_name' is not UTF-8 text"), std::string::npos) << m;
  }
  // UTF-8 names are kept and written back.
  const auto ok = parse_control_meshes("o gr\xc3\xbcn\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "meshes.obj");
  ASSERT_EQ(ok.size(), 1u);
  EXPECT_EQ(ok[0].name, "gr\xc3\xbcn");
  EXPECT_EQ(parse_control_meshes(control_meshes_to_json(ok), "back.json")[0].name, ok[0].name);
  // A curve name with DEL and a quote: shown escaped, so the quoted part ends where it seems to.
  DrawingCurve c;
  c.name = "a\x7f'b";
  EXPECT_EQ(c.label(3), "curves[3] 'a\\x7f\\x27b'");
  c.name = "eye";
  EXPECT_EQ(c.label(0), "curves[0] 'eye'");
}

// The control-mesh PLY took any weight, the JSON reader only positive ones:
// a PLY with weight -1 read, but its JSON did not read back (control_meshes
// 10-minute fuzz run). Both readers now refuse what the format forbids.
TEST(OffsetRange, ControlMeshPlyWeightsFollowTheJsonRule) {
  auto ply = [](const std::string& w) {
    return "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
           "property double weight\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
           "0 0 0 1\n1 0 0 " + w + "\n0 1 0 1\n3 0 1 2\n";
  };
  for (const char* bad : {"-1", "0", "-0"}) {
    try {
      (void)parse_control_meshes(ply(bad), "m.ply");
      FAIL() << "weight " << bad << " was accepted";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("m.ply:12"), std::string::npos) << m;
      EXPECT_NE(m.find(std::string("weight '") + bad + "' must be a positive number"), std::string::npos) << m;
    }
  }
  const auto ok = parse_control_meshes(ply("0.25"), "m.ply");
  ASSERT_EQ(ok.size(), 1u);
  const auto back = parse_control_meshes(control_meshes_to_json(ok), "back.json");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].weights, ok[0].weights);
  EXPECT_EQ(ok[0].weights[1], 0.25);
}
