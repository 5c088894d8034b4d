// The limit surface as tensor patches (interchange/vector_surface.h) and its
// PDF / PostScript encodings (vector_export.h): colour bound against the exact
// limit, exact geometry, watertight bit-identical edges, outline, determinism,
// and the files read back by an independent decoder.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <regex>

#include "edits/mesh_file.h"
#include "core/color.h"
#include "core/errors.h"
#include "halfedge/io.h"
#include "interchange/colour_difference.h"
#include "interchange/patch_stream.h"
#include "interchange/vector_export.h"
#include "interchange/vector_surface.h"
#include "dense_check.h"
#include "patch_reader.h"
#include "t_junctions.h"
#include "subdivide/patches.h"
#include "subdivide/refiner.h"
#include "tests/core/dirty_heap.h"
#include "tests/meshes/meshes.h"

using namespace surf2d;
using test::dense_check;
using test::DenseCheck;

namespace {

Mesh example(const std::string& name) {
  return read_mesh(std::string(SURF2D_SOURCE_DIR) + "/examples/" + name + ".gmesh.json");
}

// Sharma, Wu & Dalal (2005), Table 1: Lab pairs and their CIEDE2000.
struct Pair {
  Lab a, b;
  double de;
};
const Pair kSharma[] = {
    {{50.0000, 2.6772, -79.7751}, {50.0000, 0.0000, -82.7485}, 2.0425},
    {{50.0000, 3.1571, -77.2803}, {50.0000, 0.0000, -82.7485}, 2.8615},
    {{50.0000, 2.8361, -74.0200}, {50.0000, 0.0000, -82.7485}, 3.4412},
    {{50.0000, -1.3802, -84.2814}, {50.0000, 0.0000, -82.7485}, 1.0000},
    {{50.0000, -1.1848, -84.8006}, {50.0000, 0.0000, -82.7485}, 1.0000},
    {{50.0000, -0.9009, -85.5211}, {50.0000, 0.0000, -82.7485}, 1.0000},
    {{50.0000, 0.0000, 0.0000}, {50.0000, -1.0000, 2.0000}, 2.3669},
    {{50.0000, -1.0000, 2.0000}, {50.0000, 0.0000, 0.0000}, 2.3669},
    {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0009}, 7.1792},
    {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0010}, 7.1792},
    {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0011}, 7.2195},
    {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0012}, 7.2195},
    {{50.0000, -0.0010, 2.4900}, {50.0000, 0.0009, -2.4900}, 4.8045},
    {{50.0000, -0.0010, 2.4900}, {50.0000, 0.0010, -2.4900}, 4.8045},
    {{50.0000, -0.0010, 2.4900}, {50.0000, 0.0011, -2.4900}, 4.7461},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 0.0000, -2.5000}, 4.3065},
    {{50.0000, 2.5000, 0.0000}, {73.0000, 25.0000, -18.0000}, 27.1492},
    {{50.0000, 2.5000, 0.0000}, {61.0000, -5.0000, 29.0000}, 22.8977},
    {{50.0000, 2.5000, 0.0000}, {56.0000, -27.0000, -3.0000}, 31.9030},
    {{50.0000, 2.5000, 0.0000}, {58.0000, 24.0000, 15.0000}, 19.4535},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 3.1736, 0.5854}, 1.0000},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 3.2972, 0.0000}, 1.0000},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 1.8634, 0.5757}, 1.0000},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 3.2592, 0.3350}, 1.0000},
    {{60.2574, -34.0099, 36.2677}, {60.4626, -34.1751, 39.4387}, 1.2644},
    {{63.0109, -31.0961, -5.8663}, {62.8187, -29.7946, -4.0864}, 1.2630},
    {{61.2901, 3.7196, -5.3901}, {61.4292, 2.2480, -4.9620}, 1.8731},
    {{35.0831, -44.1164, 3.7933}, {35.0232, -40.0716, 1.5901}, 1.8645},
    {{22.7233, 20.0904, -46.6940}, {23.0331, 14.9730, -42.5619}, 2.0373},
    {{36.4612, 47.8580, 18.3852}, {36.2715, 50.5065, 21.2231}, 1.4146},
    {{90.8027, -2.0831, 1.4410}, {91.1528, -1.6435, 0.0447}, 1.4441},
    {{90.9257, -0.5406, -0.9208}, {88.6381, -0.8985, -0.7239}, 1.5381},
    {{6.7747, -0.2908, -2.4247}, {5.8714, -0.0985, -2.2286}, 0.6377},
    {{2.0776, 0.0795, -1.1350}, {0.9033, -0.0636, -0.5514}, 0.9082},
};


