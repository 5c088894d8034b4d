// Ternary face points of large faces (issue 10): above
// detail::kDenseFacePointLimit corners a face point is written as its local
// terms plus the face centroid (one extended source), so the tables grow
// linearly with the face instead of with its square. The values must equal
// the dense rows' to rounding (1e-12 relative), faces up to the limit keep
// the dense rows bit for bit, and every consumer (full and local steps, the
// dependents, limits through the special step, interpolate_positions, the
// memory estimate) still works.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include "subdivide/detail/face_centroids.h"
#include "subdivide/refiner.h"
#include "subdivide/stencils.h"
#include "subdivide/ternary_rules.h"

using namespace surf2d;

namespace {

// One n-gon on a jittered circle (counter-clockwise), optionally inside a
// ring of n quads (so its vertices are interior), random colours and
// directional weights in [0.05, 1].
Mesh ngon(std::mt19937& rng, int n, bool ring) {
  std::uniform_real_distribution<double> u(0, 1);
  Mesh m;
  const int rings = ring ? 2 : 1;
  for (int k = 0; k < rings; ++k)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * (i + 0.3 * u(rng)) / n, r = (k == 0 ? 50 : 60) + u(rng);
      m.positions.push_back({100 + r * std::cos(a), 100 + r * std::sin(a)});
      m.colors.push_back({static_cast<float>(u(rng)), static_cast<float>(u(rng)), static_cast<float>(u(rng))});
    }
  m.face_offsets = {0};
  for (int i = 0; i < n; ++i) m.face_vertices.push_back(i);
  m.face_offsets.push_back(n);
  if (ring)
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      for (int v : {j, i, n + i, n + j}) m.face_vertices.push_back(v);
      m.face_offsets.push_back(static_cast<int>(m.face_vertices.size()));
    }
  for (int f = 0; f < m.num_faces(); ++f) {
    const int b = m.face_offsets[f], s = m.face_offsets[f + 1] - b;
    for (int i = 0; i < s; ++i) {
      const int a = m.face_vertices[b + i], c = m.face_vertices[b + (i + 1) % s];
      m.weights[{a, c}] = 0.05 + 0.95 * u(rng);
      m.weights[{c, a}] = 0.05 + 0.95 * u(rng);
    }
  }
  return m;
}

// The dense face-point rows (detail::add_dense_face_point) for every face,
// as build_ternary_tables wrote them before the factorisation (the
// reference; faces up to the limit still get them).
StencilTable dense_positions(const Level& L, const ControlWeights& w) {
  StencilTable t = build_ternary_tables(L, w).position;
  StencilTable d;
  d.num_sources = L.num_vertices;
  const int first_face_row = L.num_vertices + 2 * L.num_edges();
  for (int r = 0; r < first_face_row; ++r) {
    for (int j = t.offsets[r]; j < t.offsets[r + 1]; ++j) d.add(t.indices[j], t.weights[j]);
    d.end_row();
  }
  for (int f = 0; f < L.num_faces(); ++f) {
    const int b = L.face_offsets[f], n = L.face_offsets[f + 1] - b;
    for (int i = 0; i < n; ++i) {
      const int c = b + i;
      detail::add_dense_face_point(d, L, f, i, face_point_weights(w.corner_next[c], w.corner_prev[c]));
    }
  }
  return d;
}

// Applies a table with sources of width w (reference evaluation, serial).
std::vector<double> apply_table(const StencilTable& t, const std::vector<double>& src, int w) {
  std::vector<double> out(static_cast<size_t>(t.num_rows()) * w, 0.0);
  for (int r = 0; r < t.num_rows(); ++r)
    for (int j = t.offsets[r]; j < t.offsets[r + 1]; ++j)
      for (int k = 0; k < w; ++k) out[static_cast<size_t>(r) * w + k] += t.weights[j] * src[static_cast<size_t>(t.indices[j]) * w + k];
  return out;
}

double max_rel_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0, scale = 0;
  for (double x : b) scale = std::max(scale, std::abs(x));
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m / std::max(scale, 1e-300);
}

// Ternary refinement options.
RefineOptions ternary(int levels, bool interpolate = false, int threads = 0) {
  RefineOptions o;
  o.scheme = Scheme::Ternary;
  o.levels = levels;
  o.interpolate_positions = interpolate;
  o.threads = threads;
  return o;
}

// The control level with adjacency, as a Refiner makes it.
Level level0_of(const Mesh& m) { return Refiner(m, ternary(0)).level(0); }

}  // namespace

TEST(LargeFaces, TablesUpToTheLimitAreTheDenseRowsBitForBit) {
  std::mt19937 rng(3);
  for (int n : {3, 5, 17, detail::kDenseFacePointLimit})
    for (bool ring : {false, true}) {
      const Mesh m = ngon(rng, n, ring);
      const Level L = level0_of(m);
      const ControlWeights w = gather_weights(m, L);
      const StencilTable t = build_ternary_tables(L, w).position;
      EXPECT_TRUE(changed_rows(t, dense_positions(L, w)).empty()) << n << "-gon";
    }
}

