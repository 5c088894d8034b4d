// The viewer under xvfb-run (Mesa llvmpipe): a script opens an example, makes
// edits, saves, takes a screenshot, then opens a corrupt file. The saved file
// must equal what `surf2d edit` writes for the same edits, the screenshot must
// match the CPU rendering of the saved file (PSNR >= 35 dB), and the corrupt
// file must give an error while the viewer keeps running.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <utility>

#include "edits/evaluator.h"
#include "edits/mesh_file.h"
#include "gradmesh/png.h"
#include "gradmesh/render.h"
#include "gradmesh/view.h"
#include "viewer_test_util.h"

namespace surf2d {
namespace {

namespace fs = std::filesystem;
const fs::path kGrid = fs::path(SURF2D_SOURCE_DIR) / "examples" / "grid.gmesh.json";

fs::path temp_dir() {
  const auto dir = fs::path(SURF2D_BINARY_DIR) / "test_viewer_script_tmp";
  fs::create_directories(dir);
  return dir;
}

using viewer_test::psnr;
using viewer_test::q;
using viewer_test::run;
using viewer_test::slurp;
using viewer_test::write;

int run_viewer(const std::string& args, const fs::path& log) {
  return viewer_test::run_viewer(args, log, SURF2D_VIEW_EXE, SURF2D_XVFB_RUN);
}

// The PSNR of a "fit" screenshot against the CPU rendering of `mesh` and of
// `without` (the same view, size and levels: 3, to the limit).
std::pair<double, double> shot_against(const fs::path& shot, const Mesh& mesh, const Mesh& without, Scheme scheme) {
  RefineOptions o;
  o.scheme = scheme;
  o.levels = 3;
  o.limit = true;
  const View view = default_view(mesh);
  const Image gpu = read_png(shot);
  const Image cpu = render_refined(refine(mesh, Edits{}, o), view, gpu.width, gpu.height);
  const Image plain = render_refined(refine(without, Edits{}, o), view, gpu.width, gpu.height);
  return {psnr(gpu, cpu), psnr(gpu, plain)};
}

TEST(ViewerScript, EditsSaveScreenshotAndSurviveACorruptFile) {
  const fs::path dir = temp_dir();
  const fs::path saved = dir / "viewer.gmesh.json", shot = dir / "viewer.png", corrupt = dir / "corrupt.gmesh.json";
  const fs::path cli = dir / "cli.gmesh.json", log = dir / "viewer.log", script = dir / "script.json";
  fs::remove(saved);
  fs::remove(shot);
  write(corrupt, "{\"format\": \"surf2d-gradient-mesh\", \"vertices\": [{\"xy\": [0, 0], \"rgb\": \"#zz\"}");
  std::ostringstream s;
  s << R"([{"action": "open", "path": ")" << kGrid.string() << R"("},
  {"action": "set_level", "level": 2},
  {"action": "select", "vertex": 60},
  {"action": "set_color", "color": "#ffffff", "mode": "pin"},
  {"action": "select", "vertex": 12},
  {"action": "move", "delta": [6, -4]},
  {"action": "set_color", "color": "#2040ff"},
  {"action": "select", "vertex": 200},
  {"action": "move", "delta": [1, 1]},
  {"action": "undo"},
  {"action": "undo"},
  {"action": "redo"},
  {"action": "set_weight", "from": 12, "to": 7, "d": 0.9},
  {"action": "set_weight", "from": 12, "to": 13, "d": 1.9},
  {"action": "expect", "error_contains": "d_ab + d_ba <= 2"},
  {"action": "expect", "edits": 2, "dirty": true},
  {"action": "save", "path": ")" << saved.string() << R"("},
  {"action": "expect", "dirty": false},
  {"action": "screenshot", "path": ")" << shot.string() << R"(", "width": 320, "view": "fit"},
  {"action": "open", "path": ")" << corrupt.string() << R"("},
  {"action": "expect", "error_contains": "corrupt.gmesh.json"},
  {"action": "expect", "edits": 2, "level": 2},
  {"action": "select", "vertex": 61},
  {"action": "move", "delta": [0.5, 0]},
  {"action": "expect", "edits": 3, "dirty": true},
  {"action": "quit", "discard": true}])";
  write(script, s.str());

