// The interchange file kinds on the `surf2d` command line, in the seams'
// model (issue 11): a file of a kind surf2d does not read as a mesh is named
// with the command that takes it; SVG and the research tools' dialects come
// in on standard input; vector pages are letterboxed as PNGs are; long
// exports show their progress on stderr.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "gradmesh/png.h"
#include "tests/apps/run.h"

namespace surf2d::test {
namespace {

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

fs::path data(const std::string& name) { return fs::path(SURF2D_SOURCE_DIR) / "tests" / "interchange" / "data" / name; }

RunResult run_ok(const std::string& args, const ScratchDir& dir) {
  RunResult r = run_surf2d(args, dir);
  EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
  return r;
}

/// The bounding box of the pixels with coverage > 0.5: {x0, y0, x1, y1}.
std::vector<int> covered_box(const Image& img) {
  int x0 = img.width, y0 = img.height, x1 = -1, y1 = -1;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.pixel(x, y)[3] > 0.5f) x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  return {x0, y0, x1, y1};
}

TEST(InterchangeCli, PdfAndPostScriptGivenAsAMeshAreNamedWithTheCommandThatWritesThem) {
  ScratchDir dir;
  run_ok("convert " + quote(example("grid")) + " " + quote(dir / "g.pdf") + " -q", dir);
  run_ok("convert " + quote(example("grid")) + " " + quote(dir / "g.eps") + " -q", dir);
  fs::copy_file(dir / "g.pdf", dir / "g.obj");  // a known extension, other content
  for (const std::string& file : {"g.pdf", "g.eps", "g.obj"}) {
    const RunResult r = run_surf2d("check " + quote(dir / file), dir);
    EXPECT_EQ(r.code, 1) << file << "\n" << r.err;
    EXPECT_TRUE(has(r.err, file + " is a " + (file == "g.eps" ? "PostScript" : "PDF") + " file, not a gradient mesh"))
        << r.err;
    EXPECT_TRUE(has(r.err, "surf2d convert MESH OUT.pdf")) << r.err;
  }
}

TEST(InterchangeCli, OtherCommandsNameTheDialectsAndSvgMeshGradients) {
  ScratchDir dir;
  const struct {
    fs::path file;
    std::string kind;
  } cases[] = {{data("lieng_v3_grid.off"), "a gradient mesh in the OFF dialect of the Lieng et al. 2017 tool"},
               {data("fash_square.obj"), "a gradient mesh in the OBJ dialect of the FASH tool"},
               {data("features.svg"), "an SVG file with mesh gradients"}};
  for (const auto& c : cases) {
    const RunResult r = run_surf2d("offset " + quote(c.file) + " -o " + quote(dir / "m.obj"), dir);
    EXPECT_EQ(r.code, 1) << c.file << "\n" << r.err;
    EXPECT_TRUE(has(r.err, c.kind + ", not a drawing")) << r.err;
    EXPECT_TRUE(has(r.err, "surf2d render")) << r.err;
    EXPECT_TRUE(has(r.err, "surf2d convert")) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "m.obj"));
}