/// Every patch edge as a key of its two end points' bits.
using EdgeKey = std::array<std::uint64_t, 4>;
EdgeKey key_of(Vec2 a, Vec2 b) {
  std::uint64_t k[4];
  std::memcpy(&k[0], &a.x, 8);
  std::memcpy(&k[1], &a.y, 8);
  std::memcpy(&k[2], &b.x, 8);
  std::memcpy(&k[3], &b.y, 8);
  EdgeKey x{k[0], k[1], k[2], k[3]}, y{k[2], k[3], k[0], k[1]};
  return std::min(x, y);
}

constexpr int kER[4][4] = {{0, 0, 0, 0}, {0, 1, 2, 3}, {3, 3, 3, 3}, {3, 2, 1, 0}};
constexpr int kEC[4][4] = {{0, 1, 2, 3}, {3, 3, 3, 3}, {3, 2, 1, 0}, {0, 0, 0, 0}};

}  // namespace

TEST(ColorDifference, FastSrgbEncodingMatchesTheCore) {
  // linear_to_srgb_fast against core/color.h's std::pow form: random values,
  // the segment boundaries, every power of two in range and just around it.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> xs = {0.0, 1e-300, 0.0031308, std::nextafter(0.0031308, 1.0), 0.5, 1.0, -0.25, 1.5, 7.0};
  for (int e = -9; e <= 0; ++e)
    for (double d : {-1e-16, 0.0, 1e-16}) xs.push_back(std::ldexp(1.0, e) * (1 + d));
  for (int i = 0; i < 200000; ++i) xs.push_back(i % 2 ? unit(rng) : std::pow(unit(rng), 6.0));  // many dark values
  double worst = 0;
  for (double x : xs) {
    const double fast = linear_to_srgb_fast(x), exact = linear_to_srgb(x);
    ASSERT_TRUE(std::isfinite(fast)) << x;
    worst = std::max(worst, std::fabs(fast - exact));
  }
  EXPECT_LT(worst, 1e-13);
  EXPECT_GT(linear_to_srgb_fast(0.5), linear_to_srgb_fast(0.25));  // (and not a copy of the same table entry)
}

TEST(ColorDifference, SharmaTable) {
  for (const Pair& p : kSharma) {
    EXPECT_NEAR(delta_e2000(p.a, p.b), p.de, 5e-5) << p.a[0] << "," << p.a[1] << "," << p.a[2];
    EXPECT_NEAR(delta_e2000(p.b, p.a), p.de, 5e-5);
    EXPECT_LT(delta_e2000(p.a, p.b), kDeltaE2000Over76 * delta_e76(p.a, p.b));
  }
  EXPECT_EQ(delta_e2000({50, 10, -20}, {50, 10, -20}), 0.0);
  // srgb_to_lab (table + fast cube root) against halfedge/colour.h's exact conversion.
  for (double r = 0; r <= 1.0; r += 0.0371)
    for (double g = 0; g <= 1.0; g += 0.0413)
      for (double b = 0; b <= 1.0; b += 0.0529) {
        const Lab fast = srgb_to_lab({r, g, b});
        const auto exact = linear_to_lab({srgb_to_linear(r), srgb_to_linear(g), srgb_to_linear(b)});
        ASSERT_LT(delta_e2000(fast, exact), 1e-4) << r << "," << g << "," << b;
      }
  // The bound holds on random pairs too, and the fast evaluation equals the
  // formulas as printed (near and far pairs, neutral and opposite hues).
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> L(0, 100), ab(-110, 110), d(-3, 3), far(-60, 60);
  for (int i = 0; i < 20000; ++i) {
    const Lab a{L(rng), ab(rng), ab(rng)}, b{a[0] + d(rng), a[1] + d(rng), a[2] + d(rng)};
    ASSERT_LT(delta_e2000(a, b), kDeltaE2000Over76 * delta_e76(a, b) + 1e-12);
    auto same = [](const Lab& x, const Lab& y) {
      const double r = delta_e2000_reference(x, y);
      ASSERT_NEAR(delta_e2000(x, y), r, 1e-8 * std::max(1.0, r));
    };
    same(a, b);
    const Lab c{L(rng), far(rng), far(rng)};
    same(a, c);
    const Lab n{a[0], 0, 0}, o{a[0] + d(rng), -a[1] + 0.2 * d(rng), -a[2] + 0.2 * d(rng)};  // nearly opposite hues
    same(a, n);
    same(n, a);
    same(a, o);
  }
}

