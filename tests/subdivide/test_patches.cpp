// Bicubic patches of the limit surface (subdivide/patches.h): exact where the
// surface is a B-spline (interior, boundaries, creases, corners), close and
// converging elsewhere, watertight bit for bit, serial == parallel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "core/errors.h"
#include "subdivide/patches.h"
#include "subdivide/refiner.h"
#include "tests/core/dirty_heap.h"
#include "tests/meshes/meshes.h"

using namespace surf2d;
using surf2d::test::grid;

namespace {

/// Level-k values of a mesh as an interleaved xy + colour buffer (width 5).
std::vector<double> level_values(const Refiner& r, const Mesh& m, int k) {
  const auto pos = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, k);
  const auto col = r.evaluate(Channel::Color, Refiner::control_colors(m), 3, k);
  const int n = r.num_vertices(k);
  std::vector<double> out(5 * static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) {
    out[5 * v] = pos[2 * v];
    out[5 * v + 1] = pos[2 * v + 1];
    for (int c = 0; c < 3; ++c) out[5 * v + 2 + c] = col[3 * v + c];
  }
  return out;
}

double bspline3(double t) {
  t = std::fabs(t);
  if (t < 1) return (4 - 6 * t * t + 3 * t * t * t) / 6;
  if (t < 2) return (2 - t) * (2 - t) * (2 - t) / 6;
  return 0;
}

/// Largest |patch(u,v) - limit sample| over the 5x5 grid of the listed faces.
double max_patch_error(const BezierPatches& P, const std::vector<double>& samples, const std::vector<int>& faces,
                       int channels) {
  double err = 0;
  const int g = 5, w = P.width;
  std::vector<double> val(w);
  for (size_t t = 0; t < faces.size(); ++t)
    for (int j = 0; j < g; ++j)
      for (int i = 0; i < g; ++i) {
        evaluate_patch(P, faces[t], i / 4.0, j / 4.0, val.data());
        const double* s = samples.data() + ((t * g + j) * g + i) * w;
        for (int k = 0; k < channels; ++k) err = std::max(err, std::fabs(val[k] - s[k]));
      }
  return err;
}

std::vector<int> all_faces(const Level& L) {
  std::vector<int> f(L.num_faces());
  for (int i = 0; i < L.num_faces(); ++i) f[i] = i;
  return f;
}

}  // namespace

TEST(Patches, RegularGridIsTheBicubicBSpline) {
  // Catmull-Clark from level 0: an interior face of a regular grid is the
  // uniform bicubic B-spline of the 4x4 control values around it.
  const int N = 8;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> field((N + 1) * (N + 1));
  for (auto& f : field) f = u(rng);
  Mesh m = grid(N, N, [](int, int) { return Color3{0.5f, 0.5f, 0.5f}; });
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  o.levels = 1;
  Refiner r(m, o);
  const Level& L = r.level_with_adjacency(0);
  // One channel: the field.
  const BezierPatches P = build_patches(L, CornerRule::Sharp, field.data(), 1, 1);
  int checked = 0;
  for (int j = 1; j + 1 < N; ++j)
    for (int i = 1; i + 1 < N; ++i) {
      const int f = j * N + i;
      ASSERT_TRUE(P.exact[f]) << "face " << f;
      for (double s : {0.0, 0.3, 0.5, 0.9, 1.0})
        for (double t : {0.0, 0.25, 0.6, 1.0}) {
          double expect = 0;
          for (int b = j - 1; b <= j + 2; ++b)
            for (int a = i - 1; a <= i + 2; ++a)
              expect += field[b * (N + 1) + a] * bspline3(i + s - a) * bspline3(j + t - b);
          double got = 0;
          evaluate_patch(P, f, s, t, &got);
          EXPECT_NEAR(got, expect, 1e-13) << "face " << f << " at " << s << "," << t;
          ++checked;
        }
    }
  EXPECT_GT(checked, 500);
}

