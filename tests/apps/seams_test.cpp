// The seams between the commands (issue 11): a file of another surf2d kind is
// named with the command that takes it; `surf2d offset`'s control meshes
// render coloured by height; usage messages in the user's terms; `surf2d
// view` passes its arguments on untouched; the 0/1/2 exit convention.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "core/color.h"
#include "gradmesh/png.h"
#include "halfedge/io.h"
#include "offset/control_mesh.h"
#include "tests/apps/run.h"

namespace surf2d::test {
namespace {

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

fs::path drawing(const std::string& name) {
  return fs::path(SURF2D_SOURCE_DIR) / "examples" / "curves" / (name + ".json");
}

// ---- a file of another kind -------------------------------------------------

TEST(Seams, MeshCommandsNameADrawingAndTheCommandThatTakesIt) {
  ScratchDir dir;
  const std::string d = quote(drawing("minimal"));
  for (const std::string& cmd : {"render " + d + " -o " + quote(dir / "x.png"), "check " + d,
                                 "convert " + d + " " + quote(dir / "x.obj"), "refine " + d + " -o " + quote(dir / "r.json")}) {
    const RunResult r = run_surf2d(cmd, dir);
    EXPECT_EQ(r.code, 1) << cmd << "\n" << r.err;
    EXPECT_TRUE(has(r.err, "surf2d: error: ")) << r.err;
    EXPECT_TRUE(has(r.err, "is a surf2d drawing")) << cmd << "\n" << r.err;
    EXPECT_TRUE(has(r.err, "surf2d offset")) << cmd << "\n" << r.err;
    EXPECT_FALSE(has(r.err, "unknown key")) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  EXPECT_FALSE(fs::exists(dir / "x.obj"));
}

TEST(Seams, CheckOfControlMeshesNamesRenderAndView) {
  ScratchDir dir;
  for (const char* ext : {"gmesh.json", "obj", "ply"}) {
    const fs::path cm = dir / (std::string("cm.") + ext);
    ASSERT_EQ(run_surf2d("offset " + quote(drawing("fig4_18_junction")) + " -o " + quote(cm), dir).code, 0);
    const RunResult r = run_surf2d("check " + quote(cm), dir);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_TRUE(has(r.err, "is a surf2d control-mesh file")) << r.err;
    EXPECT_TRUE(has(r.err, "surf2d render")) << r.err;
    EXPECT_TRUE(has(r.err, "surf2d view")) << r.err;
    EXPECT_FALSE(has(r.err, "no vertex colours")) << r.err;
    EXPECT_FALSE(has(r.err, "newer surf2d")) << r.err;
  }
}

TEST(Seams, OffsetNamesAGradientMeshAndAnImage) {
  ScratchDir dir;
  RunResult r = run_surf2d("offset " + quote(example("grid")) + " -o " + quote(dir / "m.obj"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "is a surf2d gradient mesh, not a drawing")) << r.err;
  EXPECT_TRUE(has(r.err, "surf2d render")) << r.err;
  ASSERT_EQ(run_surf2d("render " + quote(example("grid")) + " -o " + quote(dir / "g.png") + " -W 32", dir).code, 0);
  fs::copy_file(dir / "g.png", dir / "g.json");
  r = run_surf2d("offset " + quote(dir / "g.json") + " -o " + quote(dir / "m.obj"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "is a PNG image")) << r.err;
}

TEST(Seams, AnImageGivenAsAMeshIsNamed) {
  ScratchDir dir;
  ASSERT_EQ(run_surf2d("render " + quote(example("grid")) + " -o " + quote(dir / "g.png") + " -W 32", dir).code, 0);
  RunResult r = run_surf2d("check " + quote(dir / "g.png"), dir);  // unknown extension
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "g.png is a PNG image, not a gradient mesh")) << r.err;
  fs::copy_file(dir / "g.png", dir / "g.obj");  // a known extension, other content
  r = run_surf2d("render " + quote(dir / "g.obj") + " -o " + quote(dir / "x.png"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "is a PNG image")) << r.err;
}

TEST(Seams, TheMeshReaderNamesTheFormatOfAnotherSurf2dFile) {
  const std::string text = R"({"format": "surf2d-control-meshes", "version": 1, "meshes": []})";
  try {
    parse_mesh_string(text, FileFormat::Json, "cm.json");
    FAIL() << "accepted";
  } catch (const ParseError& e) {
    EXPECT_TRUE(has(e.what(), "\"surf2d-control-meshes\" file, not a \"surf2d-gradient-mesh\"")) << e.what();
    EXPECT_FALSE(has(e.what(), "unknown key")) << e.what();
  }
}

// ---- control meshes drawn coloured by height --------------------------------

/// The height of a pixel: the t whose offset::height_colour is nearest to
/// its colour, and that distance.
std::pair<double, double> height_of(const float* p) {
  double best = 0, dist = 1e9;
  for (int i = 0; i <= 2000; ++i) {
    const Color3 c = offset::height_color(i / 2000.0);
    const double d = std::max({std::abs(c[0] - p[0]), std::abs(c[1] - p[1]), std::abs(c[2] - p[2])});
    if (d < dist) dist = d, best = i / 2000.0;
  }
  return {best, dist};
}

/// One quad [0, 10] x [0, 4] with height 0 on the left edge and 20 on the
/// right: every covered pixel shows a colour of the ramp, the height rises
/// from left to right, from 0 (first column) to 20 (last), and by symmetry
/// is half way at the centre.
TEST(Seams, RenderOfControlMeshesShowsTheHeightAtEveryPixel) {
  ScratchDir dir;
  write_text(dir / "quad.gmesh.json", R"({"format": "surf2d-control-meshes", "version": 1, "meshes": [
    {"name": "q", "rows": 4, "vertices": [[0, 0, 0], [10, 0, 20], [10, 4, 20], [0, 4, 0]],
     "faces": [[0, 1, 2, 3]]}]})");
  for (const std::string scheme : {"ternary", "catmull-clark"}) {
    const RunResult r = run_surf2d("render " + quote(dir / "quad.gmesh.json") + " -o " + quote(dir / "q.png") +
                                       " --view 0,0,10,4 -W 100 -H 40 --16bit --scheme " + scheme,
                                   dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(has(r.err, "coloured by height from 0")) << r.err;
    EXPECT_TRUE(has(r.err, "to 20")) << r.err;
    const Image img = read_png(dir / "q.png");
    ASSERT_EQ(img.width, 100);
    for (int row = 2; row < img.height - 2; ++row) {
      double last = -1;
      for (int col = 0; col < img.width; ++col) {
        const float* p = img.pixel(col, row);
        ASSERT_EQ(p[3], 1.0f) << scheme << " pixel " << col << "," << row;  // the quad covers the view
        const auto [t, off_ramp] = height_of(p);
        ASSERT_LT(off_ramp, 1.5 / 255) << scheme << " pixel " << col << "," << row << " is not on the ramp";
        EXPECT_GE(t, last - 0.002) << scheme << " pixel " << col << "," << row << ": the height falls";
        last = t;
        if (col == 0) EXPECT_LT(t, 0.01) << scheme;
        if (col == img.width - 1) EXPECT_GT(t, 0.99) << scheme;
      }
      const double centre = (height_of(img.pixel(49, row)).first + height_of(img.pixel(50, row)).first) / 2;
      EXPECT_NEAR(centre, 0.5, 0.01) << scheme << " row " << row;
    }
  }
}

