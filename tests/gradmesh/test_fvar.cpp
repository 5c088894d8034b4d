// Face-varying colours (colour seams without creases, issue 13): the native
// format's "corner_colors", the value mesh and OpenSubdiv's linear
// interpolation options (subdivide/fvar.h), refinement and limits on each
// side of a seam (Conditions 1-2 of ch. 6), and the render: a colour step
// across the seam with the geometry and coverage of the mesh without it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "core/color.h"
#include "gradmesh/rasterize.h"
#include "gradmesh/render.h"
#include "halfedge/io.h"
#include "halfedge/validate.h"
#include "subdivide/fvar.h"
#include "subdivide/refine.h"
#include "tests/meshes/meshes.h"

namespace surf2d::test {
namespace {

const Color3 kRed{1, 0, 0}, kBlue{0, 0, 1};

/// nx x ny unit grid, vertex colours by column (a smooth ramp), and a colour
/// seam along the vertical line x = sx: every corner of a face right of it
/// at a vertex on the line takes the colour `right` (one table entry), so the
/// right side starts with a step.
Mesh seam_grid(int nx, int ny, int sx, Color3 right, FVarInterpolation mode = FVarInterpolation::CornersPlus1) {
  Mesh m = grid(nx, ny, [&](int i, int) {
    const float t = static_cast<float>(i) / static_cast<float>(nx);
    return Color3{1.0f - 0.5f * t, 0.2f, 0.1f + 0.2f * t};
  });
  m.corner_colors.interpolation = mode;
  m.corner_colors.colors.push_back(right);
  for (int j = 0; j < ny; ++j) {
    const int f = j * nx + sx;  // the face right of the line in row j
    for (int v : m.face(f))
      if (static_cast<int>(m.positions[v].x) == sx) m.corner_colors.corners[{f, v}] = 0;
  }
  return m;
}

Mesh without_corner_colors(Mesh m) {
  m.corner_colors = CornerColors{};
  return m;
}

std::array<double, 3> working(const Color3& c, ColorSpace space) { return srgb_to_working(c, space); }

double max_diff(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::max({std::fabs(a[0] - b[0]), std::fabs(a[1] - b[1]), std::fabs(a[2] - b[2])});
}

std::string json_of(const Mesh& m) { return format_mesh(m, FileFormat::Json); }

}  // namespace

TEST(FVarFormat, RoundTripIsBitExact) {
  Mesh m = seam_grid(4, 2, 2, Color3{0.123456789f, 0.5f, 1.0f / 3.0f}, FVarInterpolation::Boundaries);
  m.corner_colors.colors.push_back(kBlue);  // an unused table entry survives too
  m.corner_colors.corners[{0, 0}] = 1;
  const std::string text = json_of(m);
  EXPECT_NE(text.find("\"corner_colors\""), std::string::npos);
  EXPECT_NE(text.find("\"interpolation\": \"boundaries\""), std::string::npos);
  const Mesh back = parse_mesh_string(text, FileFormat::Json, "seam.gmesh.json");
  EXPECT_EQ(back.corner_colors.interpolation, FVarInterpolation::Boundaries);
  EXPECT_EQ(back.corner_colors.colors, m.corner_colors.colors);  // float colours bit for bit
  EXPECT_EQ(back.corner_colors.corners, m.corner_colors.corners);
  EXPECT_EQ(json_of(back), text);
  // Without corner colours nothing is written (files of other meshes are unchanged).
  EXPECT_EQ(json_of(without_corner_colors(m)).find("corner_colors"), std::string::npos);
}

TEST(FVarFormat, ReaderErrorsNameFileLinePathAndWhatToDo) {
  const std::string head = R"({"format": "surf2d-gradient-mesh", "version": 1,
 "vertices": [{"xy": [0, 0], "rgb": "#ff0000"}, {"xy": [1, 0], "rgb": "#ff0000"},
  {"xy": [1, 1], "rgb": "#ff0000"}, {"xy": [0, 1], "rgb": "#ff0000"}],
 "faces": [[0, 1, 2, 3]],
 "corner_colors": )";
  struct Case {
    std::string body, expected;
  };
  const std::vector<Case> cases = {
      {R"({"interpolation": "linear", "colors": [], "corners": []})",
       "corner_colors.interpolation: expected one of none, corners_only, corners_plus1, corners_plus2, boundaries, all"},
      {R"({"colors": ["#00f"], "corners": [], "extra": 1})", "corner_colors.extra: unknown key \"extra\""},
      {R"({"colors": ["#00f"]})", "corner_colors: missing \"corners\""},
      {R"({"colors": ["#00f"], "corners": [{"face": 0, "vertex": 1, "color": 0},
  {"face": 0, "vertex": 2, "color": 1}]})",
       "corner_colors.corners[1].color: expected an index into \"colors\" (0..0), found 1"},
      {R"({"colors": ["#00f"], "corners": [{"face": 3, "vertex": 1, "color": 0}]})",
       "corner_colors.corners[0].face: expected a face index 0..0 (the file has 1 faces), found 3"},
      {R"({"colors": ["#00f"], "corners": [{"face": 0, "vertex": 9, "color": 0}]})",
       "corner_colors.corners[0].vertex: vertex index 9 out of range"},
      {R"({"colors": ["#00f", "#0000zz"], "corners": []})", "corner_colors.colors[1]: malformed colour \"#0000zz\""},
      {R"({"colors": [[0, 0, 1]], "corners": [{"face": 0, "vertex": 1, "color": 0},
  {"face": 0, "vertex": 1, "color": 0}]})",
       "corner_colors.corners[1]: duplicate corner (face 0, vertex 1)"},
      {R"([1, 2])", "corner_colors: expected an object"},
  };
  for (const Case& c : cases) {
    try {
      parse_mesh_string(head + c.body + "}", FileFormat::Json, "bad.gmesh.json");
      ADD_FAILURE() << "accepted: " << c.body;
    } catch (const ParseError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("bad.gmesh.json:"), std::string::npos) << what;
      EXPECT_EQ(what.find("bad.gmesh.json:0"), std::string::npos) << "no line: " << what;
      EXPECT_NE(what.find(c.expected), std::string::npos) << what;
    }
  }
  // The error points at the line of the offending value.
  try {
    parse_mesh_string(head + cases[3].body + "}", FileFormat::Json, "bad.gmesh.json");
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.gmesh.json:6:"), std::string::npos) << e.what();
  }
  // A corner that is not a corner of its face: validation names both.
  Mesh m = parse_mesh_string(head + R"({"colors": ["#00f"], "corners": []})" + "}", FileFormat::Json, "ok.gmesh.json");
  m.corner_colors.corners[{0, 7}] = 0;
  m.positions.push_back({5, 5});
  m.colors.push_back(kRed);
  try {
    validate(m, "x.gmesh.json");
    ADD_FAILURE() << "validated a corner colour at a vertex outside the face";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("corner colour of face 0 at vertex 7, which is not a corner of that face"),
              std::string::npos)
        << e.what();
  }
}

