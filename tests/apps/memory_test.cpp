// The memory guard (apps/memory_guard.h) against measured peaks: each command
// runs with SURF2D_MEMORY_REPORT=1, which prints the estimated peak of every
// stage, and the test measures the child's peak resident set (wait4). The
// estimate must cover the measured peak (the guard would otherwise let a job
// exhaust memory) without overstating it by more than a factor 2.5 (it would
// otherwise refuse jobs that fit). Also: a limit below the estimate refuses
// the job up front, naming the estimate, the limit and what to change.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "tests/apps/run.h"

extern char** environ;

namespace surf2d::test {
namespace {

struct Measured {
  int code = -1;
  double peak_mib = 0;      ///< measured peak resident set
  double estimate_mib = 0;  ///< largest estimate the command printed
  std::string err;
};

/// Runs surf2d with `env` added to the environment; stderr is captured.
Measured measure(const std::vector<std::string>& args, const ScratchDir& dir,
                 const std::vector<std::string>& env = {"SURF2D_MEMORY_REPORT=1"}) {
  std::vector<std::string> all = {SURF2D_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> envs(env);
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind("SURF2D_MEMORY", 0) != 0) envs.push_back(*e);
  std::vector<char*> envp;
  for (std::string& e : envs) envp.push_back(e.data());
  envp.push_back(nullptr);
  const std::string err_path = (dir / "memory_stderr.txt").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, SURF2D_EXE, &actions, nullptr, argv.data(), envp.data()), 0);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  struct rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  Measured m;
  m.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  m.err = slurp(err_path);
  // The kernel's peak resident set of the program (VmHWM), which surf2d
  // prints at exit with SURF2D_MEMORY_REPORT; wait4's ru_maxrss would include
  // this test's own memory (a spawned child inherits the parent's peak
  // across exec), so it only bounds it from above.
  std::smatch peak;
  if (std::regex_search(m.err, peak, std::regex(R"(measured peak ([0-9.]+) MiB)"))) m.peak_mib = std::stod(peak[1]);
  EXPECT_LE(m.peak_mib, static_cast<double>(usage.ru_maxrss) / 1024.0 + 1) << "VmHWM above getrusage's peak";
  const std::regex re(R"(estimated peak ([0-9.]+) (MiB|GiB))");
  for (auto it = std::sregex_iterator(m.err.begin(), m.err.end(), re); it != std::sregex_iterator(); ++it) {
    const double v = std::stod((*it)[1]) * ((*it)[2] == "GiB" ? 1024 : 1);
    m.estimate_mib = std::max(m.estimate_mib, v);
  }
  return m;
}

/// An n x n grid of quads (native JSON, colours varying), written by the test.
fs::path grid(const ScratchDir& dir, int n) {
  const fs::path p = dir / ("grid" + std::to_string(n) + ".gmesh.json");
  std::ofstream out(p, std::ios::binary);
  out << "{\"format\": \"surf2d-gradient-mesh\", \"version\": 1, \"vertices\": [";
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x)
      out << (x || y ? ",\n" : "\n") << "{\"xy\": [" << x << ", " << y << "], \"rgb\": [" << (x % 7) / 7.0 << ", "
          << (y % 5) / 5.0 << ", 0.5]}";
  out << "],\n\"faces\": [";
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const int a = y * (n + 1) + x;
      out << (x || y ? ",\n" : "\n") << "[" << a << ", " << a + 1 << ", " << a + n + 2 << ", " << a + n + 1 << "]";
    }
  out << "]}\n";
  return p;
}

/// One n-gon (a circle) as OBJ.
fs::path ngon(const ScratchDir& dir, int n) {
  const fs::path p = dir / ("ngon" + std::to_string(n) + ".obj");
  std::ofstream out(p, std::ios::binary);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    out << "v " << 100 * std::cos(a) << " " << 100 * std::sin(a) << " 0 " << (i % 10) / 10.0 << " 0.5 0.5\n";
  }
  out << "f";
  for (int i = 1; i <= n; ++i) out << " " << i;
  out << "\n";
  return p;
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

