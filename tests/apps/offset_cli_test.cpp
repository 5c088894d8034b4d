// `surf2d offset` through the binary: both solutions on the bundled drawings,
// one `o` group per control mesh in OBJ, a debug SVG, and bad drawings refused
// with exit 1 and a message naming the problem.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "tests/apps/run.h"

namespace surf2d::test {
namespace {

fs::path drawing(const std::string& name) { return fs::path(SURF2D_SOURCE_DIR) / "examples" / "curves" / name; }

int count_prefix(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.rfind(prefix, 0) == 0;
  return n;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

TEST(Offset, BothSolutionsWriteOneObjGroupPerMesh) {
  ScratchDir dir;
  for (const std::string solution : {"1", "2"}) {
    const fs::path obj = dir / ("s" + solution + ".obj"), svg = dir / ("s" + solution + ".svg");
    const RunResult r = run_surf2d("offset " + quote(drawing("minimal.json")) + " --solution " + solution +
                                       " --strict -o " + quote(obj) + " --svg " + quote(svg),
                                   dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string text = slurp(obj);
    // Two curves with both sides enabled: at least two control meshes, each
    // its own group, each with vertices and faces.
    EXPECT_GE(count_prefix(text, "o "), 2) << text.substr(0, 400);
    EXPECT_GT(count_prefix(text, "v "), 8);
    EXPECT_GT(count_prefix(text, "f "), 4);
    EXPECT_NE(slurp(svg).find("<svg"), std::string::npos);
  }
}

TEST(Offset, NamedFigureExamplesRun) {
  ScratchDir dir;
  for (const std::string name : {"fig4_05_narrow_regions.json", "fig4_10_corner_and_slit.json",
                                 "fig4_18_junction.json", "fig4_20_curve_ends.json"}) {
    const RunResult r = run_surf2d("offset " + quote(drawing(name)) + " --solution 1 --strict -o " +
                                       quote(dir / (name + ".obj")),
                                   dir);
    EXPECT_EQ(r.code, 0) << name << ": " << r.err;
  }
}

TEST(Offset, ANearlyStraightSampledEdgeIsMeshed) {
  // A Cornsweet drawing's straight edge whose points wobble by a few ulps
  // (119.5 / 119.49999999999994): CGAL's exact Voronoi vertex construction
  // divided by zero (SIGFPE, exit 136) under Solution 1.
  ScratchDir dir;
  const fs::path file = fs::path(SURF2D_SOURCE_DIR) / "fuzz" / "regressions" / "offset" /
                        "cgal-sigfpe-nearly-collinear-edge.json";
  for (const std::string options : {"--solution 1", "--solution 2", "--solution 1 --raster", "--solution 2 --raster"}) {
    const fs::path out = dir / "meshes.obj";
    const RunResult r = run_surf2d("offset " + quote(file) + " " + options + " --strict -o " + quote(out), dir);
    ASSERT_EQ(r.code, 0) << options << ": " << r.err;
    const std::string text = slurp(out);
    EXPECT_GE(count_prefix(text, "o "), 2) << options;  // both sides of the edge
    EXPECT_GT(count_prefix(text, "f "), 4) << options;
    EXPECT_EQ(text.find("nan"), std::string::npos) << options;
  }
}

TEST(Offset, StrictNeverReplacesTheOutputWithMeshesItRejects) {
  // fig4_17_folds folds under plain Solution 2 (--no-fix-folds): --strict
  // exits 1 and the previous meshes file survives untouched.
  ScratchDir dir;
  const fs::path obj = dir / "meshes.obj";
  write_text(obj, "previous meshes\n");
  RunResult r = run_surf2d("offset " + quote(drawing("fig4_17_folds.json")) +
                               " --solution 2 --no-fix-folds --strict -o " + quote(obj),
                           dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("surf2d: error: " + drawing("fig4_17_folds.json").string() +
                       ": the control meshes violate Condition 1 or 2"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--strict: " + obj.string() + " was not written (its previous version is kept)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(slurp(obj), "previous meshes\n");
  // The default (the fold fix on) satisfies the conditions: written, exit 0.
  r = run_surf2d("offset " + quote(drawing("fig4_17_folds.json")) + " --solution 2 --strict -o " + quote(obj), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("(Conditions 1 and 2 hold)"), std::string::npos) << r.out;
  EXPECT_NE(slurp(obj).find("\nv "), std::string::npos);
}

TEST(Offset, BadDrawingsAreBadInput) {
  ScratchDir dir;
  const fs::path crossing = dir / "crossing.json", empty = dir / "empty.json", negative = dir / "negative.json";
  write_text(crossing, "[[[0,0,5,5],[100,100,5,5]], [[0,100,5,5],[100,0,5,5]]]");
  write_text(empty, "[]");
  write_text(negative, "[[[0,0,-5,5],[100,0,5,5],[200,50,5,5]]]");
  for (const fs::path& bad : {crossing, empty, negative}) {
    const RunResult r = run_surf2d("offset " + quote(bad) + " -o " + quote(dir / "out.obj"), dir);
    EXPECT_EQ(r.code, 1) << bad << ": " << r.err;
    EXPECT_NE(r.err.find(bad.filename().string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.obj"));
  }
  const RunResult usage = run_surf2d("offset " + quote(drawing("minimal.json")) + " --solution 3 -o x.obj", dir);
  EXPECT_EQ(usage.code, 2) << usage.err;
}

}  // namespace
}  // namespace surf2d::test