TEST(FVar, ValueMeshSplitsAlongTheSeamOnly) {
  const Mesh m = seam_grid(4, 2, 2, kBlue);
  const FVarMesh fv = build_fvar_mesh(m, CornerRule::Sharp);
  // The line x = 2 has 3 vertices, each with a second value; the seam is its 2 edges.
  EXPECT_EQ(fv.mesh.num_vertices(), m.num_vertices() + 3);
  EXPECT_EQ(fv.seam_edges, 2);
  EXPECT_EQ(fv.seam_vertices, 3);
  EXPECT_EQ(fv.mesh.face_offsets, m.face_offsets);
  for (size_t c = 0; c < m.face_vertices.size(); ++c) EXPECT_EQ(fv.vertex[fv.mesh.face_vertices[c]], m.face_vertices[c]);
  // Without corner colours: one value per vertex, no seam.
  const FVarMesh plain = build_fvar_mesh(without_corner_colors(m), CornerRule::Sharp);
  EXPECT_EQ(plain.mesh.num_vertices(), m.num_vertices());
  EXPECT_EQ(plain.seam_edges, 0);
}

// The modes tag values as OpenSubdiv's FVarLevel does. A 4 x 4 grid whose
// centre vertex (2, 2) has three values: its lower-left face alone (a corner
// of its side), its lower-right face alone, and the two upper faces (span 2).
TEST(FVar, InterpolationModesSharpenWhatOpenSubdivSharpens) {
  Mesh m = grid(4, 4, [](int, int) { return Color3{0.5f, 0.5f, 0.5f}; });
  const int centre = 2 * 5 + 2;
  m.corner_colors.colors = {kRed, kBlue};
  m.corner_colors.corners[{1 * 4 + 1, centre}] = 0;  // lower-left face (1, 1)
  m.corner_colors.corners[{1 * 4 + 2, centre}] = 1;  // lower-right face (2, 1)
  auto sharpness_of = [&](FVarInterpolation mode, int face) {
    m.corner_colors.interpolation = mode;
    const FVarMesh fv = build_fvar_mesh(m, CornerRule::Sharp);
    const int f0 = fv.mesh.face_offsets[face];
    for (int c = f0; c < fv.mesh.face_offsets[face + 1]; ++c)
      if (fv.vertex[fv.mesh.face_vertices[c]] == centre) return fv.mesh.vertex_sharpness(fv.mesh.face_vertices[c]);
    return -1.0;
  };
  const int upper = 2 * 4 + 1;  // face (1, 2): one of the span-2 value's faces
  using M = FVarInterpolation;
  EXPECT_EQ(sharpness_of(M::None, upper), 0.0);
  EXPECT_EQ(sharpness_of(M::None, 1 * 4 + 1), 0.0);  // none: even the single-face sides are smooth
  EXPECT_EQ(sharpness_of(M::CornersOnly, 1 * 4 + 1), kInfiniteSharpness);
  EXPECT_EQ(sharpness_of(M::CornersOnly, upper), 0.0);  // corners only: the span-2 side stays smooth
  EXPECT_EQ(sharpness_of(M::CornersPlus1, upper), kInfiniteSharpness);  // plus1: a junction of 3 values
  EXPECT_EQ(sharpness_of(M::CornersPlus2, upper), kInfiniteSharpness);
  EXPECT_EQ(sharpness_of(M::Boundaries, upper), kInfiniteSharpness);
  EXPECT_EQ(sharpness_of(M::All, upper), kInfiniteSharpness);
  // Two values, neither a corner: plus1 smooth, plus2 smooth, boundaries sharp.
  const Mesh s = seam_grid(4, 2, 2, kBlue);
  for (const auto& [mode, sharp] : {std::pair{M::CornersPlus1, false}, std::pair{M::CornersPlus2, false},
                                    std::pair{M::Boundaries, true}, std::pair{M::None, false}}) {
    Mesh t = s;
    t.corner_colors.interpolation = mode;
    const FVarMesh fv = build_fvar_mesh(t, CornerRule::Sharp);
    const int mid = 1 * 5 + 2;  // (2, 1): interior seam vertex, two values of span 2
    for (int i = 0; i < fv.mesh.num_vertices(); ++i)
      if (fv.vertex[i] == mid) EXPECT_EQ(fv.mesh.vertex_sharpness(i) > 0, sharp) << to_string(mode);
  }
  // The seam's ends on the boundary (2, 0) and (2, 2): values of one face each
  // (corners of each side) are sharp unless the mode is none.
  Mesh t = s;
  t.corner_colors.interpolation = M::None;
  const FVarMesh none = build_fvar_mesh(t, CornerRule::Sharp);
  for (int i = 0; i < none.mesh.num_vertices(); ++i)
    if (none.vertex[i] == 2) EXPECT_EQ(none.mesh.vertex_sharpness(i), 0.0);
}

