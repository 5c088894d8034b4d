// Corners of the outline on the command line (issue 11): `--corners ANGLE`
// on render / refine / check / convert / edit, `surf2d edit --corner V,S`,
// their errors (exit 2 for usage, naming the option), and the pictures: a
// square split into two triangles renders as a square with --corners and
// with its diagonal's corners cut off without.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "edits/mesh_file.h"
#include "gradmesh/png.h"
#include "halfedge/io.h"
#include "tests/apps/run.h"

namespace surf2d::test {
namespace {

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// The unit square as two triangles split by the diagonal 0-2 (valence 3 at
/// vertices 0 and 2), all red.
fs::path write_square(const ScratchDir& dir) {
  const fs::path p = dir / "square.gmesh.json";
  std::ofstream(p) << R"({"format": "surf2d-gradient-mesh", "version": 1, "vertices": [
    {"xy": [0, 0], "rgb": "#ff0000"}, {"xy": [1, 0], "rgb": "#ff0000"},
    {"xy": [1, 1], "rgb": "#ff0000"}, {"xy": [0, 1], "rgb": "#ff0000"}],
    "faces": [[0, 1, 2], [0, 2, 3]]})";
  return p;
}

/// Coverage (alpha) of the pixel at mesh point (x, y) of a 200 x 200 render of [-0.25, 1.25]^2.
float alpha_at(const Image& img, double x, double y) {
  const int col = static_cast<int>((x + 0.25) / 1.5 * img.width), row = static_cast<int>((y + 0.25) / 1.5 * img.height);
  return img.pixel(col, row)[3];
}

}  // namespace

