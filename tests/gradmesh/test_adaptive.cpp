// Adaptive rendering (subdivide/tessellate.h through render()): the picture
// matches deep uniform refinement, the tessellation is exact where it claims
// to be and watertight, serial == parallel bit for bit, folds are reported.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "edits/edits.h"
#include "edits/mesh_file.h"
#include "gradmesh/image.h"
#include "gradmesh/png.h"
#include <cstdio>
#include <cstdlib>
#include "gradmesh/render.h"
#include "subdivide/patches.h"
#include "subdivide/refiner.h"
#include "subdivide/tessellate.h"
#include "tests/gradmesh/adaptive_levels.h"
#include "tests/meshes/meshes.h"

namespace surf2d {
namespace {

// PSNR of two images over premultiplied R, G, B and alpha on the 8-bit scale
// (what a viewer shows: a colour under alpha 0 is invisible; identical: +inf).
double psnr(const Image& a, const Image& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  if (a.pixels.size() != b.pixels.size() || a.pixels.empty()) return 0;
  auto premultiplied = [](const Image& img, size_t i) {
    const float* p = img.pixels.data() + (i & ~size_t{3});
    return 255.0 * ((i & 3) == 3 ? p[3] : p[i & 3] * p[3]);
  };
  double se = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const double d = premultiplied(a, i) - premultiplied(b, i);
    se += d * d;
  }
  const size_t n = a.pixels.size();
  if (se == 0) return INFINITY;
  return 10 * std::log10(255.0 * 255.0 / (se / n));
}

Image render_with(const Mesh& m, const Edits& e, Scheme scheme, int levels, int width, Warnings* w = nullptr,
                  bool serial = false) {
  RenderOptions o;
  o.refine.scheme = scheme;
  o.refine.levels = levels;  // kAutoLevels: adaptive
  o.refine.threads = serial ? 1 : 0;
  o.width = width;
  return render(m, e, o, w);
}

struct Case {
  std::string name;
  Mesh mesh;
  Edits edits;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  std::mt19937 rng(14);
  auto color = [&](int, int) { return test::random_color(rng); };
  out.push_back({"grid", test::grid(4, 3, color, 10.0), {}});
  out.push_back({"irregular_disc", test::irregular_disc(), {}});
  for (int k = 0; k < 3; ++k) {
    Mesh m = test::random_grid_mesh(rng, 5, 4);
    if (m.num_faces() == 0) continue;
    if (k == 1) test::add_creases(m);  // sharp, 1.5 and 0.5
    out.push_back({"random_grid_" + std::to_string(k), m, {}});
  }
  for (int k = 0; k < 2; ++k) {
    Mesh m = test::random_fan_mesh(rng);
    if (m.num_faces() > 0) out.push_back({"random_fan_" + std::to_string(k), m, {}});
  }
  out.push_back({"creased_grid", test::creased_grid(5, 4, 7, true), {}});
  // Edits at levels 1 and 3 (moves and colour offsets).
  Case edited{"grid_with_edits", test::grid(3, 3, color, 10.0), {}};
  VertexEdit move;
  move.move = {1.5, -0.75};
  edited.edits.set(1, 5, move);
  VertexEdit tint;
  tint.color_mode = ColorEditMode::Offset;
  tint.color_offset = {8.0, -5.0, 3.0};
  edited.edits.set(3, 40, tint);
  out.push_back(edited);
  return out;
}

TEST(Adaptive, MatchesDeepUniformRefinement) {
  double lowest = INFINITY;
  for (const Case& c : cases()) {
    for (Scheme scheme : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark}) {
      Edits e = c.edits;
      e.scheme = scheme;
      Warnings wa, wu;
      const Image a = render_with(c.mesh, e, scheme, kAutoLevels, 128, &wa);
      const Image u = render_with(c.mesh, e, scheme, 6, 128, &wu);
      const double db = psnr(a, u);
      EXPECT_GE(db, 50.0) << c.name << " " << to_string(scheme);
      lowest = std::min(lowest, db);
      if (std::getenv("DUMP") && db < 50) {
        write_png(a, "/tmp/ad/dbg_" + c.name + "_" + to_string(scheme) + "_a.png");
        write_png(u, "/tmp/ad/dbg_" + c.name + "_" + to_string(scheme) + "_u.png");
      }
      // Not the same picture by accident: the uniform 2-level one differs more.
      if (c.name == "grid") {
        const Image coarse = render_with(c.mesh, e, scheme, 2, 128);
        EXPECT_LT(psnr(coarse, u), db) << to_string(scheme);
      }
    }
  }
  std::printf("lowest PSNR adaptive vs uniform level 6: %.1f dB\n", lowest);
}