TEST(VectorSurface, ColorBoundHoldsAgainstTheExactLimit) {
  // At 9 x 9 parameter points of every exact face (not the points the
  // exporter checks), the bilinear colour of the covering patch is within
  // the tolerance of the exact limit colour, and the patch passes through
  // the exact limit position.
  // Both corner-colour rules: minimax (the default) and exact corners.
  for (const std::string name : {"grid", "annulus", "creases", "lshape"}) {
    for (double tol : {1.0, 3.0, -1.0}) {
      const Mesh m = example(name);
      VectorExportOptions o;
      o.minimax_corners = tol > 0;
      if (tol < 0) tol = 1.0;
      o.tolerance = tol;
      RefineOptions ro;
      const VectorSurface s = build_vector_surface(m, Edits{}, ro, o);
      const VectorExportReport& rep = s.report;
      ASSERT_TRUE(rep.met) << name << ": " << rep.summary();
      EXPECT_LE(rep.color_error, tol);
      const DenseCheck dc = dense_check(m, s, ro);
      const double worst = dc.worst_color;
      EXPECT_LE(worst, tol * 1.02) << name << " tol " << tol << ": " << rep.summary();
      EXPECT_LT(dc.worst_position, 1e-9) << name;
      if (tol == 1.0) EXPECT_GT(worst, 0.3 * tol) << name << ": the bound should be used, not far undercut";
      if (tol > 1) EXPECT_LE(rep.patches, build_vector_surface(m, Edits{}, ro, VectorExportOptions{}).report.patches);
      if (!o.minimax_corners) {
        // Exact corners need more patches for the same bound (never fewer).
        const long long minimax = build_vector_surface(m, Edits{}, ro, VectorExportOptions{}).report.patches;
        EXPECT_GE(rep.patches, minimax) << name;
        std::cerr << name << ": " << rep.patches << " patches with exact corners, " << minimax << " with minimax corners\n";
      }
    }
  }
}

TEST(VectorSurface, NoisyGridChordsMeetTheBoundSerialEqualsParallel) {
  // A jittered grid with per-vertex colour noise (the benchmark's mesh,
  // smaller): faces fail in later rounds at centres or corners only, and the
  // chords that grow for them are chosen by cost (greedy set cover). The
  // result must still meet the bound at points the exporter does not check,
  // give the same bits serially and in parallel (the choice is serial, in
  // face order), and stay small (under 16 patches per face on average).
  const Mesh m = test::jittered_grid(16, 16, 400, 400, 7);
  VectorExportOptions serial, parallel;
  serial.threads = 1;
  parallel.threads = 2;
  const VectorSurface x = build_vector_surface(m, Edits{}, RefineOptions{}, serial);
  const VectorSurface y = build_vector_surface(m, Edits{}, RefineOptions{}, parallel);
  ASSERT_TRUE(x.report.met) << x.report.summary();
  EXPECT_GT(x.report.max_split, 1) << "the noise should need splits: " << x.report.summary();
  ASSERT_EQ(x.patches.xy.size(), y.patches.xy.size());
  EXPECT_EQ(std::memcmp(x.patches.xy.data(), y.patches.xy.data(), x.patches.xy.size() * 8), 0);
  EXPECT_EQ(std::memcmp(x.patches.rgb.data(), y.patches.rgb.data(), x.patches.rgb.size() * 4), 0);
  const DenseCheck dc = dense_check(m, x, RefineOptions{});
  EXPECT_LE(dc.worst_color, 1.02) << x.report.summary();
  EXPECT_GT(dc.worst_color, 0.3) << "the bound should be used, not far undercut";
  EXPECT_LT(dc.worst_position, 1e-9);
  EXPECT_LE(x.report.patches, 16LL * x.report.faces);
}

