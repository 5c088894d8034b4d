// Colour seams (face-varying corner colours, issue 13) on the command line:
// `surf2d edit --seam / --corner-color / --fvar-interpolation`, `check`'s
// report, `render` (a colour step, no dark line, the coverage of the mesh
// without the seam), `refine` keeping the seams, `convert` refusing OBJ /
// PLY / OFF without --lossy, and the errors (exit 2, naming the option).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "gradmesh/png.h"
#include "halfedge/io.h"
#include "tests/apps/run.h"

namespace surf2d::test {
namespace {

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// 4 x 2 unit quads, red on the left (x <= 2) fading to orange on the right.
fs::path write_grid(const ScratchDir& dir) {
  const fs::path p = dir / "grid.gmesh.json";
  std::ofstream out(p);
  out << R"({"format": "surf2d-gradient-mesh", "version": 1, "vertices": [)";
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= 4; ++i)
      out << (i + j ? ", " : "") << "{\"xy\": [" << i << ", " << j << "], \"rgb\": \"" << (i < 3 ? "#ff0000" : "#ff8000")
          << "\"}";
  out << R"(], "faces": [)";
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) {
      const int v = j * 5 + i;
      out << (i + j ? ", " : "") << "[" << v << ", " << v + 1 << ", " << v + 6 << ", " << v + 5 << "]";
    }
  out << "]}";
  return p;
}

}  // namespace

TEST(FVarCli, SeamEditCheckRenderRefineConvert) {
  ScratchDir dir;
  const fs::path grid = write_grid(dir), seam = dir / "seam.gmesh.json";
  // The vertical line 2, 7, 12 walked upwards: its right side becomes blue.
  RunResult r = run_surf2d("edit " + quote(grid) + " -o " + quote(seam) + " --seam 2,7,12 --seam-color '#0000ff'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "4 corner colour(s) in the mesh (4 set along seams, interpolation corners_plus1)")) << r.out;
  const Mesh m = read_mesh(seam);
  ASSERT_EQ(m.corner_colors.corners.size(), 4u);
  for (const auto& [key, k] : m.corner_colors.corners) {
    EXPECT_EQ(m.positions[key.second].x, 2.0);       // corners on the line
    EXPECT_GE(key.first % 4, 2) << "face " << key.first;  // of faces right of it
    EXPECT_EQ(m.corner_colors.colors[k], (Color3{0, 0, 1}));
  }
  r = run_surf2d("check " + quote(seam), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "corner colours: 4 corners set, 1 in the table; 18 colour values at 15 vertices; seams: 2 edges, "
                         "3 vertices (interpolation corners_plus1)"))
      << r.out;
  // A mesh without corner colours reports as before (no such line).
  r = run_surf2d("check " + quote(grid), dir);
  EXPECT_FALSE(has(r.out, "corner colours")) << r.out;

  const std::string view = " --view -0.5,-0.5,4.5,2.5 -W 250 -H 150";
  r = run_surf2d("render " + quote(seam) + " -o " + quote(dir / "seam.png") + view, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_surf2d("render " + quote(grid) + " -o " + quote(dir / "grid.png") + view + " --levels 5", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image a = read_png(dir / "seam.png"), b = read_png(dir / "grid.png");
  const int col = 125;  // x = 2
  for (int row = 30; row < 120; row += 10) {
    EXPECT_GT(a.pixel(col + 3, row)[2], 0.9f) << row;  // blue right of the seam
    EXPECT_LT(a.pixel(col + 3, row)[0], 0.1f) << row;
    EXPECT_GT(a.pixel(col - 3, row)[0], 0.9f) << row;  // red left of it
    EXPECT_LT(a.pixel(col - 3, row)[2], 0.1f) << row;
    for (int c = col - 3; c <= col + 3; ++c) {
      EXPECT_EQ(a.pixel(c, row)[3], 1.0f) << c << ", " << row;  // fully covered: no crack
      EXPECT_GT(std::max(a.pixel(c, row)[0], a.pixel(c, row)[2]), 0.9f) << c << ", " << row;  // no dark line
    }
  }
  for (int row = 0; row < 150; ++row)
    for (int c = 0; c < 250; ++c) ASSERT_EQ(a.pixel(c, row)[3], b.pixel(c, row)[3]) << c << ", " << row;

  r = run_surf2d("refine " + quote(seam) + " -o " + quote(dir / "refined.gmesh.json") + " --levels 1 --scheme catmull-clark", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(read_mesh(dir / "refined.gmesh.json").has_corner_colors());

  r = run_surf2d("refine " + quote(seam) + " -o " + quote(dir / "refined.obj") + " --levels 1", dir);
  EXPECT_NE(r.code, 0);
  EXPECT_TRUE(has(r.err, "cannot store the colour seams")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "refined.obj"));
  r = run_surf2d("refine " + quote(seam) + " -o " + quote(dir / "refined.obj") + " --levels 1 --lossy", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "are dropped")) << r.err;

  r = run_surf2d("convert " + quote(seam) + " " + quote(dir / "seam.obj"), dir);
  EXPECT_NE(r.code, 0);
  EXPECT_TRUE(has(r.err, "4 corner colours (colour seams)")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "seam.obj"));
  r = run_surf2d("convert " + quote(seam) + " " + quote(dir / "seam.obj") + " --lossy", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "corner colours (colour seams)")) << r.err;
}

