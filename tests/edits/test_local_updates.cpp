// Local (support-limited) updates of EditEvaluator: after every edit, every
// level and the result equal a fresh evaluation bit for bit, the reported
// result change covers every vertex that actually changed, and a fine edit
// on a large mesh recomputes only a small neighbourhood.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include "edits/evaluator.h"
#include "halfedge/io.h"
#include "halfedge/validate.h"
#include "subdivide/refine.h"
#include "subdivide/refiner.h"
#include "tests/meshes/meshes.h"

namespace surf2d {
namespace {

const std::filesystem::path kExamples = std::filesystem::path(SURF2D_SOURCE_DIR) / "examples";

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

struct Config {
  std::string mesh;
  Scheme scheme;
  int levels;
  bool limit;
  bool interpolate;
};

Mesh load(const std::string& name) {
  if (name == "grid") return test::creased_grid(5, 4, 3, false);
  if (name == "grid+creases") return test::creased_grid(6, 5, 4, true);
  if (name == "grid+corners") {  // creases and corner sharpness (inf, semi-sharp, on the boundary and inside)
    Mesh m = test::creased_grid(6, 5, 4, true);
    const double s[] = {kInfiniteSharpness, 0.5, 1.5, kInfiniteSharpness, 2.25};
    for (int i = 0; i < 5; ++i) m.set_vertex_sharpness((7 * i + 3) % m.num_vertices(), s[i]);
    return m;
  }
  return read_mesh(kExamples / name);
}

RefineOptions options_of(const Config& c) {
  RefineOptions o;
  o.scheme = c.scheme;
  o.levels = c.levels;
  o.limit = c.limit;
  o.interpolate_positions = c.interpolate;
  o.threads = 1;
  return o;
}

// Every finest-level vertex whose result bits differ must be reported.
template <class T>
void expect_covered(const std::vector<T>& before, const std::vector<T>& after, const std::vector<int>& reported,
                    const char* what) {
  ASSERT_TRUE(std::is_sorted(reported.begin(), reported.end())) << what;
  ASSERT_TRUE(std::adjacent_find(reported.begin(), reported.end()) == reported.end()) << what << " not unique";
  ASSERT_EQ(before.size(), after.size());
  int missing = 0;
  for (size_t v = 0; v < before.size(); ++v)
    if (std::memcmp(&before[v], &after[v], sizeof(T)) != 0 &&
        !std::binary_search(reported.begin(), reported.end(), static_cast<int>(v)))
      ++missing;
  EXPECT_EQ(missing, 0) << what << ": changed vertices missing from pending_result_change()";
}

// Every level and the result of `inc` equal those of `full`, bit for bit.
void expect_same_evaluation(const EditEvaluator& inc, const EditEvaluator& full) {
  ASSERT_EQ(inc.levels(), full.levels());
  for (int k = 0; k <= inc.levels(); ++k) {
    ASSERT_TRUE(same_bits(inc.positions(k), full.positions(k))) << "positions of level " << k;
    ASSERT_TRUE(same_bits(inc.colors(k), full.colors(k))) << "colours of level " << k;
  }
  ASSERT_TRUE(same_bits(inc.result_positions(), full.result_positions()));
  ASSERT_TRUE(same_bits(inc.result_colors(), full.result_colors()));
}

void run_random_sequence(const Config& c, unsigned seed, int steps) {
  const RefineOptions o = options_of(c);
  EditEvaluator inc(load(c.mesh), Edits{}, o);
  inc.clear_result_change();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  int local_updates = 0;
  for (int step = 0; step < steps; ++step) {
    const std::vector<Vec2> before_p = inc.result_positions();
    const std::vector<std::array<double, 3>> before_c = inc.result_colors();
    const int level = static_cast<int>(rng() % (c.levels + 1));
    const int v = static_cast<int>(rng() % inc.topology(level).num_vertices);
    VertexEdit e = inc.edits().get(level, v);
    const int kind = static_cast<int>(rng() % 7);
    switch (kind) {
      case 0: e.move = e.move + Vec2{0.2 * u(rng), 0.2 * u(rng)}; break;
      case 1: e = color_edit(inc, level, v, {0.5f + 0.4f * float(u(rng)), 0.3f, 0.8f}, ColorEditMode::Offset); break;
      case 2: e = color_edit(inc, level, v, {0.1f, 0.9f, 0.5f + 0.4f * float(u(rng))}, ColorEditMode::Pin); break;
      case 3: e = VertexEdit{}; break;  // removal
      case 4: e.color_mode = ColorEditMode::None; e.pin = {0, 0, 0}; e.color_offset = {0, 0, 0}; break;
      default: break;  // weight change below
    }
    if (kind <= 4) {
      inc.set_edit(level, v, e);
    } else if (kind == 5) {
      const Level& L0 = inc.topology(0);
      const int ed = static_cast<int>(rng() % L0.num_edges());
      const int a = L0.edge_verts[2 * ed], b = L0.edge_verts[2 * ed + 1];
      inc.set_weight(a, b, clamp_weight(inc.control(), a, b, 0.2 + 1.6 * std::abs(u(rng))));
    } else {
      auto w = inc.control().weights;  // undo-style replacement of the whole map
      if (!w.empty()) {
        auto it = std::next(w.begin(), static_cast<long>(rng() % w.size()));
        it->second = std::max(0.0, it->second * 0.5);
      }
      inc.set_weights(w);
    }
    SCOPED_TRACE(c.mesh + " " + to_string(c.scheme) + " levels " + std::to_string(c.levels) + " limit " +
                 std::to_string(c.limit) + " interpolate " + std::to_string(c.interpolate) + " step " +
                 std::to_string(step) + " kind " + std::to_string(kind));
    const EditEvaluator full(inc.control(), inc.edits(), o);
    expect_same_evaluation(inc, full);
    if (::testing::Test::HasFatalFailure()) return;
    const RefinedMesh r = inc.result();
    ASSERT_TRUE(same_bits(r.positions, inc.result_positions()));
    ASSERT_TRUE(same_bits(r.colors, inc.result_colors()));
    const ResultChange& ch = inc.pending_result_change();
    if (!ch.all) {
      ++local_updates;
      expect_covered(before_p, inc.result_positions(), ch.positions, "positions");
      expect_covered(before_c, inc.result_colors(), ch.colors, "colours");
    }
    inc.clear_result_change();
  }
  // The meshes are small, but most single edits stay below the 25 % limit.
  EXPECT_GT(local_updates, 0);
}

TEST(LocalUpdates, RandomEditSequencesEqualFreshEvaluation) {
  std::vector<Config> configs;
  for (const std::string mesh : {"grid", "grid+creases", "mixed.gmesh.json", "creases.gmesh.json"})
    for (Scheme s : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark})
      for (bool limit : {true, false})
        for (bool interp : {false, true}) configs.push_back({mesh, s, s == Scheme::Ternary ? 3 : 2, limit, interp});
  unsigned seed = 11;
  for (const Config& c : configs) run_random_sequence(c, seed++, 14);
}

TEST(LocalUpdates, RandomEditSequencesWithCornersEqualFreshEvaluation) {
  unsigned seed = 211;
  for (Scheme s : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark})
    for (bool limit : {true, false})
      for (bool interp : {false, true})
        run_random_sequence({"grid+corners", s, s == Scheme::Ternary ? 3 : 2, limit, interp}, seed++, 14);
}

