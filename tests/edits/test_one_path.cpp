// One evaluation path: the one-shot refine(mesh, edits, options) (the edit
// layer inside subdivide's streaming evaluation) and the incremental
// EditEvaluator give the same bits, for every scheme, with and without the
// limit and limit projection; render() with edits draws that result.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <random>

#include "edits/applied_edits.h"
#include "edits/evaluator.h"
#include "gradmesh/rasterize.h"
#include "gradmesh/render.h"
#include "halfedge/io.h"
#include "subdivide/refiner.h"

namespace surf2d {
namespace {

const std::filesystem::path kExamples = std::filesystem::path(SURF2D_SOURCE_DIR) / "examples";

template <class V>  // (std::vector, PixelBuffer)
bool same_bits(const V& a, const V& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

/// Moves, colour offsets and pins at every level 0..levels, at random vertices.
Edits random_edits(const Mesh& m, const RefineOptions& o, unsigned seed) {
  const Refiner r(m, o);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Edits e;
  e.scheme = o.scheme;
  e.space = m.space;
  for (int level = 0; level <= o.levels; ++level) {
    for (int i = 0; i < 3; ++i) {
      const int v = static_cast<int>(rng() % r.num_vertices(level));
      VertexEdit ve;
      if (i != 1) ve.move = {0.3 * u(rng), 0.3 * u(rng)};
      if (i == 1) {
        ve.color_mode = ColorEditMode::Pin;
        ve.pin = {0.9f, 0.2f, static_cast<float>(0.5 + 0.4 * u(rng))};
      } else if (i == 2) {
        ve.color_mode = ColorEditMode::Offset;
        ve.color_offset = {5 * u(rng), 5 * u(rng), 5 * u(rng)};
      }
      e.set(level, v, ve);
    }
  }
  return e;
}

TEST(OnePath, OneShotEqualsIncrementalBitForBit) {
  int cases = 0;
  for (const char* name : {"grid.gmesh.json", "star.gmesh.json", "mixed.gmesh.json", "creases.gmesh.json"}) {
    const Mesh m = read_mesh(kExamples / name);
    for (Scheme s : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark})
      for (bool limit : {false, true})
        for (bool interp : {false, true}) {
          RefineOptions o;
          o.scheme = s;
          o.levels = 3;
          o.limit = limit;
          o.interpolate_positions = interp;
          const Edits e = random_edits(m, o, static_cast<unsigned>(cases));
          const std::string what = std::string(name) + " " + to_string(s) + (limit ? " limit" : "") +
                                   (interp ? " interpolate" : "");
          const RefinedMesh one = refine(m, e, o);
          const EditEvaluator inc(m, e, o, /*strict=*/true);
          const RefinedMesh two = inc.result();
          EXPECT_TRUE(same_bits(one.positions, two.positions)) << what;
          EXPECT_TRUE(same_bits(one.colors, two.colors)) << what;
          EXPECT_EQ(one.face_offsets, two.face_offsets) << what;
          EXPECT_EQ(one.face_vertices, two.face_vertices) << what;
          // The edits do something: the result differs from the plain refinement.
          const RefinedMesh plain = refine(m, o);
          EXPECT_FALSE(same_bits(one.positions, plain.positions)) << what;
          EXPECT_FALSE(same_bits(one.colors, plain.colors)) << what;
          ++cases;
        }
  }
  EXPECT_EQ(cases, 48);
}

TEST(OnePath, RenderWithEditsDrawsTheEditedRefinement) {
  const Mesh m = read_mesh(kExamples / "grid.gmesh.json");
  RenderOptions ro;
  ro.width = 180;
  ro.refine.levels = 3;
  const RenderPlan plan = plan_render(m, ro);
  Edits e = random_edits(m, [&] {
    RefineOptions o = ro.refine;
    o.levels = 3;
    return o;
  }(), 7);
  Warnings w;
  const Image a = render(m, e, ro, &w);
  EXPECT_TRUE(w.empty()) << w.front();
  RefineOptions o = ro.refine;
  o.levels = plan.levels;
  RasterOptions rs;
  rs.view = plan.view, rs.width = plan.width, rs.height = plan.height;
  const Image b = rasterize(EditEvaluator(m, e, o).result(), rs);
  EXPECT_TRUE(same_bits(a.pixels, b.pixels));
  EXPECT_FALSE(same_bits(a.pixels, render(m, ro).pixels));
  // Edits deeper than the requested levels raise the levels to reach them.
  Edits deep;
  VertexEdit move;
  move.move = {0.5, 0.5};
  deep.set(4, 10, move);
  EXPECT_EQ(plan_render(m, deep, ro).levels, 4);
  EXPECT_TRUE(plan_render(m, deep, ro).edits_deeper);
  EXPECT_FALSE(plan_render(m, e, ro).edits_deeper);
}

TEST(OnePath, ProblemsAreWarningsOrInputErrors) {
  const Mesh m = read_mesh(kExamples / "grid.gmesh.json");
  Edits e;
  VertexEdit move;
  move.move = {1, 0};
  e.set(1, 1 << 28, move);  // no such vertex
  RenderOptions ro;
  ro.width = 40;
  Warnings w;
  render(m, e, ro, &w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("no such vertex"), std::string::npos) << w[0];
  EXPECT_THROW(render(m, e, ro), InputError);
  // An edit whose depth makes the refinement too large is named.
  Edits huge;
  huge.set(14, 0, move);
  try {
    render(m, huge, ro, &w);
    FAIL() << "no throw";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("the edit of level 14 vertex 0 needs 14 refinement levels"),
              std::string::npos)
        << err.what();
  }
}

}  // namespace
}  // namespace surf2d
