// `surf2d cornsweet`: single images in every layout, metadata and alpha kept,
// the plot and debug outputs, usage errors, and batch mode with bad files:
// progress, per-file failures, skipped entries, no partial outputs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "photo/io.h"
#include "tests/apps/run.h"
#include "tests/cornsweet/synthetic.h"

namespace surf2d::test {
namespace {

photo::Photo disk(int w, int h, int channels, int depth) {
  return synthetic(w, h, [&](double x, double y) { return std::hypot(x - w / 2.0, y - h / 2.0) < h / 3.0 ? 0.7 : 0.25; },
                   channels, depth);
}

void write_bytes(const fs::path& p, const std::vector<std::uint8_t>& b) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

/// A PNG whose header claims `w` x `h` pixels (and whose data is a 2 x 2 image).
std::vector<std::uint8_t> huge_png(std::uint32_t w, std::uint32_t h) {
  auto bytes = photo::encode_photo(photo::make_photo(2, 2, 3, 8), photo::Format::Png);
  auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) bytes[at + k] = std::uint8_t(v >> (24 - 8 * k));
  };
  put32(16, w);
  put32(20, h);
  std::uint32_t crc = 0xffffffffu;
  for (std::size_t i = 12; i < 29; ++i) {
    crc ^= bytes[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  put32(29, ~crc);
  return bytes;
}

}  // namespace

TEST(CornsweetCli, HelpNamesEveryOption) {
  ScratchDir dir;
  const RunResult r = run_surf2d("cornsweet --help", dir);
  EXPECT_EQ(r.code, 0);
  for (const char* o : {"--lambda", "--sigma", "--weight", "--edges", "--threshold-extent", "--border-margin", "--threshold-height",
                        "--method", "--plot", "--row", "--column", "--debug", "--threads", "--quality",
                        "--bit-depth", "--compare", "--measures", "--max-megapixels", "--jobs", "--quiet"})
    EXPECT_NE(r.out.find(o), std::string::npos) << o;
}

TEST(CornsweetCli, EveryLayoutKeepsItsDepthChannelsAndAlpha) {
  ScratchDir dir;
  struct Case {
    const char* in;
    const char* out;
    int channels, depth;
  };
  for (const Case& c : {Case{"grey.png", "grey_out.png", 1, 8}, Case{"rgb16.tif", "rgb16_out.tif", 3, 16},
                        Case{"rgba.png", "rgba_out.png", 4, 8}, Case{"ga16.png", "ga16_out.png", 2, 16},
                        Case{"rgb.jpg", "rgb_out.jpg", 3, 8}}) {
    SCOPED_TRACE(c.in);
    photo::Photo p = disk(120, 90, c.channels, c.depth);
    if (p.has_alpha())
      for (int y = 0; y < 90; ++y)
        for (int x = 0; x < 120; ++x) p.pixel(x, y)[p.channels - 1] = (x % 17) / 16.0f;
    photo::write_photo(p, dir / c.in);
    const RunResult r = run_surf2d("cornsweet " + quote(dir / c.in) + " -o " + quote(dir / c.out), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const photo::Photo in = photo::read_photo(dir / c.in), out = photo::read_photo(dir / c.out);
    EXPECT_EQ(out.width, 120);
    EXPECT_EQ(out.height, 90);
    EXPECT_EQ(out.channels, c.channels);
    EXPECT_EQ(out.bit_depth, c.depth);
    bool changed = false;
    for (std::size_t i = 0; i < in.pixel_count(); ++i) {
      if (in.has_alpha()) ASSERT_EQ(out.samples[i * c.channels + c.channels - 1], in.samples[i * c.channels + c.channels - 1]);
      changed |= out.samples[i * c.channels] != in.samples[i * c.channels];
    }
    EXPECT_TRUE(changed);
  }
}

TEST(CornsweetCli, IccProfileAndExifAreCarried) {
  ScratchDir dir;
  const char* hubble = "/usr/lib/python3/dist-packages/skimage/data/hubble_deep_field.jpg";
  ASSERT_TRUE(fs::exists(hubble)) << "run scripts/install-deps.sh";
  const RunResult r = run_surf2d(std::string("cornsweet ") + hubble + " -o " + quote(dir / "out.jpg") + " --quality 90", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const photo::Photo in = photo::read_photo(hubble), out = photo::read_photo(dir / "out.jpg");
  EXPECT_EQ(out.meta.icc, in.meta.icc);
  EXPECT_TRUE(out.meta.has_exif);
  const RunResult s = run_surf2d(std::string("cornsweet ") + hubble + " -o " + quote(dir / "bare.jpg") + " --strip-metadata", dir);
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_TRUE(photo::read_photo(dir / "bare.jpg").meta.icc.empty());
}

TEST(CornsweetCli, PlotDebugMeasuresAndTimes) {
  ScratchDir dir;
  photo::write_photo(disk(160, 120, 3, 8), dir / "in.png");
  const RunResult r = run_surf2d("cornsweet " + quote(dir / "in.png") + " -o " + quote(dir / "out.png") + " --compare --plot " +
                                     quote(dir / "scan.svg") + " --row 60 --debug " + quote(dir / "dbg") + " --times",
                                 dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string svg = slurp(dir / "scan.svg");
  for (const char* name : {"input", "cornsweet", "unsharp", "trentacoste", "local-laplacian", "<polyline"})
    EXPECT_NE(svg.find(name), std::string::npos) << name;
  for (const char* f : {"input.png", "edges.png", "curves.svg", "meshes.svg", "textureness.png", "depth.png", "report.json"})
    EXPECT_TRUE(fs::exists(dir / "dbg" / f)) << f;
  for (const char* m : {"cornsweet: clipped", "unsharp: clipped", "local-laplacian: clipped", "stage times", "solution1"})
    EXPECT_NE(r.out.find(m), std::string::npos) << m << "\n" << r.out;
}

TEST(CornsweetCli, UsageErrorsExitTwoAndSayWhat) {
  ScratchDir dir;
  photo::write_photo(disk(80, 60, 3, 8), dir / "in.png");
  const std::string in = quote(dir / "in.png"), out = " -o " + quote(dir / "out.png");
  struct Case {
    std::string args, says;
  };
  for (const Case& c : {Case{"--lambda -1", "lambda"}, Case{"--sigma abc", "--sigma"}, Case{"--method blur", "method"},
                        Case{"--plot " + quote(dir / "p.svg"), "--row"}, Case{"--row 5", "--plot"},
                        Case{"--plot " + quote(dir / "p.svg") + " --row 500", "--row 500"},
                        Case{"--threshold-height abc", "--threshold-height"}, Case{"--edge-low 9 --edge-high 3", "--edge-low"}}) {
    const RunResult r = run_surf2d("cornsweet " + in + out + " " + c.args, dir);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.png")) << c.args;
  }
  const RunResult same = run_surf2d("cornsweet " + in + " -o " + in, dir);
  EXPECT_EQ(same.code, 2);
  const RunResult ext = run_surf2d("cornsweet " + in + " -o " + quote(dir / "out.bmp"), dir);
  EXPECT_EQ(ext.code, 2);
}

TEST(CornsweetCli, BadInputsExitOneNamingTheFile) {
  ScratchDir dir;
  photo::write_photo(disk(80, 60, 3, 8), dir / "good.png");
  auto good = photo::encode_photo(disk(80, 60, 3, 8), photo::Format::Png);
  write_bytes(dir / "cut.png", std::vector<std::uint8_t>(good.begin(), good.begin() + good.size() / 2));
  write_bytes(dir / "empty.png", {});
  write_bytes(dir / "huge.png", huge_png(60000, 60000));
  for (const char* f : {"cut.png", "empty.png", "huge.png", "missing.png"}) {
    const RunResult r = run_surf2d("cornsweet " + quote(dir / f) + " -o " + quote(dir / "out.png"), dir);
    EXPECT_EQ(r.code, 1) << f << "\n" << r.err;
    EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.png")) << f;
  }
  const RunResult huge = run_surf2d("cornsweet " + quote(dir / "huge.png") + " -o " + quote(dir / "out.png"), dir);
  EXPECT_NE(huge.err.find("megapixels"), std::string::npos) << huge.err;
  EXPECT_NE(huge.err.find("GiB"), std::string::npos) << huge.err;
  // an edge image of the wrong size
  photo::write_photo(photo::make_photo(10, 10, 1, 8), dir / "edges.png");
  const RunResult e = run_surf2d("cornsweet " + quote(dir / "good.png") + " -o " + quote(dir / "out.png") + " --edges " +
                                     quote(dir / "edges.png"),
                                 dir);
  EXPECT_EQ(e.code, 1);
  EXPECT_NE(e.err.find("must match"), std::string::npos) << e.err;
  // the memory guard (apps/memory_guard.h) refuses from the header, naming the file and the limit
  ::setenv("SURF2D_MEMORY_LIMIT", "30M", 1);
  const RunResult m = run_surf2d("cornsweet " + quote(dir / "good.png") + " -o " + quote(dir / "out.png"), dir);
  ::unsetenv("SURF2D_MEMORY_LIMIT");
  EXPECT_EQ(m.code, 1) << m.err;
  EXPECT_NE(m.err.find("good.png"), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("80 x 60 photo"), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("SURF2D_MEMORY_LIMIT"), std::string::npos) << m.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

TEST(CornsweetCli, BatchReportsFailuresSkipsNothingSilentlyAndWritesNoPartialFiles) {
  ScratchDir dir;
  fs::create_directories(dir / "in");
  fs::create_directories(dir / "out");
  for (int k = 0; k < 3; ++k) photo::write_photo(disk(100 + 10 * k, 80, 3, 8), dir / "in" / ("ok" + std::to_string(k) + ".png"));
  photo::write_photo(disk(90, 70, 3, 16), dir / "in" / "deep.tif");
  auto good = photo::encode_photo(disk(80, 60, 3, 8), photo::Format::Jpeg);
  write_bytes(dir / "in" / "broken.jpg", std::vector<std::uint8_t>(good.begin(), good.begin() + 200));
  write_bytes(dir / "in" / "zero.png", {});
  write_bytes(dir / "in" / "huge.png", huge_png(40000, 40000));
  std::ofstream(dir / "in" / "notes.txt") << "not an image";
  fs::create_directories(dir / "in" / "sub");
  // an existing output for a broken input stays as it was
  std::ofstream(dir / "out" / "broken.jpg") << "previous version";
  const RunResult r = run_surf2d("cornsweet " + quote(dir / "in") + " -o " + quote(dir / "out"), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  for (const char* f : {"ok0.png", "ok1.png", "ok2.png", "deep.tif"}) {
    ASSERT_TRUE(fs::exists(dir / "out" / f)) << f << "\n" << r.err;
    EXPECT_NO_THROW(photo::read_photo(dir / "out" / f));
  }
  EXPECT_EQ(photo::read_photo(dir / "out" / "deep.tif").bit_depth, 16);
  EXPECT_EQ(slurp(dir / "out" / "broken.jpg"), "previous version");
  EXPECT_FALSE(fs::exists(dir / "out" / "zero.png"));
  EXPECT_FALSE(fs::exists(dir / "out" / "huge.png"));
  EXPECT_FALSE(fs::exists(dir / "out" / "notes.txt"));
  for (const auto& e : fs::directory_iterator(dir / "out"))  // no temporaries left behind
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  // the failures, at the end, each with its reason
  const std::size_t summary = r.err.find("3 of 7 image(s) failed");
  ASSERT_NE(summary, std::string::npos) << r.err;
  for (const char* f : {"broken.jpg", "zero.png", "huge.png"}) {
    EXPECT_NE(r.err.find(f, summary), std::string::npos) << f;
    // each named once per line, not "DIR/f: DIR/f: ..."
    const std::string named = (dir / "in" / f).string() + ": ";
    EXPECT_EQ(r.err.find(named + named), std::string::npos) << r.err;
  }
  // skipped entries are named; progress lines are plain when not a terminal
  EXPECT_NE(r.err.find("skipping 2 entries"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("notes.txt"), std::string::npos);
  EXPECT_NE(r.err.find("7/7 images"), std::string::npos) << r.err;
  // the same directory as output needs a suffix; --quiet prints no progress
  const RunResult same = run_surf2d("cornsweet " + quote(dir / "out") + " -o " + quote(dir / "out"), dir);
  EXPECT_EQ(same.code, 2) << same.err;
  EXPECT_NE(same.err.find("--suffix"), std::string::npos);
  fs::remove(dir / "out" / "broken.jpg");
  const RunResult quiet = run_surf2d("cornsweet " + quote(dir / "out") + " -o " + quote(dir / "out") + " --suffix _cs -q", dir);
  EXPECT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err.find("images"), std::string::npos) << quiet.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "ok0_cs.png"));
}

TEST(CornsweetCli, SvgEdgesAreUsed) {
  ScratchDir dir;
  photo::write_photo(synthetic(120, 80, [](double, double) { return 0.4; }), dir / "flat.png");
  std::ofstream(dir / "e.svg") << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"120\" height=\"80\">"
                                  "<path d=\"M 10 40 C 40 10 80 70 110 40\"/></svg>";
  const RunResult r = run_surf2d("cornsweet " + quote(dir / "flat.png") + " -o " + quote(dir / "out.png") + " --edges " +
                                     quote(dir / "e.svg") + " --sigma 20",
                                 dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const photo::Photo out = photo::read_photo(dir / "out.png"), in = photo::read_photo(dir / "flat.png");
  EXPECT_NE(out.samples, in.samples);  // a flat image has no edges of its own: the SVG's were used
}

TEST(CornsweetCli, BorderMarginZeroEndsTheProfilesAtTheBorder) {
  // a step edge leaving the photo at 30 degrees: by default its profile goes
  // on to the border; --border-margin 0 (meshes over the photo alone) leaves
  // the wedge between its end ray and the border unchanged
  ScratchDir dir;
  const double t = std::tan(M_PI / 6);
  photo::write_photo(synthetic(240, 80, [&](double x, double y) { return y < 40 + (x - 120) * t ? 0.3 : 0.6; }), dir / "in.png");
  const std::string in = quote(dir / "in.png");
  ASSERT_EQ(run_surf2d("cornsweet " + in + " -o " + quote(dir / "auto.png"), dir).code, 0);
  ASSERT_EQ(run_surf2d("cornsweet " + in + " -o " + quote(dir / "zero.png") + " --border-margin 0", dir).code, 0);
  const photo::Photo p = photo::read_photo(dir / "in.png"), a = photo::read_photo(dir / "auto.png"),
                     z = photo::read_photo(dir / "zero.png");
  // the top row, 12..40 px right of where the edge leaves (x = 50.7): the wedge below the edge
  int changed_auto = 0, changed_zero = 0;
  for (int x = 63; x < 91; ++x) {
    changed_auto += a.pixel(x, 0)[0] != p.pixel(x, 0)[0];
    changed_zero += z.pixel(x, 0)[0] != p.pixel(x, 0)[0];
  }
  EXPECT_EQ(changed_auto, 28);
  EXPECT_EQ(changed_zero, 0);
  const RunResult bad = run_surf2d("cornsweet " + in + " -o " + quote(dir / "x.png") + " --border-margin -3", dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--border-margin"), std::string::npos) << bad.err;
}

}  // namespace surf2d::test