// Corner changes (the viewer's corner control) re-evaluate everything: the
// result equals a fresh evaluation of the changed control mesh, local edits
// after a corner change stay bit-identical too, and a bad corner changes
// nothing.
TEST(LocalUpdates, CornerChangesEqualFreshEvaluation) {
  unsigned seed = 401;
  for (Scheme s : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark})
    for (bool limit : {true, false}) {
      const Config c{"grid+corners", s, s == Scheme::Ternary ? 3 : 2, limit, false};
      const RefineOptions o = options_of(c);
      EditEvaluator inc(load(c.mesh), Edits{}, o);
      std::mt19937 rng(seed++);
      const double pick[] = {0.0, 0.5, 1.0, 1.75, 3.0, kInfiniteSharpness};
      for (int step = 0; step < 8; ++step) {
        SCOPED_TRACE(to_string(s) + " limit " + std::to_string(limit) + " step " + std::to_string(step));
        const int level = static_cast<int>(rng() % (c.levels + 1));
        const int v = static_cast<int>(rng() % inc.topology(level).num_vertices);
        VertexEdit e = inc.edits().get(level, v);
        e.move = e.move + Vec2{0.1 * (step % 3), -0.05 * (step % 2)};
        inc.set_edit(level, v, e);
        std::map<int, double> corners = inc.control().corners;
        const int cv = static_cast<int>(rng() % inc.control().num_vertices());
        corners[cv] = pick[rng() % 6];
        const std::vector<Vec2> before = inc.result_positions();
        inc.clear_result_change();
        inc.set_corners(corners);
        EXPECT_TRUE(inc.pending_result_change().all);
        // Entries of 0 are dropped, as Mesh::set_vertex_sharpness does.
        for (const auto& [k, sharp] : inc.control().corners) EXPECT_GT(sharp, 0.0);
        EXPECT_EQ(inc.control().vertex_sharpness(cv), corners[cv]);
        const EditEvaluator full(inc.control(), inc.edits(), o);
        expect_same_evaluation(inc, full);
        if (::testing::Test::HasFatalFailure()) return;
        ASSERT_EQ(inc.edits().size(), full.edits().size());
      }
      // A corner on a straight stretch of the outline changes the picture (the
      // limit passes through a sharp corner's control vertex in every scheme;
      // vertex 1 is on the outline, of valence 3: the boundary rules alone
      // keep only valence-2 vertices).
      Mesh plain = load(c.mesh);
      plain.corners.clear();
      EditEvaluator smooth(plain, Edits{}, o);
      const std::vector<Vec2> smooth_result = smooth.result_positions();
      smooth.set_corners({{1, kInfiniteSharpness}});
      // The ternary and binary steps keep the vertices where they are: a
      // corner acts from the first Catmull-Clark step on (or in the limit).
      const bool acts = limit || c.levels > Refiner(plain, o).first_catmull_clark_level();
      EXPECT_EQ(same_bits(smooth.result_positions(), smooth_result), !acts);
      if (limit) {  // vertex 1 of level 0 is vertex 1 of every level (vertex points first)
        EXPECT_EQ(smooth.result_positions()[1].x, plain.positions[1].x);
        EXPECT_EQ(smooth.result_positions()[1].y, plain.positions[1].y);
      }
      smooth.set_corners({});
      EXPECT_TRUE(same_bits(smooth.result_positions(), smooth_result));
      // Refusals change nothing.
      const std::vector<Vec2> kept = inc.result_positions();
      const auto kept_corners = inc.control().corners;
      EXPECT_THROW(inc.set_corners({{inc.control().num_vertices(), 1.0}}), ArgumentError);
      EXPECT_THROW(inc.set_corners({{-1, 1.0}}), ArgumentError);
      EXPECT_THROW(inc.set_corners({{0, -0.5}}), ArgumentError);
      EXPECT_THROW(inc.set_corners({{0, std::nan("")}}), ArgumentError);
      EXPECT_EQ(inc.control().corners, kept_corners);
      EXPECT_TRUE(same_bits(inc.result_positions(), kept));
    }
}