// A seam whose every corner carries the vertex colour (one value per vertex,
// all corners listed) refines exactly like the vertex colours: away from
// seams the channel follows the vertex rules.
TEST(FVar, WithoutASeamTheColoursAreTheVertexColours) {
  std::mt19937 rng(7);
  Mesh m = random_grid_mesh(rng, 5, 4);
  ASSERT_GT(m.num_faces(), 0);
  add_creases(m);
  m.corner_colors.colors = m.colors;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int v : m.face(f)) m.corner_colors.corners[{f, v}] = v;
  for (Scheme scheme : {Scheme::CatmullClark, Scheme::Ternary, Scheme::Binary})
    for (bool limit : {false, true})
      for (FVarInterpolation mode : {FVarInterpolation::None, FVarInterpolation::CornersOnly,
                                     FVarInterpolation::CornersPlus1, FVarInterpolation::CornersPlus2}) {
        m.corner_colors.interpolation = mode;
        RefineOptions o;
        o.scheme = scheme, o.levels = 2, o.limit = limit;
        const RefinedMesh r = refine(m, o);
        ASSERT_TRUE(r.has_fvar());
        EXPECT_EQ(r.fvar_colors.size(), r.positions.size());
        double worst = 0;
        for (size_t c = 0; c < r.face_vertices.size(); ++c)
          worst = std::max(worst, max_diff(r.fvar_colors[r.fvar_corners[c]], r.colors[r.face_vertices[c]]));
        EXPECT_LT(worst, 1e-9) << to_string(scheme) << " limit " << limit << " " << to_string(mode);
      }
}

