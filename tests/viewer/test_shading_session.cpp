// The viewer's shading mode without OpenGL (viewer/shading_session.h):
// attribute edits are local and equal a fresh render, moves mesh again,
// undo/redo restore the same bits, merged slider steps, refusals leave the
// drawing unchanged, picking, the overlay, saves (never over an SVG).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.h"
#include "gradmesh/image.h"
#include "shading/drawing.h"
#include "shading/scene.h"
#include "photo/io.h"
#include "viewer/shading_session.h"

namespace surf2d::viewer {
namespace {

namespace fs = std::filesystem;

const char* kDrawing = R"({"domain": [0, 0, 200, 160], "background": "#d0d8e0",
  "curves": [
    {"name": "ball", "closed": true, "points": [[60,40],[140,40],[150,110],[100,140],[50,110]], "extent": 18, "height": 30},
    {"name": "stroke", "points": [[20,158],[100,143],[180,158]], "extent": 8, "height": -20}],
  "regions": [{"name": "ball", "fill": "#c04030", "boundary": "ball"}]})";

struct Temp {
  fs::path dir;
  Temp() {
    dir = fs::temp_directory_path() / ("surf2d_shading_session_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  ~Temp() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

fs::path write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

const View kView{0, 0, 200, 160};

std::unique_ptr<ShadingSession> open_session(const fs::path& p) {
  auto s = std::make_unique<ShadingSession>();
  s->open(p);
  s->set_view(kView, 200, 160);
  s->render();
  return s;
}

/// A fresh Scene of the session's current drawing, same view and size.
std::vector<float> fresh(const ShadingSession& s) {
  shading::Scene scene(s.drawing());
  scene.set_view(kView, 200, 160);
  return scene.render().pixels;
}

TEST(ShadingSession, AttributeEditIsLocalAndEqualsAFreshRender) {
  Temp t;
  auto s = open_session(write(t.dir / "d.json", kDrawing));
  const std::vector<float> before = s->render().pixels;
  s->select({0, 1, -1, -1});  // the stroke, both sides, every point
  AttributeChange c;
  c.height = -35;
  c.alpha2 = 0.7;
  s->change_attributes(c);
  const std::vector<float> after = s->render().pixels;
  EXPECT_FALSE(s->last_update().remeshed);
  EXPECT_GT(s->last_update().surfaces_updated, 0);
  EXPECT_LT(s->last_update().surfaces_updated, s->last_update().surfaces_total);
  // only the stroke's neighbourhood was composed again
  const shading::Window& w = s->last_update().recomposed;
  EXPECT_LT(static_cast<double>(w.width) * w.height, 0.6 * 200 * 160);
  EXPECT_NE(after, before);
  EXPECT_EQ(after, fresh(*s));
  EXPECT_TRUE(s->dirty());
  // undo restores the very bits, locally; redo the edited ones
  ASSERT_TRUE(s->undo());
  EXPECT_EQ(s->render().pixels, before);
  EXPECT_FALSE(s->last_update().remeshed);
  EXPECT_FALSE(s->dirty());
  ASSERT_TRUE(s->redo());
  EXPECT_EQ(s->render().pixels, after);
  EXPECT_FALSE(s->can_redo());
}

TEST(ShadingSession, OnePointOneSide) {
  Temp t;
  auto s = open_session(write(t.dir / "d.json", kDrawing));
  s->select({0, 0, 2, 0});  // ball, point 2, left side
  AttributeChange c;
  c.height = 5;
  s->change_attributes(c);
  const auto& curve = s->drawing().layers[0].curves.curves[0];
  EXPECT_DOUBLE_EQ(curve.attributes[0][2].height, 5);
  EXPECT_DOUBLE_EQ(curve.attributes[1][2].height, 30);
  EXPECT_DOUBLE_EQ(curve.attributes[0][1].height, 30);
  EXPECT_EQ(s->render().pixels, fresh(*s));
}

TEST(ShadingSession, ExtentChangeAndMoveMeshAgain) {
  Temp t;
  auto s = open_session(write(t.dir / "d.json", kDrawing));
  const std::vector<float> original = s->render().pixels;
  s->select({0, 0, -1, -1});
  AttributeChange c;
  c.extent = 10;
  s->change_attributes(c);
  s->render();
  EXPECT_TRUE(s->last_update().remeshed);
  EXPECT_EQ(s->render().pixels, fresh(*s));
  s->select({0, 0, 1, -1});
  s->move_point(1, {145, 30});
  const std::vector<float> moved = s->render().pixels;
  EXPECT_TRUE(s->last_update().remeshed);
  EXPECT_EQ(s->drawing().layers[0].curves.curves[0].curve.points[1], (Vec2{145, 30}));
  EXPECT_EQ(moved, fresh(*s));
  ASSERT_TRUE(s->undo());
  ASSERT_TRUE(s->undo());
  EXPECT_EQ(s->render().pixels, original);
  EXPECT_FALSE(s->can_undo());
}

TEST(ShadingSession, MergedStepsAreOneUndo) {
  Temp t;
  auto s = open_session(write(t.dir / "d.json", kDrawing));
  s->select({0, 1, -1, -1});
  for (double h : {-22.0, -25.0, -28.0}) {
    AttributeChange c;
    c.height = h;
    s->change_attributes(c, /*merge=*/h != -22.0);
  }
  EXPECT_DOUBLE_EQ(s->selected_attributes().height, -28);
  ASSERT_TRUE(s->undo());
  EXPECT_DOUBLE_EQ(s->selected_attributes().height, -20);
  EXPECT_FALSE(s->can_undo());
}

TEST(ShadingSession, RefusalsChangeNothing) {
  Temp t;
  auto s = open_session(write(t.dir / "d.json", kDrawing));
  const std::string before = shading::to_json(s->drawing());
  s->select({0, 1, -1, -1});
  AttributeChange bad;
  bad.alpha2 = 2;
  try {
    s->change_attributes(bad);
    FAIL() << "alpha2 = 2 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("alpha2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("curves[1] 'stroke'"), std::string::npos) << e.what();
  }
  // a move that makes the stroke cross the ball is refused (validate names the crossing)
  s->select({0, 1, 1, -1});
  EXPECT_THROW(s->move_point(1, {100, 60}), InputError);
  EXPECT_EQ(shading::to_json(s->drawing()), before);
  EXPECT_FALSE(s->can_undo());
  EXPECT_FALSE(s->dirty());
  EXPECT_THROW(s->select({0, 7, -1, -1}), ArgumentError);
  EXPECT_THROW(s->select({3, 0, -1, -1}), ArgumentError);
}

TEST(ShadingSession, Picking) {
  Temp t;
  auto s = open_session(write(t.dir / "d.json", kDrawing));
  EXPECT_EQ(s->pick({141, 41}, 3), (ShadingSelection{0, 0, 1, -1}));
  // on the stroke's drawn line: its middle is at (100, 148), 5 below its control point (100, 143)
  const ShadingSelection on_line = s->pick({100, 148}, 3);
  EXPECT_EQ(on_line.curve, 1);
  EXPECT_EQ(on_line.point, -1);
  EXPECT_FALSE(s->pick({5, 5}, 3).any());
}

TEST(ShadingSession, OverlayShowsMeshesAndFalloff) {
  Temp t;
  auto s = open_session(write(t.dir / "d.json", kDrawing));
  ShadingOverlayFlags f;
  f.curves = f.points = false;
  EXPECT_TRUE(s->overlay(f, 1).line_points.empty());
  f.meshes = true;
  const size_t mesh_lines = s->overlay(f, 1).line_points.size();
  EXPECT_GT(mesh_lines, 100u);
  f.meshes = false;
  f.falloff = true;
  const Overlay fall = s->overlay(f, 1);
  EXPECT_GT(fall.line_points.size(), 20u);
  // every P_{i,3} lies between the curve and the extent (at most 18 from the ball's points' hull)
  for (const Vec2& p : fall.line_points) {
    EXPECT_GT(p.x, 60 - 18 - 30 - 1);
    EXPECT_LT(p.x, 200);
  }
  f = {};
  const Overlay o = s->overlay(f, 1);
  EXPECT_EQ(o.points.size(), 8u);  // 5 + 3 control points
  EXPECT_EQ(o.line_points.size(), o.line_colors.size());
}

TEST(ShadingSession, SavesAtomicallyAndNeverOverAnSvg) {
  Temp t;
  const fs::path p = write(t.dir / "d.json", kDrawing);
  auto s = open_session(p);
  s->select({0, 1, -1, -1});
  AttributeChange c;
  c.height = -33;
  s->change_attributes(c);
  EXPECT_TRUE(s->dirty());
  s->save();
  EXPECT_FALSE(s->dirty());
  const shading::ShadingDrawing back = shading::read_drawing(p);
  EXPECT_EQ(shading::to_json(back), shading::to_json(s->drawing()));
  EXPECT_DOUBLE_EQ(back.layers[0].curves.curves[1].attributes[0][0].height, -33);
  // undo after the save: dirty again
  ASSERT_TRUE(s->undo());
  EXPECT_TRUE(s->dirty());
  EXPECT_THROW(s->save((t.dir / "out.svg").string()), ArgumentError);
  EXPECT_FALSE(fs::exists(t.dir / "out.svg"));
}

TEST(ShadingSession, SvgOpensAndSavesBesideIt) {
  Temp t;
  const fs::path p = write(t.dir / "art.svg", R"(<svg xmlns="http://www.w3.org/2000/svg" width="120" height="100">
    <circle cx="60" cy="50" r="30" fill="#3366aa" data-surf2d='{"extent": 12, "height": 25}'/></svg>)");
  ShadingSession s;
  s.open(p);
  EXPECT_EQ(s.default_save_path(), (t.dir / "art.json").string());
  s.save();
  EXPECT_TRUE(fs::exists(t.dir / "art.json"));
  const std::string svg_text = [&] {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }();
  EXPECT_NE(svg_text.find("circle"), std::string::npos);  // the SVG is untouched
  EXPECT_EQ(shading::read_drawing(t.dir / "art.json").layers.size(), s.drawing().layers.size());
}

TEST(ShadingSession, BadFileLeavesTheSessionAsItWas) {
  Temp t;
  auto s = open_session(write(t.dir / "d.json", kDrawing));
  const std::string before = shading::to_json(s->drawing());
  EXPECT_THROW(s->open(write(t.dir / "bad.json", R"({"curves": [[[0,0],[10,10]], [[0,10],[10,0]]]})")), InputError);
  EXPECT_EQ(shading::to_json(s->drawing()), before);
  EXPECT_EQ(s->path(), (t.dir / "d.json").string());
}

}  // namespace
}  // namespace surf2d::viewer

