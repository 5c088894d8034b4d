// The viewer's shading mode under xvfb-run (Mesa llvmpipe): `surf2d view
// DRAWING` opens a shading drawing; a script selects a curve, changes its
// height (local: no meshing, a small part of the picture recomposed), moves a
// control point (meshes again), undoes, saves, and takes the picture; the
// picture equals `surf2d shade` of the saved drawing at the same view and
// size, bit for bit. A crossing move is refused and leaves the file alone.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "gradmesh/png.h"
#include "photo/io.h"
#include "shading/drawing.h"
#include "viewer_test_util.h"

namespace surf2d {
namespace {

namespace fs = std::filesystem;
using viewer_test::q;
using viewer_test::slurp;

struct Temp {
  fs::path dir;
  Temp() {
    dir = fs::temp_directory_path() / ("surf2d_viewer_shading_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  ~Temp() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

int run_viewer(const std::string& args, const fs::path& log) {
  return viewer_test::run_viewer(args, log, SURF2D_VIEW_EXE, SURF2D_XVFB_RUN);
}

const char* kDrawing = R"({"domain": [0, 0, 200, 160], "background": "#d0d8e0",
  "curves": [
    {"name": "ball", "closed": true, "points": [[60,40],[140,40],[150,110],[100,140],[50,110]], "extent": 18, "height": 30},
    {"name": "stroke", "points": [[20,158],[100,143],[180,158]], "extent": 8, "height": -20}],
  "regions": [{"name": "ball", "fill": "#c04030", "boundary": "ball"}]})";

/// "picture PATH (WxH) view x0,y0,x1,y1" from the log.
std::string logged_view(const std::string& log, const fs::path& shot, int* w, int* h) {
  const std::string key = "picture " + shot.string() + " (";
  const size_t at = log.find(key);
  if (at == std::string::npos) return "";
  const size_t x = log.find('x', at + key.size()), close = log.find(')', at);
  *w = std::stoi(log.substr(at + key.size(), x - at - key.size()));
  *h = std::stoi(log.substr(x + 1, close - x - 1));
  const size_t v = log.find("view ", close);
  return log.substr(v + 5, log.find('\n', v) - v - 5);
}

/// `surf2d shade` of `saved` at the view and size the log gives for the
/// screenshot `shot` draws `picture`'s very pixels.
void expect_shade_renders(const fs::path& saved, const std::string& log, const fs::path& shot, const Image& picture,
                          const fs::path& dir) {
  int w = 0, h = 0;
  const std::string view = logged_view(log, shot, &w, &h);
  ASSERT_FALSE(view.empty()) << log;
  const fs::path again = dir / "again.png", shade_log = dir / "shade.txt";
  ASSERT_EQ(viewer_test::run(std::string(SURF2D_EXE) + " shade " + q(saved) + " -o " + q(again) + " --view " + view +
                             " --width " + std::to_string(w) + " --height " + std::to_string(h) + " > " +
                             q(shade_log) + " 2>&1"),
            0)
      << slurp(shade_log);
  const Image b = read_png(again);
  ASSERT_EQ(picture.width, b.width);
  ASSERT_EQ(picture.height, b.height);
  EXPECT_EQ(picture.pixels, b.pixels) << "PSNR " << viewer_test::psnr(picture, b);
}

TEST(ViewerShading, EditsAreLocalAndThePictureIsWhatShadeRenders) {
  Temp t;
  const fs::path drawing = t.dir / "ball.json", saved = t.dir / "saved.json", shot = t.dir / "shot.png",
                 window_shot = t.dir / "window.png", script = t.dir / "s.json", log = t.dir / "log.txt";
  viewer_test::write(drawing, kDrawing);
  viewer_test::write(script, R"([
    {"action": "wait", "frames": 1},
    {"action": "expect", "remeshed": true},
    {"action": "select", "curve": 1},
    {"action": "set", "height": -35, "alpha2": 0.7},
    {"action": "stats", "label": "height"},
    {"action": "expect", "remeshed": false, "max_surfaces_updated": 3, "max_recomposed_fraction": 0.5, "dirty": true},
    {"action": "select", "curve": 0, "point": 1},
    {"action": "move", "to": [145, 32]},
    {"action": "stats", "label": "move"},
    {"action": "expect", "remeshed": true, "no_error": true},
    {"action": "select", "curve": 1, "point": 1},
    {"action": "move", "to": [100, 60]},
    {"action": "expect", "error_contains": "cross"},
    {"action": "undo"},
    {"action": "redo"},
    {"action": "show", "meshes": true, "falloff": true},
    {"action": "save", "path": ")" + saved.string() + R"("},
    {"action": "screenshot", "path": ")" + shot.string() + R"("},
    {"action": "screenshot", "path": ")" + window_shot.string() + R"(", "window": true},
    {"action": "wait", "frames": 1},
    {"action": "quit", "discard": true}])");
  ASSERT_EQ(run_viewer(q(drawing) + " --script " + q(script) + " --width 800 --height 640", log), 0) << slurp(log);
  const std::string text = slurp(log);
  EXPECT_NE(text.find("stats [height]"), std::string::npos) << text;
  // the crossing move was refused, so the saved stroke keeps its point
  const shading::ShadingDrawing back = shading::read_drawing(saved);
  EXPECT_EQ(back.layers[0].curves.curves[1].curve.points[1], (Vec2{100, 143}));
  EXPECT_EQ(back.layers[0].curves.curves[0].curve.points[1], (Vec2{145, 32}));
  EXPECT_DOUBLE_EQ(back.layers[0].curves.curves[1].attributes[0][1].height, -35);
  // the original file is untouched (saved elsewhere)
  EXPECT_EQ(slurp(drawing), kDrawing);
  const Image a = read_png(shot);
  expect_shade_renders(saved, text, shot, a, t.dir);
  // the window shows the picture under the overlay: mostly the same pixels
  const Image win = read_png(window_shot);
  ASSERT_EQ(win.width, a.width);
  ASSERT_EQ(win.height, a.height);
  long same = 0;
  for (int r = 0; r < a.height; ++r)
    for (int c = 0; c < a.width; ++c) {
      const auto x = a.at(c, r), y = win.at(c, r);
      if (std::abs(x[0] - y[0]) < 2.5f / 255 && std::abs(x[1] - y[1]) < 2.5f / 255 && std::abs(x[2] - y[2]) < 2.5f / 255)
        ++same;
    }
  EXPECT_GT(same, static_cast<long>(0.5 * a.width * a.height));
}

// Structure and style from a script: a new curve, a point inserted and one
// deleted, a region's fill, a layer's blend and opacity; a refused deletion
// (the ball bounds the region) is shown and changes nothing; the picture is
// `surf2d shade` of the saved drawing.
TEST(ViewerShading, RegionsLayersCurvesAndPointsFromAScript) {
  Temp t;
  const fs::path drawing = t.dir / "ball.json", saved = t.dir / "saved.json", shot = t.dir / "shot.png",
                 script = t.dir / "s.json", log = t.dir / "log.txt";
  viewer_test::write(drawing, kDrawing);
  viewer_test::write(script, R"([
    {"action": "wait", "frames": 1},
    {"action": "add_curve", "points": [[20, 20], [60, 14], [100, 20]]},
    {"action": "expect", "selected": [0, 2], "no_error": true},
    {"action": "insert_point", "after": 0},
    {"action": "select", "curve": 0, "point": 2},
    {"action": "delete_point"},
    {"action": "region", "region": 0, "fill": "#3060c0", "opacity": 0.9},
    {"action": "stats", "label": "fill"},
    {"action": "expect", "remeshed": false},
    {"action": "layer", "blend": "multiply", "opacity": 0.8},
    {"action": "delete_curve", "curve": 0},
    {"action": "expect", "error_contains": "bounds regions[0] 'ball'"},
    {"action": "layer", "blend": "sideways"},
    {"action": "expect", "error_contains": "use normal, multiply or screen"},
    {"action": "save", "path": ")" + saved.string() + R"("},
    {"action": "screenshot", "path": ")" + shot.string() + R"("},
    {"action": "quit", "discard": true}])");
  ASSERT_EQ(run_viewer(q(drawing) + " --script " + q(script) + " --width 400 --height 320", log), 0) << slurp(log);
  const std::string text = slurp(log);
  const shading::ShadingDrawing back = shading::read_drawing(saved);
  const auto& curves = back.layers[0].curves.curves;
  ASSERT_EQ(curves.size(), 3u);
  EXPECT_EQ(curves[2].curve.points.size(), 4u);  // 3 + the inserted one
  EXPECT_EQ(curves[2].curve.points[1], (Vec2{40, 17}));
  EXPECT_EQ(curves[0].curve.points.size(), 4u);  // the ball lost point 2
  EXPECT_EQ(curves[0].curve.points[2], (Vec2{100, 140}));
  EXPECT_NEAR(back.layers[0].regions[0].fill[2], 0xc0 / 255.0, 1e-6);
  EXPECT_DOUBLE_EQ(back.layers[0].regions[0].opacity, 0.9);
  EXPECT_EQ(back.layers[0].blend, shading::Blend::Multiply);
  EXPECT_DOUBLE_EQ(back.layers[0].opacity, 0.8);
  expect_shade_renders(saved, text, shot, read_png(shot), t.dir);
}

TEST(ViewerShading, BadDrawingExitsOneNamingIt) {
  Temp t;
  const fs::path drawing = t.dir / "bad.json", log = t.dir / "log.txt";
  viewer_test::write(drawing, R"({"curves": [[[0,0],[10,10]], [[0,10],[10,0]]]})");
  EXPECT_EQ(run_viewer(q(drawing), log), 1);
  const std::string text = slurp(log);
  EXPECT_NE(text.find(drawing.string()), std::string::npos) << text;
  EXPECT_NE(text.find("cross"), std::string::npos) << text;
}

TEST(ViewerShading, UnknownActionIsAUsageError) {
  Temp t;
  const fs::path drawing = t.dir / "ball.json", script = t.dir / "s.json", log = t.dir / "log.txt";
  viewer_test::write(drawing, kDrawing);
  viewer_test::write(script, R"([{"action": "set_level", "level": 1}])");  // a mesh action, not a shading one
  EXPECT_EQ(run_viewer(q(drawing) + " --script " + q(script), log), 2);
  EXPECT_NE(slurp(log).find("unknown action \"set_level\""), std::string::npos) << slurp(log);
}

// Over a photograph (`--over PHOTO`, §8.1.2): a height edit, the drawing
// saved, the result saved; `surf2d shade SAVED --over PHOTO` writes the very
// same picture. --over without a drawing is a usage error naming it.
TEST(ViewerShading, OverAPhotoTheSavedResultIsWhatShadeOverWrites) {
  Temp t;
  const fs::path drawing = t.dir / "ball.json", saved = t.dir / "saved.json", result = t.dir / "result.png",
                 photo_path = t.dir / "photo.png", script = t.dir / "s.json", log = t.dir / "log.txt";
  viewer_test::write(drawing, kDrawing);
  photo::Photo p = photo::make_photo(200, 160, 3, 8);
  for (std::size_t i = 0; i < p.pixel_count(); ++i)
    for (int c = 0; c < 3; ++c) p.samples[i * 3 + c] = static_cast<float>((30 + 50 * c + (i / 200) / 2) / 255.0);
  photo::write_photo(p, photo_path);
  viewer_test::write(script, R"([
    {"action": "wait", "frames": 1},
    {"action": "select", "curve": 1},
    {"action": "set", "height": -35},
    {"action": "wait", "frames": 1},
    {"action": "save", "path": ")" + saved.string() + R"("},
    {"action": "save_result", "path": ")" + result.string() + R"("},
    {"action": "region", "region": 0, "fill": "#808080"},
    {"action": "expect", "error_contains": "not painted over a photograph"},
    {"action": "quit", "discard": true}])");
  ASSERT_EQ(run_viewer(q(drawing) + " --over " + q(photo_path) + " --script " + q(script), log), 0) << slurp(log);
  const fs::path again = t.dir / "again.png", shade_log = t.dir / "shade.txt";
  ASSERT_EQ(viewer_test::run(std::string(SURF2D_EXE) + " shade " + q(saved) + " --over " + q(photo_path) + " -o " +
                             q(again) + " > " + q(shade_log) + " 2>&1"),
            0)
      << slurp(shade_log);
  EXPECT_EQ(photo::read_photo(result).samples, photo::read_photo(again).samples);
  EXPECT_NE(photo::read_photo(result).samples, photo::read_photo(photo_path).samples);
  EXPECT_DOUBLE_EQ(shading::read_drawing(saved).layers[0].curves.curves[1].attributes[0][1].height, -35);
  // --over needs a shading drawing
  const fs::path mesh = t.dir / "m.obj", log2 = t.dir / "log2.txt";
  viewer_test::write(mesh, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(run_viewer(q(mesh) + " --over " + q(photo_path), log2), 2) << slurp(log2);
  EXPECT_NE(slurp(log2).find("--over"), std::string::npos) << slurp(log2);
}

}  // namespace
}  // namespace surf2d