TEST(FVar, TheGeometryIsTheMeshWithoutTheSeam) {
  const Mesh m = seam_grid(4, 2, 2, kBlue);
  for (Scheme scheme : {Scheme::CatmullClark, Scheme::Ternary}) {
    RefineOptions o;
    o.scheme = scheme, o.levels = 3, o.limit = true;
    const RefinedMesh a = refine(m, o), b = refine(without_corner_colors(m), o);
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.face_vertices, b.face_vertices);
    EXPECT_EQ(a.colors, b.colors);
    EXPECT_FALSE(b.has_fvar());
  }
}

// Conditions 1-2 (ch. 6) on each side of the seam, with the dissertation's
// ternary scheme: the limit colour at each control corner is that corner's
// colour (Condition 1), and each side's colours stay within the range of its
// own control colours (Condition 2). Catmull-Clark keeps Condition 2 (its
// weights are >= 0) but, as without seams, approximates the colours.
TEST(FVar, ConditionsOneAndTwoHoldOnEachSide) {
  const int nx = 4, ny = 2, sx = 2;
  for (FVarInterpolation mode : {FVarInterpolation::None, FVarInterpolation::CornersPlus1,
                                 FVarInterpolation::Boundaries}) {
    const Mesh m = seam_grid(nx, ny, sx, kBlue, mode);
    for (Scheme scheme : {Scheme::Ternary, Scheme::CatmullClark}) {
      RefineOptions o;
      o.scheme = scheme, o.levels = 3, o.limit = true;
      const RefinedMesh r = refine(m, o);
      ASSERT_TRUE(r.has_fvar());
      // Per side: the range of its control colours (working space).
      std::array<std::array<double, 3>, 2> lo, hi;
      for (int s = 0; s < 2; ++s) lo[s] = {1e300, 1e300, 1e300}, hi[s] = {-1e300, -1e300, -1e300};
      for (int f = 0; f < m.num_faces(); ++f) {
        const int side = (f % nx) >= sx;
        for (int v : m.face(f)) {
          const auto w = working(m.corner_color(f, v), m.space);
          for (int k = 0; k < 3; ++k) lo[side][k] = std::min(lo[side][k], w[k]), hi[side][k] = std::max(hi[side][k], w[k]);
        }
      }
      for (int f = 0; f < r.num_faces(); ++f) {
        double cx = 0;
        const int b = r.face_offsets[f], e = r.face_offsets[f + 1];
        for (int c = b; c < e; ++c) cx += r.positions[r.face_vertices[c]].x / (e - b);
        const int side = cx > sx;
        for (int c = b; c < e; ++c) {
          const auto& w = r.fvar_colors[r.fvar_corners[c]];
          for (int k = 0; k < 3; ++k) {
            EXPECT_GE(w[k], lo[side][k] - 1e-9) << to_string(scheme) << " " << to_string(mode) << " face " << f;
            EXPECT_LE(w[k], hi[side][k] + 1e-9) << to_string(scheme) << " " << to_string(mode) << " face " << f;
          }
        }
      }
      if (scheme != Scheme::Ternary) continue;
      // Condition 1: at each control vertex (vertex v of every level), each
      // corner's limit value is the colour of the control corners on its side.
      for (int f = 0; f < r.num_faces(); ++f)
        for (int c = r.face_offsets[f]; c < r.face_offsets[f + 1]; ++c) {
          const int v = r.face_vertices[c];
          if (v >= m.num_vertices()) continue;
          const double cx = [&] {
            double x = 0;
            for (int k = r.face_offsets[f]; k < r.face_offsets[f + 1]; ++k) x += r.positions[r.face_vertices[k]].x;
            return x / (r.face_offsets[f + 1] - r.face_offsets[f]);
          }();
          // The control face on the same side at v.
          Color3 expected{};
          for (int g = 0; g < m.num_faces(); ++g) {
            const auto fv = m.face(g);
            if (std::find(fv.begin(), fv.end(), v) != fv.end() && (((g % nx) >= sx) == (cx > sx))) {
              expected = m.corner_color(g, v);
              break;
            }
          }
          EXPECT_LT(max_diff(r.fvar_colors[r.fvar_corners[c]], working(expected, m.space)), 1e-9)
              << to_string(mode) << " vertex " << v;
        }
    }
  }
}