  const int code = run_viewer("--script " + q(script), log);
  const std::string out = slurp(log);
  ASSERT_EQ(code, 0) << out;
  // The corrupt file was reported, with its name, and the script went on.
  EXPECT_NE(out.find("error: " + corrupt.string()), std::string::npos) << out;
  ASSERT_TRUE(fs::exists(saved)) << out;
  ASSERT_TRUE(fs::exists(shot)) << out;

  // The same edits with the command line give the same bytes.
  const std::string edit = std::string(SURF2D_EXE) + " edit -q ";
  ASSERT_EQ(run(edit + q(kGrid) + " -o " + q(cli) + " --level 2 --vertex 60 --color '#ffffff' --pin"), 0);
  ASSERT_EQ(run(edit + q(cli) + " -o " + q(cli) + " --level 2 --vertex 12 --move 6,-4"), 0);
  ASSERT_EQ(run(edit + q(cli) + " -o " + q(cli) + " --level 2 --vertex 12 --color '#2040ff'"), 0);
  ASSERT_EQ(run(edit + q(cli) + " -o " + q(cli) + " --weight 12,7,0.9"), 0);
  EXPECT_EQ(slurp(saved), slurp(cli));

  // The screenshot is the CPU rendering of the saved file (same view, size, levels).
  const MeshWithEdits file = read_mesh_with_edits(saved);
  ASSERT_EQ(file.edits.size(), 2);
  RefineOptions o;
  o.levels = 3;
  o.limit = true;
  const View view = default_view(file.mesh);
  const Image gpu = read_png(shot);
  const Image cpu = render_refined(refine(file.mesh, file.edits, o), view, gpu.width, gpu.height);
  const double match = psnr(gpu, cpu);
  std::cout << "screenshot vs CPU render: " << match << " dB\n";
  EXPECT_GE(match, 35.0);
  // ...and visibly not the rendering without the edits.
  const Image plain = render_refined(refine(file.mesh, Edits{}, o), view, gpu.width, gpu.height);
  EXPECT_GT(match, psnr(gpu, plain) + 3.0) << "edited " << match << " dB, unedited " << psnr(gpu, plain) << " dB";
}

// Colour seams (corner colours): the viewer draws the surface split along
// the seams, as the CPU renders it, and visibly not as the mesh without them.
TEST(ViewerScript, ShowsColourSeams) {
  const fs::path dir = temp_dir();
  const fs::path mesh = fs::path(SURF2D_SOURCE_DIR) / "examples" / "colour_seam.gmesh.json";
  const fs::path shot = dir / "seam_shot.png", script = dir / "seam.json", log = dir / "seam.log";
  write(script, R"([{"action": "open", "path": ")" + mesh.string() + R"("},
  {"action": "screenshot", "path": ")" + shot.string() + R"(", "width": 320, "view": "fit"},
  {"action": "quit"}])");
  ASSERT_EQ(run_viewer("--script " + q(script), log), 0) << slurp(log);
  const MeshWithEdits file = read_mesh_with_edits(mesh);
  ASSERT_TRUE(file.mesh.has_corner_colors());
  Mesh plain_mesh = file.mesh;
  plain_mesh.corner_colors = CornerColors{};
  const auto [match, without] = shot_against(shot, file.mesh, plain_mesh, Scheme::Ternary);
  std::cout << "seam screenshot vs CPU render: " << match << " dB (without the seam: " << without << " dB)\n";
  EXPECT_GE(match, 35.0);
  EXPECT_GT(match, without + 3.0);
}