namespace surf2d::viewer {
namespace {

// ---- structure and style edits (issue 12: regions, layers, curves, points) --

TEST(ShadingSession, RegionFillRecomposesWithoutMeshingAndUndoesToTheSameBits) {
  Temp t;
  auto s = open_session(write(t.dir / "d.json", kDrawing));
  const std::vector<float> original = s->render().pixels;
  s->set_region_fill(0, 0, Color3{0.1f, 0.6f, 0.2f}, 0.8);
  const std::vector<float> green = s->render().pixels;
  EXPECT_FALSE(s->last_update().remeshed);
  EXPECT_NE(green, original);
  EXPECT_EQ(green, fresh(*s));
  // a pixel of the page far from the ball keeps its bits; the ball's centre turned green
  const auto at = [](const std::vector<float>& px, int x, int y, int c) { return px[(static_cast<size_t>(y) * 200 + x) * 4 + c]; };
  for (int c = 0; c < 4; ++c) EXPECT_EQ(at(green, 5, 5, c), at(original, 5, 5, c));
  EXPECT_GT(at(green, 100, 90, 1), at(original, 100, 90, 1) + 0.1f);
  // dragging the picker: one undo step back to the very original bits
  s->set_region_fill(0, 0, Color3{0.1f, 0.6f, 0.3f}, 0.8, /*merge=*/true);
  s->set_region_fill(0, 0, Color3{0.1f, 0.6f, 0.4f}, 0.8, /*merge=*/true);
  EXPECT_EQ(s->drawing().layers[0].regions[0].fill, (Color3{0.1f, 0.6f, 0.4f}));
  ASSERT_TRUE(s->undo());
  EXPECT_FALSE(s->can_undo());
  EXPECT_EQ(s->render().pixels, original);
  EXPECT_FALSE(s->dirty());
  ASSERT_TRUE(s->redo());
  EXPECT_EQ(s->render().pixels, fresh(*s));
  // refusals change nothing
  const std::string before = shading::to_json(s->drawing());
  EXPECT_THROW(s->set_region_fill(0, 1, Color3{0, 0, 0}, 1), ArgumentError);
  EXPECT_THROW(s->set_region_fill(0, 0, Color3{0, 0, 0}, 1.5), InputError);
  EXPECT_THROW(s->set_region_fill(0, 0, Color3{2, 0, 0}, 1), InputError);
  EXPECT_EQ(shading::to_json(s->drawing()), before);
}

TEST(ShadingSession, LayerStyleOnlyComposesAgain) {
  Temp t;
  const char* layered = R"({"domain": [0, 0, 200, 160], "layers": [
    {"name": "base", "background": "#d0d8e0",
     "curves": [{"name": "ball", "closed": true, "points": [[60,40],[140,40],[150,110],[100,140],[50,110]], "extent": 18, "height": 30}],
     "regions": [{"name": "ball", "fill": "#c04030", "boundary": "ball"}]},
    {"name": "shadow", "blend": "multiply", "background": "#ffffff",
     "curves": [{"name": "drop", "closed": true, "points": [[20,20],[80,20],[80,70],[20,70]], "extent": 10, "height": -30}],
     "regions": [{"name": "drop", "fill": "#8090a0", "boundary": "drop"}]}]})";
  auto s = open_session(write(t.dir / "d.json", layered));
  const std::vector<float> original = s->render().pixels;
  s->set_layer_style(1, shading::Blend::Screen, 0.5);
  const std::vector<float> screen = s->render().pixels;
  EXPECT_FALSE(s->last_update().remeshed);
  EXPECT_EQ(s->last_update().surfaces_updated, 0);
  EXPECT_NE(screen, original);
  EXPECT_EQ(screen, fresh(*s));
  EXPECT_EQ(s->drawing().layers[1].blend, shading::Blend::Screen);
  ASSERT_TRUE(s->undo());
  EXPECT_EQ(s->render().pixels, original);
  EXPECT_EQ(s->drawing().layers[1].blend, shading::Blend::Multiply);
  EXPECT_THROW(s->set_layer_style(2, shading::Blend::Normal, 1), ArgumentError);
  EXPECT_THROW(s->set_layer_style(1, shading::Blend::Normal, -0.1), InputError);
  // the saved drawing holds the style
  s->set_layer_style(1, shading::Blend::Normal, 0.25);
  s->save();
  const shading::ShadingDrawing saved = shading::read_drawing(t.dir / "d.json");
  EXPECT_EQ(saved.layers[1].blend, shading::Blend::Normal);
  EXPECT_DOUBLE_EQ(saved.layers[1].opacity, 0.25);
}

