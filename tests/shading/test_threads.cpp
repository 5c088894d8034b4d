// Serial == parallel, bit for bit: a Scene rendered with 1 thread and with 2
// gives the same picture, S, flat image, meshes and warnings, on a cold frame
// (render after invalidate()) and after an edit. The parallel frame meshes
// while it makes the outlines and the flat image with the curves' own levels
// (Scene::speculate_flat); a drawing whose merged meshes tie a curve to a
// higher level makes it discard them, one without ties keeps them: both kinds
// are here.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "shading/svg_import.h"
#include "util.h"

namespace surf2d::shading {
namespace {

// "wave" (curvy: a higher adaptive level) and "line" (straight: level 2)
// meet at (160, 100) with heights of one sign: one merged mesh, so the line's
// outline takes the wave's level.
const char* kJunction = R"({"domain": [0, 0, 300, 200],
  "curves": [
    {"name": "page", "role": "outline", "closed": true, "points": [{"x":0,"y":0,"corner":true},{"x":300,"y":0,"corner":true},{"x":300,"y":200,"corner":true},{"x":0,"y":200,"corner":true}]},
    {"name": "wave", "extent": 15, "height": 20, "points": [[40,100],[70,40],[100,160],[130,40],[160,100]]},
    {"name": "line", "extent": 15, "height": 10, "points": [[160,100],[210,100],[260,100]]},
    {"name": "ball", "closed": true, "right": {"enabled": false}, "extent": 20, "height": -20,
     "points": [[200,140],[250,140],[250,185],[200,185]]}],
  "regions": [{"fill": "#6080a0", "boundary": "page"}, {"fill": "#d0a060", "boundary": "ball"}]})";

struct Frame {
  std::vector<float> picture, flat, depth;
  std::vector<std::string> meshes;
  Warnings warnings;
};

Frame frame(Scene& s) {
  Frame f;
  f.picture = s.render().pixels;
  for (int l = 0; l < s.num_layers(); ++l) {
    f.flat.insert(f.flat.end(), s.flat(l).rgb.begin(), s.flat(l).rgb.end());
    f.flat.insert(f.flat.end(), s.flat(l).alpha.begin(), s.flat(l).alpha.end());
    f.depth.insert(f.depth.end(), s.depth(l).begin(), s.depth(l).end());
    for (const auto& m : s.meshes(l)) {
      std::string text = m.name;
      for (Vec2 p : m.mesh.positions) text += " " + std::to_string(p.x) + "," + std::to_string(p.y);
      f.meshes.push_back(text);
    }
  }
  f.warnings = s.warnings();
  return f;
}

void expect_same(const Frame& a, const Frame& b, const std::string& what) {
  EXPECT_TRUE(a.picture == b.picture) << what << ": picture";
  EXPECT_TRUE(a.flat == b.flat) << what << ": flat image";
  EXPECT_TRUE(a.depth == b.depth) << what << ": S";
  EXPECT_EQ(a.meshes, b.meshes) << what;
  EXPECT_EQ(a.warnings, b.warnings) << what;
}

/// Checks serial == parallel; returns the parallel cold frame's flats_overlapped.
int check_threads(const ShadingDrawing& d, int width, int height) {
  const Box2 b = default_view_box(d);
  std::vector<Frame> cold, edited;
  std::vector<std::vector<int>> levels;
  int overlapped = -1;
  for (int threads : {1, 2}) {
    SceneOptions o;
    o.threads = threads;
    Scene s(d, o);
    s.set_view({b.x0, b.y0, b.x1, b.y1}, width, height);
    s.render();
    s.invalidate();
    cold.push_back(frame(s));
    if (threads == 1) EXPECT_EQ(s.stats().flats_overlapped, 0);
    else overlapped = s.stats().flats_overlapped;
    levels.push_back(s.curve_levels(0));
    // an edit that keeps the meshes, then one that meshes again
    int layer = -1, curve = -1, side = 0;
    for (size_t l = 0; l < d.layers.size() && curve < 0; ++l)
      for (size_t c = 0; c < d.layers[l].curves.curves.size() && curve < 0; ++c)
        for (int sd = 0; sd < 2 && curve < 0; ++sd)
          if (d.layers[l].roles[c] == CurveRole::Curve && d.layers[l].curves.curves[c].enabled[sd])
            layer = static_cast<int>(l), curve = static_cast<int>(c), side = sd;
    EXPECT_GE(curve, 0);
    if (curve < 0) return -1;
    offset::SideAttributes a = d.layers[layer].curves.curves[curve].attributes[side][0];
    a.height += 5;
    s.set_attributes(layer, curve, side, 0, a);
    s.render();
    a.extent *= 0.8;
    s.set_attributes(layer, curve, side, 0, a);
    edited.push_back(frame(s));
  }
  expect_same(cold[0], cold[1], "cold frame");
  expect_same(edited[0], edited[1], "after edits");
  EXPECT_EQ(levels[0], levels[1]);
  EXPECT_FALSE(cold[0].meshes.empty());
  return overlapped;
}

TEST(Threads, JunctionTyingLevelsSerialEqualsParallel) {
  const ShadingDrawing d = test::drawing(kJunction);
  EXPECT_EQ(check_threads(d, 300, 200), 0);  // made again after meshing
  // (the premise: the merged mesh raised the line's outline level)
  SceneOptions o;
  Scene s(d, o);
  s.set_view({0, 0, 300, 200}, 300, 200);
  s.render();
  const std::vector<int>& lv = s.curve_levels(0);
  EXPECT_EQ(lv[1], lv[2]);
  EXPECT_GT(lv[2], o.levels);
}

TEST(Threads, FoldFixSerialEqualsParallel) {
  // A bend whose left side folds (the fold fix shrinks it: its surface is
  // made again after the first check; the other curve's is kept from it).
  const ShadingDrawing d = test::drawing(R"({"domain": [-20, -20, 60, 60],
    "curves": [{"name": "bend", "right": {"enabled": false}, "height": 10,
      "points": [[0,0,2,10],[10,0,60,10],[20,0,2,10],[22,1,60,10],[24,3,2,10],[25,6,60,10]]},
      {"name": "line", "extent": 3, "height": 10, "points": [[0,40],[20,40],[40,40]]}]})");
  check_threads(d, 160, 160);
  SceneOptions o;
  Scene s(d, o);
  s.set_view({-20, -20, 60, 60}, 160, 160);
  s.render();
  bool shrank = false;
  for (const std::string& w : s.warnings()) shrank = shrank || w.find("shrank the extents") != std::string::npos;
  EXPECT_TRUE(shrank);  // (the premise)
}

TEST(Threads, ExamplesSerialEqualsParallel) {
  const std::string dir = std::string(SURF2D_SOURCE_DIR) + "/examples/shading/";
  // (kept: made while meshing)
  EXPECT_EQ(check_threads(read_drawing(dir + "fig5_17_donut.json"), 400, 300), 1);
  const ShadingDrawing tree = read_drawing(dir + "fig5_16_shade_tree.json");
  EXPECT_GE(check_threads(tree, 300, 300), 1);
  Warnings w;
  // (junctions of the cartoon's outline: kept or made again, either way the same bits)
  EXPECT_NE(check_threads(read_svg_drawing(dir + "fig5_12_cartoon.svg", {}, w), 400, 300), -1);
}

}  // namespace
}  // namespace surf2d::shading