TEST(Patches, BoundariesCreasesAndCornersAreExact) {
  // A grid with an infinitely sharp crease line across it: with sharp
  // corners every face is regular (boundary and crease vertices have two
  // faces on each side, the crease ends are fixed corners).
  std::mt19937 rng(11);
  Mesh m = grid(6, 5, [&](int, int) { return test::random_color(rng); }, 10.0);
  for (auto& p : m.positions) p = p + Vec2{std::sin(p.y * 0.3), std::cos(p.x * 0.2)};
  for (int i = 0; i < 6; ++i) m.set_sharpness(2 * 7 + i, 2 * 7 + i + 1, kInfiniteSharpness);
  for (Scheme scheme : {Scheme::CatmullClark, Scheme::Ternary}) {
    RefineOptions o;
    o.scheme = scheme;
    o.levels = scheme == Scheme::Ternary ? 2 : 1;
    Refiner r(m, o);
    const int k = o.levels;
    const Level& L = r.level_with_adjacency(k);
    const auto vals = level_values(r, m, k);
    const BezierPatches P = build_patches(L, CornerRule::Sharp, vals.data(), 5, 5);
    const auto faces = all_faces(L);
    for (int f : faces) ASSERT_TRUE(P.exact[f]) << to_string(scheme) << " face " << f;
    const auto samples = sample_limit(L, CornerRule::Sharp, vals.data(), 5, 5, faces, 2);
    EXPECT_LT(max_patch_error(P, samples, faces, 5), 1e-10) << to_string(scheme);
  }
  // With smoothed corners the four corner faces are no longer polynomial.
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  o.levels = 1;
  o.corner_rule = CornerRule::Smooth;
  Refiner r(m, o);
  const Level& L = r.level_with_adjacency(1);
  const auto vals = level_values(r, m, 1);
  const BezierPatches P = build_patches(L, CornerRule::Smooth, vals.data(), 5, 5);
  int inexact = 0;
  for (int f = 0; f < L.num_faces(); ++f) inexact += P.exact[f] ? 0 : 1;
  EXPECT_EQ(inexact, 4);
}

TEST(Patches, IrregularFacesInterpolateLimitsAndConverge) {
  std::mt19937 rng(5);
  Mesh m;
  for (int attempt = 0; attempt < 50 && m.num_faces() == 0; ++attempt) m = test::random_grid_mesh(rng, 7, 6);
  ASSERT_GT(m.num_faces(), 0);
  RefineOptions o;
  o.levels = 4;
  Refiner r(m, o);
  double prev_err = -1;
  for (int k = 2; k <= 4; ++k) {
    const Level& L = r.level_with_adjacency(k);
    const auto vals = level_values(r, m, k);
    const BezierPatches P = build_patches(L, CornerRule::Sharp, vals.data(), 5, 5);
    std::vector<int> exact, inexact;
    for (int f = 0; f < L.num_faces(); ++f) (P.exact[f] ? exact : inexact).push_back(f);
    ASSERT_FALSE(exact.empty());
    // A sample of the exact faces is enough (sample_limit refines their neighbourhood).
    std::shuffle(exact.begin(), exact.end(), rng);
    exact.resize(std::min<size_t>(exact.size(), 200));
    ASSERT_FALSE(inexact.empty());
    const auto se = sample_limit(L, CornerRule::Sharp, vals.data(), 5, 5, exact, 2);
    EXPECT_LT(max_patch_error(P, se, exact, 5), 1e-9) << "level " << k;
    const auto si = sample_limit(L, CornerRule::Sharp, vals.data(), 5, 5, inexact, 2);
    // Corners are the exact limit points, also on inexact faces.
    for (size_t t = 0; t < inexact.size(); ++t)
      for (int c : {0, 4, 20, 24}) {
        const int r0 = c / 5 == 0 ? 0 : 3, c0 = c % 5 == 0 ? 0 : 3;
        for (int ch = 0; ch < 5; ++ch)
          EXPECT_NEAR(P.point(inexact[t], r0, c0)[ch], si[(t * 25 + c) * 5 + ch], 1e-10);
      }
    const double err = max_patch_error(P, si, inexact, 2);
    RecordProperty("level" + std::to_string(k) + "_error", std::to_string(err));
    EXPECT_GT(err, 0);
    if (prev_err > 0) EXPECT_LT(err, 0.75 * prev_err) << "level " << k;
    prev_err = err;
  }
}