// 'all' is bilinear colour (OpenSubdiv's FVAR_LINEAR_ALL): on a regular grid,
// whose refined positions are the grid itself, every refined corner's colour
// is the bilinear interpolation of its control face's corner colours. The
// smooth modes are not bilinear; corners_only keeps the colours at the
// control corners where none smooths them.
TEST(FVar, AllIsBilinearAndTheModesDiffer) {
  std::mt19937 rng(11);
  Mesh m = grid(3, 3, [&](int, int) { return random_color(rng); });
  for (int f = 0; f < m.num_faces(); ++f)
    for (int v : m.face(f)) {
      m.corner_colors.corners[{f, v}] = static_cast<int>(m.corner_colors.colors.size());
      m.corner_colors.colors.push_back(random_color(rng));  // every edge is a seam
    }
  RefineOptions o;
  o.scheme = Scheme::CatmullClark, o.levels = 3, o.limit = false;
  auto bilinear_error = [&](FVarInterpolation mode) {
    m.corner_colors.interpolation = mode;
    const RefinedMesh r = refine(m, o);
    double worst = 0;
    for (int f = 0; f < r.num_faces(); ++f) {
      Vec2 centre{0, 0};
      const int b = r.face_offsets[f], e = r.face_offsets[f + 1];
      for (int c = b; c < e; ++c) centre = centre + r.positions[r.face_vertices[c]] * (1.0 / (e - b));
      const int i = static_cast<int>(std::floor(centre.x)), j = static_cast<int>(std::floor(centre.y));
      const int g = j * 3 + i;
      auto corner = [&](int di, int dj) { return working(m.corner_color(g, (j + dj) * 4 + i + di), m.space); };
      for (int c = b; c < e; ++c) {
        const Vec2 p = r.positions[r.face_vertices[c]];
        const double u = p.x - i, v = p.y - j;
        std::array<double, 3> want;
        for (int k = 0; k < 3; ++k)
          want[k] = (1 - u) * (1 - v) * corner(0, 0)[k] + u * (1 - v) * corner(1, 0)[k] + (1 - u) * v * corner(0, 1)[k] +
                    u * v * corner(1, 1)[k];
        worst = std::max(worst, max_diff(r.fvar_colors[r.fvar_corners[c]], want));
      }
    }
    return worst;
  };
  EXPECT_LT(bilinear_error(FVarInterpolation::All), 1e-9);
  // Every corner its own value: each face is an island whose four values are
  // corners, which every mode but none keeps (OpenSubdiv's rules): bilinear too.
  EXPECT_LT(bilinear_error(FVarInterpolation::CornersOnly), 1e-9);
  EXPECT_LT(bilinear_error(FVarInterpolation::CornersPlus1), 1e-9);
  EXPECT_GT(bilinear_error(FVarInterpolation::None), 1.0);  // Lab units
  // Limits at the control vertices: every value is a corner of its side.
  o.limit = true;
  auto corner_error = [&](FVarInterpolation mode) {
    m.corner_colors.interpolation = mode;
    const RefinedMesh r = refine(m, o);
    double worst = 0;
    for (int f = 0; f < r.num_faces(); ++f)
      for (int c = r.face_offsets[f]; c < r.face_offsets[f + 1]; ++c) {
        const int v = r.face_vertices[c];
        if (v >= m.num_vertices()) continue;
        // child face f of a quad split descends from control corner f / 4^(levels-1)... find by position instead
        const Vec2 p = r.positions[v];
        Vec2 centre{0, 0};
        for (int k = r.face_offsets[f]; k < r.face_offsets[f + 1]; ++k) centre = centre + r.positions[r.face_vertices[k]] * 0.25;
        const int i = static_cast<int>(std::floor(centre.x)), j = static_cast<int>(std::floor(centre.y));
        const int cv = static_cast<int>(std::lround(p.y)) * 4 + static_cast<int>(std::lround(p.x));
        EXPECT_EQ(cv, v);
        worst = std::max(worst, max_diff(r.fvar_colors[r.fvar_corners[c]], working(m.corner_color(j * 3 + i, v), m.space)));
      }
    return worst;
  };
  EXPECT_LT(corner_error(FVarInterpolation::CornersOnly), 1e-9);
  EXPECT_GT(corner_error(FVarInterpolation::None), 1.0);

  // A seam with two values of two faces each at its inner vertices:
  // boundaries keeps each side's value there (linear along the seam),
  // corners_plus1 smooths it along the seam (the crease limit), and 'all'
  // differs from both away from the seam.
  std::mt19937 rng2(5);
  Mesh s = grid(4, 4, [&](int, int) { return random_color(rng2); });
  for (int j = 1; j < 4; ++j) {  // the right faces at the inner vertices (2, j) get their own colour
    const int v = j * 5 + 2;
    s.corner_colors.colors.push_back(random_color(rng2));
    for (int f : {(j - 1) * 4 + 2, j * 4 + 2}) s.corner_colors.corners[{f, v}] = static_cast<int>(s.corner_colors.colors.size()) - 1;
  }
  auto seam_value_error = [&](FVarInterpolation mode) {
    s.corner_colors.interpolation = mode;
    RefineOptions lo;
    lo.scheme = Scheme::CatmullClark, lo.levels = 2, lo.limit = true;
    const RefinedMesh r = refine(s, lo);
    double worst = 0;
    for (int f = 0; f < r.num_faces(); ++f)
      for (int c = r.face_offsets[f]; c < r.face_offsets[f + 1]; ++c) {
        const int v = r.face_vertices[c];
        if (v != 2 * 5 + 2) continue;  // the seam's middle vertex (2, 2)
        Vec2 centre{0, 0};
        for (int k = r.face_offsets[f]; k < r.face_offsets[f + 1]; ++k) centre = centre + r.positions[r.face_vertices[k]] * 0.25;
        const int g = static_cast<int>(std::floor(centre.y)) * 4 + static_cast<int>(std::floor(centre.x));
        worst = std::max(worst, max_diff(r.fvar_colors[r.fvar_corners[c]], working(s.corner_color(g, v), s.space)));
      }
    return worst;
  };
  EXPECT_LT(seam_value_error(FVarInterpolation::Boundaries), 1e-9);
  EXPECT_GT(seam_value_error(FVarInterpolation::CornersPlus1), 0.5);
  EXPECT_GT(seam_value_error(FVarInterpolation::None), 0.5);
}