TEST(Seams, OffsetOutputRendersTheSameFromJsonObjAndPly) {
  ScratchDir dir;
  std::vector<Image> images;
  for (const char* ext : {"gmesh.json", "obj", "ply"}) {
    const fs::path cm = dir / (std::string("cm.") + ext);
    ASSERT_EQ(run_surf2d("offset " + quote(drawing("fig4_18_junction")) + " -o " + quote(cm), dir).code, 0);
    const fs::path png = dir / (std::string("cm_") + ext + ".png");
    const RunResult r = run_surf2d("render " + quote(cm) + " -o " + quote(png) + " -W 200", dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(has(r.err, "control mesh(es) of `surf2d offset`")) << r.err;
    images.push_back(read_png(png));
  }
  // Covered pixels, and the colours on the ramp's two ends: the curves'
  // height (yellow) and the outer rows' 0 (dark violet).
  int covered = 0, top = 0, bottom = 0;
  const Image& a = images[0];
  for (int row = 0; row < a.height; ++row)
    for (int col = 0; col < a.width; ++col) {
      const float* p = a.pixel(col, row);
      if (p[3] < 1) continue;
      ++covered;
      if (p[0] > 0.8 && p[1] > 0.8 && p[2] < 0.3) ++top;
      if (p[0] < 0.35 && p[1] < 0.15 && p[2] > 0.25) ++bottom;
    }
  EXPECT_GT(covered, 1000);
  EXPECT_GT(top, 10);
  EXPECT_GT(bottom, 10);
  for (size_t k = 1; k < images.size(); ++k) {
    ASSERT_EQ(images[k].width, a.width);
    ASSERT_EQ(images[k].height, a.height);
    double worst = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) worst = std::max(worst, std::abs(double(a.pixels[i]) - images[k].pixels[i]));
    EXPECT_LE(worst, 1.5 / 255) << "format " << k;
  }
}