TEST(Adaptive, IsTheDefaultForAutomaticLevelsOnly) {
  const Mesh m = test::irregular_disc();
  RenderOptions o;
  EXPECT_TRUE(plan_render(m, o).adaptive);
  EXPECT_EQ(plan_render(m, o).levels, adaptive_base_level(Scheme::Ternary, 0));
  o.refine.levels = 4;
  EXPECT_FALSE(plan_render(m, o).adaptive);
  o.refine.levels = kAutoLevels;
  o.adaptive = false;
  EXPECT_FALSE(plan_render(m, o).adaptive);
  o.adaptive = true;
  o.refine.scheme = Scheme::Binary;
  EXPECT_TRUE(plan_render(m, o).adaptive);
  EXPECT_EQ(plan_render(m, o).levels, 2);  // after the two special steps
  o.refine.scheme = Scheme::CatmullClark;
  EXPECT_TRUE(plan_render(m, o).adaptive);
  EXPECT_EQ(plan_render(m, o).levels, 1);
  o.refine.scheme = Scheme::Ternary;
  o.refine.limit = false;  // the finest level's own values: uniform
  EXPECT_FALSE(plan_render(m, o).adaptive);
  Edits e;
  VertexEdit v;
  v.move = {0.25, 0};
  e.set(5, 3, v);
  o.refine.limit = true;
  const RenderPlan p = plan_render(m, e, o);
  EXPECT_TRUE(p.adaptive);
  EXPECT_EQ(p.levels, 5);  // refined uniformly down to the deepest edit
  EXPECT_TRUE(p.edits_deeper);
}

TEST(Adaptive, SerialEqualsParallelBitForBit) {
  for (const Case& c : cases())
    for (Scheme scheme : {Scheme::Ternary, Scheme::Binary}) {
      Edits e = c.edits;
      e.scheme = scheme;
      const Image par = render_with(c.mesh, e, scheme, kAutoLevels, 300, nullptr, false);
      const Image ser = render_with(c.mesh, e, scheme, kAutoLevels, 300, nullptr, true);
      ASSERT_EQ(par.pixels.size(), ser.pixels.size());
      EXPECT_EQ(std::memcmp(par.pixels.data(), ser.pixels.data(), par.pixels.size() * sizeof(float)), 0)
          << c.name << " " << to_string(scheme);
    }
}

using adaptive_test::level_values;
using adaptive_test::LevelValues;
using adaptive_test::screen;

// The rate along edge e of face f (GridRate::along of e's side in f).
int along(const Level& L, const std::vector<GridRate>& rates, int f, int e) {
  for (int s = 0; s < 4; ++s)
    if (L.face_edges[L.face_offsets[f] + s] == e) return rates[f].along(s);
  ADD_FAILURE() << "edge " << e << " is not a side of face " << f;
  return 0;
}