void expect_estimate_covers(const Measured& m, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(m.code, 0) << m.err;
  ASSERT_GT(m.estimate_mib, 0) << "no estimate printed: " << m.err;
  ASSERT_GT(m.peak_mib, 0) << "no measured peak printed: " << m.err;
  // ASan's redzones, quarantine and shadow memory change every peak: the
  // estimates model the real program, so only the normal build compares.
  if (kAddressSanitizer) return;
  std::cout << "[ info ] " << what << ": measured peak " << m.peak_mib << " MiB, estimated " << m.estimate_mib
            << " MiB (" << m.estimate_mib / m.peak_mib << "x)\n";
  EXPECT_GE(m.estimate_mib, m.peak_mib) << "the guard underestimates: " << m.err;
  EXPECT_LE(m.estimate_mib, 2.5 * m.peak_mib) << "the guard overstates: " << m.err;
}

TEST(MemoryGuard, EstimatesCoverTheMeasuredPeaks) {
  ScratchDir dir;
  // Under ASan (which only checks that every run is clean) the same runs on
  // smaller inputs (in the normal build this test is the suite's second longest).
  const std::string g40 = grid(dir, kAddressSanitizer ? 20 : 40).string();
  const std::string g120 = grid(dir, kAddressSanitizer ? 40 : 120).string();
  const std::string n2000 = ngon(dir, kAddressSanitizer ? 500 : 2000).string();
  const std::string out = (dir / "out.obj").string(), png = (dir / "out.png").string();
  expect_estimate_covers(measure({"check", g120}, dir), "check, 14k quads");
  expect_estimate_covers(measure({"check", g40, "--levels", "5"}, dir), "check, 1.6k quads, 5 levels");
  expect_estimate_covers(measure({"check", n2000}, dir), "check, one 2000-gon");
  expect_estimate_covers(measure({"refine", g120, "-o", out, "--levels", "2"}, dir), "refine, 14k quads, 2 levels");
  expect_estimate_covers(measure({"refine", n2000, "-o", out, "--levels", "1", "--interpolate-positions"}, dir),
                         "refine, one 2000-gon, limit projection");
  expect_estimate_covers(measure({"render", g40, "-o", png, "-W", "2000"}, dir), "render, 2000 pixels wide");
  expect_estimate_covers(measure({"render", g120, "-o", png, "-W", "300", "--levels", "3"}, dir),
                         "render, 14k quads, 3 levels");
  // Adaptive renders: the estimate is made again with the tessellation's
  // size before it is allocated (render's on_tessellation_size); the float
  // image is never made (render_png).
  const std::string flower = std::string(SURF2D_SOURCE_DIR) + "/examples/flower.gmesh.json";
  for (const char* width : {"1920", kAddressSanitizer ? "1024" : "4096"})
    expect_estimate_covers(measure({"render", flower, "-o", png, "-W", width}, dir),
                           std::string("render examples/flower adaptive, ") + width + " pixels wide");
  expect_estimate_covers(measure({"render", flower, "-o", png, "-W", "1000", "--scheme", "binary", "--16bit"}, dir),
                         "render examples/flower adaptive, binary, 16 bit");
  expect_estimate_covers(measure({"edit", g120, "-o", (dir / "e.gmesh.json").string(), "--level", "2", "--vertex",
                                  "5", "--move", "0.1,0.1"},
                                 dir),
                         "edit at level 2 of 14k quads");
  expect_estimate_covers(measure({"convert", g120, out}, dir), "convert 14k quads to OBJ");
}

TEST(MemoryGuard, RefusesUpFrontWithTheEstimateAndTheLimit) {
  ScratchDir dir;
  const std::string g60 = grid(dir, 60).string();
  const fs::path out = dir / "out.obj";
  const Measured m = measure({"refine", g60, "-o", out.string(), "--levels", "6"}, dir,
                             {"SURF2D_MEMORY_LIMIT=200M"});
  EXPECT_EQ(m.code, 1) << m.err;
  EXPECT_NE(m.err.find("surf2d refine " + g60 + "' would need about"), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("the refinement to level 6"), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("more than the limit of 200.0 MiB (SURF2D_MEMORY_LIMIT)"), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("use fewer --levels"), std::string::npos) << m.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_LT(m.peak_mib, 120) << "refused before allocating";
  // A malformed limit is a usage error naming the variable.
  const Measured bad = measure({"check", g60}, dir, {"SURF2D_MEMORY_LIMIT=lots"});
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("SURF2D_MEMORY_LIMIT='lots'"), std::string::npos) << bad.err;
}