// The render: a step from the ramp to blue across x = 2, each side reaching
// its colour, no darker line at the seam, and the coverage (alpha) of the
// mesh without the seam, pixel for pixel.
TEST(FVarRender, AColourStepAcrossTheSeamWithoutADarkLine) {
  const Mesh m = seam_grid(4, 2, 2, kBlue);
  RenderOptions o;
  o.refine.scheme = Scheme::Ternary;
  o.refine.levels = 5;
  o.view = View{-0.5, -0.5, 4.5, 2.5};
  o.width = 500, o.height = 300;
  const Image seam = render(m, o), plain = render(without_corner_colors(m), o);
  const int col_seam = static_cast<int>((2.0 + 0.5) / 5.0 * 500);  // pixel column of x = 2
  for (int row = 0; row < 300; ++row)
    for (int col = 0; col < 500; ++col)
      ASSERT_EQ(seam.pixel(col, row)[3], plain.pixel(col, row)[3]) << "coverage differs at " << col << ", " << row;
  // Rows inside the mesh: just right of the seam blue, just left the ramp's colour at x = 2.
  const Color3 ramp_at_2{0.75f, 0.2f, 0.2f};
  for (int row = 60; row < 240; row += 10) {
    const float* right = seam.pixel(col_seam + 2, row);
    const float* left = seam.pixel(col_seam - 2, row);
    EXPECT_LT(std::fabs(right[2] - 1.0f) + right[0], 0.08f) << "row " << row;
    EXPECT_LT(std::fabs(left[0] - ramp_at_2[0]) + std::fabs(left[2] - ramp_at_2[2]), 0.08f) << "row " << row;
    // No dark line: every pixel across the seam is fully covered and as bright as one of the sides.
    for (int col = col_seam - 2; col <= col_seam + 2; ++col) {
      const float* p = seam.pixel(col, row);
      EXPECT_EQ(p[3], 1.0f) << col << ", " << row;
      const float sum = p[0] + p[1] + p[2], lo = std::min(left[0] + left[1] + left[2], right[0] + right[1] + right[2]);
      EXPECT_GE(sum, lo - 0.03f) << col << ", " << row;
    }
  }
  // Far from the seam the pictures agree (the seam changes only the right side's colours near it).
  const int far_left = static_cast<int>((0.5 + 0.5) / 5.0 * 500);
  for (int row = 60; row < 240; row += 10)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(seam.pixel(far_left, row)[k], plain.pixel(far_left, row)[k], 1e-6f);
}

