// Local (subset) evaluation of subdivide/: for a changed set of parent
// vertices, the dependents of each step and of the limit, evaluated alone on
// top of the previous output, give exactly (bit for bit) the full kernels'
// output on the changed input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "core/errors.h"
#include "subdivide/evaluate.h"
#include "subdivide/limit.h"
#include "subdivide/refiner.h"
#include "subdivide/stencils.h"
#include "tests/meshes/meshes.h"

using namespace surf2d;

namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

Mesh test_mesh(std::mt19937& rng, bool creases) {
  Mesh m;
  while (m.num_faces() == 0) m = test::random_grid_mesh(rng, 7, 6);
  if (creases) test::add_creases(m);
  return m;
}

std::vector<double> random_values(std::mt19937& rng, size_t n) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> v(n);
  for (auto& x : v) x = u(rng);
  return v;
}

std::vector<int> random_set(std::mt19937& rng, int n, int count) {
  std::vector<int> s;
  for (int i = 0; i < count; ++i) s.push_back(static_cast<int>(rng() % n));
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

void perturb(std::mt19937& rng, std::vector<double>& v, const std::vector<int>& set, int width) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int i : set)
    for (int c = 0; c < width; ++c) v[static_cast<size_t>(i) * width + c] += u(rng);
}

TEST(LocalEvaluation, SubsetStepsEqualFullStepsBitForBit) {
  std::mt19937 rng(21);
  int local_steps = 0, local_limits = 0, nonlocal_limits = 0;
  for (int trial = 0; trial < 4; ++trial)
    for (Scheme scheme : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark})
      for (bool interp : {false, true}) {
        const bool creases = trial % 2 == 1;
        Mesh m = test_mesh(rng, creases);
        RefineOptions o;
        o.scheme = scheme;
        o.levels = scheme == Scheme::Ternary ? 2 : 3;
        o.interpolate_positions = interp;
        o.limit = true;
        o.serial = trial >= 2;  // both the serial and the TBB paths
        const Refiner r(m, o);
        for (Channel ch : {Channel::Position, Channel::Colour}) {
          const int w = ch == Channel::Position ? 2 : 3;
          for (int k = 0; k <= o.levels; ++k) {
            SCOPED_TRACE(to_string(scheme) + (interp ? " interpolate" : "") + (creases ? " creases" : "") +
                         " level " + std::to_string(k) + (ch == Channel::Position ? " positions" : " colours"));
            const int nk = r.num_vertices(k);
            const std::vector<double> src = random_values(rng, static_cast<size_t>(nk) * w);
            std::vector<double> src2 = src;
            const std::vector<int> S = random_set(rng, nk, 1 + static_cast<int>(rng() % 4));
            perturb(rng, src2, S, w);
            if (k < o.levels) {
              std::vector<double> d1(static_cast<size_t>(r.num_vertices(k + 1)) * w), d2(d1.size());
              r.apply(k, ch, src, d1, w);
              r.apply(k, ch, src2, d2, w);
              std::vector<int> R;
              if (!r.dependents(k, ch, S, R)) {
                EXPECT_FALSE(r.has_local_step(k, ch));
                EXPECT_TRUE(scheme == Scheme::CatmullClark && interp && k == 0 && ch == Channel::Position);
                EXPECT_THROW(r.apply_subset(k, ch, S, src2, d1, w), ArgumentError);
              } else {
                ASSERT_TRUE(std::is_sorted(R.begin(), R.end()));
                r.complete_subset(k, R);
                std::vector<double> d = d1;
                r.apply_subset(k, ch, R, src2, d, w);
                EXPECT_TRUE(same_bits(d, d2));
                ++local_steps;
                // The children outside R did not change at all.
                for (int c = 0; c < r.num_vertices(k + 1); ++c)
                  if (!std::binary_search(R.begin(), R.end(), c))
                    ASSERT_EQ(std::memcmp(&d1[static_cast<size_t>(c) * w], &d2[static_cast<size_t>(c) * w],
                                          sizeof(double) * w),
                              0)
                        << "child " << c << " changed but is not a dependent";
              }
            }
            std::vector<double> l1(src.size()), l2(src.size());
            r.limit(k, ch, src, l1, w);
            r.limit(k, ch, src2, l2, w);
            if (r.has_local_limit(k, ch)) {
              std::vector<int> L;
              r.limit_dependents(k, S, L);
              std::vector<double> l = l1;
              r.limit_subset(k, ch, L, src2, l, w);
              EXPECT_TRUE(same_bits(l, l2));
              ++local_limits;
            } else {
              EXPECT_THROW(r.limit_subset(k, ch, S, src2, l1, w), ArgumentError);
              ++nonlocal_limits;
            }
          }
        }
      }
  EXPECT_GT(local_steps, 50);
  EXPECT_GT(local_limits, 20);
  EXPECT_GT(nonlocal_limits, 10);  // special-step levels and semi-sharp creases fall back
}

TEST(LocalEvaluation, SemiSharpLevelsHaveNoLocalLimit) {
  std::mt19937 rng(5);
  Mesh m = test_mesh(rng, true);
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  o.levels = 3;
  const Refiner r(m, o);
  // 1.5 and 0.5 decrement to 0 after two Catmull-Clark steps.
  EXPECT_FALSE(r.has_local_limit(0, Channel::Colour));
  EXPECT_FALSE(r.has_local_limit(1, Channel::Colour));
  EXPECT_TRUE(r.has_local_limit(2, Channel::Colour));
  EXPECT_TRUE(r.has_local_limit(3, Channel::Position));
}

TEST(LocalEvaluation, TransposeListsEveryReader) {
  std::mt19937 rng(9);
  Mesh m = test_mesh(rng, false);
  RefineOptions o;
  o.levels = 1;
  const Refiner r(m, o);
  const StencilTable& t = r.table(0, Channel::Colour);
  const StencilTranspose tr = transpose_stencils(t);
  ASSERT_EQ(static_cast<int>(tr.offsets.size()), t.num_sources + 1);
  EXPECT_EQ(tr.rows.size(), t.indices.size());
  for (int row = 0; row < t.num_rows(); ++row)
    for (int j = t.offsets[row]; j < t.offsets[row + 1]; ++j) {
      const int i = t.indices[j];
      EXPECT_TRUE(std::binary_search(tr.rows.begin() + tr.offsets[i], tr.rows.begin() + tr.offsets[i + 1], row));
    }
  StencilTable u = t;
  EXPECT_TRUE(changed_rows(t, u).empty());
  u.weights[u.offsets[7]] += 1e-3;
  u.weights[u.offsets[3]] += 1e-3;
  EXPECT_EQ(changed_rows(t, u), (std::vector<int>{3, 7}));
}

}  // namespace