TEST(Seams, MalformedControlMeshesAreRefusedWithTheLine) {
  ScratchDir dir;
  write_text(dir / "bad.obj", "# surf2d control meshes: v x y z (z = height); one o group per mesh\no a\nv 0 0 1\nv 1 0 1\n"
                              "v 1 1 0\nf 1 2 9\n");
  RunResult r = run_surf2d("render " + quote(dir / "bad.obj") + " -o " + quote(dir / "x.png"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "bad.obj:6:")) << r.err;
  EXPECT_TRUE(has(r.err, "vertex 9 is not one of mesh \"a\"")) << r.err;
  write_text(dir / "bad.gmesh.json", R"({"format": "surf2d-control-meshes", "version": 1, "meshes": [
    {"vertices": [[0, 0, 0], [1, 0, "x"], [1, 1, 0]], "faces": [[0, 1, 2]]}]})");
  r = run_surf2d("render " + quote(dir / "bad.gmesh.json") + " -o " + quote(dir / "x.png"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "bad.gmesh.json:2: meshes[0].vertices[1]: expected three finite numbers")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

// ---- usage ------------------------------------------------------------------

TEST(Seams, AnUnknownCommandIsNamedWithTheList) {
  ScratchDir dir;
  const RunResult r = run_surf2d("rendr x.json", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "surf2d: error: unknown command 'rendr' (commands: ")) << r.err;
  EXPECT_TRUE(has(r.err, "render")) << r.err;
  EXPECT_FALSE(has(r.err, "montage")) << "a hidden helper: " << r.err;
}

TEST(Seams, NumbersAndNamesInOptionsSayWhatIsWrong) {
  ScratchDir dir;
  const std::string in = quote(example("grid")), out = quote(dir / "x.png");
  RunResult r = run_surf2d("render " + in + " -o " + out + " --levels abc", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "'abc' is not a whole number (expected 0 to 12)")) << r.err;
  r = run_surf2d("render " + in + " -o " + out + " --levels 13", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "'13' is out of range (expected 0 to 12)")) << r.err;
  r = run_surf2d("render " + in + " -o " + out + " -W 1.5", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "'1.5' is not a whole number")) << r.err;
  // names in any case, as the file formats accept them
  r = run_surf2d("render " + in + " -o " + out + " --space LAB --scheme Ternary -W 40", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  r = run_surf2d("render " + in + " -o " + out + " --space XYZ", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "'XYZ' is not one of lab, srgb, linear")) << r.err;
}

TEST(Seams, AWarningNamesItsFileOnce) {
  ScratchDir dir;
  // an unused vertex 4: validation removes it with a warning
  write_text(dir / "hole.gmesh.json", R"({"format": "surf2d-gradient-mesh", "version": 1, "vertices": [
    {"xy": [0, 0], "rgb": "#ff0000"}, {"xy": [1, 0], "rgb": "#00ff00"}, {"xy": [1, 1], "rgb": "#0000ff"},
    {"xy": [0, 1], "rgb": "#ffffff"}, {"xy": [5, 5], "rgb": "#000000"}], "faces": [[0, 1, 2, 3]]})");
  const RunResult r = run_surf2d("check " + quote(dir / "hole.gmesh.json"), dir);
  const std::string name = (dir / "hole.gmesh.json").string();
  ASSERT_TRUE(has(r.err, "unused")) << r.err;
  EXPECT_FALSE(has(r.err, name + ": " + name)) << r.err;
}

// ---- options and readers ------------------------------------------------------

