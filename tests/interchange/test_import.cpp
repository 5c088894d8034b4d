// The importers of interchange/: SVG 2 mesh gradients (svg_import.h), the
// Lieng et al. 2017 OFF dialect (lieng_off.h), the FASH OBJ dialect
// (fash_obj.h), layered pictures (layers.h). Each feature against a
// hand-computed mesh; malformed input refused naming the line and element.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/errors.h"
#include "edits/evaluator.h"
#include "edits/mesh_file.h"
#include "gradmesh/image.h"
#include "gradmesh/render.h"
#include "gradmesh/view.h"
#include "halfedge/io.h"
#include "halfedge/mesh.h"
#include "interchange/bicubic_slopes.h"
#include "interchange/fash_obj.h"
#include "interchange/layers.h"
#include "interchange/lieng_off.h"
#include "interchange/svg_export.h"
#include "interchange/svg_import.h"
#include "interchange/vector_export.h"
#include "interchange/vector_surface.h"
#include "svg/document.h"
#include "tests/meshes/meshes.h"

using namespace surf2d;

namespace {

std::string data(const std::string& name) { return std::string(SURF2D_SOURCE_DIR) + "/tests/interchange/data/" + name; }

int vertex_at(const Mesh& m, Vec2 p) {
  for (int v = 0; v < m.num_vertices(); ++v)
    if (norm(m.positions[v] - p) < 1e-9) return v;
  return -1;
}

Color3 hex(unsigned rgb) {
  return Color3{static_cast<float>(((rgb >> 16) & 255) / 255.0), static_cast<float>(((rgb >> 8) & 255) / 255.0),
                static_cast<float>((rgb & 255) / 255.0)};
}

void expect_color(const Mesh& m, Vec2 p, unsigned rgb) {
  const int v = vertex_at(m, p);
  ASSERT_GE(v, 0) << "no vertex at (" << p.x << ", " << p.y << ")";
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(m.colors[v][k], hex(rgb)[k], 1e-6) << "vertex at " << p.x << "," << p.y;
}

SvgMeshImport import_text(const std::string& text, const std::string& name = "t.svg") {
  return import_svg_meshes(svg::parse_svg(text, name));
}

/// The message of the InputError `f` throws ("" when it throws none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string wrap(const std::string& gradient, const std::string& shape = "<rect width=\"10\" height=\"10\" fill=\"url(#m)\"/>") {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100\" height=\"100\">\n<defs>\n" + gradient +
         "\n</defs>\n" + shape + "\n</svg>\n";
}

const char* kOnePatch =
    "<meshgradient id=\"m\" gradientUnits=\"userSpaceOnUse\" x=\"0\" y=\"0\"><meshrow><meshpatch>\n"
    "<stop path=\"l 10,0\" stop-color=\"#ff0000\"/>\n"
    "<stop path=\"l 0,10\" stop-color=\"#00ff00\"/>\n"
    "<stop path=\"l -10,0\" stop-color=\"#0000ff\"/>\n"
    "<stop path=\"l 0,-10\" stop-color=\"#ffffff\"/>\n"
    "</meshpatch></meshrow></meshgradient>";

}  // namespace

