// `surf2d cornsweet --strokes`: the command's picture is the library's for
// the same strokes; SVG and colour-coded pictures; --channel, --filter and
// --debug; bad strokes exit 1 naming the file and what to do.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "photo/io.h"
#include "shading/drawing.h"
#include "strokes/filters.h"
#include "strokes/shade_photo.h"
#include "strokes/shading_curves.h"
#include "strokes/strokes.h"
#include "tests/apps/run.h"
#include "tests/cornsweet/synthetic.h"

namespace surf2d::test {
namespace {

photo::Photo disk(int w, int h, int channels = 3) {
  return synthetic(w, h, [&](double x, double y) { return std::hypot(x - w / 2.0, y - h / 2.0) < h / 3.0 ? 0.7 : 0.25; },
                   channels);
}

void write_text(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

const char* kStrokes =
    "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"160\" height=\"120\" viewBox=\"0 0 160 120\">"
    "<circle cx=\"80\" cy=\"60\" r=\"42\" fill=\"none\" stroke=\"#00ff00\" stroke-width=\"12\"/>"
    "<path d=\"M140 0 L140 120\" stroke=\"red\" stroke-width=\"6\"/></svg>";

// The disk photo (in.png) and kStrokes (s.svg) written to `dir`, then
// `surf2d cornsweet in.png -o out.png --strokes s.svg EXTRA`.
RunResult cornsweet_on_the_disk(const ScratchDir& dir, const photo::Photo& p, const std::string& extra) {
  photo::write_photo(p, dir / "in.png");
  write_text(dir / "s.svg", kStrokes);
  return run_surf2d("cornsweet " + quote(dir / "in.png") + " -o " + quote(dir / "out.png") + " --strokes " +
                        quote(dir / "s.svg") + " " + extra,
                    dir);
}

}  // namespace

TEST(StrokesCli, TheCommandsPictureIsTheLibrarysForTheSameStrokes) {
  ScratchDir dir;
  const photo::Photo p = disk(160, 120);
  const RunResult r = cornsweet_on_the_disk(dir, p, "--lambda 1.5 --weight 0.6 --debug " + quote(dir / "dbg"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "dbg" / "strokes.png"));
  EXPECT_TRUE(fs::exists(dir / "dbg" / "depth.png"));
  strokes::Options o;
  o.cornsweet.surface.lambda = 1.5;
  o.cornsweet.surface.weight = 0.6;
  const strokes::StrokeSet set = strokes::read_strokes(dir / "s.svg", 160, 120);
  const strokes::Result lib = strokes::enhance(photo::read_photo(dir / "in.png"), set, o);
  photo::write_photo(lib.r.output, dir / "lib.png");
  const photo::Photo a = photo::read_photo(dir / "out.png"), b = photo::read_photo(dir / "lib.png");
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_NE(a.samples, p.samples);
  // nothing right of the barrier (x >= 137) changed
  for (int y = 0; y < 120; ++y)
    for (int x = 137; x < 160; ++x) ASSERT_EQ(a.pixel(x, y)[0], p.pixel(x, y)[0]) << x << "," << y;
}

TEST(StrokesCli, PictureStrokesChannelsAndFilters) {
  ScratchDir dir;
  photo::write_photo(disk(160, 120), dir / "in.png");
  photo::Photo s = photo::make_photo(160, 120, 3, 8);  // black, with a green ring
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x)
      if (std::abs(std::hypot(x + 0.5 - 80, y + 0.5 - 60) - 40) < 5) s.pixel(x, y)[1] = 1;
  photo::write_photo(s, dir / "s.png");
  for (const char* extra : {"", " --channel grey", " --channel rgb", " --channel chroma", " --channel saturation",
                            " --filter stylization --lambda 4", " --filter pencil", " --filter oil"}) {
    SCOPED_TRACE(extra);
    const RunResult r = run_surf2d("cornsweet " + quote(dir / "in.png") + " -o " + quote(dir / "out.png") +
                                       " --strokes " + quote(dir / "s.png") + extra,
                                   dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const photo::Photo out = photo::read_photo(dir / "out.png");
    EXPECT_EQ(out.width, 160);
    EXPECT_EQ(out.channels, std::string(extra) == " --channel grey" ? 1 : 3);
  }
}

TEST(StrokesCli, ChannelsWorkOnDetectedEdgesToo) {
  ScratchDir dir;
  const photo::Photo p = disk(160, 120);
  photo::write_photo(p, dir / "in.png");
  for (const char* ch : {"chroma", "saturation", "rgb", "grey"}) {
    SCOPED_TRACE(ch);
    const RunResult r = run_surf2d("cornsweet " + quote(dir / "in.png") + " -o " + quote(dir / "out.png") + " --channel " + ch, dir);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  // rgb without strokes has white halos: the luminance result exactly
  ASSERT_EQ(run_surf2d("cornsweet " + quote(dir / "in.png") + " -o " + quote(dir / "rgb.png") + " --channel rgb", dir).code, 0);
  ASSERT_EQ(run_surf2d("cornsweet " + quote(dir / "in.png") + " -o " + quote(dir / "lum.png"), dir).code, 0);
  const photo::Photo a = photo::read_photo(dir / "rgb.png"), b = photo::read_photo(dir / "lum.png");
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_NE(a.samples, p.samples);
}

TEST(StrokesCli, BadStrokesExitOneNamingTheFileAndWhatToDo) {
  ScratchDir dir;
  photo::write_photo(disk(160, 120), dir / "in.png");
  photo::write_photo(disk(160, 120, 1), dir / "grey.png");
  photo::write_photo(photo::make_photo(100, 100, 3, 8), dir / "small.png");
  write_text(dir / "s.svg", kStrokes);
  write_text(dir / "role.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"160\" height=\"120\">"
                               "<path id=\"x\" d=\"M0 0 L9 9\" stroke=\"lime\" data-surf2d-role=\"glow\"/></svg>");
  write_text(dir / "barrier-only.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"160\" height=\"120\">"
                                       "<path d=\"M0 0 L90 90\" stroke=\"red\" stroke-width=\"4\"/></svg>");
  write_text(dir / "empty.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"160\" height=\"120\"/>");
  struct Case {
    std::string args, expect1, expect2;
  };
  const std::string in = quote(dir / "in.png"), out = " -o " + quote(dir / "out.png");
  for (const Case& c : {Case{"cornsweet " + in + out + " --strokes " + quote(dir / "small.png"), "small.png", "100 x 100"},
                        Case{"cornsweet " + in + out + " --strokes " + quote(dir / "role.svg"), "<path id=\"x\">",
                             "not edge, barrier or texture"},
                        Case{"cornsweet " + in + out + " --strokes " + quote(dir / "barrier-only.svg"), "barrier-only.svg",
                             "no edge strokes"},
                        Case{"cornsweet " + in + out + " --strokes " + quote(dir / "empty.svg"), "empty.svg", "no strokes"},
                        Case{"cornsweet " + in + out + " --strokes " + quote(dir / "missing.svg"), "missing.svg", ""},
                        Case{"cornsweet " + quote(dir / "grey.png") + out + " --strokes " + quote(dir / "s.svg") +
                                 " --channel chroma",
                             "grey.png", "--channel luminance"}}) {
    SCOPED_TRACE(c.args);
    const RunResult r = run_surf2d(c.args, dir);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find(c.expect1), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expect2), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.png"));
  }
  // usage errors
  for (const std::string& args : {"cornsweet " + in + out + " --channel chroma --method unsharp",
                                  "cornsweet " + in + out + " --strokes " + quote(dir / "s.svg") + " --edges auto.png"}) {
    const RunResult r = run_surf2d(args, dir);
    EXPECT_NE(r.code, 0) << args;
    EXPECT_NE(r.err.find("--"), std::string::npos) << r.err;
  }
}

}  // namespace surf2d::test

namespace surf2d::test {

TEST(StrokesCli, IntrinsicRecomposesAndRefusesMismatchedImages) {
  ScratchDir dir;
  photo::write_photo(synthetic(40, 30, [](double, double) { return 0.6; }), dir / "r.png");
  photo::write_photo(synthetic(40, 30, [](double, double) { return 0.5; }, 1), dir / "s.png");
  photo::write_photo(synthetic(20, 30, [](double, double) { return 0.5; }, 1), dir / "small.png");
  write_text(dir / "d.json",
             R"({"domain": [0, 0, 40, 30], "curves": [{"name": "line", "extent": 8, "height": -25, "points": [[20, 0], [20, 15], [20, 30]]}]})");
  for (const char* mode : {"replace", "add"}) {
    const RunResult r = run_surf2d("intrinsic -r " + quote(dir / "r.png") + " -s " + quote(dir / "s.png") + " -c " +
                                       quote(dir / "d.json") + " -o " + quote(dir / "out.png") + " --mode " + mode +
                                       " --shading-out " + quote(dir / "sh.png"),
                                   dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const photo::Photo out = photo::read_photo(dir / "out.png"), sh = photo::read_photo(dir / "sh.png");
    EXPECT_EQ(out.width, 40);
    EXPECT_LT(sh.pixel(19, 15)[0], sh.pixel(2, 15)[0] - 0.05) << mode;  // the curve darkens the shading
  }
  const RunResult bad = run_surf2d("intrinsic -r " + quote(dir / "r.png") + " -s " + quote(dir / "small.png") + " -c " +
                                       quote(dir / "d.json") + " -o " + quote(dir / "bad.png"),
                                   dir);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("small.png"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("20 x 30"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}

}  // namespace surf2d::test

namespace surf2d::test {

// '-' reads standard input and '-o -' writes standard output, as every mesh
// command does: the pictures equal the files' pictures bit for bit, the
// report moves to standard error, and usage errors of the commands' own
// checks end with the help hint as CLI11's do.
TEST(StrokesCli, CornsweetAndIntrinsicInPipelines) {
  ScratchDir dir;
  photo::write_photo(disk(96, 72), dir / "in.png");
  const std::string in = quote(dir / "in.png");
  ASSERT_EQ(run_surf2d("cornsweet " + in + " -o " + quote(dir / "file.png") + " --lambda 1.2 -q", dir).code, 0);
  // photo from stdin, picture to stdout, measures to stderr
  RunResult r = run_surf2d("cornsweet - -o - --lambda 1.2 --measures < " + in, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, slurp(dir / "file.png"));
  EXPECT_NE(r.err.find("<stdin>"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("contrast gain"), std::string::npos) << r.err;
  // --format chooses stdout's encoding
  r = run_surf2d("cornsweet " + in + " -o - --format jpg -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_GE(r.out.size(), 3u);
  EXPECT_EQ(static_cast<unsigned char>(r.out[0]), 0xFF);
  EXPECT_EQ(static_cast<unsigned char>(r.out[1]), 0xD8);
  // not an image on stdin: exit 1 naming <stdin>
  r = run_surf2d("cornsweet - -o " + quote(dir / "x.png") + " < " + quote(dir / "stdout.txt"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("<stdin>"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  // a usage error of the command's own checks: exit 2, the option, the hint
  r = run_surf2d("cornsweet " + in + " -o " + quote(dir / "x.png") + " --format png", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--format"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Run 'surf2d cornsweet --help' for usage."), std::string::npos) << r.err;

  photo::write_photo(synthetic(40, 30, [](double, double) { return 0.6; }), dir / "r.png");
  photo::write_photo(synthetic(40, 30, [](double, double) { return 0.5; }, 1), dir / "s.png");
  write_text(dir / "d.json",
             R"({"domain": [0, 0, 40, 30], "curves": [{"name": "line", "extent": 8, "height": -25, "points": [[20, 0], [20, 15], [20, 30]]}]})");
  const std::string rs = " -r " + quote(dir / "r.png") + " -s " + quote(dir / "s.png");
  ASSERT_EQ(run_surf2d("intrinsic" + rs + " -c " + quote(dir / "d.json") + " -o " + quote(dir / "i.png"), dir).code, 0);
  for (const std::string& args : {"intrinsic" + rs + " -c - -o - < " + quote(dir / "d.json"),
                                  "intrinsic -r - -s " + quote(dir / "s.png") + " -c " + quote(dir / "d.json") +
                                      " -o - < " + quote(dir / "r.png")}) {
    SCOPED_TRACE(args);
    r = run_surf2d(args, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, slurp(dir / "i.png"));
  }
  // a drawing with an error, from stdin: named <stdin>, exit 1
  write_text(dir / "bad.json", R"({"domain": [0, 0, 40, 30], "curves": [{"name": "line", "extent": -8, "points": [[20, 0], [20, 30]]}]})");
  r = run_surf2d("intrinsic" + rs + " -c - -o " + quote(dir / "x.png") + " < " + quote(dir / "bad.json"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("<stdin>"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  r = run_surf2d("intrinsic -r - -s - -c " + quote(dir / "d.json") + " -o " + quote(dir / "x.png"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("standard input"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Run 'surf2d intrinsic --help' for usage."), std::string::npos) << r.err;
}

}  // namespace surf2d::test

namespace surf2d::test {

// `surf2d shade --over`: the command's picture is strokes::shade_over()'s
// (side correction on); --no-side-correction gives the uncorrected heights;
// -v counts the corrected pixels; the flags are refused where they mean
// nothing (exit 2).
TEST(ShadeOverCli, TheCommandIsTheLibraryAndTheSideCorrectionCanBeTurnedOff) {
  ScratchDir dir;
  photo::Photo p = photo::make_photo(60, 40, 3, 8);
  for (std::size_t i = 0; i < p.pixel_count(); ++i)
    for (int c = 0; c < 3; ++c) p.samples[i * 3 + c] = (120 - 30 * c) / 255.0f;
  photo::write_photo(p, dir / "in.png");
  const std::string drawing = R"({"domain": [0, 0, 60, 40], "curves": [{"name": "line", "closed": false,
    "extent": 8, "height": 20, "right": {"enabled": false}, "points": [[30.3, 0], [30.3, 20], [30.3, 40]]}]})";
  write_text(dir / "d.json", drawing);
  const std::string base = "shade " + quote(dir / "d.json") + " --over " + quote(dir / "in.png");
  const RunResult on = run_surf2d(base + " -o " + quote(dir / "on.png") + " -v", dir);
  ASSERT_EQ(on.code, 0) << on.err;
  EXPECT_NE(on.err.find("wrong-side pixel(s) zeroed"), std::string::npos) << on.err;
  const RunResult off = run_surf2d(base + " -o " + quote(dir / "off.png") + " --no-side-correction", dir);
  ASSERT_EQ(off.code, 0) << off.err;
  const photo::Photo in = photo::read_photo(dir / "in.png");
  const auto lib_on = strokes::shade_over(in, shading::parse_drawing(drawing, "d.json"));
  const auto lib_off = strokes::shade_over(in, shading::parse_drawing(drawing, "d.json"), {}, false);
  photo::write_photo(lib_on.image, dir / "lib_on.png");
  photo::write_photo(lib_off.image, dir / "lib_off.png");
  const photo::Photo a = photo::read_photo(dir / "on.png"), b = photo::read_photo(dir / "off.png");
  EXPECT_EQ(a.samples, photo::read_photo(dir / "lib_on.png").samples);
  EXPECT_EQ(b.samples, photo::read_photo(dir / "lib_off.png").samples);
  EXPECT_NE(a.samples, b.samples);
  EXPECT_EQ(run_surf2d("shade " + quote(dir / "d.json") + " -o " + quote(dir / "x.png") + " --no-side-correction", dir).code, 2);
  EXPECT_EQ(run_surf2d("intrinsic -r " + quote(dir / "in.png") + " -s " + quote(dir / "in.png") + " -c " +
                           quote(dir / "d.json") + " -o " + quote(dir / "y.png") + " --no-side-correction",
                       dir)
                .code,
            2);
}

// `surf2d cornsweet --strokes S --shading-curves C.json` writes the library's
// shading curves of the same result (the viewer's export), which `shade
// --over` applies; without --strokes it is a usage error.
TEST(ShadeOverCli, CornsweetWritesTheStrokesEdgesAsShadingCurves) {
  ScratchDir dir;
  const RunResult r = cornsweet_on_the_disk(dir, disk(160, 120), "--shading-curves " + quote(dir / "c.json") + " -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const strokes::Result lib =
      strokes::enhance(photo::read_photo(dir / "in.png"), strokes::read_strokes(dir / "s.svg", 160, 120), {});
  std::ifstream in(dir / "c.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, shading::to_json(strokes::shading_curves(lib, 160, 120)));
  EXPECT_GE(shading::read_drawing(dir / "c.json").layers.at(0).curves.curves.size(), 1u);
  const RunResult s = run_surf2d("shade " + quote(dir / "c.json") + " --over " + quote(dir / "in.png") + " -o " +
                                     quote(dir / "shaded.png"),
                                 dir);
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_NE(photo::read_photo(dir / "shaded.png").samples, photo::read_photo(dir / "in.png").samples);
  EXPECT_EQ(run_surf2d("cornsweet " + quote(dir / "in.png") + " -o " + quote(dir / "o2.png") + " --shading-curves " +
                           quote(dir / "c2.json"),
                       dir)
                .code,
            2);
}

}  // namespace surf2d::test