TEST(Seams, WeightsAreJudgedInTheirFinalStateWhateverTheOrder) {
  ScratchDir dir;
  const std::string in = quote(example("grid"));
  // grid: vertices 0 and 1 share an edge; 1.6 + 0.3 <= 2 in the end
  const RunResult a = run_surf2d("edit " + in + " -o " + quote(dir / "a.gmesh.json") + " --weight 0,1,1.6 --weight 1,0,0.3", dir);
  const RunResult b = run_surf2d("edit " + in + " -o " + quote(dir / "b.gmesh.json") + " --weight 1,0,0.3 --weight 0,1,1.6", dir);
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(slurp(dir / "a.gmesh.json"), slurp(dir / "b.gmesh.json"));
  // 1.6 + 0.5 > 2: refused in either order, naming both values
  for (const std::string order : {" --weight 0,1,1.6 --weight 1,0,0.5", " --weight 1,0,0.5 --weight 0,1,1.6"}) {
    const RunResult r = run_surf2d("edit " + in + " -o " + quote(dir / "c.gmesh.json") + order, dir);
    EXPECT_EQ(r.code, 2) << order << r.err;
    EXPECT_TRUE(has(r.err, "exceeds d_ab + d_ba <= 2")) << r.err;
    EXPECT_FALSE(fs::exists(dir / "c.gmesh.json"));
  }
  // the same halfedge twice: the last value counts
  const RunResult t = run_surf2d("edit " + in + " -o " + quote(dir / "t.gmesh.json") + " --weight 0,1,1.9 --weight 0,1,0.5", dir);
  EXPECT_EQ(t.code, 0) << t.err;
}

TEST(Seams, CheckWarnsOncePerFoldingWeightPair) {
  ScratchDir dir;
  write_text(dir / "fold.gmesh.json", R"({"format": "surf2d-gradient-mesh", "version": 1, "vertices": [
    {"xy": [0, 0], "rgb": "#ff0000"}, {"xy": [1, 0], "rgb": "#00ff00"}, {"xy": [1, 1], "rgb": "#0000ff"},
    {"xy": [0, 1], "rgb": "#ffffff"}], "faces": [[0, 1, 2, 3]],
    "weights": [{"from": 0, "to": 1, "d": 1.5}, {"from": 1, "to": 0, "d": 1.5}]})");
  const RunResult r = run_surf2d("check " + quote(dir / "fold.gmesh.json") + " --no-folds", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  size_t count = 0;
  for (size_t at = r.err.find("folds the colour surface"); at != std::string::npos;
       at = r.err.find("folds the colour surface", at + 1))
    ++count;
  EXPECT_EQ(count, 1u) << r.err;
  EXPECT_TRUE(has(r.out, "valid, with warnings")) << r.out;
}

TEST(Seams, WidthAndHeightOfAnotherAspectLetterboxOrWarn) {
  ScratchDir dir;
  const std::string in = quote(example("grid"));  // a square mesh
  RunResult r = run_surf2d("render " + in + " -o " + quote(dir / "wide.png") + " -W 200 -H 100", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const Image wide = read_png(dir / "wide.png");
  ASSERT_EQ(wide.width, 200);
  ASSERT_EQ(wide.height, 100);
  // letterboxed: the square mesh fills a centred square, the sides are empty
  EXPECT_EQ(wide.pixel(5, 50)[3], 0.0f);
  EXPECT_EQ(wide.pixel(194, 50)[3], 0.0f);
  EXPECT_EQ(wide.pixel(100, 50)[3], 1.0f);
  int covered_columns = 0;
  for (int col = 0; col < 200; ++col) covered_columns += wide.pixel(col, 50)[3] > 0.5f;
  EXPECT_NEAR(covered_columns, 100 / 1.1, 3);  // (the default view has a 5 % margin on each side)
  // an explicit view of another aspect: stretched as asked, with a warning
  r = run_surf2d("render " + in + " -o " + quote(dir / "s.png") + " -W 200 -H 100 --view 0,0,100,100", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "stretched 2x horizontally")) << r.err;
}