TEST(CornersCli, RenderKeepsTheCornersOfASplitSquare) {
  ScratchDir dir;
  const fs::path sq = write_square(dir);
  for (const char* scheme : {"ternary", "catmull-clark"}) {
    const std::string common = " --view -0.25,-0.25,1.25,1.25 -W 200 -H 200 --scheme " + std::string(scheme);
    RunResult r = run_surf2d("render " + quote(sq) + " -o " + quote(dir / "plain.png") + common, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    r = run_surf2d("render " + quote(sq) + " -o " + quote(dir / "corners.png") + common + " --corners 135", dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const Image plain = read_png(dir / "plain.png"), corners = read_png(dir / "corners.png");
    // Near the valence-3 corners (0, 0) and (1, 1): cut off without, covered with --corners.
    for (const auto& [x, y] : {std::pair{0.02, 0.02}, std::pair{0.98, 0.98}}) {
      EXPECT_LT(alpha_at(plain, x, y), 0.5f) << scheme << " at " << x << ", " << y;
      EXPECT_GT(alpha_at(corners, x, y), 0.99f) << scheme << " at " << x << ", " << y;
    }
    // The valence-2 corners are corners either way; outside the square stays empty.
    EXPECT_GT(alpha_at(plain, 0.98, 0.02), 0.99f) << scheme;
    EXPECT_GT(alpha_at(corners, 0.02, 0.98), 0.99f) << scheme;
    EXPECT_EQ(alpha_at(corners, -0.03, 0.5), 0.f) << scheme;
    EXPECT_EQ(alpha_at(corners, 0.5, 1.03), 0.f) << scheme;
  }
}

TEST(CornersCli, ConvertStoresTheCornersAndRefuseslossyFormats) {
  ScratchDir dir;
  const fs::path sq = write_square(dir);
  RunResult r = run_surf2d("convert " + quote(sq) + " " + quote(dir / "c.gmesh.json") + " --corners 100", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Mesh m = read_mesh(dir / "c.gmesh.json");
  EXPECT_EQ(m.corners.size(), 4u);
  for (int v = 0; v < 4; ++v) EXPECT_EQ(m.vertex_sharpness(v), kInfiniteSharpness);
  // check reports them
  r = run_surf2d("check " + quote(dir / "c.gmesh.json"), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "corners: 4 sharp, 0 semi-sharp vertices")) << r.out;
  // 0: valence 2 only
  r = run_surf2d("convert " + quote(sq) + " " + quote(dir / "v2.gmesh.json") + " --corners 0", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_mesh(dir / "v2.gmesh.json").corners.size(), 2u);
  // OBJ cannot store them: refused unless --lossy
  r = run_surf2d("convert " + quote(dir / "c.gmesh.json") + " " + quote(dir / "c.obj"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "4 corner sharpnesses")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "c.obj"));
  // refine writes the refined mesh (which carries no corner sharpness)
  r = run_surf2d("refine " + quote(sq) + " -o " + quote(dir / "r.gmesh.json") + " -l 2 --corners 135 --limit", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Mesh refined = read_mesh(dir / "r.gmesh.json");
  EXPECT_EQ(refined.positions[0].x, 0.0);  // the control corner's descendant sits on the corner
  EXPECT_EQ(refined.positions[0].y, 0.0);
}

TEST(CornersCli, BadAnglesAreUsageErrors) {
  ScratchDir dir;
  const fs::path sq = write_square(dir);
  for (const char* bad : {"abc", "-5", "400", "nan", "1x"}) {
    const RunResult r = run_surf2d("render " + quote(sq) + " -o " + quote(dir / "x.png") + " --corners " + bad, dir);
    EXPECT_EQ(r.code, 2) << bad << "\n" << r.err;
    EXPECT_TRUE(has(r.err, "--corners")) << r.err;
    EXPECT_TRUE(has(r.err, "0 to 360 degrees")) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(CornersCli, EditSetsAndClearsACorner) {
  ScratchDir dir;
  const fs::path sq = write_square(dir);
  RunResult r = run_surf2d("edit " + quote(sq) + " -o " + quote(dir / "e.gmesh.json") + " --corner 0,inf --corner 2,0.5", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "2 corner vertex(es)")) << r.out;
  Mesh m = read_mesh(dir / "e.gmesh.json");
  EXPECT_EQ(m.vertex_sharpness(0), kInfiniteSharpness);
  EXPECT_EQ(m.vertex_sharpness(2), 0.5);
  // the last value of a vertex counts; 0 removes it
  r = run_surf2d("edit " + quote(dir / "e.gmesh.json") + " -o " + quote(dir / "f.gmesh.json") +
                     " --corner 2,3 --corner 2,0 --corner 0,1.5",
                 dir);
  ASSERT_EQ(r.code, 0) << r.err;
  m = read_mesh(dir / "f.gmesh.json");
  EXPECT_EQ(m.corners.size(), 1u);
  EXPECT_EQ(m.vertex_sharpness(0), 1.5);
  // with a vertex edit in the same call: both are stored
  r = run_surf2d("edit " + quote(sq) + " -o " + quote(dir / "g.gmesh.json") +
                     " --corner 0,inf --level 1 --vertex 5 --move 0.01,0",
                 dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const MeshWithEdits g = read_mesh_with_edits(dir / "g.gmesh.json");
  EXPECT_EQ(g.mesh.vertex_sharpness(0), kInfiniteSharpness);
  EXPECT_EQ(g.edits.size(), 1);
  // bad values: usage errors naming the option, nothing written
  for (const char* bad : {"0", "0,-1", "0,abc", "9,inf", "1.5,inf", "0,1,2", "x,1", "0,nan"}) {
    r = run_surf2d("edit " + quote(sq) + " -o " + quote(dir / "bad.gmesh.json") + " --corner " + bad, dir);
    EXPECT_EQ(r.code, 2) << bad << "\n" << r.err;
    EXPECT_TRUE(has(r.err, "--corner")) << bad << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "bad.gmesh.json"));
  r = run_surf2d("edit " + quote(sq) + " -o " + quote(dir / "bad.obj") + " --corner 0,inf", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "save as *.gmesh.json")) << r.err;
}

}  // namespace surf2d::test
