// The viewer's Cornsweet mode under xvfb-run (Mesa llvmpipe): `surf2d view
// PHOTO --cornsweet` opens a photograph; a script paints edge, barrier and
// texture strokes, erases one, moves the lambda, sigma and w sliders, toggles
// before/after and the meshes, saves the strokes and the result; the saved
// result equals `surf2d cornsweet PHOTO -o OUT --strokes SAVED.svg --lambda
// --sigma --weight` bit for bit. A stroke set of another size and an
// unreadable photo exit 1 naming the file; in the window, a bad stroke file
// is an error shown there, and the session goes on.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "photo/io.h"
#include "photo/photo.h"
#include "viewer_test_util.h"

namespace surf2d {
namespace {

namespace fs = std::filesystem;
using viewer_test::q;
using viewer_test::slurp;

struct Temp : viewer_test::TempDir {
  Temp() : viewer_test::TempDir("surf2d_viewer_cornsweet") {}
};

int run_viewer(const std::string& args, const fs::path& log) {
  return viewer_test::run_viewer(args, log, SURF2D_VIEW_EXE, SURF2D_XVFB_RUN);
}

/// A bright disc on a ramp and a dark bar (as tests/viewer/test_cornsweet_session.cpp).
fs::path write_scene(const fs::path& p) {
  photo::Photo img = photo::make_photo(200, 150, 3, 8);
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 200; ++x) {
      const bool disc = std::hypot(x + 0.5 - 80, y + 0.5 - 75) < 40;
      const bool bar = x >= 140 && x < 190 && y >= 30 && y < 120;
      for (int c = 0; c < 3; ++c) {
        const double v = disc ? 0.72 - 0.08 * c : bar ? 0.18 + 0.03 * c : 0.40 + 0.15 * x / 200;
        img.pixel(x, y)[c] = static_cast<float>(std::round(v * 255) / 255);
      }
    }
  photo::write_photo(img, p);
  return p;
}

std::string ring_points() {
  std::string s = "[";
  for (int k = 0; k <= 48; ++k) {
    const double a = 2 * M_PI * k / 48;
    s += (k ? ", [" : "[") + std::to_string(80 + 43 * std::cos(a)) + ", " + std::to_string(75 + 43 * std::sin(a)) + "]";
  }
  return s + "]";
}

TEST(ViewerCornsweet, PaintSlideSaveEqualsTheCommandLine) {
  Temp t;
  const fs::path photo = write_scene(t.dir / "scene.png"), strokes = t.dir / "strokes.svg",
                 result = t.dir / "result.png", curves = t.dir / "curves.json", window_shot = t.dir / "window.png", script = t.dir / "s.json",
                 log = t.dir / "log.txt";
  viewer_test::write(script, R"([
    {"action": "wait", "frames": 1},
    {"action": "expect", "strokes": 0, "no_error": true},
    {"action": "stroke", "role": "edge", "width": 12, "points": )" + ring_points() + R"(},
    {"action": "stats", "label": "ring"},
    {"action": "expect", "snapped": 1, "curves": 1, "meshes": true, "dirty": true},
    {"action": "brush", "role": "edge", "width": 10},
    {"action": "stroke", "points": [[141, 40], [141, 75], [141, 110]]},
    {"action": "expect", "snapped": 1, "curves": 2},
    {"action": "stroke", "role": "barrier", "width": 6, "points": [[118, 20], [118, 130]]},
    {"action": "expect", "snapped": 0, "meshes": true},
    {"action": "stroke", "role": "raise", "width": 20, "points": [[60, 40], [100, 40]]},
    {"action": "stats", "label": "texture"},
    {"action": "expect", "snapped": 0, "meshes": false},
    {"action": "stroke", "role": "edge", "width": 8, "points": [[20, 140], [30, 140]]},
    {"action": "erase", "at": [25, 140], "width": 4},
    {"action": "expect", "strokes": 4},
    {"action": "set", "lambda": 2.5},
    {"action": "stats", "label": "lambda"},
    {"action": "expect", "meshes": false, "snapped": 0},
    {"action": "set", "sigma": 30, "weight": 1.2},
    {"action": "expect", "meshes": true},
    {"action": "show", "before": true, "meshes": true},
    {"action": "show", "before": false},
    {"action": "load_strokes", "path": "/nonexistent/strokes.svg"},
    {"action": "expect", "error_contains": "/nonexistent/strokes.svg", "strokes": 4},
    {"action": "save", "strokes": ")" + strokes.string() + R"(", "result": ")" + result.string() + R"("},
    {"action": "expect", "dirty": false},
    {"action": "export_curves", "path": ")" + curves.string() + R"(", "height": 15},
    {"action": "screenshot", "path": ")" + window_shot.string() + R"("},
    {"action": "wait", "frames": 1},
    {"action": "quit"}])");
  ASSERT_EQ(run_viewer(q(photo) + " --cornsweet --script " + q(script) + " --width 640 --height 480", log), 0)
      << slurp(log);
  const std::string text = slurp(log);
  EXPECT_NE(text.find("stats [lambda]"), std::string::npos) << text;
  ASSERT_TRUE(fs::exists(strokes)) << text;
  ASSERT_TRUE(fs::exists(result)) << text;
  ASSERT_TRUE(fs::exists(window_shot)) << text;
  // the edges as shading curves: `surf2d shade CURVES --over PHOTO` applies them
  ASSERT_TRUE(fs::exists(curves)) << text;
  const fs::path shaded = t.dir / "shaded.png", shade_log = t.dir / "shade.txt";
  ASSERT_EQ(viewer_test::run(std::string(SURF2D_EXE) + " shade " + q(curves) + " --over " + q(photo) + " -o " +
                             q(shaded) + " > " + q(shade_log) + " 2>&1"),
            0)
      << slurp(shade_log);
  const fs::path again = t.dir / "again.png", cli_log = t.dir / "cli.txt";
  ASSERT_EQ(viewer_test::run(std::string(SURF2D_EXE) + " cornsweet " + q(photo) + " -o " + q(again) + " --strokes " +
                             q(strokes) + " --lambda 2.5 --sigma 30 --weight 1.2 > " + q(cli_log) + " 2>&1"),
            0)
      << slurp(cli_log);
  const photo::Photo a = photo::read_photo(result), b = photo::read_photo(again), in = photo::read_photo(photo);
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  EXPECT_TRUE(a.samples == b.samples) << "the viewer's result is not the command line's";
  // and it is an enhancement, not the photo
  long changed = 0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) changed += a.samples[i] != in.samples[i];
  EXPECT_GT(changed, 1000);
}

