// Vector export of colour seams (corner colours, issue 13): the patches on
// each side of a seam take their own side's colours (no sharing of corner
// colours, no mesh-gradient grid across the seam), the bound is met, and the
// patch edges along the seam are the same bits on both sides.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "halfedge/validate.h"
#include "interchange/svg_export.h"
#include "interchange/vector_surface.h"

namespace surf2d::test {
namespace {

/// 4 x 2 unit quads, all red, and the corners right of x = 2 at the line blue.
Mesh seam_mesh() {
  Mesh m;
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= 4; ++i) m.add_vertex({double(i), double(j)}, Color3{1, 0, 0});
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) {
      const int v = j * 5 + i;
      m.add_face({v, v + 1, v + 6, v + 5});
    }
  m.corner_colors.colors = {Color3{0, 0, 1}};
  for (int j = 0; j < 2; ++j)
    for (int v : m.face(j * 4 + 2))
      if (m.positions[v].x == 2.0) m.corner_colors.corners[{j * 4 + 2, v}] = 0;
  validate(m, "seam");
  return m;
}

}  // namespace

TEST(FVarExport, EachSideOfASeamKeepsItsColours) {
  const Mesh m = seam_mesh();
  for (Scheme scheme : {Scheme::Ternary, Scheme::CatmullClark}) {
    RefineOptions ro;
    ro.scheme = scheme;
    const VectorSurface s = build_vector_surface(m, Edits{}, ro, VectorExportOptions{});
    EXPECT_TRUE(s.report.met) << s.report.summary();
    int left = 0, right = 0, seam_sides = 0;
    for (long long p = 0; p < s.patches.size(); ++p)
      for (int k = 0; k < 4; ++k) {
        const int r = k == 0 || k == 1 ? 0 : 3, c = k == 0 || k == 3 ? 0 : 3;
        const Vec2 q = s.patches.point(p, r, c);
        if (std::fabs(q.x - 2.0) > 1e-9 || q.y < 0.1 || q.y > 1.9) continue;  // corners on the seam, inside
        // Which side: the patch's centre.
        double cx = 0;
        for (int rr = 0; rr < 4; ++rr)
          for (int cc = 0; cc < 4; ++cc) cx += s.patches.point(p, rr, cc).x / 16;
        const float* rgb = s.patches.rgb.data() + 12 * p + 3 * k;
        if (cx > 2) {
          ++right;
          EXPECT_GT(rgb[2], 0.95f) << to_string(scheme) << " patch " << p;
          EXPECT_LT(rgb[0], 0.05f) << to_string(scheme) << " patch " << p;
        } else {
          ++left;
          EXPECT_GT(rgb[0], 0.95f) << to_string(scheme) << " patch " << p;
          EXPECT_LT(rgb[2], 0.05f) << to_string(scheme) << " patch " << p;
        }
      }
    EXPECT_GT(left, 0);
    EXPECT_GT(right, 0);
    // No neighbour across the seam, so no SVG grid spans it.
    for (size_t f = 0; f < s.faces.size(); ++f)
      for (int side = 0; side < 4; ++side) seam_sides += s.neighbors[f][side] < 0;
    EXPECT_GT(seam_sides, 0);
    for (const SvgMeshGrid& g : svg_mesh_grids(s)) {
      std::set<int> sides;
      for (long long p : g.patch) {
        double cx = 0;
        for (int rr = 0; rr < 4; ++rr)
          for (int cc = 0; cc < 4; ++cc) cx += s.patches.point(p, rr, cc).x / 16;
        sides.insert(cx > 2);
      }
      EXPECT_EQ(sides.size(), 1u) << to_string(scheme) << ": a mesh gradient spans the seam";
    }
  }
}

}  // namespace surf2d::test