TEST(VectorSurface, ApproximatedFacesAreMeasuredInImageSpace) {
  // Extraordinary vertices and n-gons: the report states the approximation
  // error, the bound includes it, and a tighter tolerance goes deeper.
  for (const std::string name : {"fan12", "decagon", "mixed", "star"}) {
    const Mesh m = example(name);
    const VectorSurface s = build_vector_surface(m, Edits{}, RefineOptions{}, VectorExportOptions{});
    EXPECT_GT(s.report.approximate_faces, 0) << name;
    EXPECT_TRUE(s.report.met) << s.report.summary();
    EXPECT_LE(s.report.approximation_color_error, 0.5);
    EXPECT_EQ(s.report.folded_faces, 0);
    VectorExportOptions tight;
    tight.tolerance = 0.05;
    const VectorSurface t = build_vector_surface(m, Edits{}, RefineOptions{}, tight);
    EXPECT_LE(t.report.approximation_color_error, 0.025 + 1e-12) << name << ": " << t.report.summary();
    EXPECT_GE(t.report.level, s.report.level);
  }
}

TEST(VectorSurface, WatertightBitIdenticalEdgesAndOutline) {
  for (const std::string name : {"annulus", "decagon", "creases", "flower"}) {
    const Mesh m = example(name);
    const VectorSurface s = build_vector_surface(m, Edits{}, RefineOptions{}, VectorExportOptions{});
    const TensorPatches& P = s.patches;
    // Every patch edge, by its end points' bits: interior edges appear
    // exactly twice with bit-identical inner points, boundary edges once.
    std::map<EdgeKey, std::vector<std::array<Vec2, 4>>> edges;
    for (long long p = 0; p < P.size(); ++p)
      for (int e = 0; e < 4; ++e) {
        std::array<Vec2, 4> pts;
        for (int k = 0; k < 4; ++k) pts[k] = P.point(p, kER[e][k], kEC[e][k]);
        edges[key_of(pts[0], pts[3])].push_back(pts);
      }
    size_t once = 0;
    for (const auto& [key, list] : edges) {
      ASSERT_LE(list.size(), 2u) << name << ": an edge shared by more than two patches";
      if (list.size() == 1) {
        ++once;
        continue;
      }
      const auto& a = list[0];
      const auto& b = list[1];
      const bool same = std::memcmp(&a[1], &b[1], sizeof(Vec2)) == 0 && std::memcmp(&a[2], &b[2], sizeof(Vec2)) == 0;
      const bool reversed = std::memcmp(&a[1], &b[2], sizeof(Vec2)) == 0 && std::memcmp(&a[2], &b[1], sizeof(Vec2)) == 0;
      ASSERT_TRUE(same || reversed) << name << ": shared edge with different inner points";
    }
    // The edges seen once are exactly the outline's segments, and the sides
    // of coarse faces (adaptive levels) covered exactly by the fine sides
    // beside them (t_junctions.h): no crack.
    size_t outline_segments = 0;
    std::map<EdgeKey, int> outline_keys;
    for (const auto& loop : s.outline) {
      ASSERT_GE(loop.size(), 4u);
      ASSERT_EQ((loop.size() - 1) % 3, 0u);
      ASSERT_EQ(std::memcmp(&loop.front(), &loop.back(), sizeof(Vec2)), 0) << "loop not closed";
      for (size_t k = 0; k + 3 < loop.size(); k += 3) {
        const auto it = edges.find(key_of(loop[k], loop[k + 3]));
        ASSERT_NE(it, edges.end()) << name << ": outline segment is not a patch edge";
        ASSERT_EQ(it->second.size(), 1u);
        ++outline_segments;
        outline_keys[it->first] = 1;
      }
    }
    std::vector<test::Cubic> inner_once;
    for (const auto& [key, list] : edges)
      if (list.size() == 1 && !outline_keys.count(key)) inner_once.push_back(list[0]);
    const test::OnceSides sides =
        test::explain_once_sides(inner_once, 1e-9 * std::max(s.bounds.x1 - s.bounds.x0, s.bounds.y1 - s.bounds.y0));
    const int t_sides = sides.t_sides;
    EXPECT_EQ(sides.uncovered(), 0) << name << ": inner patch sides that are neither shared nor covered T-junctions";
    EXPECT_EQ(once, outline_segments + inner_once.size()) << name;
    if (s.report.coarse_faces > 0) EXPECT_GT(t_sides, 0) << name << ": " << s.report.summary();
    std::cerr << name << ": " << s.report.summary() << "; " << t_sides << " T-junction sides\n";
    const size_t loops_expected = name == "annulus" ? 2 : 1;
    EXPECT_EQ(s.outline.size(), loops_expected) << name;
    // Corner colours at shared corners are identical.
    std::map<std::pair<std::uint64_t, std::uint64_t>, std::array<float, 3>> corner;
    for (long long p = 0; p < P.size(); ++p)
      for (int k = 0; k < 4; ++k) {
        const int r = k < 2 ? 0 : 3, c = (k == 1 || k == 2) ? 3 : 0;
        const Vec2 q = P.point(p, r, c);
        std::pair<std::uint64_t, std::uint64_t> key;
        std::memcpy(&key.first, &q.x, 8);
        std::memcpy(&key.second, &q.y, 8);
        const std::array<float, 3> col{P.rgb[12 * p + 3 * k], P.rgb[12 * p + 3 * k + 1], P.rgb[12 * p + 3 * k + 2]};
        auto [it, fresh] = corner.emplace(key, col);
        if (!fresh) ASSERT_EQ(std::memcmp(it->second.data(), col.data(), sizeof col), 0) << name;
      }
  }
}

