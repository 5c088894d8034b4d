// The adaptive tessellation's budget (TessellateOptions::max_vertices and
// render()'s fallback to uniform levels) and its memory limit.
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "core/errors.h"
#include "edits/mesh_file.h"
#include "gradmesh/render.h"
#include "subdivide/tessellate.h"
#include "tests/gradmesh/adaptive_levels.h"
#include "tests/meshes/meshes.h"

namespace surf2d {
namespace {

using adaptive_test::level_values;
using adaptive_test::LevelValues;
using adaptive_test::screen;

// The tessellation budget (TessellateOptions::max_vertices, render():
// adaptive_vertex_budget()): a mesh whose rates ask for more vertices than
// the pixels can show is planned, not allocated, and render() falls back to
// the uniform automatic levels with a warning. Cases: a huge n-gon (the fan
// of slivers it becomes at the base level: 1000 corners at 800 px plan ~3.5M
// vertices) and a control point far outside the view (issue 10's SVG with a
// handle at 3e7 planned 195M vertices at 120 px and ran out of memory).
Mesh far_point_mesh(double far) {
  Mesh m = test::grid(2, 2, [](int i, int j) { return Color3{0.2f + 0.3f * i, 0.1f + 0.4f * j, 0.5f}; }, 50.0);
  m.positions[1] = {far, 0.3 * far};  // a boundary point of the top row
  return m;
}

TEST(Adaptive, OverTheBudgetNothingIsAllocated) {
  const Mesh m = far_point_mesh(3e7);
  RenderOptions o;
  o.view = View{0, 0, 100, 100};
  o.width = 120;
  const RenderPlan plan = plan_render(m, o);
  ASSERT_TRUE(plan.adaptive);
  const LevelValues lv = level_values(m, plan.levels);
  TessellateOptions to = tessellate_options(plan, o);
  const long long planned = tessellation_vertices(lv.level, tessellation_rates(lv.level, lv.values.data(), 5, to));
  EXPECT_GT(planned, 20'000'000) << "the test does not reach a huge tessellation";
  to.max_vertices = 1'000'000;
  bool asked = false;
  to.on_size = [&](long long, long long) { asked = true; };
  const LimitTessellation t = tessellate_limit(lv.level, lv.values.data(), 5, to);
  EXPECT_TRUE(t.over_budget);
  EXPECT_EQ(t.planned_vertices, planned);
  EXPECT_EQ(t.num_vertices(), 0);
  EXPECT_EQ(t.num_faces(), 0);
  EXPECT_FALSE(asked) << "on_size is for tessellations within the budget";
  // Within the budget: the planned counts are the output's.
  to.max_vertices = 0;
  const LevelValues small = level_values(test::irregular_disc(), 2);
  const LimitTessellation u = tessellate_limit(small.level, small.values.data(), 5, screen(4));
  EXPECT_FALSE(u.over_budget);
  EXPECT_EQ(u.planned_vertices, u.num_vertices());
  EXPECT_EQ(u.planned_faces, u.num_faces());
}

TEST(Adaptive, OverTheBudgetRenderFallsBackToUniform) {
  struct Input {
    std::string name;
    Mesh mesh;
    std::optional<View> view;
    int width;
  };
  std::vector<Input> inputs;
  inputs.push_back({"far point", far_point_mesh(3e7), View{0, 0, 100, 100}, 120});
  Mesh ngon;
  ngon.face_offsets = {0};
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979 * i / n;
    ngon.positions.push_back({100 + 90 * std::cos(a), 100 + 90 * std::sin(a)});
    ngon.colors.push_back({static_cast<float>(0.5 + 0.5 * std::cos(a)), static_cast<float>(0.5 + 0.5 * std::sin(3 * a)), 0.5f});
    ngon.face_vertices.push_back(i);
  }
  ngon.face_offsets.push_back(n);
  inputs.push_back({"1000-gon", ngon, std::nullopt, 800});
  for (const Input& in : inputs) {
    RenderOptions o;
    o.view = in.view;
    o.width = in.width;
    Warnings w;
    const Image a = render(in.mesh, o, &w);
    bool told = false;
    for (const std::string& s : w) told = told || s.find("rendered by uniform refinement") != std::string::npos;
    EXPECT_TRUE(told) << in.name << ": no fallback warning";
    RenderOptions u = o;
    u.adaptive = false;
    EXPECT_EQ(a.pixels, render(in.mesh, u).pixels) << in.name << ": not the uniform picture";
  }
  // A small n-gon stays adaptive (no warning; not the uniform picture).
  Mesh small;
  small.face_offsets = {0};
  for (int i = 0; i < 300; ++i) {
    const double a = 2 * 3.14159265358979 * i / 300;
    small.positions.push_back({50 + 40 * std::cos(a), 50 + 40 * std::sin(a)});
    small.colors.push_back({static_cast<float>(0.5 + 0.5 * std::cos(a)), 0.5f, 0.5f});
    small.face_vertices.push_back(i);
  }
  small.face_offsets.push_back(300);
  RenderOptions o;
  o.width = o.height = 64;
  Warnings w;
  const Image a = render(small, o, &w);
  EXPECT_TRUE(w.empty()) << w.front();
  RenderOptions u = o;
  u.adaptive = false;
  EXPECT_NE(a.pixels, render(small, u).pixels);
}

// Without an on_tessellation_size hook (a library caller, the SVG layers)
// render() holds the tessellation's estimate against the memory limit
// before allocating it, and refuses with the counts, the estimate, the limit
// and what to change.
TEST(Adaptive, BeyondTheMemoryLimitTheTessellationIsRefused) {
  const MeshWithEdits file = read_mesh_with_edits(std::string(SURF2D_SOURCE_DIR) + "/examples/flower.gmesh.json");
  RenderOptions o;
  o.width = 400;
  const char* old = std::getenv("SURF2D_MEMORY_LIMIT");
  const std::string saved = old ? old : "";
  ::setenv("SURF2D_MEMORY_LIMIT", "1M", 1);
  std::string message;
  try {
    render(file.mesh, file.edits, o);
  } catch (const InputError& e) {
    message = e.what();
  }
  if (old) ::setenv("SURF2D_MEMORY_LIMIT", saved.c_str(), 1);
  else ::unsetenv("SURF2D_MEMORY_LIMIT");
  ASSERT_FALSE(message.empty()) << "not refused";
  for (const char* part : {"adaptive tessellation", "vertices and", "of memory, more than the limit of 1.0 MiB",
                           "(SURF2D_MEMORY_LIMIT)", "--width/--height"})
    EXPECT_NE(message.find(part), std::string::npos) << part << " in: " << message;
  // With the default limit it renders; a hook replaces the default check.
  EXPECT_GT(render(file.mesh, file.edits, o).width, 0);
  ::setenv("SURF2D_MEMORY_LIMIT", "1M", 1);
  long long seen = 0;
  o.on_tessellation_size = [&](long long v, long long) { seen = v; };
  EXPECT_NO_THROW(render(file.mesh, file.edits, o));
  if (old) ::setenv("SURF2D_MEMORY_LIMIT", saved.c_str(), 1);
  else ::unsetenv("SURF2D_MEMORY_LIMIT");
  EXPECT_GT(seen, 1000);
}

}  // namespace
}  // namespace surf2d