TEST(Seams, OffColorsOfZerosAndOnesFollowTheFile) {
  Warnings w;
  // among 0..1 float lines, "1 0 0" is red, with a warning
  Mesh m = parse_mesh_string("COFF\n3 1 0\n0 0 0 0.5 0.5 0.5\n1 0 0 1 0 0\n0 1 0 0.2 0.4 0.6\n3 0 1 2\n",
                             FileFormat::Off, "mixed.off", &w);
  EXPECT_EQ(m.colors[1], (Color3{1, 0, 0}));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(has(w[0], "mixed.off:4: a colour of integers 0 and 1")) << w[0];
  // only such lines: 0..255 by OFF's rule, with a warning
  w.clear();
  m = parse_mesh_string("COFF\n3 1 0\n0 0 0 1 0 0\n1 0 0 0 1 0\n0 1 0 0 0 1\n3 0 1 2\n", FileFormat::Off, "ones.off", &w);
  EXPECT_NEAR(m.colors[0][0], 1 / 255.0, 1e-7);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(has(w[0], "read as 0..255")) << w[0];
  // true 0..255 files: no warning
  w.clear();
  m = parse_mesh_string("COFF\n3 1 0\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 1\n3 0 1 2\n", FileFormat::Off, "b.off", &w);
  EXPECT_EQ(m.colors[0], (Color3{1, 0, 0}));
  EXPECT_TRUE(w.empty());
}

TEST(Seams, PlyReadsUshortColorsAndMeshLabsDiffuseNames) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n";
  Mesh m = parse_mesh_string(head + "property ushort red\nproperty ushort green\nproperty ushort blue\n"
                                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                    "0 0 65535 0 0\n1 0 0 65535 0\n0 1 0 0 32768\n3 0 1 2\n",
                             FileFormat::Ply, "u16.ply");
  EXPECT_EQ(m.colors[0], (Color3{1, 0, 0}));
  EXPECT_NEAR(m.colors[2][2], 32768 / 65535.0, 1e-7);
  m = parse_mesh_string(head + "property uchar diffuse_red\nproperty uchar diffuse_green\nproperty uchar diffuse_blue\n"
                               "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                               "0 0 255 0 0\n1 0 0 255 0\n0 1 0 0 255\n3 0 1 2\n",
                        FileFormat::Ply, "meshlab.ply");
  EXPECT_EQ(m.colors[1], (Color3{0, 1, 0}));
}

// ---- pipelines ------------------------------------------------------------------

TEST(Seams, MeshesAndPngsGoThroughPipes) {
  ScratchDir dir;
  const std::string exe = quote(SURF2D_EXE);
  // OBJ file -> convert to stdout (native JSON) -> render from stdin to stdout
  ASSERT_EQ(run_surf2d("convert " + quote(example("flower")) + " " + quote(dir / "f.obj") + " --lossy", dir).code, 0);
  ASSERT_EQ(run_surf2d("render " + quote(dir / "f.obj") + " -o " + quote(dir / "file.png") + " -W 80", dir).code, 0);
  const std::string cmd = exe + " convert " + quote(dir / "f.obj") + " - | " + exe + " render - -o - -W 80 > " +
                          quote(dir / "pipe.png") + " 2> " + quote(dir / "err.txt");
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir / "err.txt");
  EXPECT_EQ(slurp(dir / "pipe.png"), slurp(dir / "file.png"));
  // an OBJ on stdin (the format from the content), refined to stdout
  const std::string refine = exe + " refine - -o - -l 1 < " + quote(dir / "f.obj") + " > " + quote(dir / "r.json") +
                             " 2> " + quote(dir / "err.txt");
  ASSERT_EQ(std::system(refine.c_str()), 0) << slurp(dir / "err.txt");
  EXPECT_TRUE(has(slurp(dir / "r.json"), "\"surf2d-gradient-mesh\"")) << "stdout carries only the mesh";
  EXPECT_TRUE(has(slurp(dir / "err.txt"), "-: level 1")) << "the summary moves to stderr: " << slurp(dir / "err.txt");
  // offset's control meshes on stdin render too; errors name <stdin>
  const std::string bad = exe + " check - < " + quote(drawing("minimal")) + " 2> " + quote(dir / "err.txt");
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_TRUE(has(slurp(dir / "err.txt"), "<stdin> is a surf2d drawing")) << slurp(dir / "err.txt");
}

// ---- y up and planes of 3D tools ----------------------------------------------