TEST(VectorSurface, EditsAndSchemesAreExported) {
  MeshWithEdits file =
      read_mesh_with_edits(std::string(SURF2D_SOURCE_DIR) + "/examples/grid.gmesh.json");
  Edits edits;
  edits.scheme = Scheme::Ternary;
  VertexEdit pin;
  pin.color_mode = ColorEditMode::Pin;
  pin.pin = {0.1f, 0.1f, 0.9f};
  edits.set(2, 40, pin);
  VertexEdit move;
  move.move = {6, -4};
  edits.set(3, 300, move);
  const VectorSurface s = build_vector_surface(file.mesh, edits, RefineOptions{}, VectorExportOptions{});
  EXPECT_EQ(s.report.level, 3);  // deep enough for the deepest edit
  EXPECT_TRUE(s.report.met) << s.report.summary();
  for (Scheme scheme : {Scheme::Binary, Scheme::CatmullClark}) {
    RefineOptions ro;
    ro.scheme = scheme;
    const VectorSurface b = build_vector_surface(file.mesh, Edits{}, ro, VectorExportOptions{});
    EXPECT_EQ(b.report.level, scheme == Scheme::Binary ? 2 : 0);
    EXPECT_TRUE(b.report.met) << b.report.summary();
  }
}

TEST(VectorSurface, SerialEqualsParallelAndErrors) {
  const Mesh m = example("flower");
  VectorExportOptions a, b;
  a.threads = 1;
  const VectorSurface x = build_vector_surface(m, Edits{}, RefineOptions{}, a);
  const VectorSurface y = build_vector_surface(m, Edits{}, RefineOptions{}, b);
  ASSERT_EQ(x.patches.xy.size(), y.patches.xy.size());
  EXPECT_EQ(std::memcmp(x.patches.xy.data(), y.patches.xy.data(), x.patches.xy.size() * 8), 0);
  EXPECT_EQ(std::memcmp(x.patches.rgb.data(), y.patches.rgb.data(), x.patches.rgb.size() * 4), 0);
  VectorExportOptions bad;
  bad.tolerance = 0;
  EXPECT_THROW(build_vector_surface(m, Edits{}, RefineOptions{}, bad), ArgumentError);
  VectorExportOptions few;
  few.max_patches = 100;
  try {
    build_vector_surface(m, Edits{}, RefineOptions{}, few);
    FAIL() << "expected ArgumentError";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("patches would be needed"), std::string::npos) << e.what();
  }
  VectorExportOptions shallow;
  shallow.level = 0;  // ternary: level 0 is the control mesh, not a Catmull-Clark level
  Warnings w;
  build_vector_surface(m, Edits{}, RefineOptions{}, shallow, &w);
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w[0].find("too shallow"), std::string::npos);
  EXPECT_THROW(build_vector_surface(m, Edits{}, RefineOptions{}, shallow), InputError);
}