// Also on a screen stretched 10:1 (x), where the grids' u and v rates
// differ: shared edges still agree point for point.
TEST(Adaptive, TessellationIsWatertightByIndex) {
  int anisotropic = 0;
  for (const Case& c : cases())
   for (const bool stretched : {false, true}) {
    if (!c.edits.empty()) continue;
    const LevelValues lv = level_values(c.mesh, 2);
    TessellateOptions to = screen(4);
    if (stretched) to.sx = 40, to.max_rate_step = c.name == "grid" ? 1 : 0;
    const LimitTessellation t = tessellate_limit(lv.level, lv.values.data(), 5, to);
    // Every directed edge is matched by its reverse, except on the level's
    // boundary, and the unmatched ones chain exactly along boundary edges.
    std::map<std::pair<int, int>, int> directed;
    for (int f = 0; f < t.num_faces(); ++f) {
      const int b = t.face_offsets[f], n = t.face_offsets[f + 1] - b;
      ASSERT_GE(n, 3);
      for (int k = 0; k < n; ++k) ++directed[{t.face_vertices[b + k], t.face_vertices[b + (k + 1) % n]}];
    }
    int unmatched = 0;
    for (const auto& entry : directed) {
      EXPECT_EQ(entry.second, 1) << c.name << ": edge used twice in one direction";
      if (!directed.count({entry.first.second, entry.first.first})) ++unmatched;
    }
    // Boundary of the tessellation: 2^rate segments per boundary edge of the level.
    const std::vector<GridRate> rates = tessellation_rates(lv.level, lv.values.data(), 5, to);
    for (const GridRate& r : rates) anisotropic += r.u != r.v;
    int expected = 0;
    for (int e = 0; e < lv.level.num_edges(); ++e)
      if (lv.level.is_boundary_edge(e)) expected += 1 << along(lv.level, rates, lv.level.edge_faces[2 * e], e);
    EXPECT_EQ(unmatched, expected) << c.name;
    EXPECT_EQ(t.num_vertices(), tessellation_vertices(lv.level, rates)) << c.name;
  }
  EXPECT_GT(anisotropic, 100) << "the test does not reach grids with different u and v rates";
}

// A long thin face gets a long thin grid: on a grid whose faces are 1000 px
// wide and 1 px high (only max_spacing, 64 px, decides here) every face
// gets rate 4 along x (16 cells of 62.5 px) and 1 across, where the square
// grid of the long side (what the same faces get on an isotropic screen) is
// 4 x 4: the tessellation has several times fewer vertices (exactness and
// watertightness on stretched screens: the tests above and below).
TEST(Adaptive, ALongThinFaceGetsALongThinGrid) {
  const Mesh m = test::grid(6, 3, [](int i, int) { return Color3{0.1f + 0.1f * i, 0.3f, 0.5f}; }, 1.0);
  const LevelValues lv = level_values(m, 2);  // ternary level 2: faces of 1/6 x 1/6
  TessellateOptions o;
  o.position_tolerance = o.boundary_tolerance = o.value_tolerance = 1e9;
  o.sx = o.sy = 6000;
  const std::vector<GridRate> square = tessellation_rates(lv.level, lv.values.data(), 5, o);
  for (const GridRate& r : square) ASSERT_EQ(r, (GridRate{4, 4}));
  o.sy = 6;
  const std::vector<GridRate> thin = tessellation_rates(lv.level, lv.values.data(), 5, o);
  for (int f = 0; f < lv.level.num_faces(); ++f) {
    // u runs along x or along y, by the face's corner order
    const Vec2 a{lv.values[5 * lv.level.face(f)[0]], lv.values[5 * lv.level.face(f)[0] + 1]};
    const Vec2 b{lv.values[5 * lv.level.face(f)[1]], lv.values[5 * lv.level.face(f)[1] + 1]};
    const bool u_along_x = std::fabs(b.x - a.x) > std::fabs(b.y - a.y);
    EXPECT_EQ(thin[f], u_along_x ? (GridRate{4, 1}) : (GridRate{1, 4})) << "face " << f;
  }
  const LimitTessellation t = tessellate_limit(lv.level, lv.values.data(), 5, o);
  const long long square_vertices = tessellation_vertices(lv.level, square);
  EXPECT_EQ(t.num_vertices(), tessellation_vertices(lv.level, thin));
  EXPECT_LT(4 * t.num_vertices(), square_vertices) << t.num_vertices() << " vs " << square_vertices;
  std::printf("long thin faces: %d vertices with per-direction rates, %lld with square grids\n", t.num_vertices(),
              square_vertices);
}

