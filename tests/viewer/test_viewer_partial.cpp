// Local updates of the viewer under xvfb-run (Mesa llvmpipe): edits at levels
// 1-3 upload only the changed vertices and redraw only their rectangle of the
// cached picture. The picture after those partial redraws must equal the one
// a fresh open of the saved file draws in full (pixel for pixel), match the
// CPU rendering (PSNR >= 35 dB), and an undo must give back exactly the
// picture before the edit. Also: the scheme selector and the close prompt.
#include <gtest/gtest.h>

#include <iostream>

#include "edits/evaluator.h"
#include "edits/mesh_file.h"
#include "gradmesh/png.h"
#include "gradmesh/render.h"
#include "tests/viewer/viewer_test_util.h"

namespace surf2d {
namespace {

using namespace viewer_test;
const fs::path kGrid = fs::path(SURF2D_SOURCE_DIR) / "examples" / "grid.gmesh.json";

fs::path temp_dir(const std::string& name) {
  const auto dir = fs::path(SURF2D_BINARY_DIR) / "test_viewer_partial_tmp" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

int view(const fs::path& script, const fs::path& log) {
  return run_viewer("--script " + q(script), log, SURF2D_VIEW_EXE, SURF2D_XVFB_RUN);
}

std::string str(const fs::path& p) { return p.string(); }

// The CPU rendering composited over the viewer's background, as the cache shows it.
Image cpu_over_background(const fs::path& file, const LoggedShot& shot) {
  const MeshWithEdits m = read_mesh_with_edits(file);
  RefineOptions o;
  o.levels = 3;
  o.limit = true;
  const Image cpu = render_refined(refine(m.mesh, m.edits, o), shot.view, shot.width, shot.height);
  Image out(cpu.width, cpu.height);
  const float bg[3] = {0.18f, 0.18f, 0.2f};
  for (int r = 0; r < cpu.height; ++r)
    for (int c = 0; c < cpu.width; ++c) {
      const auto s = cpu.at(c, r);
      float* d = out.pixel(c, r);
      for (int k = 0; k < 3; ++k) d[k] = s[k] * s[3] + bg[k] * (1 - s[3]);
      d[3] = 1;
    }
  return out;
}

TEST(ViewerPartial, PartialRedrawsEqualAFreshFullRedraw) {
  const fs::path dir = temp_dir("partial");
  const fs::path s0 = dir / "level0.gmesh.json", s1 = dir / "overlays.gmesh.json", s2 = dir / "plain.gmesh.json";
  const fs::path a_lvl0 = dir / "a_lvl0.png", b_lvl0 = dir / "b_lvl0.png";
  const fs::path a_over = dir / "a_over.png", a_plain = dir / "a_plain.png", b_over = dir / "b_over.png",
                 b_plain = dir / "b_plain.png", u0 = dir / "u0.png", u1 = dir / "u1.png", u2 = dir / "u2.png";
  const std::string partial = R"({"action": "expect", "redraw": "partial"},)";
  std::ostringstream a;
  a << R"([{"action": "open", "path": ")" << str(kGrid) << R"("},
  {"action": "wait", "frames": 2},
  {"action": "set_level", "level": 1}, {"action": "select", "vertex": 30}, {"action": "wait", "frames": 1},
  {"action": "move", "delta": [3, -2]},)"
    << partial << R"(
  {"action": "set_color", "color": "#ff4000"},)"
    << partial << R"(
  {"action": "set_level", "level": 2}, {"action": "select", "vertex": 60}, {"action": "wait", "frames": 1},
  {"action": "set_color", "color": "#ffffff", "mode": "pin"},)"
    << partial << R"(
  {"action": "select", "vertex": 12}, {"action": "wait", "frames": 1},
  {"action": "move", "delta": [6, -4]},)"
    << partial << R"(
  {"action": "set_level", "level": 3}, {"action": "select", "vertex": 400}, {"action": "wait", "frames": 1},
  {"action": "set_color", "color": "#20ff40", "mode": "pin"},)"
    << partial << R"(
  {"action": "move", "delta": [-1.5, 2]},)"
    << partial << R"(
  {"action": "set_level", "level": 0}, {"action": "wait", "frames": 1},
  {"action": "set_weight", "from": 12, "to": 7, "d": 0.9},)"
    << partial << R"(
  {"action": "screenshot", "path": ")" << str(a_lvl0) << R"(", "cache": true},
  {"action": "save", "path": ")" << str(s0) << R"("},
  {"action": "set_level", "level": 2}, {"action": "select", "vertex": 61}, {"action": "wait", "frames": 1},
  {"action": "set_color", "color": "#2040ff"},)"
    << partial << R"(
  {"action": "screenshot", "path": ")"
    << str(a_over) << R"(", "cache": true},
  {"action": "save", "path": ")"
    << str(s1) << R"("},
  {"action": "show", "wireframe": false, "folds": false, "weights": false}, {"action": "wait", "frames": 1},
  {"action": "select", "level": 3, "vertex": 700}, {"action": "wait", "frames": 1},
  {"action": "set_color", "color": "#ffe000", "mode": "pin"},)"
    << partial << R"(
  {"action": "select", "level": 1, "vertex": 40},
  {"action": "move", "delta": [-2, 3]},)"
    << partial << R"(
  {"action": "screenshot", "path": ")"
    << str(a_plain) << R"(", "cache": true},
  {"action": "save", "path": ")"
    << str(s2) << R"("},
  {"action": "screenshot", "path": ")"
    << str(u0) << R"(", "cache": true},
  {"action": "select", "level": 2, "vertex": 100},
  {"action": "move", "delta": [4, 4]},)"
    << partial << R"(
  {"action": "screenshot", "path": ")"
    << str(u1) << R"(", "cache": true},
  {"action": "undo"},)"
    << partial << R"(
  {"action": "screenshot", "path": ")"
    << str(u2) << R"(", "cache": true},
  {"action": "expect", "no_error": true, "dirty": false},
  {"action": "quit", "discard": true}])";
  write(dir / "a.json", a.str());
  const int code = view(dir / "a.json", dir / "a.log");
  const std::string log_a = slurp(dir / "a.log");
  ASSERT_EQ(code, 0) << log_a;

  // Fresh opens of the saved files: one full redraw each, same window and view.
  std::ostringstream b0, b1, b2;
  b0 << R"([{"action": "open", "path": ")" << str(s0) << R"("},
  {"action": "set_level", "level": 0}, {"action": "wait", "frames": 2},
  {"action": "screenshot", "path": ")" << str(b_lvl0) << R"(", "cache": true}, {"action": "quit"}])";
  write(dir / "b0.json", b0.str());
  ASSERT_EQ(view(dir / "b0.json", dir / "b0.log"), 0) << slurp(dir / "b0.log");
  b1 << R"([{"action": "open", "path": ")" << str(s1) << R"("},
  {"action": "set_level", "level": 2}, {"action": "select", "vertex": 61}, {"action": "wait", "frames": 2},
  {"action": "screenshot", "path": ")"
     << str(b_over) << R"(", "cache": true}, {"action": "quit"}])";
  b2 << R"([{"action": "open", "path": ")" << str(s2) << R"("},
  {"action": "show", "wireframe": false, "folds": false, "weights": false}, {"action": "wait", "frames": 2},
  {"action": "screenshot", "path": ")"
     << str(b_plain) << R"(", "cache": true}, {"action": "quit"}])";
  write(dir / "b1.json", b1.str());
  write(dir / "b2.json", b2.str());
  ASSERT_EQ(view(dir / "b1.json", dir / "b1.log"), 0) << slurp(dir / "b1.log");
  ASSERT_EQ(view(dir / "b2.json", dir / "b2.log"), 0) << slurp(dir / "b2.log");

  // At level 0 with its weight handles, after a weight change: identical pixels.
  const Image a0 = read_png(a_lvl0), b0i = read_png(b_lvl0);
  EXPECT_EQ(differing_pixels(a0, b0i), 0) << "PSNR " << psnr(a0, b0i) << " dB";
  // With overlays (wireframe, markers, folds) and without: identical pixels.
  const Image ao = read_png(a_over), bo = read_png(b_over), ap = read_png(a_plain), bp = read_png(b_plain);
  EXPECT_EQ(differing_pixels(ao, bo), 0) << "PSNR " << psnr(ao, bo) << " dB";
  EXPECT_GE(psnr(ao, bo), 50.0);
  EXPECT_EQ(differing_pixels(ap, bp), 0) << "PSNR " << psnr(ap, bp) << " dB";
  EXPECT_GE(psnr(ap, bp), 50.0);
  // The edits are visible: the two saved states differ on screen.
  EXPECT_GT(differing_pixels(ao, ap), 1000);

  // ...and the CPU rendering of the saved file at the same view and size.
  const LoggedShot shot = logged_shot(log_a, a_plain);
  ASSERT_TRUE(shot.found) << log_a;
  ASSERT_EQ(shot.width, ap.width);
  const Image cpu = cpu_over_background(s2, shot);
  const double match = psnr(ap, cpu);
  std::cout << "partial-update picture vs CPU render: " << match << " dB\n";
  EXPECT_GE(match, 35.0);

  // Undo gives back the picture before the edit, exactly.
  const Image i0 = read_png(u0), i1 = read_png(u1), i2 = read_png(u2);
  EXPECT_EQ(differing_pixels(i0, ap), 0);
  EXPECT_GT(differing_pixels(i0, i1), 100);
  EXPECT_EQ(differing_pixels(i0, i2), 0) << "PSNR " << psnr(i0, i2) << " dB";
}

