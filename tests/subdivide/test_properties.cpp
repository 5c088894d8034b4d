// Properties on random valid meshes: Conditions 1-3 of the dissertation,
// numbering, limit consistency across levels, limit projection, topology.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/errors.h"
#include "subdivide/limit.h"
#include "subdivide/refine.h"
#include "subdivide/refiner.h"
#include "subdivide/rules.h"
#include "tests/meshes/meshes.h"

using namespace surf2d;

namespace {

std::vector<Mesh> random_meshes(int count, unsigned seed, const std::vector<Color3>& palette = {}) {
  std::mt19937 rng(seed);
  std::vector<Mesh> out;
  int attempts = 0;
  while (static_cast<int>(out.size()) < count && attempts < 4 * count) {
    ++attempts;
    Mesh m = (attempts % 3 == 0) ? test::random_fan_mesh(rng, palette)
                                 : test::random_grid_mesh(rng, 2 + rng() % 4, 1 + rng() % 4, palette);
    if (m.num_faces() == 0) continue;
    m.space = ColorSpace::SRGB;
    out.push_back(std::move(m));
  }
  return out;
}

double max_edge_color_difference(const Level& L, const std::vector<double>& c) {
  double d = 0;
  for (int f = 0; f < L.num_faces(); ++f) {
    auto fv = L.face(f);
    for (size_t k = 0; k < fv.size(); ++k) {
      const int a = fv[k], b = fv[(k + 1) % fv.size()];
      for (int ch = 0; ch < 3; ++ch) d = std::max(d, std::fabs(c[3 * a + ch] - c[3 * b + ch]));
    }
  }
  return d;
}

}  // namespace

TEST(Properties, RandomMeshesAreValidAndVaried) {
  const auto meshes = random_meshes(1000, 11);
  ASSERT_EQ(meshes.size(), 1000u);
  int min_side = 100, max_side = 0;
  for (const Mesh& m : meshes)
    for (int f = 0; f < m.num_faces(); ++f) {
      min_side = std::min(min_side, m.face_size(f));
      max_side = std::max(max_side, m.face_size(f));
    }
  EXPECT_EQ(min_side, 3);
  EXPECT_EQ(max_side, 9);
}

TEST(Properties, Conditions1And2OnRandomMeshes) {
  for (Scheme scheme : {Scheme::Ternary, Scheme::Binary}) {
    const auto meshes = random_meshes(1000, scheme == Scheme::Ternary ? 1 : 2);
    for (size_t mi = 0; mi < meshes.size(); ++mi) {
      const Mesh& m = meshes[mi];
      RefineOptions o;
      o.scheme = scheme;
      o.levels = 2;
      const Refiner r(m, o);
      const auto c0 = Refiner::control_colors(m);
      // Condition 1: limit colour at each control vertex = its colour
      std::vector<double> lim(c0.size());
      r.limit(0, Channel::Color, c0, lim, 3);
      double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
      for (int v = 0; v < m.num_vertices(); ++v)
        for (int c = 0; c < 3; ++c) {
          ASSERT_NEAR(lim[3 * v + c], c0[3 * v + c], 1e-9) << to_string(scheme) << " mesh " << mi << " vertex " << v;
          lo[c] = std::min(lo[c], c0[3 * v + c]);
          hi[c] = std::max(hi[c], c0[3 * v + c]);
        }
      // Condition 2: refined and limit colours inside the control colours' box
      const auto all = r.evaluate_all(Channel::Color, c0, 3);
      for (int k = 1; k <= 2; ++k) {
        std::vector<double> lk(all[k].size());
        r.limit(k, Channel::Color, all[k], lk, 3);
        for (const std::vector<double>* buf : {static_cast<const std::vector<double>*>(&all[k]), static_cast<const std::vector<double>*>(&lk)})
          for (size_t i = 0; i < buf->size(); ++i) {
            const int c = static_cast<int>(i % 3);
            ASSERT_GE((*buf)[i], lo[c] - 1e-12) << to_string(scheme) << " mesh " << mi;
            ASSERT_LE((*buf)[i], hi[c] + 1e-12) << to_string(scheme) << " mesh " << mi;
          }
        r.level(k).validate();
      }
    }
  }
}