// interior_by_value only ever lowers an interior face's grid size (a face
// passes by either test: the cheapest passing grid of a larger set), never a
// boundary face's rates; on a smooth, gently coloured
// grid it lowers many, and the picture stays within 50 dB of uniform
// refinement.
TEST(Adaptive, InteriorByValueOnlyCoarsensInteriorFaces) {
  std::vector<Case> all = cases();
  Mesh grid = test::smooth_grid(8, 8.0, 3);
  all.push_back({"smooth grid 8x8", grid, {}});
  int lowered = 0;
  for (const Case& c : all) {
    if (!c.edits.empty()) continue;
    for (const double scale : {40.0, 240.0}) {
      const LevelValues lv = level_values(c.mesh, 2);
      TessellateOptions plain = screen(scale);
      plain.value_tolerance = 0.4;
      plain.position_tolerance = 0.5;
      TessellateOptions by_value = plain;
      by_value.interior_by_value = true;
      by_value.interior_fallback_tolerance = 0.5;
      by_value.position_tolerance = 2;
      const std::vector<GridRate> a = tessellation_rates(lv.level, lv.values.data(), 5, plain);
      const std::vector<GridRate> b = tessellation_rates(lv.level, lv.values.data(), 5, by_value);
      ASSERT_EQ(a.size(), b.size());
      for (int f = 0; f < lv.level.num_faces(); ++f) {
        bool boundary = false;
        for (int k = lv.level.face_offsets[f]; k < lv.level.face_offsets[f + 1]; ++k)
          boundary = boundary || lv.level.is_boundary_edge(lv.level.face_edges[k]);
        if (boundary)
          EXPECT_EQ(b[f], a[f]) << c.name << " face " << f;
        else
          EXPECT_LE(b[f].u + b[f].v, a[f].u + a[f].v) << c.name << " face " << f;
        lowered += b[f].u + b[f].v < a[f].u + a[f].v;
      }
    }
  }
  EXPECT_GT(lowered, 0) << "the test does not reach the option";
  // The picture (render() uses the option) against uniform level 5.
  RenderOptions o;
  o.refine.scheme = Scheme::CatmullClark;
  o.width = 600;
  const Image adaptive = render(grid, o);
  o.refine.levels = 5;
  const Image uniform = render(grid, o);
  EXPECT_GE(psnr(adaptive, uniform), 50);
}