TEST(ViewerPartial, SchemeSelection) {
  const fs::path dir = temp_dir("scheme");
  std::ostringstream s;
  s << R"([{"action": "open", "path": ")" << str(kGrid) << R"("},
  {"action": "select", "level": 2, "vertex": 60},
  {"action": "set_color", "color": "#ffffff", "mode": "pin"},
  {"action": "expect", "scheme": "ternary", "problems": 0, "edits": 1},
  {"action": "set_scheme", "scheme": "binary"},
  {"action": "expect", "scheme": "binary", "problems": 1, "edits": 1},
  {"action": "set_scheme", "scheme": "catmull-clark"},
  {"action": "expect", "scheme": "catmull-clark", "problems": 1, "levels": 3},
  {"action": "set_scheme", "scheme": "ternary"},
  {"action": "expect", "scheme": "ternary", "problems": 0, "edits": 1, "no_error": true},
  {"action": "set_scheme", "scheme": "loop"},
  {"action": "expect", "error_contains": "scheme must be"},
  {"action": "quit", "discard": true}])";
  write(dir / "s.json", s.str());
  const int code = view(dir / "s.json", dir / "s.log");
  const std::string log = slurp(dir / "s.log");
  ASSERT_EQ(code, 0) << log;
  EXPECT_NE(log.find("numbered for the ternary scheme"), std::string::npos) << log;
}