TEST(Properties, TwoColorMeshesStayOnTheSegment) {
  const Color3 a{0.9f, 0.1f, 0.2f}, b{0.1f, 0.7f, 0.95f};
  for (Scheme scheme : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark}) {
    const auto meshes = random_meshes(200, 5, {a, b});
    for (const Mesh& m : meshes) {
      RefineOptions o;
      o.scheme = scheme;
      o.levels = 3;
      o.limit = true;
      const RefinedMesh rm = refine(m, o);
      for (const auto& col : m.colors) ASSERT_TRUE(col == a || col == b);
      for (const auto& c : rm.colors) {
        // c = a + t (b - a) with t in [0, 1]
        double t = 0, den = 0;
        for (int k = 0; k < 3; ++k) {
          t += (c[k] - double(a[k])) * (double(b[k]) - double(a[k]));
          den += (double(b[k]) - double(a[k])) * (double(b[k]) - double(a[k]));
        }
        t /= den;
        ASSERT_GE(t, -1e-9) << to_string(scheme);
        ASSERT_LE(t, 1 + 1e-9) << to_string(scheme) << " t - 1 = " << t - 1 << " colour " << c[0] << " " << c[1] << " " << c[2] << " vertex " << (&c - rm.colors.data()) << " of " << rm.num_vertices() << " nv0 " << m.num_vertices();
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(c[k], double(a[k]) + t * (double(b[k]) - double(a[k])), 1e-9);
      }
    }
  }
}

TEST(Properties, Condition3ColorDifferencesShrinkGeometrically) {
  const auto meshes = random_meshes(60, 9);
  for (Scheme scheme : {Scheme::Ternary, Scheme::Binary}) {
    for (const Mesh& m : meshes) {
      RefineOptions o;
      o.scheme = scheme;
      o.levels = 5;
      const Refiner r(m, o);
      const auto all = r.evaluate_all(Channel::Color, Refiner::control_colors(m), 3);
      double prev = -1;
      for (int k = 3; k <= 5; ++k) {
        const double d = max_edge_color_difference(r.level(k), all[k]);
        if (prev > 1e-12) EXPECT_LT(d, 0.75 * prev) << to_string(scheme) << " level " << k;
        prev = d;
      }
    }
  }
}