TEST(InterchangeCli, AnSvgWithoutMeshGradientsPointsAtShade) {
  ScratchDir dir;
  const fs::path drawing = fs::path(SURF2D_SOURCE_DIR) / "tests" / "shading" / "data" / "inkscape_cartoon.svg";
  for (const std::string& cmd : {"render " + quote(drawing) + " -o " + quote(dir / "x.png"), "check " + quote(drawing),
                                 "convert " + quote(drawing) + " " + quote(dir / "x.pdf")}) {
    const RunResult r = run_surf2d(cmd, dir);
    EXPECT_EQ(r.code, 1) << cmd << "\n" << r.err;
    EXPECT_TRUE(has(r.err, "is an SVG file without mesh gradients, not a gradient mesh")) << r.err;
    EXPECT_TRUE(has(r.err, "surf2d shade")) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  EXPECT_FALSE(fs::exists(dir / "x.pdf"));
}

TEST(InterchangeCli, StandardInputTakesSvgAndTheDialects) {
  ScratchDir dir;
  // An SVG on standard input is drawn like the file (its page, its clips).
  run_ok("render " + quote(data("features.svg")) + " -o " + quote(dir / "a.png"), dir);
  const RunResult piped = run_ok("render - -o - < " + quote(data("features.svg")), dir);  // (the PNG: stdout)
  const std::string a = slurp(dir / "a.png");
  ASSERT_GT(a.size(), 100u);
  EXPECT_EQ(a, piped.out);
  // The dialects, recognised by content: the same mesh as from the file.
  for (const std::string name : {"lieng_v3_grid.off", "fash_square.obj"}) {
    run_ok("convert " + quote(data(name)) + " " + quote(dir / "f.gmesh.json"), dir);
    run_ok("convert - " + quote(dir / "s.gmesh.json") + " < " + quote(data(name)), dir);
    EXPECT_EQ(slurp(dir / "f.gmesh.json"), slurp(dir / "s.gmesh.json")) << name;
    EXPECT_TRUE(has(slurp(dir / "s.gmesh.json"), "surf2d-gradient-mesh")) << name;
  }
  // Vector output from standard input.
  run_ok("convert - " + quote(dir / "g.pdf") + " -q < " + quote(example("grid")), dir);
  EXPECT_EQ(slurp(dir / "g.pdf").rfind("%PDF-", 0), 0u);
}

TEST(InterchangeCli, LayersOnStandardInputAndControlMeshesAmongThemAreRefused) {
  ScratchDir dir;
  run_ok("render " + quote(data("lieng_v3_grid.off")) + " " + quote(data("fash_square.obj")) + " -o " +
             quote(dir / "a.png") + " -W 64",
         dir);
  run_ok("render - " + quote(data("fash_square.obj")) + " -o " + quote(dir / "b.png") + " -W 64 < " +
             quote(data("lieng_v3_grid.off")),
         dir);
  EXPECT_EQ(slurp(dir / "a.png"), slurp(dir / "b.png"));
  RunResult r = run_surf2d("render - - -o " + quote(dir / "c.png"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "'-' (standard input) can be given once")) << r.err;
  const fs::path drawing = fs::path(SURF2D_SOURCE_DIR) / "examples" / "curves" / "fig4_18_junction.json";
  ASSERT_EQ(run_surf2d("offset " + quote(drawing) + " -o " + quote(dir / "cm.obj"), dir).code, 0);
  r = run_surf2d("render " + quote(dir / "cm.obj") + " " + quote(data("fash_square.obj")) + " -o " +
                     quote(dir / "c.png"),
                 dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "drawn alone (coloured by height), not as a layer")) << r.err;
  r = run_surf2d("render " + quote(dir / "cm.obj") + " -o " + quote(dir / "c.pdf"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "coloured by height on a PNG only")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "c.png"));
  EXPECT_FALSE(fs::exists(dir / "c.pdf"));
}

/// The page size and viewBox of an SVG written by surf2d.
std::vector<double> svg_page(const std::string& svg) {
  std::smatch m;
  const std::regex re("<svg[^>]* width=\"([0-9.]+)\" height=\"([0-9.]+)\" viewBox=\"([-0-9.e]+) ([-0-9.e]+) ([-0-9.e]+) ([-0-9.e]+)\"");
  if (!std::regex_search(svg, m, re)) return {};
  std::vector<double> v;
  for (size_t i = 1; i < m.size(); ++i) v.push_back(std::stod(m[i]));
  return v;
}

TEST(InterchangeCli, VectorPagesAndLayersAreLetterboxedLikePngs) {
  ScratchDir dir;
  // grid: a square mesh on a 4:1 page. The PNG shows it letterboxed; the
  // SVG page has the same size and a view of the same aspect.
  run_ok("render " + quote(example("grid")) + " -o " + quote(dir / "g.png") + " -W 400 -H 100", dir);
  run_ok("render " + quote(example("grid")) + " -o " + quote(dir / "g.svg") + " -W 400 -H 100 -q", dir);
  const Image png = read_png(dir / "g.png");
  ASSERT_EQ(png.width, 400);
  ASSERT_EQ(png.height, 100);
  const std::vector<int> box = covered_box(png);
  EXPECT_NEAR(box[2] - box[0], box[3] - box[1], 3) << "the square mesh is not stretched";
  const std::vector<double> page = svg_page(slurp(dir / "g.svg"));
  ASSERT_EQ(page.size(), 6u) << slurp(dir / "g.svg").substr(0, 400);
  EXPECT_NEAR(page[0] / page[1], 4.0, 1e-6);
  EXPECT_NEAR(page[4] / page[5], 4.0, 1e-6) << "the view has the page's aspect";
  // Layers too: the same square, drawn as a layer over itself (the edge
  // pixels' coverage adds up: the box may grow by a pixel).
  run_ok("render " + quote(example("grid")) + " " + quote(example("grid")) + " -o " + quote(dir / "l.png") +
             " -W 400 -H 100",
         dir);
  const std::vector<int> lbox = covered_box(read_png(dir / "l.png"));
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(lbox[k], box[k], 1) << k;
}

