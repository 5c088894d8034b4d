#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "offset/drawing.h"
#include "parse_error.h"

using namespace surf2d;
using namespace surf2d::offset;

namespace {

std::string error_of(const std::string& text) { return test::input_error(text); }

}  // namespace

TEST(Drawing, MinimalFormIsAListOfCurvesOfPoints) {
  const Drawing d = parse_drawing(R"([ [[0,0,5,20],[10,0,6,21],[20,5,7,22]], [[0,30],[10,30]] ])");
  ASSERT_EQ(d.curves.size(), 2u);
  const DrawingCurve& c = d.curves[0];
  EXPECT_FALSE(c.curve.closed);
  EXPECT_EQ(c.kind, CurveKind::Boundary);
  ASSERT_EQ(c.curve.points.size(), 3u);
  EXPECT_EQ(c.curve.points[1], (Vec2{10, 0}));
  for (int s = 0; s < 2; ++s) {
    EXPECT_EQ(c.attributes[s][1].extent, 6);
    EXPECT_EQ(c.attributes[s][2].height, 22);
    // shape defaults: the bevel of §5.4
    EXPECT_EQ(c.attributes[s][0].alpha2, 1.0);
    EXPECT_EQ(c.attributes[s][0].beta2, 0.15);
    EXPECT_EQ(c.attributes[s][0].alpha3, 0.0);
    EXPECT_EQ(c.attributes[s][0].beta3, 0.4);
  }
  EXPECT_EQ(d.curves[1].attributes[0][0].extent, 0);
}

TEST(Drawing, DefaultsCascadeAndPerSideOverrides) {
  const Drawing d = parse_drawing(R"({
    "profile": "cornsweet",
    "defaults": {"extent": 10, "height": 5, "weight": 0.5},
    "curves": [{
      "closed": true, "kind": "slope", "height": 7,
      "left": {"extent": 3}, "right": {"enabled": false},
      "points": [[0,0], {"x": 10, "y": 0, "corner": true, "right": {"extent": "inf"}}, [5, 8]]
    }]})");
  EXPECT_EQ(d.profile, Profile::Cornsweet);
  const DrawingCurve& c = d.curves[0];
  EXPECT_TRUE(c.curve.closed);
  EXPECT_EQ(c.kind, CurveKind::Slope);
  EXPECT_TRUE(c.enabled[0]);
  EXPECT_FALSE(c.enabled[1]);
  EXPECT_TRUE(c.curve.corner[1]);
  EXPECT_EQ(c.attributes[0][0].extent, 3);
  EXPECT_EQ(c.attributes[1][0].extent, 10);
  EXPECT_TRUE(std::isinf(c.attributes[1][1].extent));
  EXPECT_EQ(c.attributes[0][2].height, 7);
  EXPECT_EQ(c.attributes[1][2].weight, 0.5);
}

TEST(Drawing, RoundTripIsExact) {
  const Drawing d = parse_drawing(R"({"domain": [-5, -5, 50, 50], "barriers": [[[1,1],[2,3]]],
    "curves": [{"name": "eye", "ends": "fade", "points": [[0.1,0.2,1.5,-3],[10.7,0.3,2.25,4],[20.125,5,3,5]]},
               {"closed": true, "points": [[30,30],[40,30],{"x":35,"y":40,"corner":true,"left":{"alpha2":0.3}}]}]})");
  const Drawing e = parse_drawing(drawing_to_json(d));
  ASSERT_EQ(e.curves.size(), d.curves.size());
  EXPECT_EQ(drawing_to_json(e), drawing_to_json(d));
  EXPECT_EQ(e.curves[0].name, "eye");
  EXPECT_EQ(e.curves[0].ends, EndStyle::Fade);
  EXPECT_EQ(e.curves[1].attributes[0][2].alpha2, 0.3);
  EXPECT_EQ(e.curves[0].curve.points[2], (Vec2{20.125, 5}));
  EXPECT_EQ(e.domain.x1, 50);
  ASSERT_EQ(e.barriers.size(), 1u);
  // file round trip (atomic write)
  const auto path = std::filesystem::path(SURF2D_BINARY_DIR) / "offset_roundtrip.json";
  write_drawing(d, path);
  EXPECT_EQ(drawing_to_json(read_drawing(path)), drawing_to_json(d));
  std::filesystem::remove(path);
}

