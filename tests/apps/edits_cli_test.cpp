// Multi-resolution edits through the command line: `surf2d render` and
// `surf2d refine` apply a file's edits, `check` says they are ignored, and
// `convert` keeps them in the native format.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "gradmesh/png.h"
#include "halfedge/io.h"
#include "tests/apps/run.h"

namespace surf2d::test {
namespace {

double colour_distance(const Color3& a, const Color3& b) {
  return std::fabs(a[0] - b[0]) + std::fabs(a[1] - b[1]) + std::fabs(a[2] - b[2]);
}

/// grid with a black pin at level 2 on the descendant of control vertex 6
/// (an interior vertex; the numbering keeps index 6 at every level).
fs::path make_pinned_grid(const ScratchDir& dir) {
  const fs::path edited = dir / "pinned.gmesh.json";
  const RunResult r = run_surf2d("edit " + quote(example("grid")) + " -o " + quote(edited) +
                                     " --level 2 --vertex 6 --color '#000000' --pin",
                                 dir);
  EXPECT_EQ(r.code, 0) << r.err;
  return edited;
}

TEST(Edits, RefineAppliesThePinAtTheLimit) {
  ScratchDir dir;
  const Mesh control = read_mesh(example("grid"));
  ASSERT_GT(colour_distance(control.colors[6], {0, 0, 0}), 0.3) << "pick a vertex that is not black already";
  const fs::path edited = make_pinned_grid(dir);
  const fs::path out = dir / "refined.gmesh.json", plain = dir / "plain.gmesh.json";
  RunResult r = run_surf2d("refine " + quote(edited) + " -o " + quote(out) + " --levels 3 --limit", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_surf2d("refine " + quote(example("grid")) + " -o " + quote(plain) + " --levels 3 --limit", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Mesh a = read_mesh(out), b = read_mesh(plain);
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  // Pin: the limit colour at the edited vertex is exactly the pinned colour.
  EXPECT_LT(colour_distance(a.colors[6], {0, 0, 0}), 1e-4);
  // Without the edit it is the control colour (Condition 1).
  EXPECT_LT(colour_distance(b.colors[6], control.colors[6]), 1e-3);
  // The edit is local: a far control vertex keeps its colour.
  EXPECT_LT(colour_distance(a.colors[24], b.colors[24]), 1e-6);
}

TEST(Edits, RenderShowsThePin) {
  ScratchDir dir;
  const Mesh control = read_mesh(example("grid"));
  const fs::path edited = make_pinned_grid(dir);
  // A view centred on control vertex 6, 1 mesh unit per pixel.
  const Vec2 p = control.positions[6];
  const std::string view = std::to_string(p.x - 20) + "," + std::to_string(p.y - 20) + "," +
                           std::to_string(p.x + 20) + "," + std::to_string(p.y + 20);
  const std::string opts = " --width 41 --height 41 --levels 4 --view " + view;
  ASSERT_EQ(run_surf2d("render " + quote(edited) + " -o " + quote(dir / "e.png") + opts, dir).code, 0);
  ASSERT_EQ(run_surf2d("render " + quote(example("grid")) + " -o " + quote(dir / "o.png") + opts, dir).code, 0);
  const Image e = read_png(dir / "e.png"), o = read_png(dir / "o.png");
  const auto pe = e.at(20, 20), po = o.at(20, 20);
  EXPECT_LT(colour_distance({pe[0], pe[1], pe[2]}, {0, 0, 0}), 0.05);
  EXPECT_LT(colour_distance({po[0], po[1], po[2]}, control.colors[6]), 0.05);
}

TEST(Edits, CheckWarnsAndConvertKeepsThem) {
  ScratchDir dir;
  const fs::path edited = make_pinned_grid(dir);
  RunResult r = run_surf2d("check " + quote(edited), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("ignored"), std::string::npos) << r.err;
  const fs::path copy = dir / "copy.gmesh.json";
  r = run_surf2d("convert " + quote(edited) + " " + quote(copy), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(copy), slurp(edited)) << "json -> json must keep the edits exactly";
  // OBJ cannot store them: refused unless the user says --lossy.
  r = run_surf2d("convert " + quote(edited) + " " + quote(dir / "x.obj"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("multi-resolution edit"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.obj"));
  r = run_surf2d("convert " + quote(edited) + " " + quote(dir / "x.obj") + " --lossy", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("multi-resolution edit"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace surf2d::test