// boundary_outline_only (render()'s choice): a face with a boundary edge is
// held to boundary_tolerance only along that edge. Its grid is never finer
// than without the option (the interior tolerance being the looser one),
// interior faces keep their rates, some boundary faces get coarser, and the
// outline of the tessellation still lies within boundary_tolerance of the
// limit outline (the patches' boundary curves, sampled densely).
TEST(Adaptive, BoundaryOutlineOnlyKeepsTheOutlineWithinItsTolerance) {
  std::vector<Case> all = cases();
  all.push_back({"smooth grid 8x8", test::smooth_grid(8, 8.0, 3), {}});
  int lowered = 0, checked_sides = 0;
  double worst = 0;
  for (const Case& c : all) {
    if (!c.edits.empty()) continue;
    for (const double scale : {40.0, 240.0}) {
      const LevelValues lv = level_values(c.mesh, 2);
      const Level& L = lv.level;
      TessellateOptions whole = screen(scale);
      whole.position_tolerance = 2;
      whole.interior_by_value = true;
      whole.interior_fallback_tolerance = 0.5;
      whole.value_tolerance = 0.4;
      TessellateOptions outline = whole;
      outline.boundary_outline_only = true;
      const std::vector<GridRate> a = tessellation_rates(L, lv.values.data(), 5, whole);
      const std::vector<GridRate> b = tessellation_rates(L, lv.values.data(), 5, outline);
      for (int f = 0; f < L.num_faces(); ++f) {
        bool boundary = false;
        for (int k = L.face_offsets[f]; k < L.face_offsets[f + 1]; ++k) boundary = boundary || L.is_boundary_edge(L.face_edges[k]);
        if (!boundary) EXPECT_EQ(b[f], a[f]) << c.name << " face " << f;
        EXPECT_LE(b[f].u + b[f].v, a[f].u + a[f].v) << c.name << " face " << f;
        lowered += b[f].u + b[f].v < a[f].u + a[f].v;
      }
      // The tessellation's outline: its directed edges without a reverse.
      const LimitTessellation t = tessellate_limit(L, lv.values.data(), 5, outline);
      std::map<std::pair<int, int>, int> directed;
      for (int f = 0; f < t.num_faces(); ++f)
        for (int k = t.face_offsets[f]; k < t.face_offsets[f + 1]; ++k) {
          const int next = k + 1 < t.face_offsets[f + 1] ? k + 1 : t.face_offsets[f];
          ++directed[{t.face_vertices[k], t.face_vertices[next]}];
        }
      std::vector<std::pair<Vec2, Vec2>> segments;  // (pixels)
      auto px = [&](Vec2 p) { return Vec2{p.x * scale, p.y * scale}; };
      for (const auto& [e, count] : directed)
        if (!directed.count({e.second, e.first})) segments.push_back({px(t.positions[e.first]), px(t.positions[e.second])});
      ASSERT_FALSE(segments.empty()) << c.name;
      auto distance = [&](Vec2 p) {
        double best = INFINITY;
        for (const auto& [s0, s1] : segments) {
          const Vec2 d = s1 - s0;
          const double len2 = dot(d, d);
          const double u = len2 > 0 ? std::clamp(dot(p - s0, d) / len2, 0.0, 1.0) : 0.0;
          const Vec2 q = s0 + u * d - p;
          best = std::min(best, std::sqrt(dot(q, q)));
        }
        return best;
      };
      // The limit outline of the exact boundary faces (their Bezier rows /
      // columns along the boundary sides), at 65 points per side.
      const BezierPatches P = build_patches(L, whole.corner_rule, lv.values.data(), 5, 5);
      static constexpr int kR[4][4] = {{0, 0, 0, 0}, {0, 1, 2, 3}, {3, 3, 3, 3}, {3, 2, 1, 0}};
      static constexpr int kC[4][4] = {{0, 1, 2, 3}, {3, 3, 3, 3}, {3, 2, 1, 0}, {0, 0, 0, 0}};
      for (int f = 0; f < L.num_faces(); ++f) {
        if (!P.exact[f]) continue;
        for (int side = 0; side < 4; ++side) {
          if (!L.is_boundary_edge(L.face_edges[L.face_offsets[f] + side])) continue;
          Vec2 cp[4];
          for (int i = 0; i < 4; ++i) cp[i] = px({P.point(f, kR[side][i], kC[side][i])[0], P.point(f, kR[side][i], kC[side][i])[1]});
          for (int j = 0; j <= 64; ++j) {
            const double s = j / 64.0, r = 1 - s;
            const Vec2 p = r * r * r * cp[0] + 3 * r * r * s * cp[1] + 3 * r * s * s * cp[2] + s * s * s * cp[3];
            worst = std::max(worst, distance(p));
            EXPECT_LE(distance(p), outline.boundary_tolerance + 1e-9) << c.name << " face " << f << " side " << side;
          }
          ++checked_sides;
        }
      }
    }
  }
  EXPECT_GT(lowered, 0) << "the test does not reach the option";
  EXPECT_GT(checked_sides, 100);
  std::printf("boundary_outline_only: %d boundary faces coarser; outline within %.4f px of the limit (%d sides)\n",
              lowered, worst, checked_sides);
}