// The patch arrays and the lattice are sized without a zero fill
// (core/fill_vector.h): every entry must be written. On a heap that hands
// out non-zero bytes (tests/core/dirty_heap.h) the patches, the underlay and
// the PDF / PostScript bytes are those of a clean heap: the flower has
// approximated faces, coarse level-1 faces and T-junction underlays, the
// colour seam corner colours, the grid one split count along whole strips.
TEST(VectorSurface, EveryEntryIsWrittenOnADirtyHeap) {
  for (const char* name : {"flower", "colour_seam", "grid"}) {
    const Mesh m = example(name);
    const VectorPage page = make_page(default_view(m));
    const VectorSurface clean = build_vector_surface(m, Edits{}, RefineOptions{}, VectorExportOptions{});
    const std::string clean_pdf = format_pdf(clean, page), clean_ps = format_ps(clean, page, false);
    if (std::string(name) == "flower") {
      ASSERT_GT(clean.report.coarse_faces, 0);
      ASSERT_GT(clean.underlay.size(), 0);
      ASSERT_GT(clean.report.approximate_faces, 0);
    }
    for (int threads : {1, 0}) {
      test::DirtyHeap dirty;
      VectorExportOptions o;
      o.threads = threads;
      const VectorSurface d = build_vector_surface(m, Edits{}, RefineOptions{}, o);
      ASSERT_EQ(d.patches.xy.size(), clean.patches.xy.size()) << name;
      EXPECT_EQ(std::memcmp(d.patches.xy.data(), clean.patches.xy.data(), d.patches.xy.size() * 8), 0) << name;
      EXPECT_EQ(std::memcmp(d.patches.rgb.data(), clean.patches.rgb.data(), d.patches.rgb.size() * 4), 0) << name;
      EXPECT_EQ(d.underlay.xy, clean.underlay.xy) << name;
      EXPECT_EQ(d.underlay.rgb, clean.underlay.rgb) << name;
      EXPECT_EQ(d.outline, clean.outline) << name;
      PdfOptions po;
      po.threads = threads;
      EXPECT_TRUE(format_pdf(d, page, po) == clean_pdf) << name << " threads " << threads;
      EXPECT_TRUE(format_ps(d, page, false, po) == clean_ps) << name << " threads " << threads;
    }
  }
}

