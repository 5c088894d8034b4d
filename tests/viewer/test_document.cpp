// The viewer's document: every edit undoable, undo/redo restore the
// evaluation bit for bit, the dirty flag follows saves, drags are one step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "edits/mesh_file.h"
#include "halfedge/corners.h"
#include "halfedge/io.h"
#include "offset/control_mesh.h"
#include "viewer/camera.h"
#include "viewer/document.h"
#include "viewer/script.h"
#include "viewer/shading_viewer.h"

namespace surf2d::viewer {
namespace {

const std::filesystem::path kGrid = std::filesystem::path(SURF2D_SOURCE_DIR) / "examples" / "grid.gmesh.json";

std::filesystem::path temp_path(const std::string& name) {
  const auto dir = std::filesystem::path(SURF2D_BINARY_DIR) / "test_viewer_tmp";
  std::filesystem::create_directories(dir);
  return dir / name;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

bool same_result(const Document& d, const RefinedMesh& r) {
  const RefinedMesh now = d.eval().result();
  return same_bits(now.positions, r.positions) && same_bits(now.colors, r.colors);
}

Document open_grid() {
  Document d;
  RefineOptions o;
  o.levels = 3;
  o.limit = true;
  d.set_options(o);
  d.open(kGrid);
  return d;
}

TEST(Document, UndoRedoRestoreTheEvaluationExactly) {
  Document d = open_grid();
  const RefinedMesh r0 = d.eval().result();
  d.move_vertex(2, 40, {3, -1});
  const RefinedMesh r1 = d.eval().result();
  d.set_color(1, 7, {1, 0, 0}, ColorEditMode::Pin);
  const RefinedMesh r2 = d.eval().result();
  d.set_weight(12, 7, 1.0);
  const RefinedMesh r3 = d.eval().result();
  EXPECT_EQ(d.history().size(), 3u);
  EXPECT_FALSE(same_result(d, r2));
  d.undo();
  EXPECT_TRUE(same_result(d, r2));
  EXPECT_EQ(d.control().weight(12, 7), 0.3);
  d.undo();
  EXPECT_TRUE(same_result(d, r1));
  d.undo();
  EXPECT_TRUE(same_result(d, r0));
  EXPECT_TRUE(d.edits().empty());
  EXPECT_FALSE(d.can_undo());
  d.redo();
  d.redo();
  d.redo();
  EXPECT_TRUE(same_result(d, r3));
  EXPECT_EQ(d.control().weight(12, 7), 1.0);
  EXPECT_FALSE(d.can_redo());
  // A new edit clears the redo stack.
  d.undo();
  d.move_vertex(0, 0, {1, 1});
  EXPECT_FALSE(d.can_redo());
}

TEST(Document, DirtyFollowsSavesAndUndo) {
  Document d = open_grid();
  EXPECT_FALSE(d.dirty());
  d.move_vertex(1, 3, {1, 0});
  EXPECT_TRUE(d.dirty());
  const auto path = temp_path("doc.gmesh.json");
  d.save_as(path);
  EXPECT_FALSE(d.dirty());
  EXPECT_EQ(d.path(), path);
  d.undo();
  EXPECT_TRUE(d.dirty());  // differs from the saved file
  d.redo();
  EXPECT_FALSE(d.dirty());
  // The saved file holds the edit.
  const MeshWithEdits back = read_mesh_with_edits(path);
  ASSERT_NE(back.edits.find(1, 3), nullptr);
  EXPECT_EQ(back.edits.find(1, 3)->move, (Vec2{1, 0}));
}

TEST(Document, ADragIsOneUndoStep) {
  Document d = open_grid();
  const RefinedMesh r0 = d.eval().result();
  d.begin_drag();
  d.drag_move(2, 30, {1, 0});
  d.drag_move(2, 30, {2, 1});
  d.drag_move(2, 30, {4, 2});
  d.end_drag("drag");
  ASSERT_EQ(d.history().size(), 1u);
  EXPECT_EQ(d.edits().get(2, 30).move, (Vec2{4, 2}));
  d.undo();
  EXPECT_TRUE(same_result(d, r0));
  EXPECT_TRUE(d.edits().empty());
}

TEST(Document, WeightDragIsClamped) {
  Document d = open_grid();
  // d(13 -> 12) = 0.4 in grid.gmesh.json: d(12 -> 13) is clamped to 1.6.
  d.begin_drag();
  d.drag_weight(12, 13, 1.95);
  d.end_drag("weight");
  EXPECT_DOUBLE_EQ(d.control().weight(12, 13), 1.6);
  d.begin_drag();
  d.drag_weight(12, 13, -3);
  d.end_drag("weight");
  EXPECT_DOUBLE_EQ(d.control().weight(12, 13), 0.0);
  EXPECT_EQ(d.history().size(), 2u);
  d.undo();
  d.undo();
  EXPECT_DOUBLE_EQ(d.control().weight(12, 13), 1.2);
  // The checked setter refuses instead.
  EXPECT_THROW(d.set_weight(12, 13, 1.7), ArgumentError);
}

// Corner sharpness from the viewer: one undo step each, undo/redo restore
// the evaluation bit for bit, the outline marking is halfedge's, the file
// keeps the corners, and bad corners change nothing.
TEST(Document, CornersAreUndoableAndSaved) {
  Document d = open_grid();
  const RefinedMesh r0 = d.eval().result();
  ASSERT_TRUE(d.control().corners.empty());
  d.set_corner(1, kInfiniteSharpness);  // on the outline, of valence 3
  const RefinedMesh r1 = d.eval().result();
  EXPECT_FALSE(same_result(d, r0));
  d.set_corner(5, 1.5);
  EXPECT_EQ(d.control().vertex_sharpness(5), 1.5);
  const RefinedMesh r2 = d.eval().result();
  // The outline as `--corners 135` marks it.
  Mesh probe = d.control();
  const int expected = mark_boundary_corners(probe, 135);
  ASSERT_GT(expected, 0);
  EXPECT_EQ(d.mark_boundary_corners(135), expected);
  EXPECT_EQ(d.control().corners, probe.corners);
  EXPECT_EQ(d.history().size(), 3u);
  EXPECT_EQ(d.mark_boundary_corners(135), 0);  // nothing new: nothing recorded
  EXPECT_EQ(d.history().size(), 3u);
  d.undo();
  EXPECT_TRUE(same_result(d, r2));
  d.undo();
  EXPECT_TRUE(same_result(d, r1));
  d.undo();
  EXPECT_TRUE(same_result(d, r0));
  EXPECT_TRUE(d.control().corners.empty());
  d.redo();
  d.redo();
  EXPECT_TRUE(same_result(d, r2));
  // Removing a corner (0) is an edit too; a later move stays local and exact.
  d.set_corner(5, 0);
  EXPECT_EQ(d.control().corners.count(5), 0u);
  d.move_vertex(1, 9, {0.5, 0.25});
  const EditEvaluator fresh(d.control(), d.edits(), d.options());
  EXPECT_TRUE(same_bits(d.eval().result_positions(), fresh.result_positions()));
  EXPECT_TRUE(same_bits(d.eval().result_colors(), fresh.result_colors()));
  // Bad corners: nothing recorded, nothing changed.
  const size_t steps = d.history().size();
  EXPECT_THROW(d.set_corner(d.control().num_vertices(), 1), ArgumentError);
  EXPECT_THROW(d.set_corner(0, -1), ArgumentError);
  EXPECT_THROW(d.mark_boundary_corners(400), ArgumentError);
  EXPECT_EQ(d.history().size(), steps);
  // Saved with the corners.
  const auto path = temp_path("corners.gmesh.json");
  d.save_as(path);
  const MeshWithEdits back = read_mesh_with_edits(path);
  EXPECT_EQ(back.mesh.corners, d.control().corners);
  EXPECT_TRUE(std::isinf(back.mesh.vertex_sharpness(1)));
  EXPECT_EQ(back.mesh.corners.size(), 1u);  // the marking was undone, vertex 5's corner removed
}

TEST(Document, FailedOpenKeepsTheDocument) {
  Document d = open_grid();
  d.move_vertex(0, 1, {1, 1});
  const auto bad = temp_path("corrupt.gmesh.json");
  {
    std::ofstream out(bad);
    out << "{\"format\": \"surf2d-gradient-mesh\", \"vertices\": [";
  }
  EXPECT_THROW(d.open(bad), ParseError);
  EXPECT_EQ(d.path(), kGrid);
  EXPECT_EQ(d.edits().size(), 1);
  EXPECT_TRUE(d.dirty());
}

TEST(Document, EditsOnMissingTargetsAreRefused) {
  Document d = open_grid();
  EXPECT_THROW(d.move_vertex(2, 1000000, {1, 1}), ArgumentError);
  EXPECT_THROW(d.move_vertex(4, 0, {1, 1}), ArgumentError);
  EXPECT_TRUE(d.history().empty());
}

TEST(Camera, ZoomKeepsThePointUnderTheCursor) {
  Camera c;
  c.resize(800, 600);
  c.fit(View{0, 0, 400, 400});
  const Vec2 s{123, 456};
  const Vec2 p = c.to_mesh(s);
  c.zoom_about(s, 2.5);
  const Vec2 q = c.to_mesh(s);
  EXPECT_NEAR(p.x, q.x, 1e-9);
  EXPECT_NEAR(p.y, q.y, 1e-9);
  EXPECT_NEAR(c.units_per_pixel(), 400.0 / 600 / 2.5, 1e-12);
  const Vec2 before = c.to_screen({100, 100});
  c.pan({10, -5});
  const Vec2 after = c.to_screen({100, 100});
  EXPECT_NEAR(after.x - before.x, 10, 1e-9);
  EXPECT_NEAR(after.y - before.y, -5, 1e-9);
}

TEST(Script, MalformedScriptsAreRejected) {
  EXPECT_THROW(parse_script("{}", "s.json"), ParseError);
  EXPECT_THROW(parse_script("[{\"action\": \"explode\"}]", "s.json"), ParseError);
  EXPECT_THROW(parse_script("[{\"action\": \"move\", \"delta\": [1, 2], \"extra\": 1}]", "s.json"), ParseError);
  EXPECT_THROW(parse_script("[{\"action\": \"move\"", "s.json"), ParseError);
  const auto ok = parse_script(R"([{"action": "open", "path": "x"}, {"action": "quit"}])", "s.json");
  ASSERT_EQ(ok.size(), 2u);
  EXPECT_EQ(ok[1].name, "quit");
  try {
    parse_script("[{\"action\": \"quit\"}, {\"action\": \"nope\"}]", "s.json");
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("action 1"), std::string::npos) << e.what();
  }
}

TEST(Document, OpensControlMeshesColoredByHeightAndNamesOtherKinds) {
  // `surf2d offset`'s control meshes: one quad, heights 0 (left) and 8 (right)
  const auto cm = temp_path("heights.gmesh.json");
  {
    std::ofstream out(cm);
    out << R"({"format": "surf2d-control-meshes", "version": 1, "meshes": [
      {"name": "q", "vertices": [[0, 0, 0], [4, 0, 8], [4, 2, 8], [0, 2, 0]], "faces": [[0, 1, 2, 3]]}]})";
  }
  Document d;
  Warnings w;
  d.open(cm, &w);
  ASSERT_TRUE(d.loaded());
  ASSERT_EQ(d.control().num_vertices(), 4);
  EXPECT_EQ(d.control().colors[0], offset::height_color(0));
  EXPECT_EQ(d.control().colors[1], offset::height_color(1));
  EXPECT_NE(d.path(), cm) << "a save must never replace the control meshes";
  EXPECT_EQ(d.path().filename().string(), "heights.gmesh.heights.gmesh.json");
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w.back().find("coloured by height from 0 (dark violet) to 8 (yellow)"), std::string::npos) << w.back();
  // a drawing is named, with the command that takes it; the document stays
  const auto drawing = std::filesystem::path(SURF2D_SOURCE_DIR) / "examples" / "curves" / "minimal.json";
  try {
    d.open(drawing);
    FAIL() << "a drawing opened as a mesh";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a surf2d drawing"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("surf2d offset"), std::string::npos) << e.what();
  }
  EXPECT_EQ(d.control().num_vertices(), 4);
}