TEST(Drawing, ErrorsNameTheJsonPath) {
  std::string e = error_of(R"({"curves": [[[0,0,1,1],[5,0,-3,1]]]})");
  EXPECT_NE(e.find("d.json"), std::string::npos) << e;
  EXPECT_NE(e.find("$.curves[0].points[1]"), std::string::npos) << e;
  EXPECT_NE(e.find("extent"), std::string::npos) << e;
  EXPECT_NE(e.find(">= 0"), std::string::npos) << e;

  e = error_of(R"({"curves": [{"points": [[0,0],[5,0]], "colour": 3}]})");
  EXPECT_NE(e.find("$.curves[0].colour"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;

  e = error_of(R"({"curves": []})");
  EXPECT_NE(e.find("empty"), std::string::npos) << e;
  e = error_of(R"({})");
  EXPECT_NE(e.find("empty"), std::string::npos) << e;

  e = error_of(R"({"curves": [[[0,0],[5,"x"]]]})");
  EXPECT_NE(e.find("$.curves[0].points[1][1]"), std::string::npos) << e;

  e = error_of(R"({"curves": [{"points": [[0,0],[5,0]], "left": {"alpha2": 1.5}}]})");
  EXPECT_NE(e.find("alpha2"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 1]"), std::string::npos) << e;

  e = error_of(R"({"curves": [{"closed": true, "points": [[0,0],[5,0]]}]})");
  EXPECT_NE(e.find("at least 3"), std::string::npos) << e;

  e = error_of("{\"curves\": [\n[[0,0],\n[NaN, 1]]]}");
  EXPECT_NE(e.find("d.json:3"), std::string::npos) << e;

  e = error_of(R"({"domain": [0,0,10,10], "curves": [[[1,1],[12,5]]]})");
  EXPECT_NE(e.find("$.curves[0].points[1]"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the domain"), std::string::npos) << e;

  e = error_of(R"({"curves": [[[0,0],[0,0],[1,1]]]})");
  EXPECT_NE(e.find("coincides"), std::string::npos) << e;
}

TEST(Drawing, CrossingCurvesAreRejectedWithTheirNamesAndThePoint) {
  const std::string e = error_of(R"({"curves": [
      {"name": "a", "points": [[0,0],[10,10]]},
      {"name": "b", "points": [[0,10],[10,0]]}]})");
  EXPECT_NE(e.find("'a'"), std::string::npos) << e;
  EXPECT_NE(e.find("'b'"), std::string::npos) << e;
  EXPECT_NE(e.find("(5, 5)"), std::string::npos) << e;
  // crossing exactly at sample points of both curves is still a crossing
  const std::string x = error_of(R"([[[0,0],[10,10]],[[0,10],[10,0]]])");
  EXPECT_NE(x.find("curves[0] and curves[1] cross at (5, 5)"), std::string::npos) << x;
  // a closed curve crossing itself
  const std::string s = error_of(R"([{"closed": true, "points": [[0,0],[10,10],[10,0],[0,10]]}])");
  EXPECT_NE(s.find("itself"), std::string::npos) << s;
}

TEST(Drawing, TJunctionsAreRejectedWithAClearMessage) {
  // the end point of 'a' lies on the interior of 'b'
  const std::string e = error_of(R"({"curves": [
      {"name": "b", "points": [[0,0],[10,0],[20,0]]},
      {"name": "a", "points": [[5,0],[5,10],[5,20]]}]})");
  EXPECT_NE(e.find("the end point (5, 0) of curves[1] 'a' lies on curves[0] 'b'"), std::string::npos) << e;
  EXPECT_NE(e.find("T-junction"), std::string::npos) << e;
  EXPECT_NE(e.find("tagged as a corner"), std::string::npos) << e;
  // the suggested fix is accepted: the curves then meet at a shared corner
  const Drawing d = parse_drawing(R"({"curves": [
      {"name": "b", "points": [[0,0],{"x": 5, "y": 0, "corner": true},[20,0]]},
      {"name": "a", "points": [[5,0],[5,10],[5,20]]}]})");
  EXPECT_NO_THROW(validate_drawing(d));
}

TEST(Drawing, JunctionsAtSharedEndPointsAreNotCrossings) {
  const Drawing d = parse_drawing(R"([ [[0,0],[5,1],[10,0]], [[10,0],[15,3],[20,0]], [[10,0],[10,-8]] ])");
  EXPECT_TRUE(find_crossings(d).empty());
}

TEST(Drawing, BarrierMaskBecomesBoundarySegments) {
  const Drawing d = parse_drawing(R"({"barrier_mask": {"origin": [100, 100], "pixel_size": 2, "rows": ["##", ".#"]},
    "curves": [[[0,0],[5,0]]]})");
  // an L of three pixels has 8 boundary edges
  EXPECT_EQ(d.mask_segments.size(), 8u);
  for (const auto& [a, b] : d.mask_segments) EXPECT_NEAR(norm(a - b), 2, 1e-12);
}

TEST(Drawing, MissingFileIsAnIoError) {
  EXPECT_THROW(read_drawing("/nonexistent/x.json"), IoError);
}