// A close request (the window manager's close button) with unsaved changes
// opens the prompt and the viewer keeps running until it is answered.
TEST(ViewerPartial, ClosePromptWaitsForAnAnswer) {
  const fs::path dir = temp_dir("close");
  const std::string original = slurp(kGrid);
  const fs::path saved = dir / "save.gmesh.json", discarded = dir / "discard.gmesh.json",
                 clean = dir / "clean.gmesh.json";
  write(saved, original);
  write(discarded, original);
  write(clean, original);
  // Actions after the answer must not run: this one would fail the run.
  const std::string never = R"({"action": "expect", "edits": 999})";
  auto script = [&](const fs::path& file, const std::string& answer) {
    std::ostringstream s;
    s << R"([{"action": "open", "path": ")" << str(file) << R"("},
    {"action": "select", "level": 1, "vertex": 30},
    {"action": "move", "delta": [2, 1]},
    {"action": "expect", "dirty": true, "close_prompt": false},
    {"action": "request_close"},
    {"action": "wait", "frames": 5},
    {"action": "expect", "close_prompt": true, "dirty": true},
    {"action": "answer_close", "answer": "cancel"},
    {"action": "wait", "frames": 3},
    {"action": "expect", "close_prompt": false, "dirty": true, "edits": 1},
    {"action": "request_close"},
    {"action": "wait", "frames": 2},
    {"action": "expect", "close_prompt": true},
    {"action": "answer_close", "answer": ")"
      << answer << R"("},
    )" << never
      << "]";
    return s.str();
  };
  write(dir / "save.json", script(saved, "save"));
  write(dir / "discard.json", script(discarded, "discard"));
  ASSERT_EQ(view(dir / "save.json", dir / "save.log"), 0) << slurp(dir / "save.log");
  ASSERT_EQ(view(dir / "discard.json", dir / "discard.log"), 0) << slurp(dir / "discard.log");
  // "save" wrote the edit (and left no temporary file); "discard" wrote nothing.
  const MeshWithEdits m = read_mesh_with_edits(saved);
  EXPECT_EQ(m.edits.size(), 1);
  EXPECT_NE(m.edits.find(1, 30), nullptr);
  EXPECT_EQ(slurp(discarded), original);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir))
    files += e.path().extension() != ".json" && e.path().extension() != ".log";
  EXPECT_EQ(files, 0) << "temporary files left behind";
  // Without unsaved changes a close request quits at once.
  std::ostringstream s;
  s << R"([{"action": "open", "path": ")" << str(clean) << R"("}, {"action": "request_close"}, )" << never << "]";
  write(dir / "clean.json", s.str());
  EXPECT_EQ(view(dir / "clean.json", dir / "clean.log"), 0) << slurp(dir / "clean.log");
  // An answer without a prompt is an error, and the viewer goes on.
  write(dir / "noprompt.json", R"([{"action": "answer_close", "answer": "save"},
    {"action": "expect", "error_contains": "no close prompt is open"}, {"action": "quit"}])");
  EXPECT_EQ(view(dir / "noprompt.json", dir / "noprompt.log"), 0) << slurp(dir / "noprompt.log");
}

}  // namespace
}  // namespace surf2d