#ifdef SURF2D_VIEWER_HAVE_INTERCHANGE
TEST(Document, OpensTheResearchToolsDialectsAndSvgMeshGradientsSavingBesideThem) {
  const auto data = std::filesystem::path(SURF2D_SOURCE_DIR) / "tests" / "interchange" / "data";
  const struct {
    const char* file;
    int vertices;  // of the control mesh, counted in the file
    const char* kind;
  } cases[] = {{"lieng_v3_grid.off", 9, "OFF dialect of the Lieng et al. 2017 tool"},
               {"fash_square.obj", 6, "OBJ dialect of the FASH tool"},
               {"features.svg", 6, "an SVG file with mesh gradients"}};
  for (const auto& c : cases) {
    Document d;
    Warnings w;
    d.open(data / c.file, &w);
    ASSERT_TRUE(d.loaded()) << c.file;
    EXPECT_EQ(d.control().num_vertices(), c.vertices) << c.file;
    EXPECT_EQ(d.path().extension(), ".json") << c.file;
    EXPECT_NE(d.path(), data / c.file) << "a save must never replace " << c.file;
    ASSERT_FALSE(w.empty()) << c.file;
    EXPECT_NE(w.back().find(c.kind), std::string::npos) << w.back();
    EXPECT_NE(w.back().find("saving writes"), std::string::npos) << w.back();
  }
  {
    // Saving an SVG's mesh keeps its page (issue 13: a mesh brought in from
    // Inkscape goes back on the page it came from); a save of what was read keeps it again.
    Document d;
    d.open(data / "features.svg");
    const auto saved = std::filesystem::path(SURF2D_BINARY_DIR) / "test_document_page.gmesh.json";
    d.save_as(saved);
    const MeshWithEdits back = read_mesh_with_edits(saved);
    ASSERT_TRUE(back.page.has_value());
    EXPECT_EQ(back.page->x1, 200);
    EXPECT_EQ(back.page->y1, 100);
    EXPECT_EQ(back.page->width_px, 200);
    Document again;
    again.open(saved);
    const auto twice = std::filesystem::path(SURF2D_BINARY_DIR) / "test_document_page2.gmesh.json";
    again.save_as(twice);
    EXPECT_TRUE(read_mesh_with_edits(twice).page.has_value());
    std::filesystem::remove(saved);
    std::filesystem::remove(twice);
  }
  EXPECT_FALSE(is_shading_drawing((data / "features.svg").string())) << "a mesh gradient opens as a mesh";
  EXPECT_TRUE(is_shading_drawing(
      (std::filesystem::path(SURF2D_SOURCE_DIR) / "tests" / "shading" / "data" / "inkscape_cartoon.svg").string()));
}
#endif

