// The `surf2d` command line: help, exit codes (0 ok, 1 bad input, 2 bad usage),
// diagnostics on stderr, and what each subcommand writes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "gradmesh/png.h"
#include "gradmesh/view.h"
#include "halfedge/io.h"
#include "tests/apps/run.h"

namespace surf2d::test {
namespace {

const std::vector<std::string> kCommands = {"render", "refine", "check", "convert", "montage"};

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

TEST(Cli, TopLevelHelpListsTheSubcommands) {
  ScratchDir dir;
  const RunResult r = run_surf2d("--help", dir);
  EXPECT_EQ(r.code, 0);
  for (const char* name : {"render", "refine", "check", "convert"})
    EXPECT_NE(r.out.find(name), std::string::npos) << name << " missing from:\n" << r.out;
  EXPECT_EQ(r.out.find("montage"), std::string::npos) << "montage is a hidden helper";
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(Cli, EverySubcommandHasHelp) {
  ScratchDir dir;
  for (const auto& name : kCommands) {
    const RunResult r = run_surf2d(name + " --help", dir);
    EXPECT_EQ(r.code, 0) << name;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << name << ":\n" << r.out;
    EXPECT_NE(r.out.find(name), std::string::npos) << name << ":\n" << r.out;
  }
  const RunResult render = run_surf2d("render --help", dir);
  for (const char* option : {"--levels", "--width", "--height", "--view", "--space", "--scheme",
                             "--interpolate-positions", "--threads", "--16bit"})
    EXPECT_NE(render.out.find(option), std::string::npos) << option;
}

TEST(Cli, VersionExitsZero) {
  ScratchDir dir;
  const RunResult r = run_surf2d("--version", dir);
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("surf2d"), std::string::npos);
}

TEST(Cli, MissingOrUnknownSubcommandIsUsageError) {
  ScratchDir dir;
  for (const std::string args : {"", "frobnicate", "--bogus"}) {
    const RunResult r = run_surf2d(args, dir);
    EXPECT_EQ(r.code, 2) << "'" << args << "'";
    EXPECT_TRUE(starts_with(r.err, "surf2d: error: ")) << r.err;
  }
}

TEST(Cli, UnknownOptionIsUsageErrorForEverySubcommand) {
  ScratchDir dir;
  const std::string grid = quote(example("grid"));
  const std::string out_png = quote(dir / "out.png");
  const std::vector<std::string> calls = {
      "render " + grid + " -o " + out_png + " --bogus",
      "refine " + grid + " -o " + quote(dir / "r.obj") + " --bogus",
      "check " + grid + " --bogus",
      "convert " + grid + " " + quote(dir / "c.obj") + " --bogus",
      "montage " + out_png + " " + out_png + " --bogus",
  };
  for (const auto& call : calls) {
    const RunResult r = run_surf2d(call, dir);
    EXPECT_EQ(r.code, 2) << call;
    EXPECT_TRUE(starts_with(r.err, "surf2d: error: ")) << r.err;
    EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "out.png"));
  EXPECT_FALSE(fs::exists(dir / "r.obj"));
  EXPECT_FALSE(fs::exists(dir / "c.obj"));
}

TEST(Cli, BadOptionValuesAreUsageErrors) {
  ScratchDir dir;
  const std::string grid = quote(example("grid"));
  const std::string render = "render " + grid + " -o " + quote(dir / "out.png") + " ";
  const std::vector<std::string> calls = {
      render + "--levels -1",
      render + "--levels many",
      render + "--scheme loop",
      render + "--space hsv",
      render + "--width 0",
      render + "--height -5",
      render + "--view 1,2,3",
      render + "--view 0,0,x,1",
      render + "--view 10,0,0,10",  // x1 < x0
      render + "--threads -2",
      "render " + grid + " -o " + quote(dir / "out.jpg"),
      "render " + grid,  // -o is required
      "refine " + grid + " -o " + quote(dir / "out.xyz"),
      "refine " + grid + " -o " + quote(dir / "out.obj") + " --binary",
      "convert " + grid + " " + quote(dir / "out.obj") + " --binary",
      "convert " + grid,
  };
  for (const auto& call : calls) {
    const RunResult r = run_surf2d(call, dir);
    EXPECT_EQ(r.code, 2) << call << "\n" << r.err;
    EXPECT_TRUE(starts_with(r.err, "surf2d: error: ")) << call << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "out.png"));
  EXPECT_FALSE(fs::exists(dir / "out.obj"));
}