TEST(ShadingSession, InsertAndDeleteControlPoints) {
  Temp t;
  auto s = open_session(write(t.dir / "d.json", kDrawing));
  const std::vector<float> original = s->render().pixels;
  s->select({0, 0, 1, -1});
  s->insert_point(1);  // between (140,40) and (150,110)
  const auto& ball = s->drawing().layers[0].curves.curves[0];
  ASSERT_EQ(ball.curve.points.size(), 6u);
  EXPECT_EQ(ball.curve.points[2], (Vec2{145, 75}));
  EXPECT_EQ(ball.attributes[0].size(), 6u);
  EXPECT_EQ(ball.curve.corner.size(), 6u);
  EXPECT_DOUBLE_EQ(ball.attributes[1][2].height, 30);
  EXPECT_EQ(s->selection().point, 2);
  const std::vector<float> inserted = s->render().pixels;
  EXPECT_TRUE(s->last_update().remeshed);
  EXPECT_NE(inserted, original);
  EXPECT_EQ(inserted, fresh(*s));
  // a closed curve wraps: after the last point
  s->insert_point(5);
  EXPECT_EQ(s->drawing().layers[0].curves.curves[0].curve.points.size(), 7u);
  ASSERT_TRUE(s->undo());
  ASSERT_TRUE(s->undo());
  EXPECT_EQ(s->render().pixels, original);
  EXPECT_LT(s->selection().point, 5);  // (never a point the curve does not have)
  // the stroke is open with 3 points: delete one, the next deletion is refused
  s->select({0, 1, 1, -1});
  EXPECT_THROW(s->insert_point(2), ArgumentError);  // after an open curve's last point
  s->delete_point(1);
  EXPECT_EQ(s->drawing().layers[0].curves.curves[1].curve.points.size(), 2u);
  EXPECT_EQ(s->render().pixels, fresh(*s));
  s->select({0, 1, 0, -1});
  try {
    s->delete_point(0);
    FAIL() << "an open curve of 2 points lost one";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 2"), std::string::npos) << e.what();
  }
  ASSERT_TRUE(s->undo());
  EXPECT_EQ(s->render().pixels, original);
}