// --- SVG: the Inkscape-written 2 x 2 example (../shared/reference/formats.md).
TEST(SvgImport, InkscapeTwoByTwoCornersColorsAndWeights) {
  const SvgMeshImport imp = read_svg_meshes(data("inkscape_2x2.svg"));
  ASSERT_EQ(imp.meshes.size(), 1u);
  const ImportedMesh& im = imp.meshes[0];
  EXPECT_EQ(im.gradient, "m");
  EXPECT_EQ(im.patches, 4);
  const Mesh& m = im.mesh;
  EXPECT_EQ(m.num_vertices(), 9);
  EXPECT_EQ(m.num_faces(), 4);
  // Shared-edge omission: the colours of later patches come from stops 1-2 only.
  expect_color(m, {10, 10}, 0xff0000);
  expect_color(m, {60, 10}, 0xffff00);
  expect_color(m, {60, 60}, 0xffffff);
  expect_color(m, {10, 60}, 0xff00ff);
  expect_color(m, {110, 10}, 0x00ff00);
  expect_color(m, {110, 60}, 0x00ffff);
  expect_color(m, {60, 110}, 0x000000);
  expect_color(m, {10, 110}, 0x0000ff);
  expect_color(m, {110, 110}, 0x008000);
  // Straight sides with handles at thirds: the default weight 2/3 on every
  // halfedge, and nothing the weights cannot express (no edits).
  int weights = 0;
  for (const auto& [key, d] : m.weights) {
    EXPECT_NEAR(d, 2.0 / 3, 1e-4);
    ++weights;
  }
  EXPECT_EQ(weights, 0 + static_cast<int>(m.weights.size()));
  // Nothing for the positions to fix: the only edits are colour offsets.
  for (const auto& [key, e] : im.edits.vertices) {
    EXPECT_FALSE(e.has_move()) << "a position edit for a plain grid at vertex " << key.second;
    EXPECT_EQ(e.color_mode, ColorEditMode::Offset);
  }
  // Condition 1 survives the colour fit: the limit colour at every corner is its colour.
  RefineOptions lim;
  lim.scheme = Scheme::Ternary;
  lim.levels = 1;
  lim.limit = true;
  const RefinedMesh at_limit = EditEvaluator(m, im.edits, lim, false).result();
  for (int v = 0; v < m.num_vertices(); ++v)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(at_limit.colors[v][k], m.colors[v][k], 1e-6) << "vertex " << v;
  // Straight boundary sides: the limit boundary is the same lines.
  EXPECT_LT(im.side_error, 1e-6);
  EXPECT_DOUBLE_EQ(imp.page.x1 - imp.page.x0, 120);
  EXPECT_DOUBLE_EQ(imp.width, 120);
}

// Inkscape's slope rule for bicubic mesh gradients (interchange/bicubic_slopes.h).
TEST(SvgImport, BicubicSlopesFollowInkscapesRule) {
  // One row of three corners at x = 0, 1, 3 (uneven spacing), one patch row.
  auto row = [](std::array<float, 3> red) {
    const std::vector<Vec2> p = {{0, 0}, {1, 0}, {3, 0}, {0, 1}, {1, 1}, {3, 1}};
    std::vector<Color3> c;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 3; ++j) c.push_back({red[j], 0.5f, 0.25f});
    return bicubic_slopes(1, 2, p, c);
  };
  // Linear in x (0.1 + 0.2 x): every slope is the gradient, the ends too.
  const BicubicSlopes lin = row({0.1f, 0.3f, 0.7f});
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(lin.along_u(0, j, 0), 0.2, 1e-6) << j;
  for (int j = 0; j < 3; ++j) EXPECT_EQ(lin.along_v(0, j, 0), 0.0);  // constant down the columns
  // A maximum in the middle: a flat top there.
  const BicubicSlopes top = row({0.2f, 0.9f, 0.4f});
  EXPECT_EQ(top.along_u(0, 1, 0), 0.0);
  // The ends: the parabola through the end, its neighbour and the
  // neighbour's slope (0 here): 2 (0.9 - 0.2) / 1 and 2 (0.4 - 0.9) / 2.
  EXPECT_NEAR(top.along_u(0, 0, 0), 1.4, 1e-6);
  EXPECT_NEAR(top.along_u(0, 2, 0), -0.5, 1e-6);
  // No overshoot: the mean of 0.01 and 0.495 is limited to 3 x 0.01.
  const BicubicSlopes steep = row({0.0f, 0.01f, 1.0f});
  EXPECT_NEAR(steep.along_u(0, 1, 0), 0.03, 1e-6);
  // Coincident corners: no slope across them.
  const std::vector<Vec2> p = {{0, 0}, {0, 0}, {0, 1}, {0, 1}};
  const std::vector<Color3> c = {{0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {1, 1, 1}};
  const BicubicSlopes same = bicubic_slopes(1, 1, p, c);
  for (int k = 0; k < 2; ++k) EXPECT_EQ(same.along_u(0, k, 0), 0.0);
}