// A straight seam across a two-colour mesh (red left of x = 2, blue right of
// it: every corner of the right faces is blue) at pixel x = 250.25: column
// 250 is a quarter red and three quarters blue in the working space, and no
// other pixel differs from the point-sampled render.
TEST(FVarRender, TheSeamColumnIsTheAreaWeightedMixOfTheTwoSides) {
  Mesh m = grid(4, 2, [](int, int) { return kRed; });
  m.corner_colors.colors.push_back(kBlue);
  for (int f = 0; f < m.num_faces(); ++f)
    if (f % 4 >= 2)
      for (int v : m.face(f)) m.corner_colors.corners[{f, v}] = 0;
  for (Scheme scheme : {Scheme::CatmullClark, Scheme::Ternary}) {
    RefineOptions ro;
    ro.scheme = scheme, ro.levels = 4, ro.limit = true;
    const RefinedMesh refined = refine(m, ro);
    ASSERT_TRUE(refined.has_fvar());
    std::vector<Vec2> positions;
    const RasterMesh rm = raster_mesh_with_seams(refined, positions);
    RasterOptions o;
    o.view = View{-0.5025, -0.5, 4.4975, 2.5};  // x = 2 at pixel x = 250.25
    o.width = 500, o.height = 300;
    const ChannelImage mixed = rasterize_channels(rm, o);
    o.antialias_seams = false;
    const ChannelImage sampled = rasterize_channels(rm, o);
    ASSERT_EQ(mixed.coverage, sampled.coverage);
    const std::array<double, 3> red = working(kRed, m.space), blue = working(kBlue, m.space);
    int changed = 0;
    for (int row = 0; row < 300; ++row)
      for (int col = 0; col < 500; ++col) {
        const float* p = mixed.pixel(col, row);
        const float* q = sampled.pixel(col, row);
        const bool differs = std::memcmp(p, q, 3 * sizeof(float)) != 0;
        changed += differs;
        if (col != 250) {
          ASSERT_FALSE(differs) << to_string(scheme) << ": pixel " << col << ", " << row << " off the seam changed";
          continue;
        }
        if (row < 52 || row > 247 || mixed.coverage_at(col, row) < 1) continue;  // (the mesh is y in [0, 2]: rows 50..249)
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(p[k], 0.25 * red[k] + 0.75 * blue[k], 1e-4 * (1 + std::fabs(red[k]) + std::fabs(blue[k])))
              << to_string(scheme) << ": row " << row << " channel " << k;
        // The point sample is the blue side (the centre 250.5 lies right of the seam).
        EXPECT_NEAR(q[2], blue[2], 1e-4 * (1 + std::fabs(blue[2]))) << row;
      }
    EXPECT_GE(changed, 190) << to_string(scheme);  // the seam column inside the mesh
  }
}

TEST(FVarRender, SerialEqualsParallelAndAutomaticLevelsRenderUniformly) {
  Mesh m = seam_grid(6, 3, 3, kBlue, FVarInterpolation::CornersPlus2);
  RenderOptions o;
  o.refine.scheme = Scheme::CatmullClark;
  o.width = 240;
  const RenderPlan plan = plan_render(m, o);
  EXPECT_FALSE(plan.adaptive);  // corner colours render uniformly
  EXPECT_TRUE(plan_render(without_corner_colors(m), o).adaptive);
  o.refine.threads = 1;
  const Image serial = render(m, o);
  o.refine.threads = 0;
  const Image parallel = render(m, o);
  ASSERT_EQ(serial.width, parallel.width);
  EXPECT_TRUE(std::equal(serial.pixels.begin(), serial.pixels.end(), parallel.pixels.begin()));
  RefineOptions ro;
  ro.scheme = Scheme::Ternary, ro.levels = 3, ro.limit = true, ro.threads = 1;
  const RefinedMesh a = refine(m, ro);
  ro.threads = 0;
  const RefinedMesh b = refine(m, ro);
  EXPECT_EQ(a.fvar_colors, b.fvar_colors);
  EXPECT_EQ(a.fvar_corners, b.fvar_corners);
}