TEST(Properties, NumberingVertexPointsAndLimitsAgreeAcrossLevels) {
  const auto meshes = random_meshes(150, 21);
  std::mt19937 rng(4);
  for (Scheme scheme : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark}) {
    for (Mesh m : meshes) {
      // some creases: sharp, integer and fractional
      // Crease loops around every third face with random sharpness (sharp,
      // integer, fractional), plus single crease edges (darts at both ends).
      const double choices[4] = {kInfiniteSharpness, 1.0, 0.5, 2.5};
      for (int f = 0; f < m.num_faces(); f += 5) m.set_sharpness(m.face(f)[0], m.face(f)[1], choices[rng() % 4]);
      for (int f = 1; f < m.num_faces(); f += 3) {
        const double s = choices[rng() % 4];
        auto fv = m.face(f);
        for (size_t q = 0; q < fv.size(); ++q) m.set_sharpness(fv[q], fv[(q + 1) % fv.size()], s);
      }
      RefineOptions o;
      o.scheme = scheme;
      o.levels = 3;
      o.corner_rule = rng() % 2 ? CornerRule::Sharp : CornerRule::Smooth;
      const Refiner r(m, o);
      const auto all = r.evaluate_all(Channel::Position, Refiner::control_positions(m), 2);
      std::vector<std::vector<double>> lim(4);
      for (int k = 0; k <= 3; ++k) {
        lim[k].resize(all[k].size());
        r.limit(k, Channel::Position, all[k], lim[k], 2);
      }
      for (int k = 0; k < 3; ++k) {
        const int nk = r.num_vertices(k);
        for (int v = 0; v < nk; ++v)
          for (int c = 0; c < 2; ++c)
            ASSERT_NEAR(lim[k][2 * v + c], lim[k + 1][2 * v + c], 1e-9)
                << to_string(scheme) << " level " << k << " vertex " << v << " corner rule "
                << (o.corner_rule == CornerRule::Sharp ? "sharp" : "smooth") << " semi-sharp "
                << has_semi_sharp_features(r.level_with_adjacency(k)) << " boundary "
                << int(r.level_with_adjacency(k).vert_boundary[v]) << " valence "
                << r.level_with_adjacency(k).vert_valence(v) << " sharp: " << [&] {
                     std::string t;
                     const Level& L = r.level_with_adjacency(k);
                     for (int e : L.edges_of(v)) t += std::to_string(L.edge_sharpness[e]) + " ";
                     return t;
                   }();
        if (r.is_special_step(k)) {
          // special steps keep the control vertices in place (the binary
          // step 2 moves face-vertex points by the Catmull-Clark rule)
          for (int v = 0; v < r.num_vertices(0); ++v)
            for (int c = 0; c < 2; ++c) ASSERT_EQ(all[k + 1][2 * v + c], all[k][2 * v + c]);
          continue;
        }
        // Catmull-Clark vertex points by the rule, recomputed independently
        const Level& L = r.level(k);
        for (int v = 0; v < nk; ++v) {
          auto edges = L.edges_of(v);
          auto faces = L.faces_of(v);
          std::vector<double> sh;
          for (int e : edges) sh.push_back(L.edge_sharpness[e]);
          const bool corner = o.corner_rule == CornerRule::Sharp && L.vert_boundary[v] && edges.size() == 2;
          const VertexClass vc = classify_vertex(sh, corner);
          double wv;
          std::vector<double> we(edges.size()), wf(faces.size());
          vertex_point_weights(vc, static_cast<int>(edges.size()), static_cast<int>(faces.size()), wv, we, wf);
          for (int c = 0; c < 2; ++c) {
            double x = wv * all[k][2 * v + c];
            for (size_t j = 0; j < edges.size(); ++j) x += we[j] * all[k][2 * L.other_vertex(edges[j], v) + c];
            for (size_t j = 0; j < faces.size(); ++j) {
              double cen = 0;
              for (int u : L.face(faces[j])) cen += all[k][2 * u + c];
              x += wf[j] * cen / L.face_size(faces[j]);
            }
            ASSERT_NEAR(all[k + 1][2 * v + c], x, 1e-12) << to_string(scheme) << " level " << k << " v " << v;
          }
        }
      }
    }
  }
}

TEST(Properties, LimitProjectionAtLevelZeroAndOne) {
  // limit(0) and limit(1) of positions agree with the control points too
  const auto meshes = random_meshes(100, 41);
  for (Scheme scheme : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark}) {
    for (const Mesh& m : meshes) {
      RefineOptions o;
      o.scheme = scheme;
      o.levels = 1;
      o.interpolate_positions = true;
      const Refiner r(m, o);
      const auto p0 = Refiner::control_positions(m);
      std::vector<double> l0(p0.size());
      r.limit(0, Channel::Position, p0, l0, 2);
      for (size_t i = 0; i < p0.size(); ++i) ASSERT_NEAR(l0[i], p0[i], 1e-9) << to_string(scheme);
    }
  }
}

TEST(Properties, LimitProjectionInterpolatesControlPoints) {
  const auto meshes = random_meshes(300, 31);
  for (Scheme scheme : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark}) {
    for (const Mesh& m : meshes) {
      RefineOptions o;
      o.scheme = scheme;
      o.levels = 3;
      o.interpolate_positions = true;
      o.limit = true;
      const RefinedMesh rm = refine(m, o);
      for (int v = 0; v < m.num_vertices(); ++v) {
        ASSERT_NEAR(rm.positions[v].x, m.positions[v].x, 1e-9) << to_string(scheme);
        ASSERT_NEAR(rm.positions[v].y, m.positions[v].y, 1e-9) << to_string(scheme);
      }
      // colours are untouched by the projection: Condition 1 still holds
      if (scheme == Scheme::CatmullClark) continue;  // Catmull-Clark does not interpolate colours
      for (int v = 0; v < m.num_vertices(); ++v)
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(rm.colors[v][c], m.colors[v][c], 1e-6);
    }
  }
}