TEST(SvgImport, CoonsColorsAtTheThirdsAreBilinear) {
  // Without type="bicubic" Inkscape interpolates each patch bilinearly: the
  // ternary points at 1/3 of a side take that colour at level 1.
  std::ifstream in(data("inkscape_2x2.svg"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find(" type=\"bicubic\""), 15, "");
  const SvgMeshImport imp = import_text(text);
  const ImportedMesh& im = imp.meshes[0];
  RefineOptions one;
  one.scheme = Scheme::Ternary;
  one.levels = 1;
  const RefinedMesh l1 = EditEvaluator(im.mesh, im.edits, one, false).result();
  // Between red (10,10) and yellow (60,10): (1, 1/3, 0) at x = 10 + 50/3.
  int found = -1;
  for (int v = 0; v < l1.num_vertices(); ++v)
    if (norm(l1.positions[v] - Vec2{10 + 50.0 / 3, 10}) < 1e-3) found = v;  // the file's handles: 16.6667
  ASSERT_GE(found, 0);
  EXPECT_NEAR(l1.colors[found][0], 1.0, 1e-6);
  EXPECT_NEAR(l1.colors[found][1], 1.0 / 3, 1e-5);
  EXPECT_NEAR(l1.colors[found][2], 0.0, 1e-6);
  // The face point next to the white centre (60,60) in the first patch: bilinear at (2/3, 2/3).
  const Color3 c0 = hex(0xff0000), c1 = hex(0xffff00), c2 = hex(0xffffff), c3 = hex(0xff00ff);
  found = -1;
  for (int v = 0; v < l1.num_vertices(); ++v)
    if (norm(l1.positions[v] - Vec2{10 + 100.0 / 3, 10 + 100.0 / 3}) < 1e-3) found = v;
  ASSERT_GE(found, 0);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(l1.colors[found][k], (c0[k] + 2 * c1[k] + 4 * c2[k] + 2 * c3[k]) / 9.0, 1e-6);
}

TEST(SvgImport, HrefChainTransformsSideTypesTensorAndStyles) {
  const SvgMeshImport imp = read_svg_meshes(data("features.svg"));
  ASSERT_EQ(imp.meshes.size(), 1u);
  const ImportedMesh& im = imp.meshes[0];
  EXPECT_EQ(im.gradient, "moved");  // rows from #base through the href chain
  const Mesh& m = im.mesh;
  ASSERT_EQ(m.num_vertices(), 6);
  // Shape transform translate(5,0) after gradientTransform translate(10,20).
  const Vec2 o{15, 20};
  expect_color(m, o + Vec2{0, 0}, 0xff0000);    // stop-color attribute
  expect_color(m, o + Vec2{60, 0}, 0x00ff00);   // style, an L side
  expect_color(m, o + Vec2{60, 60}, 0x0000ff);  // a colour name, a C side
  expect_color(m, o + Vec2{0, 60}, 0xffffff);   // rgb() in style
  expect_color(m, o + Vec2{120, 0}, 0x000000);  // second patch: a c side ends here
  expect_color(m, o + Vec2{120, 60}, 0x808080);
  // The C side's handles (40,70), (20,70) project to 1/3 and 2/3 of the side:
  // weight 2/3 at both ends; their offset (10 below the side) is an edit.
  const int a = vertex_at(m, o + Vec2{60, 60}), b = vertex_at(m, o + Vec2{0, 60});
  EXPECT_NEAR(m.weight(a, b), 2.0 / 3, 1e-9);
  EXPECT_NEAR(m.weight(b, a), 2.0 / 3, 1e-9);
  EXPECT_FALSE(im.edits.empty());
  for (const auto& [key, e] : im.edits.vertices) EXPECT_EQ(key.first, 1) << "edits live at level 1";
  // The curved top side of patch 2 bulges 7.5 up at its middle; the curved bottom
  // of patch 1 7.5 down. The limit boundary follows them within a fraction of that.
  EXPECT_GT(im.side_error, 0);
  EXPECT_LT(im.side_error, 2.5) << "the limit boundary strays from the curved sides";
  // The shape's outline (the clip) is in document units.
  const Box2 clip = svg::bounds(im.clip);
  EXPECT_DOUBLE_EQ(clip.x0, 15);
  EXPECT_DOUBLE_EQ(clip.x1, 135);
}

TEST(SvgImport, WithoutHandleFitTheLimitIsFurtherFromCurvedSides) {
  SvgMeshOptions plain;
  plain.fit_handles = false;
  const auto fitted = read_svg_meshes(data("features.svg"));
  const auto unfitted = read_svg_meshes(data("features.svg"), plain);
  EXPECT_TRUE(unfitted.meshes[0].edits.empty());
  EXPECT_LT(fitted.meshes[0].side_error, unfitted.meshes[0].side_error);
}

TEST(SvgImport, ObjectBoundingBoxUnits) {
  const std::string g =
      "<meshgradient id=\"m\" x=\"0\" y=\"0\"><meshrow><meshpatch>"
      "<stop path=\"l 1,0\" stop-color=\"#ff0000\"/><stop path=\"l 0,1\" stop-color=\"#00ff00\"/>"
      "<stop path=\"l -1,0\" stop-color=\"#0000ff\"/><stop path=\"l 0,-1\" stop-color=\"#ffffff\"/>"
      "</meshpatch></meshrow></meshgradient>";
  const auto imp = import_text(wrap(g, "<rect x=\"20\" y=\"30\" width=\"40\" height=\"10\" fill=\"url(#m)\"/>"));
  const Mesh& m = imp.meshes[0].mesh;
  expect_color(m, {20, 30}, 0xff0000);
  expect_color(m, {60, 30}, 0x00ff00);
  expect_color(m, {60, 40}, 0x0000ff);
  expect_color(m, {20, 40}, 0xffffff);
}

TEST(SvgImport, SeveralGradientsAreSeveralMeshesInPaintOrder) {
  std::string g = kOnePatch;
  std::string g2 = g;
  g2.replace(g2.find("id=\"m\""), 6, "id=\"n\"");
  const auto imp = import_text(wrap(g + g2, "<rect width=\"10\" height=\"10\" fill=\"url(#n)\"/>"
                                            "<rect width=\"10\" height=\"10\" style=\"fill:url(#m)\"/>"));
  ASSERT_EQ(imp.meshes.size(), 2u);
  EXPECT_EQ(imp.meshes[0].gradient, "n");
  EXPECT_EQ(imp.meshes[1].gradient, "m");
}

TEST(SvgImport, MalformedInputNamesLineAndElement) {
  struct Case {
    std::string text, expect;
  };
  const std::string stops3 =
      "<meshgradient id=\"m\" gradientUnits=\"userSpaceOnUse\"><meshrow><meshpatch>\n"
      "<stop path=\"l 10,0\"/><stop path=\"l 0,10\"/><stop path=\"l -10,0\"/>\n"
      "</meshpatch></meshrow></meshgradient>";
  std::string badpath = kOnePatch;
  badpath.replace(badpath.find("l 0,10"), 6, "m 0,10");
  std::string twoseg = kOnePatch;
  twoseg.replace(twoseg.find("l 0,10"), 6, "l 0,5 l 0,5");
  std::string badcolor = kOnePatch;
  badcolor.replace(badcolor.find("#00ff00"), 7, "#zz");
  std::string huge = kOnePatch;
  huge.replace(huge.find("l 10,0"), 6, "l 1e300,0");
  std::string units = kOnePatch;
  units.replace(units.find("userSpaceOnUse"), 14, "strokeBox");
  std::string tensor = kOnePatch;
  tensor.replace(tensor.find("<meshpatch>"), 11, "<meshpatch tensor=\"1,2,3\">");
  const Case cases[] = {
      {"<svg xmlns=\"http://www.w3.org/2000/svg\"><defs><meshgradient id=\"m\">", "t.svg:1"},
      {wrap(stops3), "t.svg:3: <meshpatch"},
      {wrap(badpath), "l, L, c or C"},
      {wrap(twoseg), "exactly one"},
      {wrap(badcolor), "stop-color"},
      {wrap(huge), "beyond 1e+15"},
      {wrap(units), "gradientUnits"},
      {wrap(tensor), "tensor"},
      {wrap("<meshgradient id=\"m\" href=\"#n\"/><meshgradient id=\"n\" href=\"#m\"/>"), "cycle"},
      {wrap("<meshgradient id=\"m\"><meshrow/></meshgradient>"), "<meshrow"},
      {wrap(kOnePatch, "<rect width=\"10\" height=\"10\" fill=\"red\"/>"), "no shape is filled with a mesh gradient"},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of([&] { import_text(c.text); });
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "message: '" << msg << "' for\n" << c.text;
    EXPECT_NE(msg.find("t.svg"), std::string::npos) << msg;
  }
}

TEST(SvgImport, RowsOfDifferentLengthsAreRefused) {
  const std::string g =
      "<meshgradient id=\"m\" gradientUnits=\"userSpaceOnUse\">\n<meshrow><meshpatch>"
      "<stop path=\"l 10,0\"/><stop path=\"l 0,10\"/><stop path=\"l -10,0\"/><stop path=\"l 0,-10\"/></meshpatch>"
      "<meshpatch><stop path=\"l 10,0\"/><stop path=\"l 0,10\"/><stop path=\"l -10,0\"/></meshpatch></meshrow>\n"
      "<meshrow><meshpatch><stop path=\"l 0,10\"/><stop path=\"l -10,0\"/><stop path=\"l 0,-10\"/></meshpatch>"
      "</meshrow></meshgradient>";
  const std::string msg = error_of([&] { import_text(wrap(g)); });
  EXPECT_NE(msg.find("t.svg:5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("same number of patches"), std::string::npos) << msg;
}

TEST(SvgImport, UnsupportedFeaturesAreWarningsNamingTheElement) {
  std::string g = kOnePatch;
  g.replace(g.find("stop-color=\"#00ff00\""), 20, "stop-color=\"#00ff00\" stop-opacity=\"0.5\"");
  const auto imp = import_text(wrap(g));
  bool opacity = false;
  for (const auto& w : imp.warnings) opacity = opacity || (w.find("stop-opacity") != std::string::npos &&
                                                           w.find("t.svg:") != std::string::npos);
  EXPECT_TRUE(opacity);
}

// --- The Lieng et al. 2017 OFF dialect ---------------------------------------
TEST(LiengOff, VersionThreeGridWeightsColorsAndNoEdits) {
  Warnings w;
  MeshDialect dialect;
  const MeshWithEdits f = read_any_mesh(data("lieng_v3_grid.off"), &w, &dialect);
  EXPECT_EQ(dialect, MeshDialect::LiengOff);
  const Mesh& m = f.mesh;
  EXPECT_EQ(m.num_vertices(), 9);
  EXPECT_EQ(m.num_faces(), 4);
  EXPECT_EQ(m.space, ColorSpace::SRGB);  // mode 1: RGB
  expect_color(m, {0, 0}, 0xff0000);
  expect_color(m, {60, 0}, 0x0000ff);
  // Constraint vectors of length 10 along edges of length 30: weight 2/3.
  ASSERT_FALSE(m.weights.empty());
  for (const auto& [key, d] : m.weights) EXPECT_NEAR(d, 2.0 / 3, 1e-9);
}

TEST(LiengOff, LabModeAndVectorsOffTheEdgeBecomeEdits) {
  // One quad in mode 0 (CIELAB); vertex 0's vector towards 1 leaves the edge.
  const std::string text =
      "OFF\n4 1 0\n"
      "0 0 1 50 0 0 2 1 3 10 5 0 10 0 0 0\n"
      "30 0 1 50 0 0 2 0 2 -10 0 0 10 0 0 0\n"
      "30 30 1 100 0 0 2 1 3 0 -10 -10 0 0 0 0\n"
      "0 30 1 0 0 0 2 2 0 10 0 0 -10 0 0 0\n"
      "4 0 1 2 3\n";
  const MeshWithEdits f = parse_lieng_off(text, "lab.off");
  EXPECT_EQ(f.mesh.space, ColorSpace::Lab);
  const int white = vertex_at(f.mesh, {30, 30});
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.mesh.colors[white][k], 1.0, 1e-3);  // L = 100
  EXPECT_FALSE(f.edits.empty());
}

TEST(LiengOff, MalformedLinesAreNamed) {
  const std::string good =
      "OFF\n4 1 1\n"
      "0 0 1 1 0 0 2 1 3 10 0 0 10 0 0 0\n"
      "30 0 1 0 1 0 2 0 2 -10 0 0 10 0 0 0\n"
      "30 30 1 0 0 1 2 1 3 0 -10 -10 0 0 0 0\n"
      "0 30 1 1 1 1 2 2 0 10 0 0 -10 0 0 0\n"
      "4 0 1 2 3\n";
  EXPECT_NO_THROW(parse_lieng_off(good, "g.off"));
  std::string bad_nb = good;
  bad_nb.replace(bad_nb.find("2 1 3 10"), 8, "2 1 9 10");
  EXPECT_NE(error_of([&] { parse_lieng_off(bad_nb, "g.off"); }).find("g.off:3"), std::string::npos);
  std::string bad_face = good;
  bad_face.replace(bad_face.find("4 0 1 2 3"), 9, "4 0 1 2 7");
  EXPECT_NE(error_of([&] { parse_lieng_off(bad_face, "g.off"); }).find("g.off:7"), std::string::npos);
  std::string short_file = good.substr(0, good.find("4 0 1 2 3"));
  EXPECT_NE(error_of([&] { parse_lieng_off(short_file, "g.off"); }).find("announces"), std::string::npos);
  std::string bad_num = good;
  bad_num.replace(bad_num.find("30 30 1"), 7, "30 x 1");
  EXPECT_NE(error_of([&] { parse_lieng_off(bad_num, "g.off"); }).find("g.off:5"), std::string::npos);
}

// --- The FASH OBJ dialect ----------------------------------------------------
TEST(FashObj, TwoDimensionalVerticesDefaultWhiteAndColorEdits) {
  Warnings w;
  MeshDialect dialect;
  const MeshWithEdits f = read_any_mesh(data("fash_square.obj"), &w, &dialect);
  EXPECT_EQ(dialect, MeshDialect::FashObj);
  EXPECT_EQ(f.mesh.num_vertices(), 6);
  EXPECT_EQ(f.mesh.num_faces(), 2);
  for (const Color3& c : f.mesh.colors)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(c[k], 1.0f) << "FASH colours default to white";
  // Two ce lines: colour pins at level 1 (the tool's level 0 is after its ternary step).
  int pins = 0;
  for (const auto& [key, e] : f.edits.vertices) {
    EXPECT_EQ(key.first, 1);
    pins += e.color_mode == ColorEditMode::Pin;
  }
  EXPECT_EQ(pins, 2);
  for (const auto& s : w) EXPECT_NE(s.find("fash_square.obj"), std::string::npos) << s;
}

TEST(FashObj, MalformedLinesAreNamed) {
  const std::string good = "v 0 0\nv 1 0\nv 1 1\nv 0 1\nf 1 2 3 4\n";
  EXPECT_NO_THROW(parse_fash_obj(good, "g.obj"));
  EXPECT_NE(error_of([&] { parse_fash_obj(good + "f 1 2 9\n", "g.obj"); }).find("g.obj:6"), std::string::npos);
  EXPECT_NE(error_of([&] { parse_fash_obj("v 0 zero\n" + good, "g.obj"); }).find("g.obj:1"), std::string::npos);
  EXPECT_NE(error_of([&] { parse_fash_obj(good + "ce 0 1 0.5\n", "g.obj"); }).find("g.obj:6"), std::string::npos);
  // A colour edit on a halfedge the level does not have: reported per line.
  Warnings w;
  EXPECT_NO_THROW(parse_fash_obj(good + "ce 0 100000 1 0 0\n", "g.obj", &w));
  bool named = false;
  for (const auto& s : w) named = named || s.find("g.obj:6") != std::string::npos;
  EXPECT_TRUE(named);
}

TEST(FashObj, EditsThatNeedTooDeepARefinementAreRefusedUpFront) {
  const std::string quad = "v 0 0\nv 1 0\nv 1 1\nv 0 1\nf 1 2 3 4\n";
  // level 3 on one quad: 36 faces at our level 1, 2304 at level 4: read
  EXPECT_NO_THROW(parse_fash_obj(quad + "ce 3 0 1 0 0\n", "g.obj"));
  // level 9 (our 10: 36 * 4^9 = 9.4 million faces): refused at once, naming the line
  const std::string m = error_of([&] { parse_fash_obj(quad + "ce 1 0 1 0 0\nce 9 4 0 0 1\n", "g.obj"); });
  EXPECT_NE(m.find("g.obj:7"), std::string::npos) << m;
  EXPECT_NE(m.find("at level 9"), std::string::npos) << m;
  EXPECT_NE(m.find("at most 262144"), std::string::npos) << m;
}

// --- Layers ------------------------------------------------------------------
TEST(Layers, LaterLayersCoverEarlierOnesAndSvgClipsToTheShape) {
  // The 2x2 gradient drawn in a circle: outside it the canvas is transparent.
  std::string svg;
  {
    std::ifstream in(data("inkscape_2x2.svg"));
    svg.assign(std::istreambuf_iterator<char>(in), {});
  }
  svg.replace(svg.find("<rect"), svg.find("/>", svg.find("<rect")) + 2 - svg.find("<rect"),
              "<circle cx=\"60\" cy=\"60\" r=\"40\" style=\"fill:url(#m)\"/>");
  const std::string path = ::testing::TempDir() + "/circle.svg";
  {
    std::ofstream out(path);
    out << svg;
  }
  const LayeredPicture pic = read_layers({path});
  ASSERT_EQ(pic.layers.size(), 1u);
  ASSERT_TRUE(pic.page);
  RenderOptions ro;
  ro.width = 120;
  ro.height = 120;
  ro.view = *pic.page;
  const Image img = render_layers(pic, ro);
  ASSERT_EQ(img.width, 120);
  EXPECT_LT(img.at(5, 5)[3], 0.01f) << "outside the circle";
  EXPECT_GT(img.at(60, 60)[3], 0.99f) << "inside the circle";
  // The centre vertex is white.
  EXPECT_GT(img.at(60, 60)[0], 0.9f);
}

// --- Round trip: our export read back ----------------------------------------
TEST(SvgRoundTrip, ExportedPatchCornersAndColorsComeBack) {
  // A mesh with an n-gon and an extraordinary vertex, exported as SVG mesh
  // gradients (one per grid of patches, svg_mesh_grids) and imported again:
  // every imported mesh is one grid, its corners the patch corners (bit for
  // bit with exact decimals, within 1/512 page pixel by default), its
  // colours the corner colours to 8 bits.
  const Mesh mesh = read_mesh(std::string(SURF2D_SOURCE_DIR) + "/examples/fan12.gmesh.json");
  const VectorSurface surface = build_vector_surface(mesh, Edits{}, RefineOptions{}, VectorExportOptions{});
  const VectorPage page = make_page(default_view(mesh), 200);
  const double units_per_px = (page.view.x1 - page.view.x0) / 200;
  const std::vector<SvgMeshGrid> grids = svg_mesh_grids(surface);
  ASSERT_LT(grids.size(), surface.faces.size() / 10) << "faces are grouped into grids";
  for (const int decimals : {kSvgExactDecimals, kSvgAutoDecimals}) {
    SCOPED_TRACE(decimals == kSvgExactDecimals ? "exact decimals" : "auto decimals");
    const double tol = decimals == kSvgExactDecimals ? 0.0 : units_per_px / 512;
    SvgExportOptions no_skirts;
    no_skirts.skirt_px = 0;
    no_skirts.decimals = decimals;
    const std::string text = format_svg(surface, page, no_skirts);
    const SvgMeshImport back = import_svg_meshes(svg::parse_svg(text, "roundtrip.svg"));
    ASSERT_EQ(back.meshes.size(), grids.size());
    EXPECT_NEAR(back.page.x0, page.view.x0, 0);
    EXPECT_NEAR(back.width, page.width_pt / kPointsPerUnit, 1e-9);
    long long checked = 0;
    for (size_t g = 0; g < grids.size(); ++g) {
      const SvgMeshGrid& G = grids[g];
      const Mesh& m = back.meshes[g].mesh;
      EXPECT_EQ(back.meshes[g].gradient, "m" + std::to_string(g));
      EXPECT_EQ(m.num_faces(), G.cols * G.rows);
      for (size_t cell = 0; cell < G.patch.size(); ++cell) {
        const long long p = G.patch[cell];
        static constexpr int cr[4] = {0, 0, 3, 3}, cc[4] = {0, 3, 3, 0};
        for (int k = 0; k < 4; ++k) {
          const Vec2 q = surface.patches.point(p, cr[k], cc[k]);
          int v = -1;
          for (int w = 0; w < m.num_vertices() && v < 0; ++w)
            if (std::fabs(m.positions[w].x - q.x) <= tol && std::fabs(m.positions[w].y - q.y) <= tol) v = w;
          ASSERT_GE(v, 0) << "grid " << g << " patch " << p << " corner " << k << " not found";
          for (int ch = 0; ch < 3; ++ch)
            EXPECT_NEAR(m.colors[v][ch], surface.patches.rgb[12 * p + 3 * k + ch], 0.5 / 255 + 1e-6);
          ++checked;
        }
      }
    }
    EXPECT_EQ(checked, 4 * surface.patches.size());
  }
}

TEST(SvgGrids, EveryPatchOnceAndNeighboursShareTheirSidesBitForBit) {
  // svg_mesh_grids: each patch in exactly one grid; in every grid the right
  // side of a cell is the left side of the next one (reversed) and its bottom
  // the top of the one below, bit for bit, through the cells' turns; a
  // regular quad grid is one grid; the SVG has one <meshgradient> per grid
  // and one per outline loop (the skirts), and is smaller than one per face.
  auto turned = [](const TensorPatches& t, long long p, int turn, int R, int C) {
    switch (turn) {
      case 1: return t.point(p, C, 3 - R);
      case 2: return t.point(p, 3 - R, 3 - C);
      case 3: return t.point(p, 3 - C, R);
      default: return t.point(p, R, C);
    }
  };
  for (const std::string name : {"grid", "fan12", "annulus", "flower", "creases", "decagon"}) {
    SCOPED_TRACE(name);
    const Mesh mesh = read_mesh(std::string(SURF2D_SOURCE_DIR) + "/examples/" + name + ".gmesh.json");
    const VectorSurface s = build_vector_surface(mesh, Edits{}, RefineOptions{}, VectorExportOptions{});
    const std::vector<SvgMeshGrid> grids = svg_mesh_grids(s);
    std::vector<int> seen(s.patches.size(), 0);
    long long shared_sides = 0;
    for (const SvgMeshGrid& G : grids) {
      ASSERT_EQ(G.patch.size(), static_cast<size_t>(G.cols) * G.rows);
      ASSERT_EQ(G.turn.size(), G.patch.size());
      for (int j = 0; j < G.rows; ++j)
        for (int i = 0; i < G.cols; ++i) {
          const size_t a = static_cast<size_t>(j) * G.cols + i;
          ASSERT_GE(G.patch[a], 0);
          ASSERT_LT(G.patch[a], s.patches.size());
          ++seen[G.patch[a]];
          for (int k = 0; k < 4; ++k) {
            if (i + 1 < G.cols) {  // right side (R = k, C = 3) == next cell's left side (R = k, C = 0)
              const Vec2 u = turned(s.patches, G.patch[a], G.turn[a], k, 3);
              const Vec2 w = turned(s.patches, G.patch[a + 1], G.turn[a + 1], k, 0);
              ASSERT_TRUE(u.x == w.x && u.y == w.y) << "cells (" << i << ", " << j << ") and right";
            }
            if (j + 1 < G.rows) {
              const Vec2 u = turned(s.patches, G.patch[a], G.turn[a], 3, k);
              const Vec2 w = turned(s.patches, G.patch[a + G.cols], G.turn[a + G.cols], 0, k);
              ASSERT_TRUE(u.x == w.x && u.y == w.y) << "cells (" << i << ", " << j << ") and below";
            }
          }
          // Corner colours agree across shared corners, too.
          if (i + 1 < G.cols) {
            const int t0 = G.turn[a], t1 = G.turn[a + 1];
            for (int ch = 0; ch < 3; ++ch) {
              EXPECT_EQ(s.patches.rgb[12 * G.patch[a] + 3 * ((1 + t0) % 4) + ch],
                        s.patches.rgb[12 * G.patch[a + 1] + 3 * ((0 + t1) % 4) + ch]);
              EXPECT_EQ(s.patches.rgb[12 * G.patch[a] + 3 * ((2 + t0) % 4) + ch],
                        s.patches.rgb[12 * G.patch[a + 1] + 3 * ((3 + t1) % 4) + ch]);
            }
          }
          shared_sides += (i + 1 < G.cols) + (j + 1 < G.rows);
        }
    }
    for (long long p = 0; p < s.patches.size(); ++p) ASSERT_EQ(seen[p], 1) << "patch " << p;
    EXPECT_LT(grids.size(), s.faces.size() / 4) << "faces are grouped";
    EXPECT_GT(shared_sides, s.patches.size()) << "most patches share sides inside grids";
    if (name == "grid") EXPECT_EQ(grids.size(), 1u) << "a regular quad grid is one mesh gradient";
    const VectorPage page = make_page(default_view(mesh), 320);
    const std::string text = format_svg(s, page);
    size_t meshes = 0;
    for (size_t at = text.find("<meshgradient"); at != std::string::npos; at = text.find("<meshgradient", at + 1))
      ++meshes;
    EXPECT_EQ(meshes, grids.size() + s.outline.size()) << "one per grid and one skirt row per outline loop";
  }
  // A 50 x 50 jittered grid with colours: one grid, whatever the split counts.
  const Mesh jittered = test::jittered_grid(50, 50, 500, 500, 3);
  const VectorSurface js = build_vector_surface(jittered, Edits{}, RefineOptions{}, VectorExportOptions{});
  EXPECT_GT(js.report.max_split, 1);
  EXPECT_EQ(svg_mesh_grids(js).size(), 1u);
}