TEST(ShadingSession, AddAndDeleteCurves) {
  Temp t;
  auto s = open_session(write(t.dir / "d.json", kDrawing));
  const std::vector<float> original = s->render().pixels;
  const std::string original_json = shading::to_json(s->drawing());
  s->add_curve(0, {{20, 20}, {60, 15}, {100, 20}}, false);
  ASSERT_EQ(s->drawing().layers[0].curves.curves.size(), 3u);
  EXPECT_EQ(s->selection().curve, 2);
  const auto& added = s->drawing().layers[0].curves.curves[2];
  EXPECT_DOUBLE_EQ(added.attributes[0][0].height, 20);  // §5.4
  EXPECT_GT(added.attributes[0][0].extent, 0);
  const std::vector<float> with = s->render().pixels;
  EXPECT_TRUE(s->last_update().remeshed);
  EXPECT_NE(with, original);
  EXPECT_EQ(with, fresh(*s));
  // delete it again: the original bits and drawing
  s->delete_curve();
  EXPECT_EQ(s->render().pixels, original);
  EXPECT_EQ(shading::to_json(s->drawing()), original_json);
  // the stroke goes; the region's reference to the ball stays right
  s->select({0, 1, -1, -1});
  s->delete_curve();
  EXPECT_EQ(s->drawing().layers[0].curves.curves.size(), 1u);
  EXPECT_EQ(s->render().pixels, fresh(*s));
  // the ball bounds the region: refused, naming it
  s->select({0, 0, -1, -1});
  try {
    s->delete_curve();
    FAIL() << "a region's outline was deleted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("regions[0] 'ball'"), std::string::npos) << e.what();
  }
  // three undos: back to the file
  ASSERT_TRUE(s->undo());
  ASSERT_TRUE(s->undo());
  ASSERT_TRUE(s->undo());
  EXPECT_FALSE(s->can_undo());
  EXPECT_EQ(shading::to_json(s->drawing()), original_json);
  EXPECT_EQ(s->render().pixels, original);
  // refusals
  EXPECT_THROW(s->add_curve(0, {{20, 20}}, false), ArgumentError);
  EXPECT_THROW(s->add_curve(0, {{20, 20}, {40, 20}}, true), ArgumentError);
  EXPECT_THROW(s->add_curve(4, {{20, 20}, {40, 20}}, false), ArgumentError);
  // a curve crossing the ball: refused by the drawing's checks, nothing changes
  EXPECT_THROW(s->add_curve(0, {{10, 80}, {190, 80}}, false), InputError);
  EXPECT_EQ(shading::to_json(s->drawing()), original_json);
  EXPECT_TRUE(s->can_redo());  // the refusals did not cut the redo history
  EXPECT_FALSE(s->can_undo());
}