TEST(Patches, SharedEdgesAreBitIdentical) {
  std::mt19937 rng(9);
  Mesh m;
  for (int attempt = 0; attempt < 50 && m.num_faces() == 0; ++attempt) m = test::random_grid_mesh(rng, 6, 6);
  ASSERT_GT(m.num_faces(), 0);
  m.set_sharpness(m.face(0)[0], m.face(0)[1], kInfiniteSharpness);
  RefineOptions o;
  o.levels = 2;
  Refiner r(m, o);
  const Level& L = r.level_with_adjacency(2);
  const auto vals = level_values(r, m, 2);
  const BezierPatches P = build_patches(L, CornerRule::Sharp, vals.data(), 5, 5);
  // Boundary row of face f along its edge from corner i to i+1, in that order.
  auto edge_row = [&](int f, int i, int k) {
    static constexpr int rr[4][4] = {{0, 0, 0, 0}, {0, 1, 2, 3}, {3, 3, 3, 3}, {3, 2, 1, 0}};
    static constexpr int cc[4][4] = {{0, 1, 2, 3}, {3, 3, 3, 3}, {3, 2, 1, 0}, {0, 0, 0, 0}};
    return P.point(f, rr[i][k], cc[i][k]);
  };
  int shared = 0;
  for (int e = 0; e < L.num_edges(); ++e) {
    if (L.is_boundary_edge(e)) continue;
    const int f0 = L.edge_faces[2 * e], f1 = L.edge_faces[2 * e + 1];
    int i0 = -1, i1 = -1;
    for (int i = 0; i < 4; ++i) {
      if (L.face_edges[L.face_offsets[f0] + i] == e) i0 = i;
      if (L.face_edges[L.face_offsets[f1] + i] == e) i1 = i;
    }
    ASSERT_GE(i0, 0);
    ASSERT_GE(i1, 0);
    for (int k = 0; k < 4; ++k)
      ASSERT_EQ(std::memcmp(edge_row(f0, i0, k), edge_row(f1, i1, 3 - k), 5 * sizeof(double)), 0)
          << "edge " << e << " point " << k;
    ++shared;
  }
  EXPECT_GT(shared, 100);
}

TEST(Patches, SerialEqualsParallel) {
  std::mt19937 rng(1);
  Mesh m = grid(20, 20, [&](int, int) { return test::random_color(rng); });
  RefineOptions o;
  o.levels = 2;
  Refiner r(m, o);
  const Level& L = r.level_with_adjacency(2);
  ASSERT_GT(L.num_faces(), 4096);
  const auto vals = level_values(r, m, 2);
  const BezierPatches a = build_patches(L, CornerRule::Sharp, vals.data(), 5, 5, true);
  const BezierPatches b = build_patches(L, CornerRule::Sharp, vals.data(), 5, 5, false);
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(double)), 0);
  EXPECT_EQ(a.exact, b.exact);
}

// The point arrays are sized without a zero fill (core/fill_vector.h):
// every point must be written. On a heap that hands out non-zero bytes the
// patches are bit for bit those built on a clean one (extraordinary
// vertices, boundaries and a crease: every kind of corner and edge point).
TEST(Patches, EveryPointIsWrittenOnADirtyHeap) {
  std::mt19937 rng(5);
  Mesh m = test::random_grid_mesh(rng, 12, 12);
  ASSERT_GT(m.num_faces(), 0);
  test::add_creases(m);
  RefineOptions o;
  o.levels = 2;
  Refiner r(m, o);
  const Level& L = r.level_with_adjacency(2);
  const auto vals = level_values(r, m, 2);
  std::vector<int> some;
  for (int f = 0; f < L.num_faces(); f += 3) some.push_back(f);
  const BezierPatches clean = build_patches(L, CornerRule::Sharp, vals.data(), 5, 5);
  const BezierPatches clean_some = build_patches(L, CornerRule::Sharp, vals.data(), 5, 5, some);
  int inexact = 0;
  for (int f = 0; f < L.num_faces(); ++f) inexact += clean.exact[f] ? 0 : 1;
  ASSERT_GT(inexact, 0);
  ASSERT_GT(L.num_faces(), 4096);  // (parallel pieces with threads = 0)
  for (int threads : {1, 0}) {
    test::DirtyHeap dirty;
    const BezierPatches d = build_patches(L, CornerRule::Sharp, vals.data(), 5, 5, threads);
    ASSERT_EQ(d.points.size(), clean.points.size());
    EXPECT_EQ(std::memcmp(d.points.data(), clean.points.data(), d.points.size() * sizeof(double)), 0) << threads;
    const BezierPatches ds = build_patches(L, CornerRule::Sharp, vals.data(), 5, 5, some);
    ASSERT_EQ(ds.points.size(), clean_some.points.size());
    EXPECT_EQ(std::memcmp(ds.points.data(), clean_some.points.data(), ds.points.size() * sizeof(double)), 0);
  }
}

