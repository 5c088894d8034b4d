// Bad input through the command line: malformed edits, absurd sizes, bad
// option values and unwritable outputs give exit 1 (input) or 2 (usage) with a
// message naming the file / element / option and what to do, and never leave
// a damaged output or a temporary file behind.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <string>
#include <vector>

#include "tests/apps/run.h"

namespace surf2d::test {
namespace {

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// The grid example with `tail` (e.g. `"edits": {...}`) added as top-level keys.
std::string grid_with(const std::string& tail) {
  std::string text = slurp(example("grid"));
  const size_t end = text.rfind('}');
  return text.substr(0, end) + ", " + tail + "}\n";
}

/// Names of the files in `dir` (no temporary files may stay behind).
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

bool has_temp_file(const fs::path& dir) {
  for (const std::string& n : listing(dir))
    if (n.find(".tmp") != std::string::npos) return true;
  return false;
}

struct BadEdits {
  const char* name;
  const char* edits;    // the value of "edits" or extra top-level keys
  const char* message;  // expected in stderr
};

TEST(Robust, MalformedEditsAreBadInputNamingTheElement) {
  const BadEdits cases[] = {
      {"dup_key", R"("edits": {"vertices": [{"level": 1, "vertex": 2, "level": 3, "move": [1, 1]}]})",
       "edits.vertices[0].level: duplicate key \"level\""},
      {"dup_edits", R"("edits": {"vertices": []}, "edits": {"vertices": [{"level": 1, "vertex": 2, "move": [1, 1]}]})",
       "edits: duplicate key \"edits\""},
      {"level_string", R"("edits": {"vertices": [{"level": "1", "vertex": 2, "move": [1, 1]}]})",
       "edits.vertices[0].level: expected a non-negative integer"},
      {"level_negative", R"("edits": {"vertices": [{"level": -1, "vertex": 2, "move": [1, 1]}]})",
       "edits.vertices[0].level: index -1 out of range"},
      {"vertex_fraction", R"("edits": {"vertices": [{"level": 1, "vertex": 2.5, "move": [1, 1]}]})",
       "edits.vertices[0].vertex: expected a non-negative integer"},
      {"move_huge", R"("edits": {"vertices": [{"level": 1, "vertex": 2, "move": [1e308, 0]}]})",
       "edits.vertices[0].move[0]: move 1e+308 is absurd"},
      {"offset_huge", R"("edits": {"vertices": [{"level": 1, "vertex": 2, "color_offset": [0, -1e300, 0]}]})",
       "edits.vertices[0].color_offset[1]: colour offset -1e+300 is absurd"},
      {"offset_short", R"("edits": {"vertices": [{"level": 1, "vertex": 2, "color_offset": [0, 1]}]})",
       "edits.vertices[0].color_offset: expected an array of three numbers"},
      {"pin_hex", R"("edits": {"vertices": [{"level": 1, "vertex": 2, "pin": "#ggg000"}]})",
       "edits.vertices[0].pin: malformed colour"},
      {"pin_range", R"("edits": {"vertices": [{"level": 1, "vertex": 2, "pin": [1, 1.5, 0]}]})",
       "edits.vertices[0].pin: colour component 1.5 outside [0, 1]"},
      {"unknown_mode", R"("edits": {"vertices": [{"level": 1, "vertex": 2, "mode": "pin"}]})",
       "edits.vertices[0].mode: unknown key"},
      {"unknown_scheme", R"("edits": {"scheme": "loop", "vertices": []})", "edits.scheme: unknown scheme"},
      {"both_colours", R"("edits": {"vertices": [{"level": 1, "vertex": 2, "pin": "#ffffff", "color_offset": [0, 0, 1]}]})",
       "has both \"color_offset\" and \"pin\""},
      {"second_target", R"("edits": {"vertices": [{"level": 1, "vertex": 2, "move": [1, 1]}, {"level": 1, "vertex": 2, "move": [2, 2]}]})",
       "edits.vertices[1]: a second edit of level 1 vertex 2"},
      {"not_object", R"("edits": [1, 2])", "edits: expected an object, found array"},
      {"nan_literal", R"("edits": {"vertices": [{"level": 1, "vertex": 2, "move": [NaN, 1]}]})", "invalid JSON"},
      {"mesh_dup_key", R"("color_space": "srgb")", "color_space: duplicate key \"color_space\""},
  };
  ScratchDir dir;
  for (const BadEdits& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path in = dir / (std::string(c.name) + ".gmesh.json");
    write_text(in, grid_with(c.edits));
    for (const std::string cmd : {"edit", "render", "refine", "convert", "check"}) {
      SCOPED_TRACE(cmd);
      const fs::path out = dir / (cmd == "render" ? "out.png" : "out.gmesh.json");
      std::string args = cmd + " " + quote(in);
      if (cmd == "edit") args += " -o " + quote(out) + " --level 1 --vertex 3 --move 1,1";
      if (cmd == "render" || cmd == "refine") args += " -o " + quote(out);
      if (cmd == "convert") args += " " + quote(out);
      const RunResult r = run_surf2d(args, dir);
      EXPECT_EQ(r.code, 1) << r.err;
      EXPECT_NE(r.err.find(in.string() + ":"), std::string::npos) << "names the file: " << r.err;
      EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
      EXPECT_FALSE(fs::exists(out)) << "no output for bad input";
    }
  }
  EXPECT_FALSE(has_temp_file(dir.path()));
}

TEST(Robust, TruncatedMeshFileIsBadInput) {
  ScratchDir dir;
  const std::string text = grid_with(R"("edits": {"vertices": [{"level": 1, "vertex": 2, "move": [1, 1]}]})");
  const fs::path in = dir / "cut.gmesh.json";
  write_text(in, text.substr(0, text.size() - 40));
  const RunResult r = run_surf2d("edit " + quote(in) + " -o " + quote(dir / "o.gmesh.json") +
                                     " --level 1 --vertex 3 --move 1,1", dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(in.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("invalid JSON"), std::string::npos) << r.err;
}

// What refine writes, every reader takes back (issue 10): refined nets can
// have faces of zero area (a weight of 0; a binary-scheme weight above 1, as
// the grid example's 1.2 at level 3, face 445; a folding control mesh, the
// fuzz finding fuzz/regressions/render/folding-quad-refines-to-a-zero-area-face.obj),
// which the readers once refused. They are read with a warning naming the
// faces; a mesh with no area at all is still refused.
TEST(Robust, RefinedMeshesWithZeroAreaFacesReadBack) {
  ScratchDir dir;
  const fs::path g3 = dir / "g3.obj";
  const RunResult r = run_surf2d("refine " + quote(example("grid")) + " --scheme binary -l 3 -q -o " + quote(g3), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const RunResult c = run_surf2d("check -q " + quote(g3), dir);
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.err.find("g3.obj: 4 faces (445, 597, 645, 653) have zero area"), std::string::npos) << c.err;
  EXPECT_EQ(run_surf2d("render -q -W 40 -H 40 " + quote(g3) + " -o " + quote(dir / "g3.png"), dir).code, 0);
  // check --scheme binary says why (its limit surface does not fold).
  const RunResult cb = run_surf2d("check -q --scheme binary " + quote(example("grid")), dir);
  EXPECT_EQ(cb.code, 0) << cb.err;
  EXPECT_NE(cb.out.find("binary scheme: 2 weights above 1"), std::string::npos) << cb.out;
  EXPECT_NE(cb.out.find("folds: 0 of"), std::string::npos) << cb.out;
  EXPECT_EQ(run_surf2d("check -q " + quote(example("grid")), dir).out.find("binary scheme"), std::string::npos);

  const fs::path fold = dir / "fold.obj";
  write_text(fold, "v 0 0 0 1 0 0\nv 1 5 0 0 1 0\nv 1 0 0 0 0 1\nv 0 1 0 1 1 0\nf 1 2 3 4\n");
  int degenerate = 0;
  for (const char* scheme : {"ternary", "binary", "catmull-clark"})
    for (const char* level : {"1", "2"})
      for (const char* ext : {".obj", ".ply", ".gmesh.json"}) {
        const fs::path out = dir / (std::string("fold-") + scheme + "-" + level + ext);
        const RunResult rf = run_surf2d("refine " + quote(fold) + " --scheme " + scheme + " -l " + level + " -q -o " +
                                            quote(out), dir);
        ASSERT_EQ(rf.code, 0) << out << "\n" << rf.err;
        const RunResult cf = run_surf2d("check -q -l 1 " + quote(out), dir);
        EXPECT_EQ(cf.code, 0) << out << "\n" << cf.err;
        degenerate += cf.err.find("zero area") != std::string::npos;
      }
  EXPECT_GT(degenerate, 0) << "the folding quad no longer refines to a degenerate face: the test lost its point";

  // Weights of 0 (valid): the ternary step puts each vertex's one-ring on it.
  std::string text = slurp(example("grid"));
  const size_t at = text.find("\"weights\"");
  ASSERT_NE(at, std::string::npos);
  text = text.substr(0, at) + R"("weights": [{"from": 12, "to": 13, "d": 0}, {"from": 12, "to": 7, "d": 0}]})" "\n";
  const fs::path zero = dir / "zero.gmesh.json", z1 = dir / "z1.ply";
  write_text(zero, text);
  ASSERT_EQ(run_surf2d("refine " + quote(zero) + " -l 1 -q -o " + quote(z1), dir).code, 0);
  const RunResult cz = run_surf2d("check -q -l 1 " + quote(z1), dir);
  EXPECT_EQ(cz.code, 0) << cz.err;
  EXPECT_NE(cz.err.find("zero area"), std::string::npos) << cz.err;

  // A mesh of nothing but zero-area faces is refused, naming the problem.
  const fs::path line = dir / "line.obj";
  write_text(line, "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 2 0 0 0 0 1\nf 1 2 3\n");
  const RunResult cl = run_surf2d("check " + quote(line), dir);
  EXPECT_EQ(cl.code, 1) << cl.err;
  EXPECT_NE(cl.err.find("line.obj: every face has zero area"), std::string::npos) << cl.err;
}

// An edit may move a vertex by up to 1e15 (edits_json.h), which takes a
// refined vertex of the grid past the readers' coordinate range of +-1e15:
// refine wrote that mesh, and no reader took it back. Now it refuses, names
// the vertex and writes nothing; a smaller move refines and reads back.
TEST(Robust, RefineWritesNoCoordinateTheReadersRefuse) {
  ScratchDir dir;
  const fs::path far = dir / "far.gmesh.json", near = dir / "near.gmesh.json";
  write_text(far, grid_with(R"("edits": {"vertices": [{"level": 1, "vertex": 4, "move": [1e15, 0]}]})"));
  write_text(near, grid_with(R"("edits": {"vertices": [{"level": 1, "vertex": 4, "move": [1e14, 0]}]})"));
  for (const char* out : {"r.obj", "r.ply", "r.gmesh.json"}) {
    const RunResult r = run_surf2d("refine " + quote(far) + " -l 2 -q -o " + quote(dir / out), dir);
    EXPECT_EQ(r.code, 1) << out << "\n" << r.err;
    EXPECT_NE(r.err.find("far.gmesh.json: refined vertex 4 of level 2 lies at (1000000000000360, 40)"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("nothing was written"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / out)) << out;
  }
  const RunResult ok = run_surf2d("refine " + quote(near) + " -l 2 -q -o " + quote(dir / "near.obj"), dir);
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(run_surf2d("check -q -l 1 " + quote(dir / "near.obj"), dir).code, 0);
}

TEST(Robust, EditsTooDeepToRefineAreRefusedWithTheEstimate) {
  ScratchDir dir;
  const fs::path deep = dir / "deep.gmesh.json", absurd = dir / "absurd.gmesh.json";
  write_text(deep, grid_with(R"("edits": {"vertices": [{"level": 12, "vertex": 3, "move": [1, 1]}]})"));
  write_text(absurd, grid_with(R"("edits": {"vertices": [{"level": 1000000, "vertex": 3, "move": [1, 1]}]})"));
  for (const std::string cmd : {"edit", "render"}) {
    SCOPED_TRACE(cmd);
    const std::string out = cmd == "edit" ? " -o " + quote(dir / "o.gmesh.json") + " --level 1 --vertex 3 --move 1,1"
                                          : " -o " + quote(dir / "o.png");
    RunResult r = run_surf2d(cmd + " " + quote(deep) + out, dir);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find(deep.string() + ": the edit of level 12 vertex 3"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("would have 604028929 vertices"), std::string::npos) << "the estimate: " << r.err;
    r = run_surf2d(cmd + " " + quote(absurd) + out, dir);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("level 1000000 vertex 3 lies deeper than level 12"), std::string::npos) << r.err;
  }
  // refine evaluates --levels only: the deeper edit is reported, not applied.
  const RunResult r = run_surf2d("refine " + quote(deep) + " -o " + quote(dir / "r.gmesh.json") + " --levels 2", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("edit of level 12 vertex 3: deeper than the evaluated levels"), std::string::npos) << r.err;
}

TEST(Robust, StaleEditsAreReportedAndKept) {
  ScratchDir dir;
  const fs::path in = dir / "stale.gmesh.json";
  write_text(in, grid_with(R"("edits": {"scheme": "ternary", "vertices": [{"level": 1, "vertex": 9999, "move": [1, 1]}]})"));
  RunResult r = run_surf2d("render " + quote(in) + " -o " + quote(dir / "s.png") + " --width 40", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("edit of level 1 vertex 9999: no such vertex (level 1 has 169 vertices"), std::string::npos)
      << r.err;
  // Numbered for another scheme.
  const fs::path other = dir / "other.gmesh.json";
  write_text(other, grid_with(R"("edits": {"scheme": "ternary", "vertices": [{"level": 1, "vertex": 5, "move": [1, 1]}]})"));
  r = run_surf2d("refine " + quote(other) + " -o " + quote(dir / "s.gmesh.json") + " --levels 1 --scheme binary", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("edit of level 1 vertex 5: numbered for the ternary scheme"), std::string::npos) << r.err;
  r = run_surf2d("convert " + quote(in) + " " + quote(dir / "copy.gmesh.json"), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(dir / "copy.gmesh.json").find("\"vertex\": 9999"), std::string::npos) << "kept in the file";
}

struct BadArgs {
  const char* args;  // after "edit GRID -o OUT"
  int code;
  std::string message;
};

TEST(Robust, EditOptionErrorsNameTheOption) {
  const BadArgs cases[] = {
      {"--level 1 --vertex -3 --move 1,1", 2, "--vertex: '-3' is out of range (expected 0 to 2147483647)"},
      {"--level 1 --vertex 9999 --move 1,1", 2, "--vertex 9999: level 1 of"},
      {"--level 13 --vertex 3 --move 1,1", 2, "--level: '13' is out of range (expected 0 to 12)"},
      {"--level 12 --vertex 3 --move 1,1", 2, "--level 12: 'surf2d edit " + example("grid").string() +
                                               "' would need about"},
      {"--level 12 --vertex 3 --move 1,1", 2, "the refinement to level 12, which would have 604028929 vertices"},
      {"--level 1 --vertex 3 --move 1e308,1", 2, "--move 1e308,1: 1e+308 is absurd"},
      {"--level 1 --vertex 3 --move nan,1", 2, "--move: 'nan' is not a finite number"},
      {"--level 1 --vertex 3 --color '#12345g'", 2, "--color: '#12345g' is not a colour"},
      {"--weight 0,6,1", 2, "--weight 0,6,1: weight (0, 6): not an edge of the control mesh"},
      {"--weight 0,1,2.1", 2, "is outside [0, 2]"},
      {"--weight 0,1,1.5 --weight 1,0,1.5", 2, "exceeds d_ab + d_ba <= 2"},
      {"--weight 1e12,1,1", 2, "--weight: 1e+12 is not a vertex index"},
      {"--weight 0,1", 2, "--weight: expected FROM,TO,d"},
  };
  ScratchDir dir;
  const fs::path out = dir / "out.gmesh.json";
  for (const BadArgs& c : cases) {
    SCOPED_TRACE(c.args);
    const RunResult r = run_surf2d("edit " + quote(example("grid")) + " -o " + quote(out) + " " + c.args, dir);
    EXPECT_EQ(r.code, c.code) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  // OBJ cannot hold the weight --weight sets: refused, not silently dropped.
  const RunResult r = run_surf2d("edit " + quote(example("grid")) + " -o " + quote(dir / "w.obj") + " --weight 0,1,1.1", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("cannot store the directional weights"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "w.obj"));
}

TEST(Robust, UnwritableOutputsKeepThePreviousFile) {
  ScratchDir dir;
  const std::string edit = " --level 1 --vertex 3 --move 1,1";
  const std::string grid = quote(example("grid"));
  // A missing directory.
  RunResult r = run_surf2d("edit " + grid + " -o " + quote(dir / "missing" / "o.gmesh.json") + edit, dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("the directory '" + (dir / "missing").string() + "' does not exist"), std::string::npos) << r.err;

  // A read-only directory holding a previous version: refused, the file intact.
  const fs::path ro = dir / "ro";
  fs::create_directory(ro);
  const fs::path prev = ro / "prev.gmesh.json";
  write_text(prev, "previous version\n");
  ASSERT_EQ(::chmod(ro.c_str(), 0555), 0);
  for (const std::string cmd : {"edit", "refine", "render", "convert"}) {
    SCOPED_TRACE(cmd);
    const fs::path target = cmd == "render" ? ro / "prev.png" : prev;
    std::string args = cmd + " " + grid + (cmd == "convert" ? " " : " -o ") + quote(target);
    if (cmd == "edit") args += edit;
    r = run_surf2d(args, dir);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("is not writable"), std::string::npos) << r.err;
  }
  r = run_surf2d("offset " + quote(fs::path(SURF2D_SOURCE_DIR) / "examples" / "curves" / "minimal.json") + " -o " +
                     quote(ro / "m.obj"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("is not writable"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(prev), "previous version\n");
  EXPECT_EQ(listing(ro).size(), 1u) << "no temporary or new files";
  ASSERT_EQ(::chmod(ro.c_str(), 0755), 0);

  // A read-only file is not replaced.
  ASSERT_EQ(::chmod(prev.c_str(), 0444), 0);
  r = run_surf2d("edit " + grid + " -o " + quote(prev) + edit, dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("read-only and is left untouched"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(prev), "previous version\n");
  // The output is a directory.
  r = run_surf2d("edit " + grid + " -o " + quote(ro) + edit, dir);
  EXPECT_NE(r.code, 0);
  EXPECT_TRUE(fs::is_directory(ro));
  EXPECT_FALSE(has_temp_file(ro));
  EXPECT_FALSE(has_temp_file(dir.path()));
}

TEST(Robust, EditInPlaceKeepsTheMeshAndAddsTheEdit) {
  ScratchDir dir;
  const fs::path f = dir / "same.gmesh.json";
  fs::copy_file(example("grid"), f);
  RunResult r = run_surf2d("edit " + quote(f) + " -o " + quote(f) + " --level 1 --vertex 3 --move 1,1", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_surf2d("edit " + quote(f) + " -o " + quote(f) + " --level 2 --vertex 5 --move 0,2 -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = slurp(f);
  EXPECT_NE(text.find(R"({"level": 1, "vertex": 3, "move": [1.0, 1.0]})"), std::string::npos) << text;
  EXPECT_NE(text.find(R"({"level": 2, "vertex": 5, "move": [0.0, 2.0]})"), std::string::npos) << text;
  r = run_surf2d("check " + quote(f), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(has_temp_file(dir.path()));
}

TEST(Robust, OffsetOptionAndOutputErrors) {
  ScratchDir dir;
  const std::string drawing = quote(fs::path(SURF2D_SOURCE_DIR) / "examples" / "curves" / "minimal.json");
  const fs::path out = dir / "m.obj";
  const BadArgs cases[] = {
      {"--raster --pixel nan", 2, "--pixel: 'nan' is not a finite number"},
      {"--solution 1 --threshold nan", 2, "--threshold: 'nan' is not a finite number"},
      {"--solution 1 --threshold inf", 2, "--threshold: 'inf' is not a finite number"},
      {"--max-angle nan", 2, "--max-angle: 'nan' is not a finite number"},
      {"--max-angle 0", 2, "--max-angle: '0' must be >= 1"},
      // 6.6e8 pixels (~10 GB) and 6.6e16 pixels: refused with the estimate, never attempted.
      {"--raster --pixel 0.01", 2, "would need a 28818 x 22818 raster"},
      {"--raster --pixel 1e-6", 2, "use --pixel 0.03"},
      {"--raster --pixel 1e6", 2, "coarser than"},
  };
  for (const BadArgs& c : cases) {
    SCOPED_TRACE(c.args);
    const RunResult r = run_surf2d("offset " + drawing + " -o " + quote(out) + " " + c.args, dir);
    EXPECT_EQ(r.code, c.code) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  // The raster that fits still runs.
  RunResult r = run_surf2d("offset " + drawing + " -o " + quote(out) + " --raster --pixel 0.5", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out));

  // Output (or --svg) into a missing directory: refused before any work, nothing written.
  const fs::path out2 = dir / "n.obj";
  r = run_surf2d("offset " + drawing + " -o " + quote(out2) + " --svg " + quote(dir / "nodir" / "x.svg"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("--svg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("does not exist; create it first"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out2));
  // A directory as the drawing.
  r = run_surf2d("offset " + quote(dir.path()) + " -o " + quote(out2), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
}

TEST(Robust, OffsetDrawingWithDuplicateKeysIsBadInput) {
  ScratchDir dir;
  const fs::path a = dir / "a.json", b = dir / "b.json";
  write_text(a, R"({"curves": [[[0,0,10,20],[40,5,10,20],[80,0,10,20]]], "curves": [[[0,0],[1,1]]]})");
  write_text(b, R"({"curves": [{"points": [[0,0,10,20],[40,5,10,20],[80,0,10,20]], "closed": true, "closed": false}]})");
  RunResult r = run_surf2d("offset " + quote(a) + " -o " + quote(dir / "a.obj"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(a.string() + ":1: column 65: $.curves: duplicate key \"curves\""), std::string::npos) << r.err;
  r = run_surf2d("offset " + quote(b) + " -o " + quote(dir / "b.obj"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("curves[0].closed: duplicate key \"closed\""), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "a.obj"));
}

}  // namespace
}  // namespace surf2d::test

namespace surf2d::test {
namespace {

TEST(Robust, OutputsThatWouldOverwriteAnInputAreRefused) {
  ScratchDir dir;
  const fs::path drawing = dir / "d.json", mesh = dir / "m.gmesh.json", obj = dir / "m.obj";
  fs::copy_file(fs::path(SURF2D_SOURCE_DIR) / "examples" / "curves" / "minimal.json", drawing);
  fs::copy_file(example("grid"), mesh);
  const std::string drawing_text = slurp(drawing), mesh_text = slurp(mesh);
  // The debug SVG on top of the meshes.
  RunResult r = run_surf2d("offset " + quote(drawing) + " -o " + quote(obj) + " --svg " + quote(dir / "." / "m.obj"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("the same file as -o"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(obj));
  // The meshes on top of the drawing.
  r = run_surf2d("offset " + quote(drawing) + " -o " + quote(drawing), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("would overwrite the drawing"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(drawing), drawing_text);
  // The refined mesh on top of its control mesh.
  r = run_surf2d("refine " + quote(mesh) + " -o " + quote(dir / "." / "m.gmesh.json"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("is the input"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(mesh), mesh_text);
}

}  // namespace
}  // namespace surf2d::test

namespace surf2d::test {
namespace {

TEST(Robust, ColorEditWithOffsetsOfAnotherSpaceIsBadInput) {
  ScratchDir dir;
  const fs::path in = dir / "srgb.gmesh.json", out = dir / "o.gmesh.json";
  write_text(in, grid_with(R"("edits": {"color_space": "srgb", "vertices": [{"level": 1, "vertex": 3, "color_offset": [0.1, 0, 0]}]})"));
  RunResult r = run_surf2d("render " + quote(in) + " -o " + quote(dir / "x.png") + " --width 30", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("colour offset given in srgb, working space is lab; not applied"), std::string::npos) << r.err;
  r = run_surf2d("edit " + quote(in) + " -o " + quote(out) + " --level 1 --vertex 4 --color '#ff0000'", dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(in.string() + ": edit of level 1 vertex 4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("make the two agree"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace surf2d::test