TEST(Script, AMeshGivenAsTheScriptIsNamed) {
  try {
    read_script(kGrid);
    FAIL() << "a mesh read as a script";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a surf2d gradient mesh, not a viewer script"), std::string::npos)
        << e.what();
  }
}

TEST(Script, EveryActionOfTheTableIsParsedAndDocumented) {
  // One table (script_actions.cpp) gives the parser its language: every
  // action and every field it lists is accepted, and docs/edits.md names
  // them all for users.
  std::ifstream in(std::string(SURF2D_SOURCE_DIR) + "/docs/edits.md");
  ASSERT_TRUE(in) << "docs/edits.md";
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto& specs = script_action_specs();
  ASSERT_FALSE(specs.empty());
  std::vector<std::string> names;
  for (const ScriptActionSpec& a : specs) {
    names.push_back(a.name);
    nlohmann::json action{{"action", a.name}};
    for (const std::string& f : a.fields) action[f] = 0;  // field types are checked when the action runs
    EXPECT_NO_THROW(parse_script(nlohmann::json::array({action}).dump(), "s.json")) << a.name;
    EXPECT_NE(doc.find("`" + a.name + "`"), std::string::npos) << "docs/edits.md does not describe " << a.name;
    for (const std::string& f : a.fields)
      EXPECT_NE(doc.find("`" + f + "`"), std::string::npos) << "docs/edits.md: " << a.name << "'s field " << f;
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end()) << "an action is listed twice";
  EXPECT_EQ(script_action_names(), names);
}

}  // namespace
}  // namespace surf2d::viewer