TEST(LargeFaces, FactorisedTablesGiveTheDenseValues) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n : {detail::kDenseFacePointLimit + 1, 100, 257})
    for (bool ring : {false, true}) {
      SCOPED_TRACE(std::to_string(n) + "-gon" + (ring ? " in a ring of quads" : ""));
      const Mesh m = ngon(rng, n, ring);
      const Level L = level0_of(m);
      const ControlWeights w = gather_weights(m, L);
      const StencilTable fact = build_ternary_tables(L, w).position;
      const StencilTable dense = dense_positions(L, w);
      // Four entries per face point of the n-gon instead of n.
      const size_t n2 = static_cast<size_t>(n);
      EXPECT_EQ(dense.indices.size() - fact.indices.size(), n2 * n2 - 4 * n2);
      for (int threads : {1, 0}) {
        const Refiner r(m, ternary(2, false, threads));
        std::vector<double> src(static_cast<size_t>(m.num_vertices()) * 2);
        for (auto& x : src) x = 100 * u(rng);
        const std::vector<double> want1 = apply_table(dense, src, 2);
        std::vector<double> got1(want1.size());
        r.apply(0, Channel::Position, src, got1, 2);
        EXPECT_LT(max_rel_diff(got1, want1), 1e-12);
        // Level 2 and the limit, pushed through the special step, against the
        // same Catmull-Clark steps on the dense level 1.
        std::vector<double> got2(static_cast<size_t>(r.num_vertices(2)) * 2), want2(got2.size());
        r.apply(1, Channel::Position, got1, got2, 2);
        r.apply(1, Channel::Position, want1, want2, 2);
        EXPECT_LT(max_rel_diff(got2, want2), 1e-12);
        std::vector<double> lim0(src.size()), lim1(want1.size());
        r.limit(0, Channel::Position, src, lim0, 2);
        r.limit(1, Channel::Position, want1, lim1, 2);
        for (size_t i = 0; i < lim0.size(); ++i) ASSERT_NEAR(lim0[i], lim1[i], 1e-12 * 100) << i;
      }
    }
}

TEST(LargeFaces, InterpolatedPositionsAreTheLimitOfTheControlPoints) {
  std::mt19937 rng(11);
  for (bool ring : {false, true}) {
    const Mesh m = ngon(rng, 300, ring);
    const Refiner r(m, ternary(1, true));
    const std::vector<double> src = Refiner::control_positions(m);
    std::vector<double> lim(src.size());
    r.limit(0, Channel::Position, src, lim, 2);
    for (size_t i = 0; i < src.size(); ++i) ASSERT_NEAR(lim[i], src[i], 1e-9) << "vertex " << i / 2;
  }
}

TEST(LargeFaces, LocalStepsEqualFullStepsBitForBit) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1, 1);
  for (bool interp : {false, true})
    for (bool ring : {false, true}) {
      SCOPED_TRACE(std::string(interp ? "interpolate " : "") + (ring ? "ring" : "alone"));
      const Mesh m = ngon(rng, 120, ring);
      const Refiner r(m, ternary(2, interp));
      const int n0 = r.num_vertices(0), n1 = r.num_vertices(1);
      std::vector<double> src(static_cast<size_t>(n0) * 2);
      for (auto& x : src) x = u(rng);
      std::vector<double> src2 = src;
      // A vertex of the 120-gon (and one of the outer ring).
      std::vector<int> S = {static_cast<int>(rng() % 120)};
      if (ring) S.push_back(120 + static_cast<int>(rng() % 120));
      for (int v : S) src2[2 * static_cast<size_t>(v)] += 0.25;
      std::vector<double> d1(static_cast<size_t>(n1) * 2), d2(d1.size());
      r.apply(0, Channel::Position, src, d1, 2);
      r.apply(0, Channel::Position, src2, d2, 2);
      std::vector<int> R;
      ASSERT_TRUE(r.dependents(0, Channel::Position, S, R));
      // The centroid moved: every face point of the 120-gon depends on S.
      EXPECT_GE(R.size(), 120u);
      std::vector<double> d = d1;
      r.apply_subset(0, Channel::Position, R, src2, d, 2);
      EXPECT_EQ(std::memcmp(d.data(), d2.data(), d.size() * sizeof(double)), 0);
      for (int c = 0; c < n1; ++c)
        if (!std::binary_search(R.begin(), R.end(), c))
          ASSERT_EQ(std::memcmp(&d1[2 * static_cast<size_t>(c)], &d2[2 * static_cast<size_t>(c)], 16), 0)
              << "child " << c << " changed but is not a dependent";
    }
}

TEST(LargeFaces, TablesAndEstimateGrowLinearlyWithTheFace) {
  std::mt19937 rng(17);
  for (int n : {1000, 20000}) {
    const Mesh m = ngon(rng, n, false);
    for (bool interp : {false, true}) {
      const Refiner r(m, ternary(1, interp));
      const size_t entries = r.table(0, Channel::Position).indices.size();
      // V rows of 1, 2E rows of 2, n face points of 4 (the projection of
      // interpolate_positions adds a bounded mask per control vertex).
      EXPECT_LE(entries, static_cast<size_t>(interp ? 40 : 9) * n) << n << "-gon";
      const double est = ternary_face_point_entries(m, Scheme::Ternary, interp);
      EXPECT_LE(est, (interp ? 2 : 1) * (4.0 * n + 1));
    }
  }
}

TEST(LargeFaces, ValidationNamesTheFirstRepeatedVertexOfALargeFace) {
  for (int n : {20, 100}) {  // the pairwise check and the sorted one
    Level L;
    L.num_vertices = n;
    L.face_offsets = {0, n};
    for (int i = 0; i < n; ++i) L.face_verts.push_back(i);
    L.validate();
    // Position n-5 repeats vertex 3, position n-8 (earlier) repeats vertex 7.
    L.face_verts[n - 5] = 3;
    L.face_verts[n - 8] = 7;
    try {
      L.validate();
      ADD_FAILURE() << "no error for a repeated vertex";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("face 0 repeats vertex 7"), std::string::npos) << e.what();
    }
    L.face_verts[n - 10] = n + 4;  // out of range before both repeats
    try {
      L.validate();
      ADD_FAILURE() << "no error for an out-of-range vertex";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("references vertex " + std::to_string(n + 4)), std::string::npos)
          << e.what();
    }
  }
}