TEST(FVarCli, CornerColorAndModeEditsAndTheirErrors) {
  ScratchDir dir;
  const fs::path grid = write_grid(dir), out = dir / "out.gmesh.json";
  RunResult r = run_surf2d("edit " + quote(grid) + " -o " + quote(out) +
                               " --corner-color 1,2,#00ff00 --corner-color 2,2,#00ff00 --fvar-interpolation boundaries",
                           dir);
  ASSERT_EQ(r.code, 0) << r.err;
  Mesh m = read_mesh(out);
  EXPECT_EQ(m.corner_colors.interpolation, FVarInterpolation::Boundaries);
  ASSERT_EQ(m.corner_colors.colors.size(), 1u);  // one entry: the two corners share a value
  EXPECT_EQ(m.corner_colors.index(1, 2), 0);
  EXPECT_EQ(m.corner_colors.index(2, 2), 0);
  r = run_surf2d("edit " + quote(out) + " -o " + quote(out) + " --corner-color 1,2,vertex", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_mesh(out).corner_colors.index(1, 2), -1);

  r = run_surf2d("edit " + quote(grid) + " -o " + quote(dir / "x.gmesh.json") + " --corner-color 0,7,#00ff00", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "--corner-color 0,7,#00ff00: vertex 7 is not a corner of face 0 (its vertices: 0, 1, 6, 5)")) << r.err;
  r = run_surf2d("edit " + quote(grid) + " -o " + quote(dir / "x.gmesh.json") + " --corner-color 0,0,green", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "'green' is not a colour")) << r.err;
  r = run_surf2d("edit " + quote(grid) + " -o " + quote(dir / "x.gmesh.json") + " --seam 0,1", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "a boundary edge")) << r.err;
  r = run_surf2d("edit " + quote(grid) + " -o " + quote(dir / "x.obj") + " --corner-color 0,0,#00ff00", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "cannot store corner colours")) << r.err;
  // Colour edits and corner colours do not mix.
  r = run_surf2d("edit " + quote(out) + " -o " + quote(dir / "x.gmesh.json") + " --level 1 --vertex 3 --color '#ffffff'", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "--corner-color F,V,#rrggbb")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.gmesh.json"));
  // A bad file names its line and path.
  std::ofstream(dir / "bad.gmesh.json") << R"({"format": "surf2d-gradient-mesh", "version": 1,
"vertices": [{"xy": [0, 0], "rgb": "#f00"}, {"xy": [1, 0], "rgb": "#f00"}, {"xy": [0, 1], "rgb": "#f00"}],
"faces": [[0, 1, 2]],
"corner_colors": {"colors": ["#00f"],
  "corners": [{"face": 0, "vertex": 1, "color": 3}]}})";
  r = run_surf2d("render " + quote(dir / "bad.gmesh.json") + " -o " + quote(dir / "bad.png"), dir);
  EXPECT_NE(r.code, 0);
  EXPECT_TRUE(has(r.err, "bad.gmesh.json:5: corner_colors.corners[0].color: expected an index into \"colors\" (0..0), found 3"))
      << r.err;
}

}  // namespace surf2d::test