TEST(VectorExport, PdfDecodesToTheQuantisedPatches) {
  const Mesh m = example("decagon");
  const VectorSurface s = build_vector_surface(m, Edits{}, RefineOptions{}, VectorExportOptions{});
  const VectorPage page = make_page(default_view(m));
  for (int bits : {16, 24}) {
    for (double grid_px : {1.0 / 4, 1.0 / 4096}) {
     for (bool share : {false, true}) {
      PdfOptions o;
      o.coord_bits = bits;
      o.grid_px = grid_px;
      o.share_edges = share;
      o.patches_per_shading = 300;  // several shadings
      const std::string pdf = format_pdf(s, page, o);
      // xref offsets point at their objects.
      const size_t xref = std::stoul(pdf.substr(pdf.rfind("startxref\n") + 10));
      ASSERT_EQ(pdf.compare(xref, 5, "xref\n"), 0);
      std::regex entry("(\\d{10}) 00000 n ");
      int obj = 1;
      for (auto it = std::sregex_iterator(pdf.begin() + xref, pdf.end(), entry); it != std::sregex_iterator();
           ++it, ++obj) {
        const size_t off = std::stoul((*it)[1]);
        ASSERT_EQ(pdf.compare(off, std::to_string(obj).size() + 6, std::to_string(obj) + " 0 obj"), 0) << obj;
      }
      std::vector<std::string> dicts;
      const auto streams = test::pdf_streams(pdf, "/ShadingType 7", &dicts);
      ASSERT_GE(streams.size(), 4u);  // skirts + main patches in several chunks
      // Skirt shadings come first; they have as many patches as outline segments.
      size_t outline_segments = 0;
      for (const auto& loop : s.outline) outline_segments += loop.size() / 3;
      std::vector<test::DecodedPatch> skirts, all;
      double step = 0;  // the grid step the writer chose
      for (size_t i = 0; i < streams.size(); ++i) {
        std::smatch d;
        ASSERT_TRUE(std::regex_search(dicts[i], d, std::regex("/BitsPerCoordinate (\\d+)")));
        const int file_bits = std::stoi(d[1]);
        ASSERT_GE(file_bits, bits);
        ASSERT_TRUE(std::regex_search(dicts[i], d,
                                      std::regex("/Decode \\[([-0-9.]+) ([-0-9.]+) ([-0-9.]+) ([-0-9.]+)")));
        const std::array<double, 4> decode{std::stod(d[1]), std::stod(d[2]), std::stod(d[3]), std::stod(d[4])};
        auto part = test::decode_type7(streams[i], file_bits, 16, decode);
        step = std::max(step, (decode[1] - decode[0]) / (std::ldexp(1.0, file_bits) - 1));
        auto& dst = skirts.size() < outline_segments ? skirts : all;
        dst.insert(dst.end(), part.begin(), part.end());
      }
      ASSERT_EQ(skirts.size(), outline_segments);
      ASSERT_EQ(static_cast<long long>(all.size()), s.patches.size());
      // Each decoded patch is the original rounded to the grid, in one of the
      // eight orientations of its control net, with its corner colours.
      const double extent = std::max(s.bounds.x1 - s.bounds.x0, s.bounds.y1 - s.bounds.y0);
      const double units_per_px = (page.view.x1 - page.view.x0) / (page.width_pt / kPointsPerUnit);
      EXPECT_LE(step, 8 * grid_px * units_per_px) << "grid coarser than 8 x the asked precision";
      EXPECT_GE(step, std::ldexp(extent, -31));
      long long flagged = 0;
      for (long long p = 0; p < s.patches.size(); ++p) {
        const auto& q = all[p];
        bool found = false;
        for (int o8 = 0; o8 < 8 && !found; ++o8) {
          bool ok = true;
          for (int i = 0; i < 4 && ok; ++i)
            for (int j = 0; j < 4 && ok; ++j) {
              int a = (o8 & 1) ? 3 - i : i, b = (o8 & 2) ? 3 - j : j;
              if (o8 & 4) std::swap(a, b);
              const Vec2 want = s.patches.point(p, a, b);
              ok = std::fabs(q.p[4 * i + j][0] - want.x) <= 0.5001 * step &&
                   std::fabs(q.p[4 * i + j][1] - want.y) <= 0.5001 * step;
            }
          if (!ok) continue;
          const int pc[4][2] = {{0, 0}, {0, 3}, {3, 3}, {3, 0}};
          for (int k = 0; k < 4 && ok; ++k) {
            int a = (o8 & 1) ? 3 - pc[k][0] : pc[k][0], b = (o8 & 2) ? 3 - pc[k][1] : pc[k][1];
            if (o8 & 4) std::swap(a, b);
            const int ours = a == 0 ? (b == 0 ? 0 : 1) : (b == 0 ? 3 : 2);
            for (int ch = 0; ch < 3; ++ch)
              ok = ok && std::fabs(q.c[k][ch] - s.patches.rgb[12 * p + 3 * ours + ch]) <= 0.51 / 65535;
          }
          found = ok;
          if (found && o8 != 0) ++flagged;
        }
        ASSERT_TRUE(found) << "patch " << p << " does not decode to itself (" << bits << " bits)";
      }
      if (share) EXPECT_GT(flagged, 0);  // edge sharing re-orients patches
      else EXPECT_EQ(flagged, 0);        // otherwise every patch keeps its orientation
      // Points shared by patches in different shadings decode to the same
      // coordinates, bit for bit (the windows are aligned on one grid).
      std::map<std::pair<std::uint64_t, std::uint64_t>, std::array<double, 2>> seen;
      long long cross_checked = 0;
      for (long long p = 0; p < s.patches.size(); ++p)
        for (int k = 0; k < 16; ++k) {
          const Vec2 src = s.patches.point(p, k / 4, k % 4);
          std::pair<std::uint64_t, std::uint64_t> key;
          std::memcpy(&key.first, &src.x, 8);
          std::memcpy(&key.second, &src.y, 8);
          // Find the decoded point of this source point (any orientation).
          const auto& q = all[p];
          for (int i = 0; i < 16; ++i)
            if (std::fabs(q.p[i][0] - src.x) <= 0.5001 * step && std::fabs(q.p[i][1] - src.y) <= 0.5001 * step) {
              auto [it, fresh] = seen.emplace(key, q.p[i]);
              if (!fresh) {
                ASSERT_EQ(std::memcmp(it->second.data(), q.p[i].data(), 16), 0) << "patch " << p;
                ++cross_checked;
              }
              break;
            }
        }
      EXPECT_GT(cross_checked, 1000);
     }
    }
  }
}