// max_rate_step: neighbouring faces' rates differ by at most the step, no
// face gets a lower rate than its own tolerances ask for, and the
// tessellation stays watertight with the raised rates.
TEST(Adaptive, RateStepBoundsNeighbourJumps) {
  int raised = 0;
  for (const Case& c : cases()) {
    if (!c.edits.empty()) continue;
    const LevelValues lv = level_values(c.mesh, 2);
    const TessellateOptions free = screen(40);
    TessellateOptions stepped = free;
    stepped.max_rate_step = 1;
    const std::vector<GridRate> a = tessellation_rates(lv.level, lv.values.data(), 5, free);
    const std::vector<GridRate> b = tessellation_rates(lv.level, lv.values.data(), 5, stepped);
    for (int f = 0; f < lv.level.num_faces(); ++f) {
      EXPECT_GE(b[f].u, a[f].u) << c.name;
      EXPECT_GE(b[f].v, a[f].v) << c.name;
      raised += b[f].u + b[f].v > a[f].u + a[f].v;
    }
    for (int e = 0; e < lv.level.num_edges(); ++e) {
      const int f0 = lv.level.edge_faces[2 * e], f1 = lv.level.edge_faces[2 * e + 1];
      if (f1 >= 0)
        EXPECT_LE(std::abs(along(lv.level, b, f0, e) - along(lv.level, b, f1, e)), 1) << c.name << " edge " << e;
    }
    const LimitTessellation t = tessellate_limit(lv.level, lv.values.data(), 5, stepped);
    EXPECT_EQ(t.num_vertices(), tessellation_vertices(lv.level, b)) << c.name;
    std::map<std::pair<int, int>, int> directed;
    for (int f = 0; f < t.num_faces(); ++f)
      for (int k = t.face_offsets[f]; k < t.face_offsets[f + 1]; ++k) {
        const int next = k + 1 < t.face_offsets[f + 1] ? k + 1 : t.face_offsets[f];
        ++directed[{t.face_vertices[k], t.face_vertices[next]}];
      }
    for (const auto& entry : directed) EXPECT_EQ(entry.second, 1) << c.name << ": edge used twice in one direction";
  }
  EXPECT_GT(raised, 0) << "the test does not reach the step limit";
}

TEST(Adaptive, TessellationPointsAreExactLimitValues) {
  // Against sample_limit() (exact limit values by refinement) at the grid of
  // every face, extraordinary and semi-sharp ones included: exact with
  // limit_tolerance 0; with a limit tolerance, points near features may come
  // from a patch whose parent was within it, and stay within it.
  std::mt19937 rng(3);
  Mesh m = test::random_grid_mesh(rng, 4, 3);
  ASSERT_GT(m.num_faces(), 0);
  test::add_creases(m);
  // sample_limit() is exact only for sharpness 0 or +inf (patches.h).
  for (auto& entry : m.sharpness)
    if (std::isfinite(entry.second)) entry.second = INFINITY;
  const LevelValues lv = level_values(m, 2);
  int anisotropic = 0;
  for (double limit_tolerance : {0.0, 0.05, 0.5}) {
    TessellateOptions o = screen(8);
    o.sx = 24;  // (stretched: u and v rates differ on many faces)
    o.max_rate = 3;
    o.limit_tolerance = limit_tolerance;
    const LimitTessellation t = tessellate_limit(lv.level, lv.values.data(), 5, o);
    EXPECT_GT(t.refined_faces, 0);
    EXPECT_GT(t.exact_faces, 0);
    if (limit_tolerance == 0) EXPECT_EQ(t.approximated, 0);
    if (limit_tolerance == 0.5) EXPECT_GT(t.approximated, 0) << "the test does not reach the approximation";
    const std::vector<GridRate> rates = tessellation_rates(lv.level, lv.values.data(), 5, o);
    for (const GridRate& r : rates) anisotropic += r.u != r.v;
    double worst_px = 0, worst_value = 0;
    for (int f = 0; f < lv.level.num_faces(); ++f) {
      const int mrate = rates[f].max(), g = (1 << mrate) + 1;
      const int faces[1] = {f};
      const std::vector<double> ref = sample_limit(lv.level, o.corner_rule, lv.values.data(), 5, 5, faces, mrate);
      for (int p = 0; p < g * g; ++p) {
        // (the face's own grid: every 2^(mrate - u)-th point along u, 2^(mrate - v)-th along v)
        if ((p % g) % (1 << (mrate - rates[f].u)) != 0 || (p / g) % (1 << (mrate - rates[f].v)) != 0) continue;
        const double* r = ref.data() + 5 * p;
        // The tessellation vertex at that point: the nearest one.
        int best = -1;
        double bd = INFINITY;
        for (int v = 0; v < t.num_vertices(); ++v) {
          const double d = std::hypot(t.positions[v].x - r[0], t.positions[v].y - r[1]);
          if (d < bd) bd = d, best = v;
        }
        worst_px = std::max(worst_px, bd * o.sx);
        for (int k = 0; k < 3; ++k) worst_value = std::max(worst_value, std::fabs(t.values[3 * best + k] - r[2 + k]));
      }
    }
    if (limit_tolerance == 0) {
      EXPECT_LT(worst_px, 1e-8);
      EXPECT_LT(worst_value, 1e-9);
    } else {
      // (measured at five points per parent: up to about twice that between them)
      EXPECT_LE(worst_px, 2 * limit_tolerance) << limit_tolerance;
      EXPECT_LE(worst_value, o.value_tolerance) << limit_tolerance;
      EXPECT_GT(worst_px + worst_value, 0) << "no point was approximated";
    }
    std::printf("limit_tolerance %.2f px: %lld descendants approximated, worst %.3g px, %.3g in colour\n",
                limit_tolerance, t.approximated, worst_px, worst_value);
  }
  EXPECT_GT(anisotropic, 0) << "the test does not reach grids with different u and v rates";
}