// Vector export refines to its patch level: refused up front like render
// (it used to reach the refiner's 8 GiB budget and exit 2 with "Use fewer
// levels", an option convert does not have), with advice that fits.
TEST(MemoryGuard, VectorExportIsRefusedWithTheEstimate) {
  ScratchDir dir;
  const std::string g120 = grid(dir, 120).string();
  const fs::path pdf = dir / "out.pdf";
  // (reading fits in 60 MiB; the 130k patches of level 1 do not)
  const Measured m = measure({"convert", g120, pdf.string()}, dir, {"SURF2D_MEMORY_LIMIT=200M"});
  EXPECT_EQ(m.code, 1) << m.err;
  EXPECT_NE(m.err.find("would need about"), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("the refinement to level 1, which would have"), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("the patches of its 129600 faces"), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("level 1 is the first level whose faces can all be patches (ternary scheme); --scheme "
                       "catmull-clark or binary refines less"),
            std::string::npos)
      << m.err;
  EXPECT_FALSE(fs::exists(pdf));
  // A deeper --patch-level asked for: the command's own advice.
  const Measured deep = measure({"render", g120, "-o", pdf.string(), "--patch-level", "3"}, dir,
                                {"SURF2D_MEMORY_LIMIT=200M"});
  EXPECT_EQ(deep.code, 1) << deep.err;
  EXPECT_NE(deep.err.find("the refinement to level 3"), std::string::npos) << deep.err;
  EXPECT_NE(deep.err.find("use a lower --patch-level (the first whose faces can all be patches is 1)"),
            std::string::npos)
      << deep.err;
  EXPECT_FALSE(fs::exists(pdf));
}

TEST(MemoryGuard, AHugeNgonIsCheckedInLinearMemory) {
  // The ternary step's face points read every vertex of their face. Written
  // as dense rows a 40000-gon needed ~20 GiB of tables (it used to grow until
  // the kernel killed it, then was refused); factorised through the face's
  // centroid (subdivide/detail/face_centroids.h) it is checked in well under
  // 1 GiB.
  ScratchDir dir;
  const std::string n = ngon(dir, 40000).string();
  const Measured m = measure({"check", n}, dir, {"SURF2D_MEMORY_LIMIT=8G"});
  EXPECT_EQ(m.code, 0) << m.err;
  EXPECT_LT(m.peak_mib, 1024);
  // Under a small limit it is still refused up front, with the estimate.
  const Measured small = measure({"check", n}, dir, {"SURF2D_MEMORY_LIMIT=100M"});
  EXPECT_EQ(small.code, 1) << small.err;
  EXPECT_NE(small.err.find("would need about"), std::string::npos) << small.err;
  EXPECT_NE(small.err.find("the refinement to level 3, which would have"), std::string::npos) << small.err;
  EXPECT_NE(small.err.find("--no-folds"), std::string::npos) << small.err;
  EXPECT_LT(small.peak_mib, 200);
  // Without the fold test (no refinement) it is checked.
  const Measured ok = measure({"check", n, "--no-folds"}, dir, {"SURF2D_MEMORY_LIMIT=100M"});
  EXPECT_EQ(ok.code, 0) << ok.err;
}

TEST(MemoryGuard, AFarHandleSvgRendersInBoundedMemory) {
  // A mesh gradient with a handle at 3e7 (fuzz/regressions/svg_mesh): the
  // patch spans 10^7 pixels and its adaptive tessellation was planned at 195M
  // vertices for 120 x 120 pixels, which ran out of memory (23 GB, killed).
  // Over the tessellation's budget it is planned, not allocated, and the
  // render falls back to the uniform automatic levels, saying so.
  ScratchDir dir;
  const std::string svg =
      (fs::path(SURF2D_SOURCE_DIR) / "fuzz" / "regressions" / "svg_mesh" / "far-handle-long-side-grid-blowup.svg").string();
  const Measured m = measure({"render", svg, "-o", (dir / "far.png").string()}, dir);
  EXPECT_EQ(m.code, 0) << m.err;
  EXPECT_NE(m.err.find("rendered by uniform refinement"), std::string::npos) << m.err;
  EXPECT_GT(m.peak_mib, 0) << m.err;
  if (!kAddressSanitizer) EXPECT_LT(m.peak_mib, 200) << m.err;
  EXPECT_TRUE(fs::exists(dir / "far.png"));
}

}  // namespace
}  // namespace surf2d::test