// Issue 13: "an exported PDF, PS or SVG page is ... the page the mesh came
// from". A mesh brought in from an SVG keeps that page through the native
// format (convert, edit, refine), so the same mesh lands on the same page.
TEST(InterchangeCli, TheNativeFormatKeepsTheSvgPageThroughEveryCommand) {
  ScratchDir dir;
  const std::string svg = quote(data("inkscape_2x2.svg"));  // page 120 x 120, mesh at 10..110
  run_ok("convert " + svg + " " + quote(dir / "a.gmesh.json"), dir);
  const std::string json = slurp(dir / "a.gmesh.json");
  EXPECT_TRUE(has(json, "\"page\": {\"view\": [0, 0, 120, 120], \"width\": 120, \"height\": 120}")) << json;
  run_ok("edit " + quote(dir / "a.gmesh.json") + " -k 1 -i 0 --move 0.5,0 -q -o " + quote(dir / "b.gmesh.json"), dir);
  run_ok("edit " + quote(dir / "b.gmesh.json") + " --corner 0,inf -q -o " + quote(dir / "c.gmesh.json"), dir);
  run_ok("refine " + quote(dir / "c.gmesh.json") + " -l 1 -q -o " + quote(dir / "r.gmesh.json"), dir);
  { std::ofstream(dir / "d.gmesh.json") << run_ok("convert " + quote(dir / "c.gmesh.json") + " -", dir).out; }
  for (const char* name : {"b.gmesh.json", "c.gmesh.json", "r.gmesh.json", "d.gmesh.json"})
    EXPECT_TRUE(has(slurp(dir / name), "\"page\": {\"view\": [0, 0, 120, 120]")) << name << " lost the page";
  // The page is the default view and size: the mesh renders where the SVG's does.
  run_ok("render " + svg + " -o " + quote(dir / "svg.png"), dir);
  run_ok("render " + quote(dir / "a.gmesh.json") + " -o " + quote(dir / "json.png"), dir);
  const Image from_svg = read_png(dir / "svg.png"), from_json = read_png(dir / "json.png");
  ASSERT_EQ(from_json.width, from_svg.width);
  ASSERT_EQ(from_json.height, from_svg.height);
  EXPECT_EQ(from_json.width, 120);
  const std::vector<int> a = covered_box(from_svg), b = covered_box(from_json);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(a[k], b[k]) << k;
  EXPECT_EQ(b[0], 10);
  EXPECT_EQ(b[2], 109);
  // Vector pages: the SVG page of the converted mesh is the original page.
  run_ok("convert " + quote(dir / "c.gmesh.json") + " " + quote(dir / "back.svg") + " -q", dir);
  const std::vector<double> page = svg_page(slurp(dir / "back.svg"));
  ASSERT_EQ(page.size(), 6u) << slurp(dir / "back.svg").substr(0, 400);
  EXPECT_EQ(page, (std::vector<double>{120, 120, 0, 0, 120, 120}));
  // Without a page (a mesh made by hand) nothing changes: bounding box + 5 %.
  run_ok("convert " + quote(example("grid")) + " " + quote(dir / "g.gmesh.json"), dir);
  EXPECT_FALSE(has(slurp(dir / "g.gmesh.json"), "\"page\"")) << "no page is invented";
  // A bad page is refused naming the file, the line and the key.
  std::string bad = json;
  bad.replace(bad.find("\"width\": 120"), 12, "\"width\": -1");
  { std::ofstream(dir / "bad.gmesh.json") << bad; }
  const RunResult r = run_surf2d("render " + quote(dir / "bad.gmesh.json") + " -o " + quote(dir / "x.png"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "bad.gmesh.json:")) << r.err;
  EXPECT_TRUE(has(r.err, "page.width")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(InterchangeCli, LongExportsShowProgressAndQuietSilencesIt) {
  ScratchDir dir;
  const std::string args = "convert " + quote(example("flower")) + " " + quote(dir / "f.pdf");
  const RunResult r = run_surf2d_env("SURF2D_PROGRESS=lines SURF2D_PROGRESS_DELAY=0", args, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "surf2d convert: ")) << r.err;
  EXPECT_TRUE(has(r.err, "fitting")) << r.err;
  EXPECT_TRUE(has(r.err, "encoding")) << r.err;
  EXPECT_TRUE(has(r.err, "patch level")) << r.err;  // the report
  const std::string pdf = slurp(dir / "f.pdf");
  const RunResult q = run_surf2d_env("SURF2D_PROGRESS=lines SURF2D_PROGRESS_DELAY=0", args + " -q", dir);
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_TRUE(q.err.empty()) << q.err;
  EXPECT_EQ(slurp(dir / "f.pdf"), pdf) << "the file does not depend on the display";
}

}  // namespace
}  // namespace surf2d::test