TEST(ViewerCornsweet, BadPhotoOrStrokesExitOneNamingTheFile) {
  Temp t;
  const fs::path photo = write_scene(t.dir / "scene.png"), small = t.dir / "small.png", broken = t.dir / "broken.jpg",
                 log = t.dir / "log.txt";
  photo::write_photo(photo::make_photo(50, 40, 3, 8), small);
  viewer_test::write(broken, "not a photograph");
  EXPECT_EQ(run_viewer(q(photo) + " --cornsweet --strokes " + q(small), log), 1);
  std::string text = slurp(log);
  EXPECT_NE(text.find("small.png"), std::string::npos) << text;
  EXPECT_NE(text.find("50 x 40"), std::string::npos) << text;
  EXPECT_EQ(text.find("Segmentation"), std::string::npos) << text;
  EXPECT_EQ(run_viewer(q(broken) + " --cornsweet", log), 1);
  text = slurp(log);
  EXPECT_NE(text.find("broken.jpg"), std::string::npos) << text;
  EXPECT_EQ(run_viewer(q(photo) + " --strokes " + q(small), log), 2);  // --strokes without --cornsweet
  EXPECT_NE(slurp(log).find("--cornsweet"), std::string::npos) << slurp(log);
}

}  // namespace
}  // namespace surf2d