TEST(Cli, MalformedInputIsBadInputNamingTheFile) {
  ScratchDir dir;
  write_text(dir / "broken.gmesh.json", "{\"format\": \"surf2d-gradient-mesh\", \"version\": 1, \"vertices\": [");
  write_text(dir / "broken.obj", "v 0 0 0\nv 1 0 0\nv 0 zz 0\nf 1 2 3\n");
  for (const char* file : {"broken.gmesh.json", "broken.obj"}) {
    const std::string in = quote(dir / file);
    const std::vector<std::string> calls = {
        "render " + in + " -o " + quote(dir / "out.png"),
        "refine " + in + " -o " + quote(dir / "out.ply"),
        "check " + in,
        "convert " + in + " " + quote(dir / "out.off"),
    };
    for (const auto& call : calls) {
      const RunResult r = run_surf2d(call, dir);
      EXPECT_EQ(r.code, 1) << call;
      EXPECT_TRUE(starts_with(r.err, "surf2d: error: ")) << r.err;
      EXPECT_NE(r.err.find(file), std::string::npos) << call << "\n" << r.err;
    }
  }
  EXPECT_FALSE(fs::exists(dir / "out.png"));
  EXPECT_FALSE(fs::exists(dir / "out.ply"));
  EXPECT_FALSE(fs::exists(dir / "out.off"));
}