// The corner control: set, mark the outline, undo/redo, refuse a bad value,
// save. The file equals what `surf2d edit --corner/--corners` writes, and the
// screenshot is the CPU rendering of it, visibly not the mesh without corners.
TEST(ViewerScript, SetsCornersAsTheCommandLineDoes) {
  const fs::path dir = temp_dir();
  const fs::path saved = dir / "corners.gmesh.json", cli = dir / "corners_cli.gmesh.json";
  const fs::path shot = dir / "corners.png", script = dir / "corners.json", log = dir / "corners.log";
  fs::remove(saved);
  write(script, R"([{"action": "open", "path": ")" + kGrid.string() + R"("},
  {"action": "set_scheme", "scheme": "catmull-clark"},
  {"action": "set_corner", "sharpness": 1},
  {"action": "expect", "error_contains": "no vertex is selected"},
  {"action": "select", "vertex": 7},
  {"action": "set_corner", "sharpness": 1},
  {"action": "expect", "error_contains": "select a vertex on level 0"},
  {"action": "set_level", "level": 0},
  {"action": "select", "vertex": 7},
  {"action": "set_corner", "sharpness": 2.5},
  {"action": "expect", "corners": 1, "dirty": true},
  {"action": "set_corner", "vertex": 2, "sharpness": "inf"},
  {"action": "mark_corners", "angle": 135},
  {"action": "expect", "corners": 6},
  {"action": "undo"},
  {"action": "expect", "corners": 2},
  {"action": "redo"},
  {"action": "set_corner", "vertex": 3, "sharpness": "sharp"},
  {"action": "expect", "error_contains": "a number >= 0 or \"inf\""},
  {"action": "set_corner", "vertex": 999, "sharpness": 1},
  {"action": "expect", "error_contains": "no vertex 999"},
  {"action": "expect", "corners": 6},
  {"action": "save", "path": ")" + saved.string() + R"("},
  {"action": "screenshot", "path": ")" + shot.string() + R"(", "width": 320, "view": "fit"},
  {"action": "quit"}])");
  ASSERT_EQ(run_viewer("--script " + q(script), log), 0) << slurp(log);
  ASSERT_TRUE(fs::exists(saved)) << slurp(log);

  const std::string edit = std::string(SURF2D_EXE) + " edit -q ";
  ASSERT_EQ(run(edit + q(kGrid) + " -o " + q(cli) + " --corner 7,2.5 --corner 2,inf"), 0);
  ASSERT_EQ(run(edit + q(cli) + " -o " + q(cli) + " --corners 135"), 0);
  EXPECT_EQ(slurp(saved), slurp(cli));

  const MeshWithEdits file = read_mesh_with_edits(saved);
  ASSERT_EQ(file.mesh.corners.size(), 6u);
  EXPECT_EQ(file.mesh.vertex_sharpness(7), 2.5);
  // (Catmull-Clark: on this uniform grid the ternary and binary steps'
  // vertices sit where the corners would keep them anyway.)
  Mesh plain_mesh = file.mesh;
  plain_mesh.corners.clear();
  const auto [match, without] = shot_against(shot, file.mesh, plain_mesh, Scheme::CatmullClark);
  std::cout << "corner screenshot vs CPU render: " << match << " dB (without the corners: " << without << " dB)\n";
  EXPECT_GE(match, 35.0);
  EXPECT_GT(match, without + 1.0);
}

TEST(ViewerScript, MalformedScriptIsBadInput) {
  const fs::path dir = temp_dir();
  write(dir / "bad_script.json", R"([{"action": "levitate"}])");
  const fs::path log = dir / "bad_script.log";
  EXPECT_EQ(run_viewer(q(dir / "bad_script.json").insert(0, "--script "), log), 1) << slurp(log);  // bad input
  EXPECT_NE(slurp(log).find("unknown action \"levitate\""), std::string::npos) << slurp(log);
}

TEST(ViewerScript, FailedExpectationFailsTheRun) {
  const fs::path dir = temp_dir();
  write(dir / "expect.json", R"([{"action": "expect", "error_contains": "something that never happened"},
                                 {"action": "quit"}])");
  const fs::path log = dir / "expect.log";
  EXPECT_EQ(run_viewer("--script " + q(dir / "expect.json"), log), 1) << slurp(log);
  // Exit 1 for the failed expectation, not for a display that did not start.
  EXPECT_NE(slurp(log).find("expected an error containing \"something that never happened\""), std::string::npos)
      << slurp(log);
}

TEST(ViewerScript, SurfViewStartsTheViewer) {
  const fs::path dir = temp_dir();
  write(dir / "quit.json", R"([{"action": "expect", "no_error": true, "edits": 0, "level": 1}, {"action": "quit"}])");
  // (an X authority file of ours, as viewer_test::run_viewer() gives)
  const fs::path auth = fs::temp_directory_path() / ("surf2d_xvfb_" + std::to_string(::getpid()) + "_view.xauth");
  viewer_test::write(auth, "");
  const int code = run(std::string(SURF2D_XVFB_RUN) + " -a -f " + q(auth) + " " + SURF2D_EXE + " view " + q(kGrid) +
                       " --script " + q(dir / "quit.json") + " > " + q(dir / "view.log") + " 2>&1");
  fs::remove(auth);
  EXPECT_EQ(code, 0) << slurp(dir / "view.log");
}

}  // namespace
}  // namespace surf2d