// Every tessellation vertex of the base level (limit_tolerance 0) is a limit
// point of the uniform refinement `extra` levels deeper (the grid points are
// dyadic parameters of the base faces), on meshes whose base level still has
// semi-sharp edges: the binary scheme's special steps keep the control mesh's
// sharpness (1.5 and 0.5 here), so level 2 has vertices whose limit mask holds
// only after more steps (their limit points were the crease ones before: a
// kink and folds on examples/flower).
TEST(Adaptive, TessellationVerticesAreUniformLimitPoints) {
  std::mt19937 rng(5);
  int checked = 0;
  for (int k = 0; k < 3; ++k) {
    Mesh m = test::random_grid_mesh(rng, 4, 3);
    if (m.num_faces() == 0) continue;
    test::add_creases(m);  // sharp, 1.5 and 0.5
    for (Scheme scheme : {Scheme::Binary, Scheme::Ternary, Scheme::CatmullClark}) {
      const int base = adaptive_base_level(scheme, 0), extra = 3;
      RefineOptions ro;
      ro.scheme = scheme;
      ro.levels = base;
      ro.limit = false;
      Refiner r(m, ro);
      const Level level = r.level_with_adjacency(base);
      const RefinedMesh b = refine(std::move(r), m);
      std::vector<double> values;
      for (int v = 0; v < b.num_vertices(); ++v)
        values.insert(values.end(), {b.positions[v].x, b.positions[v].y, b.colors[v][0], b.colors[v][1], b.colors[v][2]});
      TessellateOptions o;
      o.limit_tolerance = 0;
      o.position_tolerance = o.boundary_tolerance = o.value_tolerance = o.min_spacing = 1e-9;
      o.max_rate = extra;  // every face at rate `extra`
      const LimitTessellation t = tessellate_limit(level, values.data(), 5, o);
      RefineOptions ru = ro;
      ru.levels = base + extra;
      ru.limit = true;
      const RefinedMesh u = refine(m, ru);
      std::map<std::pair<long long, long long>, std::vector<int>> cells;  // uniform limit points by 1/8-unit cell
      auto cell = [](Vec2 p) { return std::make_pair(std::llround(std::floor(8 * p.x)), std::llround(std::floor(8 * p.y))); };
      for (int v = 0; v < u.num_vertices(); ++v) cells[cell(u.positions[v])].push_back(v);
      double worst = 0;
      for (int v = 0; v < t.num_vertices(); ++v) {
        double best = INFINITY;
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy) {
            const auto it = cells.find(cell(Vec2{t.positions[v].x + dx / 8.0, t.positions[v].y + dy / 8.0}));
            if (it == cells.end()) continue;
            for (int w : it->second) {
              double d = std::hypot(u.positions[w].x - t.positions[v].x, u.positions[w].y - t.positions[v].y);
              for (int c = 0; c < 3; ++c) d = std::max(d, std::fabs(u.colors[w][c] - t.values[3 * v + c]));
              best = std::min(best, d);
            }
          }
        worst = std::max(worst, best);
      }
      EXPECT_LT(worst, 1e-9) << "mesh " << k << " " << to_string(scheme);
      ++checked;
    }
  }
  EXPECT_GE(checked, 6);
}