TEST(Patches, ErrorsAreClear) {
  Mesh m = test::grid(2, 2, [](int, int) { return Color3{1, 0, 0}; });
  m.add_vertex({3, 0}, {0, 0, 1});
  m.add_face({2, 9, 5});  // a triangle beside the grid
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  o.levels = 1;
  Refiner r(m, o);
  const auto vals = level_values(r, m, 0);
  try {
    build_patches(r.level_with_adjacency(0), CornerRule::Sharp, vals.data(), 5, 5);
    FAIL() << "expected ArgumentError";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("face 4 has 3 corners"), std::string::npos) << e.what();
  }
  const auto v1 = level_values(r, m, 1);
  const int f0[] = {0};
  EXPECT_THROW(sample_limit(r.level_with_adjacency(1), CornerRule::Sharp, v1.data(), 5, 5, f0, 7), ArgumentError);
  EXPECT_THROW(build_patches(r.level_with_adjacency(1), CornerRule::Sharp, v1.data(), 5, 0), ArgumentError);
}

// patch_corner_table(): the per-vertex summary gives every corner the same
// class as the direct O(valence) scan, on levels with creases (sharp, 1.5,
// 0.5), corner sharpness, boundaries, n-gons' extraordinary vertices and one
// vertex of valence 200 with sharp edges among its spokes.
TEST(Patches, CornerTableClassifiesAsTheDirectScan) {
  std::vector<Mesh> meshes;
  std::mt19937 rng(9);
  for (int k = 0; k < 3; ++k) {
    Mesh m = test::random_grid_mesh(rng, 5, 4);
    if (m.num_faces() == 0) continue;
    test::add_creases(m);
    if (m.num_vertices() > 3) m.set_vertex_sharpness(3, k == 0 ? 2.0 : INFINITY);
    meshes.push_back(m);
  }
  Mesh fan;
  fan.add_vertex({0, 0}, {0.5f, 0.5f, 0.5f});
  const int n = 200;
  for (int i = 0; i < n; ++i)
    fan.add_vertex({std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n)}, {0.2f, 0.4f, 0.6f});
  for (int i = 0; i < n; ++i) fan.add_face({0, 1 + i, 1 + (i + 1) % n});
  for (int i = 0; i < n; i += 7) fan.set_sharpness(0, 1 + i, i % 2 ? INFINITY : 1.5);
  meshes.push_back(fan);
  int corners = 0, irregular = 0, regular = 0;
  for (const Mesh& m : meshes)
    for (int levels : {1, 2}) {
      RefineOptions o;
      o.scheme = Scheme::CatmullClark;
      o.levels = levels;
      Refiner r(m, o);
      const Level& L = r.level_with_adjacency(levels);
      const PatchCornerTable table = patch_corner_table(L);
      for (CornerRule rule : {CornerRule::Sharp, CornerRule::Smooth})
        for (int f = 0; f < L.num_faces(); ++f) {
          for (int i = 0; i < 4; ++i) {
            const PatchCorner a = classify_patch_corner(L, f, i, rule), b = classify_patch_corner(L, f, i, rule, table);
            ASSERT_EQ(static_cast<int>(a), static_cast<int>(b)) << "level " << levels << " face " << f << " corner " << i;
            ++corners;
            irregular += a == PatchCorner::Irregular;
            regular += a != PatchCorner::Irregular && a != PatchCorner::Smooth;
          }
          EXPECT_EQ(is_exact_patch(L, f, rule), is_exact_patch(L, f, rule, table));
        }
    }
  EXPECT_GT(irregular, 0);
  EXPECT_GT(regular, 0) << "no crease or corner classes reached";
  std::printf("%d corners classified alike (%d irregular, %d crease or corner)\n", corners, irregular, regular);
}