TEST(LocalUpdates, ShallowLevelsPassTheLimitThroughSpecialSteps) {
  // levels below the first Catmull-Clark level: the limit is not local, and
  // weight changes beyond the evaluated levels still update it.
  for (Scheme s : {Scheme::Ternary, Scheme::Binary})
    for (int levels = 0; levels < (s == Scheme::Binary ? 2 : 1) + 1; ++levels)
      run_random_sequence({"grid+creases", s, levels, true, levels % 2 == 0}, 100 + levels, 10);
}

TEST(LocalUpdates, ResultChangeAccumulatesUntilCleared) {
  const Config c{"grid", Scheme::Ternary, 2, true, false};
  EditEvaluator e(load(c.mesh), Edits{}, options_of(c));
  EXPECT_TRUE(e.pending_result_change().all);  // construction
  e.clear_result_change();
  EXPECT_FALSE(e.pending_result_change().all);
  EXPECT_TRUE(e.pending_result_change().positions.empty());
  const std::vector<Vec2> p0 = e.result_positions();
  const std::vector<std::array<double, 3>> c0 = e.result_colors();
  const int n2 = e.topology(2).num_vertices;
  VertexEdit move;
  move.move = {0.01, 0.02};
  e.set_edit(2, n2 / 2, move);
  e.set_edit(2, n2 / 3, color_edit(e, 2, n2 / 3, {0.2f, 0.4f, 0.6f}, ColorEditMode::Offset));
  const ResultChange& ch = e.pending_result_change();
  ASSERT_FALSE(ch.all);
  EXPECT_FALSE(ch.positions.empty());
  EXPECT_FALSE(ch.colors.empty());
  expect_covered(p0, e.result_positions(), ch.positions, "positions");
  expect_covered(c0, e.result_colors(), ch.colors, "colours");
  EXPECT_TRUE(std::binary_search(ch.positions.begin(), ch.positions.end(), n2 / 2));
  e.set_edits(e.edits());
  EXPECT_TRUE(e.pending_result_change().all);
}

