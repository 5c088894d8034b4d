// The primitive end to end (needs subdivide's refine()).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "core/errors.h"
#include "gradmesh/folds.h"
#include "gradmesh/render.h"

namespace surf2d {
namespace {

// 3 x 3 control points on [0,100]^2 (four quads), distinct colours.
Mesh gradient_mesh(ColorSpace space) {
  Mesh m;
  m.space = space;
  const Color3 cols[9] = {{0.9f, 0.1f, 0.1f}, {0.9f, 0.8f, 0.1f}, {0.1f, 0.8f, 0.2f},
                          {0.8f, 0.2f, 0.9f}, {0.5f, 0.5f, 0.5f}, {0.1f, 0.7f, 0.9f},
                          {0.1f, 0.1f, 0.9f}, {0.9f, 0.9f, 0.9f}, {0.2f, 0.3f, 0.1f}};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) m.add_vertex({50.0 * i, 50.0 * j + (i == 1 && j == 1 ? 7.0 : 0.0)}, cols[3 * j + i]);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const int a = 3 * j + i;
      m.add_face({a, a + 1, a + 4, a + 3});
    }
  return m;
}

// Pixel centres of col / row c are at -5 + c / 2: the control points (0, 50,
// 100 and 57) land exactly on pixel centres.
RenderOptions centred_options() {
  RenderOptions o;
  o.view = View{-5.25, -5.25, 105.25, 105.25};
  o.width = o.height = 221;
  o.refine.interpolate_positions = true;
  return o;
}

TEST(Render, ControlVerticesKeepTheirColors) {
  for (ColorSpace space : {ColorSpace::SRGB, ColorSpace::Lab}) {
    const Mesh m = gradient_mesh(space);
    Warnings w;
    const Image img = render(m, centred_options(), &w);
    EXPECT_TRUE(w.empty()) << w.front();
    ASSERT_EQ(img.width, 221);
    for (int v = 0; v < m.num_vertices(); ++v) {
      const int c = static_cast<int>(std::lround(2 * (m.positions[v].x + 5)));
      const int r = static_cast<int>(std::lround(2 * (m.positions[v].y + 5)));
      const auto px = img.at(c, r);
      EXPECT_GT(px[3], 0.0f) << v;
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(px[k], m.colors[v][k], 2.0 / 255) << "vertex " << v << " channel " << k << " " << to_string(space);
    }
  }
}

TEST(Render, SrgbModeStaysInTheColorHull) {
  const Mesh m = gradient_mesh(ColorSpace::SRGB);
  RenderOptions o = centred_options();
  o.refine.interpolate_positions = false;
  const Image img = render(m, o);
  float lo[3] = {1, 1, 1}, hi[3] = {0, 0, 0};
  for (const Color3& c : m.colors)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
  int opaque = 0;
  for (int r = 0; r < img.height; ++r)
    for (int c = 0; c < img.width; ++c) {
      const auto px = img.at(c, r);
      if (px[3] == 0) continue;
      opaque += px[3] == 1;
      for (int k = 0; k < 3; ++k) {
        ASSERT_GE(px[k], lo[k] - 1e-5) << c << "," << r;
        ASSERT_LE(px[k], hi[k] + 1e-5) << c << "," << r;
      }
    }
  EXPECT_GT(opaque, 150 * 150);
}

TEST(Render, SerialEqualsParallel) {
  const Mesh m = gradient_mesh(ColorSpace::Lab);
  RenderOptions o;
  o.width = 300;
  o.refine.threads = 1;  // the whole render's: refinement and rasteriser
  const Image a = render(m, o);
  for (int threads : {0, 3}) {
    o.refine.threads = threads;
    const Image b = render(m, o);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float))) << threads;
  }
  o.refine.threads = -1;
  try {
    (void)render(m, o);
    ADD_FAILURE() << "threads = -1 accepted";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("RenderOptions::refine.threads"), std::string::npos) << e.what();
  }
}

