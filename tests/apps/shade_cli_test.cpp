// `surf2d shade` through the binary: JSON and SVG drawings to PNG with the
// optional outputs, and bad input refused with exit 1 (2 for usage), a
// message naming the element, and nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "gradmesh/png.h"
#include "tests/apps/run.h"

namespace surf2d::test {
namespace {

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

const char* kDrawing = R"({"domain": [0, 0, 160, 120],
  "curves": [{"name": "ball", "closed": true, "right": {"enabled": false}, "extent": 30, "height": -20,
              "points": [[40,30],[120,30],[120,90],[40,90]]}],
  "regions": [{"name": "ball", "fill": "#d08040", "boundary": "ball"}]})";

TEST(Shade, JsonDrawingWithEveryOutput) {
  ScratchDir dir;
  write_text(dir / "d.json", kDrawing);
  const RunResult r = run_surf2d("shade " + quote(dir / "d.json") + " -o " + quote(dir / "out.png") + " --depth " +
                                     quote(dir / "s.exr") + " --flat " + quote(dir / "flat.png") + " --meshes " +
                                     quote(dir / "m.obj") + " --svg " + quote(dir / "debug.svg") + " -v",
                                 dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image img = read_png(dir / "out.png");
  EXPECT_EQ(img.width, 160);  // the domain's size in user units
  EXPECT_EQ(img.height, 120);
  const Image flat = read_png(dir / "flat.png");
  // Shading darkens the ball's rim; the flat image does not.
  EXPECT_LT(img.at(80, 32)[0], flat.at(80, 32)[0] - 0.05);
  EXPECT_NEAR(img.at(2, 2)[0], 1.0, 1e-6);  // the white page
  EXPECT_EQ(slurp(dir / "s.exr").substr(0, 4), std::string("\x76\x2f\x31\x01", 4));  // OpenEXR magic
  EXPECT_NE(slurp(dir / "m.obj").find("o ball_left"), std::string::npos);
  EXPECT_NE(slurp(dir / "debug.svg").find("<svg"), std::string::npos);
  EXPECT_NE(r.err.find("surfaces"), std::string::npos);  // -v
  // 16-bit and a PNG depth image.
  const RunResult r16 = run_surf2d("shade " + quote(dir / "d.json") + " -o " + quote(dir / "o16.png") + " --16bit --width 80 --depth " +
                                       quote(dir / "s.png"),
                                   dir);
  ASSERT_EQ(r16.code, 0) << r16.err;
  int depth = 0;
  const Image i16 = read_png(dir / "o16.png", &depth);
  EXPECT_EQ(depth, 16);
  EXPECT_EQ(i16.width, 80);
  EXPECT_EQ(i16.height, 60);
}

TEST(Shade, StandardInputAndOutput) {
  ScratchDir dir;
  write_text(dir / "d.json", kDrawing);
  ASSERT_EQ(run_surf2d("shade " + quote(dir / "d.json") + " -o " + quote(dir / "file.png"), dir).code, 0);
  // a JSON drawing on stdin, the PNG on stdout: the file's bytes
  RunResult r = run_surf2d("shade - -o - < " + quote(dir / "d.json"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, slurp(dir / "file.png"));
  // an SVG told by its content
  write_text(dir / "d.svg", R"(<svg xmlns="http://www.w3.org/2000/svg" width="40" height="20"><rect width="40" height="20" fill="#335577"/></svg>)");
  r = run_surf2d("shade - -o " + quote(dir / "svg.png") + " < " + quote(dir / "d.svg"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_png(dir / "svg.png").width, 40);
  // bad input on stdin is named <stdin>
  write_text(dir / "bad.json", R"({"domain": [0, 0, 10, 10], "curves": 3})");
  r = run_surf2d("shade - -o " + quote(dir / "x.png") + " < " + quote(dir / "bad.json"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("<stdin>"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(Shade, SvgDrawing) {
  ScratchDir dir;
  write_text(dir / "d.svg", R"(<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100" viewBox="0 0 400 200">
<rect width="400" height="200" fill="#335577"/>
<circle id="sun" cx="200" cy="100" r="60" fill="#ffcc33" stroke="black"
  data-surf2d='{"inside": {"extent": 40, "height": -30}, "outside": {"extent": 30, "height": 25}}'/>
<text x="10" y="20">caption</text></svg>)");
  const RunResult r = run_surf2d("shade " + quote(dir / "d.svg") + " -o " + quote(dir / "out.png"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image img = read_png(dir / "out.png");
  EXPECT_EQ(img.width, 200);  // the SVG's width and height in px
  EXPECT_EQ(img.height, 100);
  EXPECT_NE(r.err.find("<text>: text is not supported"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("strokes are not drawn"), std::string::npos) << r.err;
}

TEST(Shade, BadInputExitsOneNamingTheElementAndWritesNothing) {
  ScratchDir dir;
  struct Case {
    std::string name, text, expect;
  };
  const Case cases[] = {
      {"bad.json", "{\"curves\": [[[0,0],[10,0]]],", "bad.json:1: column 29: invalid JSON"},
      {"open.json", R"({"curves": [[[0,0],[50,0],[50,50]]], "regions": [{"fill": "#fff", "boundary": 0}]})",
       "$.regions[0]: boundary: curves[0] is an open curve"},
      {"flat.json",
       R"({"curves": [{"role": "outline", "closed": true, "points": [[0,0],[10,0],[20,0]]}], "regions": [{"fill": "#fff", "boundary": 0}]})",
       "encloses no area"},
      {"cross.json", R"({"curves": [[[0,0],[10,10]], [[0,10],[10,0]]]})", "cross at (5, 5)"},
      {"huge.json", R"({"curves": [[[0,0],[1e300,0]]]})", "too far from the origin"},
      {"bad.svg", "<svg><rect></svg>", "bad.svg:1: not well-formed XML"},
      {"path.svg", R"(<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"><path id="p" d="M 0 0 L 5"/></svg>)",
       "path.svg:1: <path id=\"p\"> d: expected x, y for 'L'"},
      {"attr.svg",
       R"(<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"><path id="q" d="M0 0 L5 5" data-surf2d='{"height": "high"}'/></svg>)",
       "<path id=\"q\">: data-surf2d: $.height: expected a number"},
  };
  for (const Case& c : cases) {
    write_text(dir / c.name, c.text);
    const fs::path out = dir / (c.name + ".png");
    const RunResult r = run_surf2d("shade " + quote(dir / c.name) + " -o " + quote(out), dir);
    EXPECT_EQ(r.code, 1) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
  // A failing run leaves an existing output as it was.
  write_text(dir / "keep.png", "old");
  const RunResult r = run_surf2d("shade " + quote(dir / "cross.json") + " -o " + quote(dir / "keep.png"), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(slurp(dir / "keep.png"), "old");
}

TEST(Shade, UsageErrorsExitTwo) {
  ScratchDir dir;
  write_text(dir / "d.json", kDrawing);
  for (const std::string args : {"-o " + quote(dir / "o.jpg"), "-o " + quote(dir / "o.png") + " --width 100000",
                                 "-o " + quote(dir / "o.png") + " --levels 9",
                                 "-o " + quote(dir / "o.png") + " --view 1,2,3",
                                 "-o " + quote(dir / "o.png") + " --depth " + quote(dir / "s.tif"),
                                 "-o " + quote(dir / "d.json")}) {
    const RunResult r = run_surf2d("shade " + quote(dir / "d.json") + " " + args, dir);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
  }
  EXPECT_EQ(slurp(dir / "d.json"), kDrawing);  // never overwritten
  const RunResult missing = run_surf2d("shade " + quote(dir / "nope.json") + " -o " + quote(dir / "o.png"), dir);
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("no such file"), std::string::npos);
  const RunResult help = run_surf2d("shade --help", dir);
  EXPECT_EQ(help.code, 0);
  for (const char* opt : {"--depth", "--flat", "--meshes", "--levels", "--solution", "--view", "--16bit"})
    EXPECT_NE(help.out.find(opt), std::string::npos) << opt;
}

}  // namespace
}  // namespace surf2d::test

namespace surf2d::test {
namespace {

TEST(Shade, NamedExamplesRender) {
  ScratchDir dir;
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(SURF2D_SOURCE_DIR) / "examples" / "shading")) {
    const std::string ext = e.path().extension().string();
    if (ext != ".json" && ext != ".svg") continue;
    ++n;
    const fs::path out = dir / (e.path().stem().string() + ".png");
    const RunResult r = run_surf2d("shade " + quote(e.path()) + " -o " + quote(out) + " --width 240", dir);
    EXPECT_EQ(r.code, 0) << e.path() << ": " << r.err;
    EXPECT_EQ(r.err.find("error"), std::string::npos) << r.err;
    const Image img = read_png(out);
    EXPECT_EQ(img.width, 240);
    // Shaded: the picture is not just its flat colours.
    const RunResult f = run_surf2d("shade " + quote(e.path()) + " -o " + quote(dir / "x.png") + " --width 240 --flat " +
                                       quote(dir / "flat.png"),
                                   dir);
    ASSERT_EQ(f.code, 0);
    const Image flat = read_png(dir / "flat.png");
    double diff = 0;
    for (size_t i = 0; i < img.pixels.size(); ++i) diff += std::fabs(img.pixels[i] - flat.pixels[i]);
    EXPECT_GT(diff / img.pixels.size(), 0.002) << e.path();
  }
  EXPECT_GE(n, 7);
}

}  // namespace
}  // namespace surf2d::test