TEST(Seams, AMeshInTheGroundPlaneOfAYUpToolIsRead) {
  ScratchDir dir;
  // Blender's default OBJ export of a plane: y up, the plane lies in y = 0.
  write_text(dir / "plane.obj", "v -1 0 1 1 0 0\nv 1 0 1 0 1 0\nv 1 0 -1 0 0 1\nv -1 0 -1 1 1 1\nf 1 2 3 4\n");
  const RunResult r = run_surf2d("check " + quote(dir / "plane.obj"), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "lies in the plane y = 0")) << r.err;
  EXPECT_TRUE(has(r.err, "read as 2D (x, z)")) << r.err;
  EXPECT_TRUE(has(r.out, "vertices 4, edges 4")) << r.out;
  EXPECT_TRUE(has(r.out, "bounds: [-1, 1] x [-1, 1]")) << r.out;
  // not a plane at all: refused with the line
  write_text(dir / "bent.obj", "v 0 0 0 1 0 0\nv 1 0 1 0 1 0\nv 1 1 0 0 0 1\nf 1 2 3\n");
  const RunResult b = run_surf2d("check " + quote(dir / "bent.obj"), dir);
  EXPECT_EQ(b.code, 1);
  EXPECT_TRUE(has(b.err, "bent.obj:2: vertex 2 has z = 1 but vertex 1 has z = 0")) << b.err;
  EXPECT_TRUE(has(b.err, "plane x = c or y = c")) << b.err;
}

TEST(Seams, YUpMirrorsTheInputSoThePictureIsUpright) {
  ScratchDir dir;
  Mesh mesh = read_mesh(example("grid"));
  write_mesh(mesh, dir / "down.obj");
  for (Vec2& p : mesh.positions) p.y = -p.y;
  write_mesh(mesh, dir / "up.obj");
  ASSERT_EQ(run_surf2d("render " + quote(dir / "down.obj") + " -o " + quote(dir / "down.png") + " -W 64", dir).code, 0);
  const RunResult r = run_surf2d("render " + quote(dir / "up.obj") + " --y-up -o " + quote(dir / "up.png") + " -W 64", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(dir / "down.png"), slurp(dir / "up.png"));
  // without --y-up it is upside down (a different picture)
  ASSERT_EQ(run_surf2d("render " + quote(dir / "up.obj") + " -o " + quote(dir / "flipped.png") + " -W 64", dir).code, 0);
  EXPECT_NE(slurp(dir / "down.png"), slurp(dir / "flipped.png"));
  // convert --y-up writes the upright (y-down) mesh
  ASSERT_EQ(run_surf2d("convert " + quote(dir / "up.obj") + " " + quote(dir / "fixed.obj") + " --y-up", dir).code, 0);
  EXPECT_EQ(slurp(dir / "fixed.obj"), slurp(dir / "down.obj"));
}

// ---- progress on stderr -------------------------------------------------------

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::string line;
  for (char c : text) {
    if (c == '\n') out.push_back(line), line.clear();
    else line += c;
  }
  if (!line.empty()) out.push_back(line);
  return out;
}