// Random meshes (holes, n-gons, fans, creases) with random corner colours:
// every scheme and mode refines and limits without error, the value level has
// the geometry's corners, and every colour stays within the range of the
// control colours (Condition 2; the rules' weights are >= 0).
TEST(FVar, RandomSeamsRefineEverywhereWithinTheColourRange) {
  std::mt19937 rng(3);
  int meshes = 0;
  for (int trial = 0; trial < 24; ++trial) {
    Mesh m = trial % 2 ? random_fan_mesh(rng) : random_grid_mesh(rng, 4, 3);
    if (m.num_faces() == 0) continue;
    if (trial % 3 == 0) add_creases(m);
    m.weights.clear();  // (Condition 2 is stated for weights whose pairs do not fold)
    std::uniform_int_distribution<int> pick(0, 3);
    for (int k = 0; k < 3; ++k) m.corner_colors.colors.push_back(random_color(rng));
    for (int f = 0; f < m.num_faces(); ++f)
      for (int v : m.face(f))
        if (pick(rng) > 0) m.corner_colors.corners[{f, v}] = pick(rng) % 3;
    ++meshes;
    std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (int f = 0; f < m.num_faces(); ++f)
      for (int v : m.face(f)) {
        const auto w = working(m.corner_color(f, v), m.space);
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], w[k]), hi[k] = std::max(hi[k], w[k]);
      }
    for (Scheme scheme : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark})
      for (int mode = 0; mode <= static_cast<int>(FVarInterpolation::All); ++mode) {
        m.corner_colors.interpolation = static_cast<FVarInterpolation>(mode);
        RefineOptions o;
        o.scheme = scheme, o.levels = 2, o.limit = mode % 2 == 0;
        RefinedMesh r;
        ASSERT_NO_THROW(r = refine(m, o)) << trial << " " << to_string(scheme) << " mode " << mode;
        ASSERT_EQ(r.fvar_corners.size(), r.face_vertices.size());
        for (const auto& c : r.fvar_colors)
          for (int k = 0; k < 3; ++k) {
            ASSERT_TRUE(std::isfinite(c[k]));
            EXPECT_GE(c[k], lo[k] - 1e-9) << trial << " " << to_string(scheme) << " mode " << mode;
            EXPECT_LE(c[k], hi[k] + 1e-9) << trial << " " << to_string(scheme) << " mode " << mode;
          }
      }
  }
  EXPECT_GT(meshes, 10);
}

// to_mesh() writes the face-varying values of a refined level as corner
// colours; reading them back gives the same values at the same corners.
TEST(FVar, RefinedMeshesKeepTheirSeams) {
  const Mesh m = seam_grid(4, 2, 2, kBlue, FVarInterpolation::Boundaries);
  RefineOptions o;
  o.scheme = Scheme::CatmullClark, o.levels = 2, o.limit = false;
  const RefinedMesh r = refine(m, o);
  Mesh out = to_mesh(r, m.corner_colors.interpolation);
  EXPECT_EQ(out.corner_colors.interpolation, FVarInterpolation::Boundaries);
  Mesh back = parse_mesh_string(json_of(out), FileFormat::Json, "refined.gmesh.json");
  validate(back, "refined.gmesh.json");
  const FVarMesh fv = build_fvar_mesh(back, CornerRule::Sharp);
  EXPECT_EQ(fv.mesh.num_vertices(), static_cast<int>(r.fvar_colors.size()));
  EXPECT_EQ(fv.seam_edges, 2 * 4);  // the seam's 2 edges, each split in 4
  for (size_t c = 0; c < r.face_vertices.size(); ++c) {
    const int f = static_cast<int>(std::upper_bound(r.face_offsets.begin(), r.face_offsets.end(), static_cast<int>(c)) -
                                   r.face_offsets.begin()) - 1;
    const Color3 want = back.corner_color(f, r.face_vertices[c]);
    const auto s = working_to_srgb(r.fvar_colors[r.fvar_corners[c]], r.space);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(want[k], std::clamp(s[k], 0.0, 1.0), 1e-6);
  }
}

}  // namespace surf2d::test