TEST(LocalUpdates, UneditedColorEqualsTheWholeLevelStencils) {
  for (Scheme s : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark}) {
    const Config c{"grid+creases", s, 3, false, false};
    const RefineOptions o = options_of(c);
    EditEvaluator e(load(c.mesh), Edits{}, o);
    for (int k = 0; k <= 2; ++k) {  // edits whose colours the finer levels read
      const int v = e.topology(k).num_vertices / 2;
      e.set_edit(k, v, color_edit(e, k, v, {0.9f, 0.2f, 0.1f}, k == 1 ? ColorEditMode::Pin : ColorEditMode::Offset));
    }
    const Refiner r(e.control(), o);
    for (int k = 1; k <= 3; ++k) {
      std::vector<std::array<double, 3>> want(r.num_vertices(k));
      r.apply(k - 1, Channel::Color,
              {reinterpret_cast<const double*>(e.colors(k - 1).data()), e.colors(k - 1).size() * 3},
              {reinterpret_cast<double*>(want.data()), want.size() * 3}, 3);
      for (int v = 0; v < r.num_vertices(k); ++v) {
        const std::array<double, 3> got = e.unedited_color(k, v);
        ASSERT_EQ(std::memcmp(&got, &want[v], sizeof got), 0) << to_string(s) << " level " << k << " vertex " << v;
      }
    }
  }
}

// The viewer's case: a 10k-face grid, ternary, 3 levels, limit on.
class LargeGrid : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mesh_ = new Mesh(test::creased_grid(100, 100, 5, false));
    RefineOptions o;
    o.levels = 3;
    o.limit = true;
    eval_ = new EditEvaluator(*mesh_, Edits{}, o);
  }
  static void TearDownTestSuite() {
    delete eval_;
    delete mesh_;
  }
  static Mesh* mesh_;
  static EditEvaluator* eval_;
};
Mesh* LargeGrid::mesh_ = nullptr;
EditEvaluator* LargeGrid::eval_ = nullptr;