TEST(Seams, LongWorkShowsItsStagesAsLinesWhenStderrIsNoTerminal) {
  ScratchDir dir;
  const std::string in = quote(example("flower"));
  const RunResult r = run_surf2d_env("SURF2D_PROGRESS=auto SURF2D_PROGRESS_DELAY=0",
                                    "render " + in + " -o " + quote(dir / "p.png") + " -W 600", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  // (stderr is a file here: plain lines, no escape sequences)
  EXPECT_FALSE(has(r.err, "\033")) << r.err;
  bool preparing = false, refining = false, rasterising = false, png = false, final_line = false;
  int last = -1;
  std::string stage;
  for (const std::string& line : lines_of(r.err)) {
    ASSERT_EQ(line.rfind("surf2d render: ", 0), 0u) << line;
    const size_t pct = line.find('%');
    ASSERT_NE(pct, std::string::npos) << line;
    const int value = std::stoi(line.substr(15, pct - 15));
    EXPECT_GE(value, 0);
    EXPECT_LE(value, 100);
    const std::string now = line.substr(pct + 1, line.find(',', pct) - pct - 1);
    if (now != stage) stage = now, last = -1;
    EXPECT_GT(value, last) << "percentages rise within a stage: " << line;  // (each 10 % once)
    last = value;
    preparing = preparing || has(line, "preparing");
    refining = refining || has(line, "refining");
    rasterising = rasterising || has(line, "rasterising");
    png = png || has(line, "encoding the PNG");
    final_line = final_line || (value == 100 && has(line, " s"));
  }
  EXPECT_TRUE(preparing && refining && rasterising && png) << r.err;
  EXPECT_TRUE(final_line) << r.err;
  // The picture does not depend on the display.
  const RunResult q = run_surf2d_env("SURF2D_PROGRESS=auto SURF2D_PROGRESS_DELAY=0",
                                    "render " + in + " -o " + quote(dir / "q.png") + " -W 600 -q", dir);
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_TRUE(q.err.empty()) << q.err;
  EXPECT_EQ(slurp(dir / "p.png"), slurp(dir / "q.png"));
}

TEST(Seams, OnATerminalTheProgressIsOneBarRedrawnInPlace) {
  ScratchDir dir;
  const RunResult r = run_surf2d_env("SURF2D_PROGRESS=bar SURF2D_PROGRESS_DELAY=0",
                                     "refine " + quote(example("flower")) + " -l 4 -o " + quote(dir / "r.gmesh.json"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "\r\033[Ksurf2d refine: [")) << r.err;
  EXPECT_TRUE(has(r.err, "refining 4 levels")) << r.err;
  EXPECT_TRUE(has(r.err, "] 100%")) << r.err;
  // one final line: everything else was redrawn over
  EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
  // -q (refine's own "no summary") silences it too
  const RunResult q = run_surf2d_env("SURF2D_PROGRESS=bar SURF2D_PROGRESS_DELAY=0",
                                     "refine " + quote(example("flower")) + " -l 4 -q -o " + quote(dir / "r.gmesh.json"), dir);
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_TRUE(q.err.empty()) << q.err;
}

TEST(Seams, OffsetShowsItsSteps) {
  ScratchDir dir;
  const fs::path drawing = fs::path(SURF2D_SOURCE_DIR) / "examples" / "curves" / "fig4_17_folds.json";
  for (const char* solution : {"1", "2"}) {
    SCOPED_TRACE(solution);
    const RunResult r = run_surf2d_env("SURF2D_PROGRESS=lines SURF2D_PROGRESS_DELAY=0",
                                       "offset " + quote(drawing) + " --solution " + solution + " -o " +
                                           quote(dir / "m.obj"),
                                       dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(has(r.err, "surf2d offset: 0% preparing 2 curve(s)")) << r.err;
    EXPECT_TRUE(has(r.err, " columns")) << r.err;
    EXPECT_TRUE(has(r.err, std::string(solution) == "1" ? "settling crossing rays" : "merging particles")) << r.err;
    EXPECT_TRUE(has(r.err, "for folds")) << r.err;
    EXPECT_TRUE(has(r.err, "surf2d offset: 100%, ")) << r.err;  // the final line
    const RunResult q = run_surf2d_env("SURF2D_PROGRESS=lines SURF2D_PROGRESS_DELAY=0",
                                       "offset " + quote(drawing) + " --solution " + solution + " -q -o " +
                                           quote(dir / "m.obj"),
                                       dir);
    ASSERT_EQ(q.code, 0) << q.err;
    EXPECT_FALSE(has(q.err, "columns")) << q.err;
  }
}

TEST(Seams, AShortJobPrintsNoProgress) {
  ScratchDir dir;
  // the default delay (1 s) is far longer than a 16-pixel render
  const RunResult r = run_surf2d_env("SURF2D_PROGRESS=lines", "render " + quote(example("grid")) + " -o " +
                                                                   quote(dir / "p.png") + " -W 16 --levels 1", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

// ---- surf2d view passes everything on ----------------------------------------

#ifdef SURF2D_HAVE_VIEWER
TEST(Seams, ViewPassesScriptWithASpaceAndKeepsTheExitConvention) {
  ScratchDir dir;
  // The script is read before any window opens: a missing one is bad input.
  RunResult r = run_surf2d("view " + quote(example("grid")) + " --script " + quote(dir / "missing.json"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "surf2d-view: error: ")) << r.err;
  EXPECT_TRUE(has(r.err, "missing.json")) << r.err;
  EXPECT_FALSE(has(r.err, "required")) << r.err;
  r = run_surf2d("view --script " + quote(dir / "missing.json"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "missing.json")) << r.err;
  // usage errors: 2, with the prefix
  r = run_surf2d("view --frobnicate", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "surf2d-view: error: ")) << r.err;
  r = run_surf2d("view --levels abc", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "'abc' is not a whole number")) << r.err;
  // --help is the viewer's
  r = run_surf2d("view --help", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "--script")) << r.out;
}
#endif

}  // namespace
}  // namespace surf2d::test