TEST(Render, PlanFillsDefaults) {
  const Mesh m = gradient_mesh(ColorSpace::Lab);
  const RenderPlan p = plan_render(m, RenderOptions{});
  EXPECT_EQ(p.view, default_view(m));
  EXPECT_EQ(p.width, kDefaultImageSide);
  EXPECT_EQ(p.height, kDefaultImageSide);
  EXPECT_TRUE(p.adaptive);  // automatic levels: adaptive from the base level
  EXPECT_EQ(p.levels, adaptive_base_level(Scheme::Ternary, 0));
  RenderOptions uniform;
  uniform.adaptive = false;
  const RenderPlan pu = plan_render(m, uniform);
  EXPECT_FALSE(pu.adaptive);
  EXPECT_GE(pu.levels, kMinAutoLevels);
  EXPECT_LE(pu.levels, kMaxAutoLevels);
  EXPECT_EQ(p.space, ColorSpace::Lab);
  RenderOptions o;
  o.height = 64;
  o.refine.levels = 2;
  o.space = ColorSpace::Linear;
  const RenderPlan q = plan_render(m, o);
  EXPECT_EQ(q.width, 64);
  EXPECT_EQ(q.levels, 2);
  EXPECT_EQ(q.space, ColorSpace::Linear);
  const Image img = render(m, o);
  EXPECT_EQ(img.width, 64);
  EXPECT_EQ(img.height, 64);
  o.refine.levels = -2;  // kAutoLevels (-1) is the only negative value accepted
  EXPECT_THROW(plan_render(m, o), ArgumentError);
  EXPECT_THROW(plan_render(Mesh{}, RenderOptions{}), ArgumentError);
}

TEST(Render, AutoLevelsFollowsEdgeLengthInPixels) {
  const Mesh m = gradient_mesh(ColorSpace::Lab);  // longest edge: sqrt(50^2 + 7^2) = 50.5
  const View v{0, 0, 100, 100};
  // 1 unit = 2 px: 101 px -> ternary 33.7, 16.8, 8.4, 4.2, 2.1, 1.05: 6 levels.
  EXPECT_EQ(auto_levels(m, Scheme::Ternary, v, 200, 200), 6);
  // Catmull-Clark halves from the start: 101 / 2^6 = 1.6.
  EXPECT_EQ(auto_levels(m, Scheme::CatmullClark, v, 200, 200), 6);
  // Small output: the minimum of 3 levels.
  EXPECT_EQ(auto_levels(m, Scheme::Ternary, v, 10, 10), kMinAutoLevels);
  // Huge zoom: capped.
  EXPECT_EQ(auto_levels(m, Scheme::Ternary, View{0, 0, 1, 1}, 4000, 4000), kMaxAutoLevels);
  // Zooming in never lowers the level count.
  int prev = 0;
  for (int w = 16; w <= 4096; w *= 2) {
    const int l = auto_levels(m, Scheme::Ternary, v, w, w);
    EXPECT_GE(l, prev);
    prev = l;
  }
}

double distance_to_control_edges(const Mesh& m, Vec2 p) {
  double best = 1e300;
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto fv = m.face(f);
    for (size_t k = 0; k < fv.size(); ++k) {
      const Vec2 a = m.positions[fv[k]], b = m.positions[fv[(k + 1) % fv.size()]];
      const Vec2 ab = b - a;
      const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
      best = std::min(best, norm(p - (a + t * ab)));
    }
  }
  return best;
}

TEST(Render, RefinedFacesAreAttributedToTheirControlFaces) {
  Mesh m = gradient_mesh(ColorSpace::Lab);
  // Add a triangle on the right so face sizes differ.
  const int extra = m.add_vertex({150, 50}, {0.5f, 0.5f, 0.5f});
  m.add_face({2, extra, 5});
  for (Scheme scheme : {Scheme::Ternary, Scheme::CatmullClark, Scheme::Binary}) {
    for (int levels = 1; levels <= 3; ++levels) {
      RefineOptions ro;
      ro.scheme = scheme;
      ro.levels = levels;
      const RefinedMesh r = refine(m, ro);
      const std::vector<int> owner = control_faces_of(m, scheme, r);
      ASSERT_EQ(owner.size(), static_cast<size_t>(r.num_faces())) << to_string(scheme) << " " << levels;
      int checked = 0;
      for (int f = 0; f < r.num_faces(); ++f) {
        const Vec2 c = face_centroid(r, f);
        if (distance_to_control_edges(m, c) < 8) continue;
        ++checked;
        ASSERT_EQ(owner[f], locate_control_face(m, c)) << to_string(scheme) << " level " << levels << " face " << f;
      }
      EXPECT_GT(checked, r.num_faces() / 10);
    }
  }
}

TEST(Render, SpaceOverrideEqualsChangingTheMesh) {
  Mesh m = gradient_mesh(ColorSpace::SRGB);
  RenderOptions o;
  o.width = 120;
  o.refine.levels = 3;
  o.space = ColorSpace::Linear;
  const Image a = render(m, o);
  m.space = ColorSpace::Linear;
  o.space.reset();
  const Image b = render(m, o);
  EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)));
  m.space = ColorSpace::SRGB;
  const Image c = render(m, o);
  EXPECT_NE(0, std::memcmp(a.pixels.data(), c.pixels.data(), a.pixels.size() * sizeof(float)));
}

}  // namespace
}  // namespace surf2d