TEST(VectorExport, PostScriptCarriesTheSamePatches) {
  const Mesh m = example("annulus");
  const VectorSurface s = build_vector_surface(m, Edits{}, RefineOptions{}, VectorExportOptions{});
  const VectorPage page = make_page(default_view(m));
  PdfOptions o;
  const std::string pdf = format_pdf(s, page, o);
  const auto pdf_streams = test::pdf_streams(pdf, "/ShadingType 7");
  for (bool eps : {false, true}) {
    const std::string ps = format_ps(s, page, eps, o);
    EXPECT_EQ(ps.rfind(eps ? "%!PS-Adobe-3.0 EPSF-3.0\n" : "%!PS-Adobe-3.0\n", 0), 0u);
    EXPECT_NE(ps.find("%%BoundingBox: 0 0 "), std::string::npos);
    EXPECT_EQ(ps.find("setpagedevice") == std::string::npos, eps);
    std::vector<std::string> data;
    size_t at = 0;
    const std::string tag = "/ReusableStreamDecode filter\n";
    while ((at = ps.find(tag, at)) != std::string::npos) {
      const size_t end = ps.find("~>", at);
      const std::string text = ps.substr(at + tag.size(), end - at - tag.size());
      EXPECT_EQ(text.find("\n%"), std::string::npos) << "a data line starts with '%' (a DSC comment)";
      EXPECT_NE(text[0], '%');
      data.push_back(test::inflate_bytes(test::ascii85_decode(text)));
      at = end;
    }
    ASSERT_EQ(data, pdf_streams);
  }
}

TEST(VectorExport, PageAndNumbers) {
  const VectorPage p = make_page({0, 0, 400, 200});
  EXPECT_DOUBLE_EQ(p.width_pt, 300);
  EXPECT_DOUBLE_EQ(p.height_pt, 150);
  const VectorPage q = make_page({0, 0, 1, 2});  // tiny units: 800 px wide
  EXPECT_DOUBLE_EQ(q.width_pt, 600);
  EXPECT_DOUBLE_EQ(q.height_pt, 1200);
  const VectorPage r = make_page({0, 0, 400, 200}, 1000, {});
  EXPECT_DOUBLE_EQ(r.width_pt, 750);
  EXPECT_DOUBLE_EQ(r.height_pt, 375);
  EXPECT_EQ(pdf_number(1e-9), "0");
  EXPECT_EQ(pdf_number(-0.0), "0");
  EXPECT_EQ(pdf_number(12345678.5, 2), "12345678.5");
  EXPECT_EQ(pdf_number(0.1 + 0.2, 6), "0.3");
  EXPECT_THROW(pdf_number(NAN), ArgumentError);
  EXPECT_THROW(make_page({0, 0, 0, 1}), ArgumentError);
}