TEST_F(LargeGrid, LevelTwoColorEditRecomputesASmallSet) {
  EditEvaluator& e = *eval_;
  e.clear_result_change();
  const int v = e.topology(2).num_vertices / 2 + 17;
  e.set_edit(2, v, color_edit(e, 2, v, {0.9f, 0.1f, 0.2f}, ColorEditMode::Offset));
  const UpdateStats& s = e.last_update();
  ASSERT_EQ(static_cast<int>(s.colors_recomputed.size()), 4);
  EXPECT_EQ(s.colors_recomputed[0], 0);
  EXPECT_EQ(s.colors_recomputed[1], 0);
  EXPECT_GE(s.colors_recomputed[2], 1);      // the edited vertex (and the new face points it reads)
  EXPECT_LE(s.colors_recomputed[2], 5);
  EXPECT_GT(s.colors_recomputed[3], 0);
  EXPECT_LE(s.colors_recomputed[3], 60);     // its children's face 1-ring (of ~1M vertices)
  EXPECT_GT(s.limit_colors_recomputed, 0);
  EXPECT_LE(s.limit_colors_recomputed, 120);
  EXPECT_EQ(s.color_from, 2);
  EXPECT_EQ(s.position_from, -1);
  for (int n : s.positions_recomputed) EXPECT_EQ(n, 0);
  EXPECT_EQ(s.limit_positions_recomputed, 0);
  const ResultChange& ch = e.pending_result_change();
  ASSERT_FALSE(ch.all);
  EXPECT_TRUE(ch.positions.empty());
  EXPECT_FALSE(ch.colors.empty());
  EXPECT_LE(static_cast<int>(ch.colors.size()), s.limit_colors_recomputed);
}

TEST_F(LargeGrid, PinLevelZeroMoveAndWeightChangeStayLocal) {
  EditEvaluator& e = *eval_;
  const int n3 = e.topology(3).num_vertices;
  const int v2 = e.topology(2).num_vertices / 3 + 5;
  e.set_edit(2, v2, color_edit(e, 2, v2, {0.2f, 0.8f, 0.2f}, ColorEditMode::Pin));
  EXPECT_GT(e.last_update().colors_recomputed[2], 1);  // the pin's face 1-ring
  EXPECT_LE(e.last_update().colors_recomputed[2], 16);
  EXPECT_LT(e.last_update().colors_recomputed[3], n3 / 1000);
  VertexEdit move;
  move.move = {0.05, -0.03};
  e.set_edit(0, 101 * 50 + 50, move);
  const UpdateStats& s = e.last_update();
  EXPECT_EQ(s.positions_recomputed[0], 1);
  EXPECT_GT(s.positions_recomputed[3], 0);
  EXPECT_LT(s.positions_recomputed[3], n3 / 100);
  EXPECT_LT(s.limit_positions_recomputed, n3 / 100);
  for (int n : s.colors_recomputed) EXPECT_EQ(n, 0);
  const int a = 101 * 40 + 40, b = a + 1;
  e.set_weight(a, b, clamp_weight(e.control(), a, b, e.control().weight(a, b) > 0.6 ? 0.2 : 1.0));
  EXPECT_EQ(e.last_update().positions_recomputed[0], 0);
  EXPECT_GT(e.last_update().positions_recomputed[1], 0);
  EXPECT_LT(e.last_update().positions_recomputed[3], n3 / 100);
  EXPECT_LT(e.last_update().colors_recomputed[3], n3 / 100);
  // And the result is still exactly a fresh evaluation's.
  const EditEvaluator full(e.control(), e.edits(), e.options());
  for (int k = 0; k <= 3; ++k) {
    EXPECT_TRUE(same_bits(e.positions(k), full.positions(k))) << k;
    EXPECT_TRUE(same_bits(e.colors(k), full.colors(k))) << k;
  }
  EXPECT_TRUE(same_bits(e.result_positions(), full.result_positions()));
  EXPECT_TRUE(same_bits(e.result_colors(), full.result_colors()));
}

TEST_F(LargeGrid, LargeChangesFallBackToWholeLevels) {
  EditEvaluator& e = *eval_;
  Edits many = e.edits();
  e.set_edits(many);  // whole re-evaluation
  const UpdateStats& s = e.last_update();
  for (int k = 0; k <= 3; ++k) EXPECT_EQ(s.positions_recomputed[k], e.topology(k).num_vertices);
  EXPECT_EQ(s.limit_colors_recomputed, e.topology(3).num_vertices);
  EXPECT_TRUE(e.pending_result_change().all);
}

}  // namespace
}  // namespace surf2d
