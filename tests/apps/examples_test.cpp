// Every examples/*.gmesh.json: valid, documented, and rendered through the CLI
// without warnings (none of the examples is meant to fold), without cracks,
// and interpolating the control colours at the interior control points
// (Condition 1 of the dissertation, with --interpolate-positions so the limit
// point of each control vertex is the control point itself).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "gradmesh/png.h"
#include "gradmesh/view.h"
#include "halfedge/io.h"
#include "tests/apps/run.h"

namespace surf2d::test {
namespace {

constexpr int kWidth = 400;

std::vector<std::string> example_names() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(fs::path(SURF2D_SOURCE_DIR) / "examples")) {
    const std::string file = entry.path().filename().string();
    const std::string suffix = ".gmesh.json";
    if (file.size() > suffix.size() && file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0)
      names.push_back(file.substr(0, file.size() - suffix.size()));
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// Vertices on an edge that only one face uses.
std::set<int> boundary_vertices(const Mesh& mesh) {
  std::map<std::pair<int, int>, int> uses;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto face = mesh.face(f);
    for (size_t i = 0; i < face.size(); ++i) {
      const int a = face[i], b = face[(i + 1) % face.size()];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::set<int> out;
  for (const auto& [edge, n] : uses)
    if (n == 1) out.insert({edge.first, edge.second});
  return out;
}

TEST(Examples, EnoughAndVaried) {
  const auto names = example_names();
  EXPECT_GE(names.size(), 8u);
  int largest = 0, max_face = 0;
  bool weights = false, creases = false, semi_sharp = false;
  for (const auto& name : names) {
    const Mesh m = read_mesh(example(name));
    largest = std::max(largest, m.num_faces());
    for (int f = 0; f < m.num_faces(); ++f) max_face = std::max(max_face, m.face_size(f));
    weights = weights || !m.weights.empty();
    for (const auto& [edge, s] : m.sharpness) {
      creases = creases || std::isinf(s);
      semi_sharp = semi_sharp || (s > 0 && std::isfinite(s));
    }
  }
  EXPECT_GE(largest, 200);
  EXPECT_GE(max_face, 10);
  EXPECT_TRUE(weights);
  EXPECT_TRUE(creases);
  EXPECT_TRUE(semi_sharp);
}

class Example : public ::testing::TestWithParam<std::string> {};

TEST_P(Example, ValidAndDescribed) {
  Warnings warnings;
  const Mesh mesh = read_mesh(example(GetParam()), &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_GT(mesh.num_faces(), 0);
  const std::string readme = slurp(fs::path(SURF2D_SOURCE_DIR) / "examples" / "README.md");
  EXPECT_NE(readme.find("`" + GetParam() + ".gmesh.json`"), std::string::npos)
      << GetParam() << " is not described in examples/README.md";
}

TEST_P(Example, RendersCleanlyAndInterpolatesColors) {
  const std::string name = GetParam();
  ScratchDir dir;
  const fs::path png = dir / "out.png";
  const RunResult r = run_surf2d("render " + quote(example(name)) + " -o " + quote(png) + " --width " +
                                     std::to_string(kWidth) + " --interpolate-positions",
                                 dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "unexpected diagnostics (folds?):\n" << r.err;
  const Image image = read_png(png);
  const Mesh mesh = read_mesh(example(name));
  const View view = default_view(mesh);
  const ImageSize size = resolve_size(view, kWidth, std::nullopt);
  ASSERT_EQ(image.width, size.width);
  ASSERT_EQ(image.height, size.height);

  // Coverage, and no cracks: a pixel that is not fully opaque lies within two
  // pixels of a transparent one (anti-aliased outline), never inside the mesh.
  long opaque = 0;
  int cracks = 0;
  for (int row = 0; row < image.height; ++row)
    for (int col = 0; col < image.width; ++col) {
      const float a = image.at(col, row)[3];
      if (a >= 0.999f) { ++opaque; continue; }
      if (a <= 0.01f) continue;
      bool near_outside = false;
      for (int dr = -2; dr <= 2 && !near_outside; ++dr)
        for (int dc = -2; dc <= 2 && !near_outside; ++dc) {
          const int c = col + dc, rr = row + dr;
          near_outside = c < 0 || rr < 0 || c >= image.width || rr >= image.height || image.at(c, rr)[3] <= 0.01f;
        }
      cracks += !near_outside;
    }
  EXPECT_GT(opaque, static_cast<long>(image.width) * image.height / 5) << name;
  EXPECT_EQ(cracks, 0) << name << ": partially transparent pixels inside the mesh";

  // Condition 1: interior control points show their own colour.
  const std::set<int> boundary = boundary_vertices(mesh);
  int checked = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (boundary.count(v)) continue;
    const Vec2 p = to_pixel(view, image.width, image.height, mesh.positions[v]);
    const int col = std::clamp(static_cast<int>(std::floor(p.x)), 0, image.width - 1);
    const int row = std::clamp(static_cast<int>(std::floor(p.y)), 0, image.height - 1);
    const auto px = image.at(col, row);
    EXPECT_NEAR(px[3], 1.0f, 1e-3f) << name << " vertex " << v;
    // On a colour seam each side has its own corner colour at the vertex and
    // the pixel mixes the sides by area (the seam is anti-aliased): each
    // channel lies within the range of the vertex's corner colours.
    Color3 lo = mesh.colors[v], hi = mesh.colors[v];
    bool first = true;
    for (int f = 0; f < mesh.num_faces() && mesh.has_corner_colors(); ++f)
      for (int u : mesh.face(f))
        if (u == v) {
          const Color3 c = mesh.corner_color(f, v);
          for (int k = 0; k < 3; ++k) {
            lo[k] = first ? c[k] : std::min(lo[k], c[k]);
            hi[k] = first ? c[k] : std::max(hi[k], c[k]);
          }
          first = false;
        }
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(px[k], lo[k] - 0.05f) << name << " vertex " << v << " channel " << k;
      EXPECT_LE(px[k], hi[k] + 0.05f) << name << " vertex " << v << " channel " << k;
    }
    ++checked;
  }
  if (name != "star" && name != "mixed" && name != "annulus" && name != "lshape") EXPECT_GT(checked, 0) << name;
}

INSTANTIATE_TEST_SUITE_P(All, Example, ::testing::ValuesIn(example_names()),
                         [](const auto& info) { return info.param; });

TEST(Examples, AnnulusHasAHole) {
  ScratchDir dir;
  const fs::path png = dir / "annulus.png";
  ASSERT_EQ(run_surf2d("render " + quote(example("annulus")) + " -o " + quote(png) + " --width 100", dir).code, 0);
  const Image image = read_png(png);
  EXPECT_EQ(image.at(image.width / 2, image.height / 2)[3], 0.0f);  // the centre (200, 200) is in the hole
  const Mesh mesh = read_mesh(example("annulus"));
  const View view = default_view(mesh);
  // A point in the middle ring (radius 125) is covered.
  const Vec2 p = to_pixel(view, image.width, image.height, {200 + 125, 200});
  EXPECT_EQ(image.at(static_cast<int>(p.x), static_cast<int>(p.y))[3], 1.0f);
}

}  // namespace
}  // namespace surf2d::test