TEST(Cli, InvalidTopologyIsBadInput) {
  ScratchDir dir;
  // Three triangles on the edge 1-2: not a manifold.
  write_text(dir / "fan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 -1 0\n"
                               "f 1 2 3\nf 2 1 4\nf 1 2 5\n");
  const RunResult r = run_surf2d("check " + quote(dir / "fan.obj"), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(starts_with(r.err, "surf2d: error: ")) << r.err;
  EXPECT_NE(r.err.find("fan.obj"), std::string::npos) << r.err;
}

TEST(Cli, MissingInputFileIsBadInput) {
  ScratchDir dir;
  const RunResult r = run_surf2d("check " + quote(dir / "nowhere.gmesh.json"), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(starts_with(r.err, "surf2d: error: ")) << r.err;
  EXPECT_NE(r.err.find("nowhere.gmesh.json"), std::string::npos) << r.err;
  const RunResult r2 = run_surf2d("render " + quote(dir / "nowhere.obj") + " -o " + quote(dir / "x.png"), dir);
  EXPECT_EQ(r2.code, 1);
  EXPECT_NE(r2.err.find("nowhere.obj"), std::string::npos) << r2.err;
}

TEST(Cli, UnwritableOutputIsBadInputAndLeavesNothing) {
  ScratchDir dir;
  const fs::path target = dir / "no" / "such" / "dir" / "out.png";
  const RunResult r = run_surf2d("render " + quote(example("star")) + " -o " + quote(target) + " --width 32", dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(starts_with(r.err, "surf2d: error: ")) << r.err;
  EXPECT_FALSE(fs::exists(target));
}

TEST(Render, WritesTheRequestedSize) {
  ScratchDir dir;
  const fs::path png = dir / "grid.png";
  const RunResult r = run_surf2d("render " + quote(example("grid")) + " -o " + quote(png) +
                                     " --width 64 --height 40 --levels 3",
                                 dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  int depth = 0;
  const Image image = read_png(png, &depth);
  EXPECT_EQ(image.width, 64);
  EXPECT_EQ(image.height, 40);
  EXPECT_EQ(depth, 8);
}

TEST(Render, LevelsBeyondWhatTheOutputShowsAreWarned) {
  ScratchDir dir;
  const fs::path png = dir / "star.png";
  // At 40 pixels the star's refined edges are below a pixel long after a few
  // levels: level 8 is allowed (the picture is written) but warned.
  const RunResult deep = run_surf2d("render " + quote(example("star")) + " -o " + quote(png) + " -W 40 --levels 8", dir);
  ASSERT_EQ(deep.code, 0) << deep.err;
  EXPECT_NE(deep.err.find("warning: --levels 8: at 40x"), std::string::npos) << deep.err;
  EXPECT_NE(deep.err.find("without a visible change"), std::string::npos) << deep.err;
  EXPECT_EQ(read_png(png).width, 40);
  // Levels the output can show: no warning.
  const RunResult shallow = run_surf2d("render " + quote(example("star")) + " -o " + quote(png) + " -W 400 --levels 3", dir);
  ASSERT_EQ(shallow.code, 0) << shallow.err;
  EXPECT_EQ(shallow.err.find("warning"), std::string::npos) << shallow.err;
}

TEST(Render, MissingSideFollowsTheDefaultViewAspect) {
  ScratchDir dir;
  // creases.gmesh.json is wider than tall, so the aspect matters.
  const fs::path mesh_path = example("creases");
  const View view = default_view(read_mesh(mesh_path));
  ASSERT_GT(view.x1 - view.x0, 1.3 * (view.y1 - view.y0));
  struct Case {
    std::string args;
    ImageSize expected;
  };
  const std::vector<Case> cases = {
      {"--width 120", resolve_size(view, 120, std::nullopt)},
      {"--height 50", resolve_size(view, std::nullopt, 50)},
      {"", resolve_size(view, 800, std::nullopt)},  // default width 800
  };
  for (const auto& c : cases) {
    const fs::path png = dir / "out.png";
    const RunResult r = run_surf2d("render " + quote(mesh_path) + " -o " + quote(png) + " --levels 3 " + c.args, dir);
    ASSERT_EQ(r.code, 0) << c.args << "\n" << r.err;
    const Image image = read_png(png);
    EXPECT_EQ(image.width, c.expected.width) << c.args;
    EXPECT_EQ(image.height, c.expected.height) << c.args;
  }
  EXPECT_EQ(cases[0].expected.height,
            static_cast<int>(std::lround(120 * (view.y1 - view.y0) / (view.x1 - view.x0))));
  EXPECT_EQ(cases[2].expected.width, 800);
}

TEST(Render, ExplicitViewSetsAspectAndYPointsDown) {
  ScratchDir dir;
  const fs::path png = dir / "top.png";
  // The top half of the grid (mesh y in [0, 200] with y down): 2:1 aspect.
  const RunResult r = run_surf2d("render " + quote(example("grid")) + " -o " + quote(png) +
                                     " --view 0,0,400,200 --width 100 --levels 4",
                                 dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image image = read_png(png);
  ASSERT_EQ(image.width, 100);
  ASSERT_EQ(image.height, 50);
  const Mesh grid = read_mesh(example("grid"));
  // Pixel (12, 12) covers mesh (50, 50) near the top-left vertex 0 at (40, 40);
  // with y up it would show vertex 20 at (40, 360) instead.
  ASSERT_EQ(grid.positions[0], (Vec2{40, 40}));
  const auto px = image.at(12, 12);
  EXPECT_NEAR(px[3], 1.0f, 1e-6f);
  auto dist = [&](const Color3& c) {
    return std::fabs(px[0] - c[0]) + std::fabs(px[1] - c[1]) + std::fabs(px[2] - c[2]);
  };
  EXPECT_LT(dist(grid.colors[0]), 0.15f);
  EXPECT_GT(dist(grid.colors[20]), 0.5f);
  // Row 0 is above the mesh (y < 40 is outside): transparent.
  EXPECT_EQ(image.at(50, 1)[3], 0.0f);
}

TEST(Render, SixteenBitAndSerialMatchParallel) {
  ScratchDir dir;
  const std::string base = "render " + quote(example("decagon")) + " --width 72 --levels 4 ";
  ASSERT_EQ(run_surf2d(base + "-o " + quote(dir / "a.png") + " --threads 1", dir).code, 0);
  ASSERT_EQ(run_surf2d(base + "-o " + quote(dir / "b.png") + " --threads 2", dir).code, 0);
  EXPECT_EQ(slurp(dir / "a.png"), slurp(dir / "b.png")) << "serial and parallel renders differ";
  ASSERT_EQ(run_surf2d(base + "-o " + quote(dir / "c.png") + " --16bit", dir).code, 0);
  int depth = 0;
  const Image wide = read_png(dir / "c.png", &depth);
  EXPECT_EQ(depth, 16);
  const Image narrow = read_png(dir / "a.png");
  ASSERT_EQ(wide.pixels.size(), narrow.pixels.size());
  for (size_t i = 0; i < wide.pixels.size(); ++i) ASSERT_NEAR(wide.pixels[i], narrow.pixels[i], 0.5f / 255 + 1e-6f);
}

TEST(Render, SpaceAndSchemeOptionsChangeThePicture) {
  ScratchDir dir;
  const std::string base = "render " + quote(example("grid")) + " --width 48 --levels 3 ";
  ASSERT_EQ(run_surf2d(base + "-o " + quote(dir / "lab.png"), dir).code, 0);
  ASSERT_EQ(run_surf2d(base + "-o " + quote(dir / "srgb.png") + " --space srgb", dir).code, 0);
  ASSERT_EQ(run_surf2d(base + "-o " + quote(dir / "cc.png") + " --scheme catmull-clark", dir).code, 0);
  ASSERT_EQ(run_surf2d(base + "-o " + quote(dir / "bin.png") + " --scheme binary", dir).code, 0);
  const std::string lab = slurp(dir / "lab.png");
  EXPECT_NE(lab, slurp(dir / "srgb.png"));
  EXPECT_NE(lab, slurp(dir / "cc.png"));
  EXPECT_NE(lab, slurp(dir / "bin.png"));
}

void expect_same_mesh(const Mesh& a, const Mesh& b, const std::string& what) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices()) << what;
  ASSERT_EQ(a.face_offsets, b.face_offsets) << what;
  EXPECT_EQ(a.face_vertices, b.face_vertices) << what;
  for (int v = 0; v < a.num_vertices(); ++v) {
    EXPECT_EQ(a.positions[v], b.positions[v]) << what << " vertex " << v;
    EXPECT_EQ(a.colors[v], b.colors[v]) << what << " vertex " << v;
  }
}

TEST(Convert, RoundTripsKeepPositionsColorsAndFaces) {
  ScratchDir dir;
  const Mesh original = read_mesh(example("mixed"));
  const std::vector<std::string> hops = {"m.obj", "m.ply", "m.off"};
  for (const auto& hop : hops) {
    for (bool binary : {false, true}) {
      if (binary && hop != "m.ply") continue;
      const fs::path mid = dir / hop, back = dir / "back.gmesh.json";
      const RunResult r1 =
          run_surf2d("convert " + quote(example("mixed")) + " " + quote(mid) + (binary ? " --binary" : ""), dir);
      ASSERT_EQ(r1.code, 0) << r1.err;
      const RunResult r2 = run_surf2d("convert " + quote(mid) + " " + quote(back), dir);
      ASSERT_EQ(r2.code, 0) << r2.err;
      expect_same_mesh(original, read_mesh(back), hop + (binary ? " (binary)" : ""));
    }
  }
  if (hops.size() == 3) {
    const std::string ply = slurp(dir / "m.ply");
    EXPECT_NE(ply.find("binary_little_endian"), std::string::npos);
  }
}

TEST(Convert, OutputAsMinusOEqualsTheSecondPositional) {
  // `-o` as in render, refine and edit, or the second positional; not both
  ScratchDir dir;
  const fs::path a = dir / "a.ply", b = dir / "b.ply";
  const RunResult r1 = run_surf2d("convert " + quote(example("mixed")) + " " + quote(a), dir);
  ASSERT_EQ(r1.code, 0) << r1.err;
  const RunResult r2 = run_surf2d("convert " + quote(example("mixed")) + " -o " + quote(b), dir);
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_EQ(slurp(a), slurp(b));
  const RunResult both = run_surf2d("convert " + quote(example("mixed")) + " " + quote(a) + " -o " + quote(b), dir);
  EXPECT_EQ(both.code, 2) << both.err;
}

TEST(Convert, RefusesToDropWeightsAndCreasesUnlessLossy) {
  ScratchDir dir;
  const fs::path obj = dir / "c.obj";
  RunResult r = run_surf2d("convert " + quote(example("creases")) + " " + quote(obj), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(starts_with(r.err, "surf2d: error: ")) << r.err;
  EXPECT_NE(r.err.find("cannot store the 24 directional weights and 6 crease sharpnesses of " +
                       example("creases").string()),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("nothing was written"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--lossy"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(obj));
  // An existing file is kept as it was.
  {
    std::ofstream(obj) << "previous\n";
  }
  r = run_surf2d("convert " + quote(example("creases")) + " " + quote(obj), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(slurp(obj), "previous\n");
  // --lossy: written, and the warning says what was dropped.
  r = run_surf2d("convert " + quote(example("creases")) + " " + quote(obj) + " --lossy", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(starts_with(r.err, "surf2d: warning: ")) << r.err;
  EXPECT_NE(r.err.find("24 directional weights and 6 crease sharpnesses"), std::string::npos) << r.err;
  expect_same_mesh(read_mesh(example("creases")), read_mesh(obj), "obj");
  // A mesh without them converts without --lossy, silently.
  r = run_surf2d("convert " + quote(example("mixed")) + " " + quote(dir / "m.obj"), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  // The native format keeps them: no warning, and the round trip is exact.
  const RunResult r2 = run_surf2d("convert " + quote(example("creases")) + " " + quote(dir / "c.gmesh.json"), dir);
  ASSERT_EQ(r2.code, 0);
  EXPECT_TRUE(r2.err.empty()) << r2.err;
  const Mesh a = read_mesh(example("creases")), b = read_mesh(dir / "c.gmesh.json");
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ(a.sharpness, b.sharpness);
  expect_same_mesh(a, b, "json");
}

TEST(Refine, GridVertexAndFaceCounts) {
  ScratchDir dir;
  // A 4x4 grid of quads: the ternary step makes it 12x12, each Catmull-Clark step doubles.
  struct Case {
    std::string args;
    int n;  // quads per side
  };
  for (const Case& c : {Case{"--levels 0", 4}, Case{"--levels 1", 12}, Case{"--levels 2", 24},
                        Case{"--levels 3", 48}, Case{"--levels 2 --scheme catmull-clark", 16}}) {
    const fs::path out = dir / "r.obj";
    const RunResult r = run_surf2d("refine " + quote(example("grid")) + " -o " + quote(out) + " " + c.args, dir);
    ASSERT_EQ(r.code, 0) << c.args << "\n" << r.err;
    const Mesh refined = read_mesh(out);
    EXPECT_EQ(refined.num_vertices(), (c.n + 1) * (c.n + 1)) << c.args;
    EXPECT_EQ(refined.num_faces(), c.n * c.n) << c.args;
    for (int f = 0; f < refined.num_faces(); ++f) ASSERT_EQ(refined.face_size(f), 4);
  }
}

TEST(Refine, FirstVerticesDescendFromTheControlVertices) {
  ScratchDir dir;
  const Mesh control = read_mesh(example("grid"));
  const int n = control.num_vertices();
  // --limit: the first n vertices are the limit points of the control
  // vertices; colours are interpolated (Condition 1), positions lie close.
  const fs::path limit = dir / "limit.gmesh.json";
  ASSERT_EQ(run_surf2d("refine " + quote(example("grid")) + " -o " + quote(limit) + " --levels 3 --limit", dir).code, 0);
  const Mesh a = read_mesh(limit);
  ASSERT_GT(a.num_vertices(), n);
  for (int v = 0; v < n; ++v) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.colors[v][k], control.colors[v][k], 2e-4) << "vertex " << v;
    // Control edges are 80 long. Directional weights also move the ternary
    // edge points, so a weighted vertex's limit point may drift further (but
    // stays within its third of the edges).
    bool weighted = false;
    for (const auto& [key, d] : control.weights) weighted = weighted || key.first == v || key.second == v;
    EXPECT_LT(norm(a.positions[v] - control.positions[v]), weighted ? 80.0 / 3 : 0.05 * 80) << "vertex " << v;
  }
  // --interpolate-positions: limit positions are the control positions.
  const fs::path exact = dir / "exact.gmesh.json";
  ASSERT_EQ(run_surf2d("refine " + quote(example("grid")) + " -o " + quote(exact) +
                           " --levels 3 --limit --interpolate-positions",
                       dir)
                .code,
            0);
  const Mesh b = read_mesh(exact);
  for (int v = 0; v < n; ++v) {
    EXPECT_NEAR(b.positions[v].x, control.positions[v].x, 1e-6) << "vertex " << v;
    EXPECT_NEAR(b.positions[v].y, control.positions[v].y, 1e-6) << "vertex " << v;
  }
  // Without --limit only positions and colours change: same numbering and faces.
  const fs::path raw = dir / "raw.gmesh.json";
  ASSERT_EQ(run_surf2d("refine " + quote(example("grid")) + " -o " + quote(raw) + " --levels 3", dir).code, 0);
  const Mesh c = read_mesh(raw);
  EXPECT_EQ(c.num_vertices(), a.num_vertices());
  EXPECT_EQ(c.face_vertices, a.face_vertices);
  EXPECT_EQ(c.face_offsets, a.face_offsets);
}

TEST(Check, ReportsTheGridCounts) {
  ScratchDir dir;
  const RunResult r = run_surf2d("check " + quote(example("grid")), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* line : {"vertices 25, edges 40 (16 on the boundary), faces 16", "1 connected component",
                           "4-gon x16", "2: 4 3: 12 4: 9", "boundary loops: 1 (vertices: 16)",
                           "weights: 6 set", "folds: 0 of", "valid"})
    EXPECT_NE(r.out.find(line), std::string::npos) << "'" << line << "' missing from:\n" << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(Check, ReportsHolesNgonsAndCreases) {
  ScratchDir dir;
  const RunResult annulus = run_surf2d("check " + quote(example("annulus")), dir);
  ASSERT_EQ(annulus.code, 0);
  EXPECT_NE(annulus.out.find("boundary loops: 2 (vertices: 16 16)"), std::string::npos) << annulus.out;
  const RunResult decagon = run_surf2d("check " + quote(example("decagon")), dir);
  EXPECT_NE(decagon.out.find("10-gon x1"), std::string::npos) << decagon.out;
  const RunResult fan = run_surf2d("check " + quote(example("fan12")), dir);
  EXPECT_NE(fan.out.find("12: 1"), std::string::npos) << fan.out;
  const RunResult creases = run_surf2d("check " + quote(example("creases")), dir);
  EXPECT_NE(creases.out.find("creases: 3 sharp, 3 semi-sharp"), std::string::npos) << creases.out;
}

TEST(Check, WarnsAboutWeightsThatFold) {
  ScratchDir dir;
  // One quad with d_01 + d_10 = 1.8 + 0.9 > 2 on edge 0-1.
  write_text(dir / "fold.gmesh.json", R"({
  "format": "surf2d-gradient-mesh", "version": 1,
  "vertices": [{"xy": [0, 0], "rgb": [1, 0, 0]}, {"xy": [100, 0], "rgb": [0, 1, 0]},
               {"xy": [100, 100], "rgb": [0, 0, 1]}, {"xy": [0, 100], "rgb": [1, 1, 0]}],
  "faces": [[0, 1, 2, 3]],
  "weights": [{"from": 0, "to": 1, "d": 1.8}, {"from": 1, "to": 0, "d": 0.9}]
})");
  const RunResult r = run_surf2d("check " + quote(dir / "fold.gmesh.json"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("surf2d: warning: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("edge (0, 1): weights d(0->1) = 1.8"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("valid, with warnings"), std::string::npos) << r.out;
}

TEST(Montage, LaysOutTilesInAGrid) {
  ScratchDir dir;
  for (const char* name : {"star", "grid", "annulus"})
    ASSERT_EQ(run_surf2d("render " + quote(example(name)) + " -o " + quote(dir / (std::string(name) + ".png")) +
                             " --width 40 --levels 3",
                         dir)
                  .code,
              0);
  const RunResult r = run_surf2d("montage " + quote(dir / "sheet.png") + " " + quote(dir / "star.png") + " " +
                                     quote(dir / "grid.png") + " " + quote(dir / "annulus.png") +
                                     " --tile 64 --columns 2",
                                 dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image sheet = read_png(dir / "sheet.png");
  // 2 columns x 2 rows of 64 px tiles, 12 px gaps, 24 px label rows.
  EXPECT_EQ(sheet.width, 2 * (64 + 12) + 12);
  EXPECT_EQ(sheet.height, 2 * (64 + 24 + 12) + 12);
  const RunResult missing = run_surf2d("montage " + quote(dir / "s2.png") + " " + quote(dir / "none.png"), dir);
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("none.png"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace surf2d::test