// Every example, every scheme: the adaptive picture against uniform
// refinement (level 6 at 128 px; `surf2d render --levels 8` at 256 px gives
// the same figures, bench/README.md).
TEST(Adaptive, EveryExampleMatchesUniformRefinement) {
  const std::string dir = std::string(SURF2D_SOURCE_DIR) + "/examples/";
  int compared = 0;
  double lowest = INFINITY;
  for (const char* name : {"annulus", "creases", "decagon", "fan12", "flower", "grid", "lshape", "mixed", "star"}) {
    const MeshWithEdits file = read_mesh_with_edits(dir + name + ".gmesh.json");
    for (Scheme scheme : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark}) {
      Edits e = file.edits;
      e.scheme = scheme;
      const int levels = std::string(name) == "flower" ? 5 : 6;  // (the flower's level 6: 1.3 M faces per scheme)
      const Image a = render_with(file.mesh, e, scheme, kAutoLevels, 128);
      const Image u = render_with(file.mesh, e, scheme, levels, 128);
      const double db = psnr(a, u);
      EXPECT_GE(db, 50.0) << name << " " << to_string(scheme);
      lowest = std::min(lowest, db);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 27);
  std::printf("lowest PSNR over the examples, adaptive vs uniform: %.1f dB\n", lowest);
}

TEST(Adaptive, NoCracksInsideTheMesh) {
  // A view inside the mesh: every pixel must be fully covered, whatever the
  // rates of neighbouring faces (a crack would leave coverage < 1).
  const Mesh m = test::irregular_mesh(12, 120.0, 5);
  RenderOptions o;
  o.view = View{20, 20, 100, 100};
  o.width = 400;
  const Image img = render(m, o);
  int partial = 0;
  for (int r = 0; r < img.height; ++r)
    for (int c = 0; c < img.width; ++c) partial += img.at(c, r)[3] != 1.0f;
  EXPECT_EQ(partial, 0);
}

TEST(Adaptive, FoldsAreStillReported) {
  // 3 x 3 control points with the centre pulled across its neighbours.
  Mesh m;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) m.add_vertex({50.0 * i + (i == 1 && j == 1 ? 95.0 : 0.0), 50.0 * j}, {0.5f, 0.2f, 0.1f});
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) m.add_face({3 * j + i, 3 * j + i + 1, 3 * j + i + 4, 3 * j + i + 3});
  Warnings adaptive, uniform;
  render_with(m, {}, Scheme::Ternary, kAutoLevels, 128, &adaptive);
  render_with(m, {}, Scheme::Ternary, 5, 128, &uniform);
  ASSERT_FALSE(uniform.empty());
  ASSERT_FALSE(adaptive.empty());
  EXPECT_NE(adaptive.front().find("fold over"), std::string::npos) << adaptive.front();
}

TEST(Adaptive, BadInputIsRefused) {
  const LevelValues lv = level_values(test::irregular_disc(), 2);
  TessellateOptions o = screen(10);
  EXPECT_THROW(tessellate_limit(lv.level, lv.values.data(), 1, o), ArgumentError);
  o.max_rate = 0;
  EXPECT_THROW(tessellate_limit(lv.level, lv.values.data(), 5, o), ArgumentError);
  o = screen(10);
  o.boundary_tolerance = 0;
  EXPECT_THROW(tessellate_limit(lv.level, lv.values.data(), 5, o), ArgumentError);
  const LevelValues l1 = level_values(test::irregular_disc(), 1);  // ternary level 1 has n-gons
  EXPECT_THROW(tessellate_limit(l1.level, l1.values.data(), 5, screen(10)), ArgumentError);
  RenderOptions ro;
  ro.adaptive_tolerance = -1;
  EXPECT_THROW(plan_render(test::irregular_disc(), ro), ArgumentError);
}

}  // namespace
}  // namespace surf2d