// Over a photograph (open_over, §8.1.2): the result is the bits `surf2d
// shade SAVED --over PHOTO` gives (strokes::shade_over of the saved drawing)
// before and after an edit; the saved drawing keeps its own ground; region
// fills are refused; the view is the photo's.
TEST(ShadingSession, OverAPhotoTheResultIsShadeOverOfTheSavedDrawing) {
  Temp t;
  photo::Photo p = photo::make_photo(200, 160, 3, 8);
  for (std::size_t i = 0; i < p.pixel_count(); ++i)
    for (int c = 0; c < 3; ++c) p.samples[i * 3 + c] = static_cast<float>((40 + 60 * c + (i % 200) / 4) / 255.0);
  const fs::path photo_path = t.dir / "photo.png";
  photo::write_photo(p, photo_path);
  const photo::Photo read = photo::read_photo(photo_path);
  ShadingSession s;
  s.open_over(write(t.dir / "d.json", kDrawing), photo_path);
  EXPECT_TRUE(s.over());
  EXPECT_THROW(s.over_result(), ArgumentError);  // nothing rendered yet
  s.set_view({10, 10, 50, 50}, 64, 64);           // the camera: ignored
  s.render();
  EXPECT_EQ(s.scene().width(), 200);
  EXPECT_EQ(s.default_view().x1, 200);
  auto shade = [&](const fs::path& drawing) { return strokes::shade_over(read, shading::read_drawing(drawing)); };
  const fs::path saved0 = t.dir / "saved0.json", saved1 = t.dir / "saved1.json";
  s.save(saved0.string());
  EXPECT_EQ(s.over_result().image.samples, shade(saved0).image.samples);
  EXPECT_GT(s.over_result().sides.filled + s.over_result().sides.wrong_side, 0);
  // the saved drawing has the ground it was read with (not the neutral grey)
  const shading::ShadingDrawing d0 = shading::read_drawing(saved0);
  const shading::ShadingDrawing original = shading::parse_drawing(kDrawing);
  EXPECT_EQ(d0.layers[0].background, original.layers[0].background);
  EXPECT_EQ(d0.layers[0].regions[0].fill, original.layers[0].regions[0].fill);
  // an edit: the result follows, as the command gives it for the saved drawing
  const std::vector<float> before = s.over_result().image.samples;
  s.select({0, 1, -1, -1});
  AttributeChange c;
  c.height = -35;
  s.change_attributes(c);
  s.render();
  s.save(saved1.string());
  EXPECT_NE(s.over_result().image.samples, before);
  EXPECT_EQ(s.over_result().image.samples, shade(saved1).image.samples);
  EXPECT_THROW(s.set_region_fill(0, 0, Color3{0.5f, 0.5f, 0.5f}, 1), ArgumentError);
  // the result is written atomically in the extension's format
  s.save_result((t.dir / "out.png").string());
  EXPECT_EQ(photo::read_photo(t.dir / "out.png").samples.size(), read.samples.size());
  EXPECT_THROW(s.save_result((t.dir / "out.xyz").string()), ArgumentError);
  // a photo that does not decode: refused, the session keeps its drawing
  EXPECT_THROW(s.open_over(t.dir / "d.json", write(t.dir / "bad.png", "not a png")), Error);
  EXPECT_TRUE(s.over());
}

}  // namespace
}  // namespace surf2d::viewer
