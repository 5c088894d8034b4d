// The viewer's Cornsweet mode without OpenGL (viewer/cornsweet_session.h,
// strokes/incremental.h): after every edit (a new edge stroke, a second one
// crossing nothing, a barrier, a texture stroke, lambda, sigma, w, the
// channel, an erase, undo, redo) the session's result equals a fresh
// strokes::enhance() of the strokes its saved SVG holds, bit for bit, and the
// update redid only what the edit reaches. Opened strokes (a picture) are
// saved as pixel runs that read back to the same pixels. Bad input (strokes
// of another size, an unreadable photo, a stroke off the photo) is refused
// naming the file and what to do, leaving the session as it was.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/memory_limit.h"
#include "photo/io.h"
#include "photo/photo.h"
#include "shading/drawing.h"
#include "strokes/incremental.h"
#include "strokes/shade_photo.h"
#include "strokes/shading_curves.h"
#include "strokes/stroke_set.h"
#include "strokes/strokes.h"
#include "svg/document.h"
#include "viewer/cornsweet_session.h"
#include "viewer_test_util.h"

namespace surf2d::viewer {
namespace {

namespace fs = std::filesystem;

struct Temp : viewer_test::TempDir {
  Temp() : viewer_test::TempDir("surf2d_cornsweet_session") {}
};

constexpr int kW = 200, kH = 150;

/// A bright disc (centre (80, 75), radius 40) on a ramp, and a dark bar at
/// x 140..190 with light noise-free shading: two separate edges.
photo::Photo scene() {
  photo::Photo p = photo::make_photo(kW, kH, 3, 8);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const bool disc = std::hypot(x + 0.5 - 80, y + 0.5 - 75) < 40;
      const bool bar = x >= 140 && x < 190 && y >= 30 && y < 120;
      for (int c = 0; c < 3; ++c) {
        const double v = disc ? 0.72 - 0.08 * c : bar ? 0.18 + 0.03 * c : 0.40 + 0.15 * x / kW;
        p.pixel(x, y)[c] = static_cast<float>(std::round(v * 255) / 255);
      }
    }
  p.source = "scene.png";
  return p;
}

PaintedStroke ring(double r, double width) {
  PaintedStroke s;
  s.role = BrushRole::Edge;
  s.width = width;
  for (int k = 0; k <= 64; ++k) {
    const double a = 2 * M_PI * k / 64;
    s.points.push_back({80 + r * std::cos(a), 75 + r * std::sin(a)});
  }
  return s;
}

PaintedStroke line(BrushRole role, double width, std::vector<Vec2> pts) {
  PaintedStroke s;
  s.role = role;
  s.width = width;
  s.points = std::move(pts);
  return s;
}

strokes::Options options_of(const CornsweetSettings& s) {
  strokes::Options o;
  o.cornsweet.surface.lambda = s.lambda;
  o.cornsweet.surface.extent = s.sigma;
  o.cornsweet.surface.weight = s.weight;
  o.channel = s.channel;
  return o;
}

/// The session's result against strokes::enhance() of its saved strokes.
void expect_fresh(const CornsweetSession& session, const std::string& step) {
  SCOPED_TRACE(step);
  strokes::StrokeSet set =
      strokes::svg_strokes(svg::parse_svg(session.strokes_svg(), "saved.svg"), session.width(), session.height());
  set.source = session.stroke_set().source;  // the warnings name it
  const strokes::Result fresh = strokes::enhance(session.photo(), set, options_of(session.settings()));
  const strokes::Result& have = session.result();
  ASSERT_EQ(fresh.r.curves.curves.size(), have.r.curves.curves.size());
  ASSERT_EQ(fresh.r.surfaces.size(), have.r.surfaces.size());
  ASSERT_EQ(fresh.r.depth.D.v.size(), have.r.depth.D.v.size());
  long long differ = 0;
  for (std::size_t i = 0; i < fresh.r.depth.D.v.size(); ++i) differ += fresh.r.depth.D.v[i] != have.r.depth.D.v[i];
  EXPECT_EQ(differ, 0) << "pixels of D differ";
  EXPECT_TRUE(fresh.r.output.samples == have.r.output.samples) << "the output differs";
  EXPECT_EQ(fresh.r.warnings, have.r.warnings);
}

long long changed_pixels(const photo::Photo& a, const photo::Photo& b) {
  long long n = 0;
  for (std::size_t i = 0; i < a.pixel_count(); ++i)
    for (int c = 0; c < a.channels; ++c) {
      if (a.samples[i * a.channels + c] != b.samples[i * b.channels + c]) {
        ++n;
        break;
      }
    }
  return n;
}

TEST(CornsweetSession, EveryEditEqualsAFreshRunAndRedoesOnlyWhatItReaches) {
  Temp t;
  const fs::path photo_path = t.dir / "scene.png";
  photo::write_photo(scene(), photo_path);
  CornsweetSession s;
  s.open(photo_path.string());
  ASSERT_TRUE(s.loaded());

  // no strokes: the photo, with a warning
  s.update();
  EXPECT_EQ(changed_pixels(s.result().r.output, s.photo()), 0);
  ASSERT_FALSE(s.result().r.warnings.empty());

  s.add_stroke(ring(43, 12));
  strokes::PipelineUpdate u = s.update();
  EXPECT_EQ(u.strokes_snapped, 1);
  EXPECT_TRUE(u.chains && u.meshes);
  ASSERT_EQ(s.result().r.curves.curves.size(), 1u);
  const long long ring_changed = changed_pixels(s.result().r.output, s.photo());
  EXPECT_GT(ring_changed, 1000);
  expect_fresh(s, "one ring");

  // a second edge stroke: only it is snapped
  s.add_stroke(line(BrushRole::Edge, 10, {{141, 40}, {141, 75}, {141, 110}}));
  u = s.update();
  EXPECT_EQ(u.strokes_snapped, 1);
  EXPECT_EQ(u.strokes_kept, 1);
  EXPECT_EQ(s.result().r.curves.curves.size(), 2u);
  expect_fresh(s, "ring + bar");

  // a barrier: meshes again, no snapping
  s.add_stroke(line(BrushRole::Barrier, 6, {{118, 20}, {118, 130}}));
  u = s.update();
  EXPECT_EQ(u.strokes_snapped, 0);
  EXPECT_TRUE(u.meshes);
  EXPECT_FALSE(u.chains);
  expect_fresh(s, "barrier");
  EXPECT_EQ(s.result().skeletons.size(), 3u);  // one per stroke, as enhance() gives
  // nothing beyond the barrier changes between the two edges... the bar's
  // surface stops at it
  for (int y = 30; y < 120; ++y) EXPECT_EQ(s.result().r.depth.D.at(118, y), 0.0f) << y;

  // a texture stroke: T and the heights, not the meshes
  s.add_stroke(line(BrushRole::TextureRaise, 20, {{60, 40}, {100, 40}}));
  u = s.update();
  EXPECT_EQ(u.strokes_snapped, 0);
  EXPECT_TRUE(u.texture);
  EXPECT_FALSE(u.meshes);
  expect_fresh(s, "texture");

  // lambda: heights only; sigma and w: the meshes (w is in the drawing)
  CornsweetSettings st = s.settings();
  st.lambda = 2.5;
  s.set_settings(st);
  u = s.update();
  EXPECT_FALSE(u.meshes);
  EXPECT_FALSE(u.chains);
  expect_fresh(s, "lambda 2.5");
  st.sigma = 12;
  s.set_settings(st);
  u = s.update();
  EXPECT_TRUE(u.meshes);
  expect_fresh(s, "sigma 12");
  st.weight = 1.4;
  s.set_settings(st);
  s.update();
  expect_fresh(s, "w 1.4");
  // nothing changed: nothing redone
  u = s.update();
  EXPECT_FALSE(u.changed);

  // erase the bar's stroke (and nothing else)
  EXPECT_EQ(s.erase({141, 75}, 2), 1);
  u = s.update();
  EXPECT_EQ(u.strokes_snapped, 0);
  EXPECT_EQ(u.strokes_kept, 1);
  EXPECT_EQ(s.result().r.curves.curves.size(), 1u);
  expect_fresh(s, "erased the bar");
  EXPECT_EQ(s.erase({5, 5}, 2), 0);

  // undo brings it back (kept snapping: none redone), redo removes it again
  ASSERT_TRUE(s.undo());
  u = s.update();
  EXPECT_EQ(s.result().r.curves.curves.size(), 2u);
  expect_fresh(s, "undo");
  ASSERT_TRUE(s.redo());
  s.update();
  expect_fresh(s, "redo");

  // another channel: the photo-wide stages again, still the same as a fresh run
  st.channel = strokes::Channel::Chroma;
  s.set_settings(st);
  s.update();
  expect_fresh(s, "chroma");

  // the saves: the strokes read back from the file give the same result
  const fs::path svg = t.dir / "strokes.svg", out = t.dir / "out.png";
  s.save_strokes(svg.string());
  EXPECT_FALSE(s.strokes_dirty());
  s.save_result(out.string());
  const strokes::StrokeSet back = strokes::read_strokes(svg, kW, kH);
  EXPECT_EQ(static_cast<int>(back.strokes.size()), s.stroke_count());
  const strokes::Result fresh = strokes::enhance(s.photo(), back, options_of(s.settings()));
  const fs::path fresh_out = t.dir / "fresh.png";
  photo::write_photo(fresh.r.output, fresh_out);
  EXPECT_EQ(changed_pixels(photo::read_photo(out), photo::read_photo(fresh_out)), 0);
}

TEST(CornsweetSession, OpenedStrokesArePixelRunsThatReadBackTheSame) {
  Temp t;
  const fs::path photo_path = t.dir / "scene.png", picture = t.dir / "strokes.png";
  photo::write_photo(scene(), photo_path);
  // a colour-coded picture: a green ring band and a red barrier block
  photo::Photo pic = photo::make_photo(kW, kH, 3, 8);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double r = std::hypot(x + 0.5 - 80, y + 0.5 - 75);
      float* px = pic.pixel(x, y);
      if (r > 36 && r < 46) px[1] = 1;
      if (x >= 130 && x < 135 && y >= 20 && y < 130) px[0] = 1;
    }
  photo::write_photo(pic, picture);
  CornsweetSession s;
  s.open(photo_path.string(), picture.string());
  EXPECT_EQ(s.stroke_count(), 2);
  const strokes::StrokeSet opened = strokes::read_strokes(picture, kW, kH);
  const strokes::StrokeSet round =
      strokes::svg_strokes(svg::parse_svg(s.strokes_svg(), "saved.svg"), kW, kH);
  ASSERT_EQ(round.strokes.size(), opened.strokes.size());
  for (std::size_t i = 0; i < opened.strokes.size(); ++i) {
    EXPECT_EQ(round.strokes[i].role, opened.strokes[i].role);
    EXPECT_TRUE(round.strokes[i].pixels == opened.strokes[i].pixels) << i;
  }
  s.update();
  EXPECT_EQ(s.result().r.curves.curves.size(), 1u);
  expect_fresh(s, "opened picture");
  // painting on top keeps the opened strokes first
  s.add_stroke(line(BrushRole::Edge, 10, {{141, 40}, {141, 110}}));
  s.update();
  expect_fresh(s, "opened + painted");
}

TEST(CornsweetSession, BadInputIsRefusedNamingTheFileAndTheSessionStays) {
  Temp t;
  const fs::path photo_path = t.dir / "scene.png", small = t.dir / "small.png", broken = t.dir / "broken.jpg";
  photo::write_photo(scene(), photo_path);
  photo::write_photo(photo::make_photo(50, 40, 3, 8), small);
  std::ofstream(broken, std::ios::binary) << "not a jpeg at all";
  CornsweetSession s;
  try {
    s.open(broken.string());
    FAIL() << "opened a broken photo";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.jpg"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(s.loaded());
  s.open(photo_path.string());
  // strokes of another size: the file, both sizes
  try {
    s.open(photo_path.string(), small.string());
    FAIL() << "opened strokes of another size";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("small.png"), std::string::npos) << m;
    EXPECT_NE(m.find("50 x 40"), std::string::npos) << m;
    EXPECT_NE(m.find("200 x 150"), std::string::npos) << m;
  }
  EXPECT_TRUE(s.loaded());
  EXPECT_EQ(s.width(), kW);
  EXPECT_THROW(s.load_strokes(small.string()), InputError);
  EXPECT_THROW(s.load_strokes((t.dir / "missing.svg").string()), Error);
  EXPECT_EQ(s.stroke_count(), 0);
  // strokes off the photo, bad widths, bad settings
  EXPECT_THROW(s.add_stroke(line(BrushRole::Edge, 10, {{-100, -100}, {-50, -100}})), ArgumentError);
  EXPECT_THROW(s.add_stroke(line(BrushRole::Edge, 0, {{10, 10}})), ArgumentError);
  EXPECT_THROW(s.add_stroke(line(BrushRole::Edge, 10, {})), ArgumentError);
  EXPECT_EQ(s.stroke_count(), 0);
  CornsweetSettings bad = s.settings();
  bad.lambda = -1;
  EXPECT_THROW(s.set_settings(bad), ArgumentError);
  EXPECT_EQ(s.settings().lambda, 1);
  // chroma of a grey photo: refused when chosen, the session keeps its channel
  const fs::path grey = t.dir / "grey.png";
  photo::Photo g = photo::make_photo(kW, kH, 1, 8);
  photo::write_photo(g, grey);
  CornsweetSession gs;
  gs.open(grey.string());
  CornsweetSettings chroma = gs.settings();
  chroma.channel = strokes::Channel::Chroma;
  EXPECT_THROW(gs.set_settings(chroma), ArgumentError);
  EXPECT_EQ(gs.settings().channel, strokes::Channel::Luminance);
  gs.add_stroke(line(BrushRole::Edge, 10, {{20, 20}, {80, 20}}));
  gs.update();  // a flat photo: no edge under the stroke, a warning, no failure
  EXPECT_FALSE(gs.result().r.warnings.empty());
  // a save to a directory that does not exist names it and keeps nothing half-written
  s.add_stroke(line(BrushRole::Edge, 10, {{141, 40}, {141, 110}}));
  EXPECT_THROW(s.save_strokes((t.dir / "no" / "such" / "dir.svg").string()), Error);
  EXPECT_TRUE(s.strokes_dirty());
}

TEST(CornsweetSession, SnappedEdgesBecomeShadingCurvesOverThePhoto) {
  Temp t;
  const fs::path photo_path = t.dir / "scene.png", curves = t.dir / "curves.json";
  photo::write_photo(scene(), photo_path);
  CornsweetSession s;
  s.open(photo_path.string());
  s.add_stroke(ring(43, 12));
  s.update();
  strokes::ShadingCurveOptions o;
  o.height = 25;
  o.extent = 10;
  s.export_shading_curves(curves.string(), o);
  const shading::ShadingDrawing d = shading::read_drawing(curves);
  ASSERT_EQ(d.layers.size(), 1u);
  ASSERT_EQ(d.layers[0].curves.curves.size(), 1u);
  // the fitted curve, its sides signed as the Cornsweet pipeline decided: the disc's side up
  const offset::DrawingCurve& c = d.layers[0].curves.curves[0];
  EXPECT_TRUE(c.curve.closed);
  const offset::DrawingCurve& cs_curve = s.result().r.drawing.curves[0];
  ASSERT_EQ(c.curve.points.size(), cs_curve.curve.points.size());
  for (std::size_t i = 0; i < c.curve.points.size(); ++i) {
    EXPECT_EQ(c.curve.points[i], cs_curve.curve.points[i]);
    for (int side = 0; side < 2; ++side) {
      EXPECT_EQ(c.attributes[side][i].height, cs_curve.attributes[side][i].height > 0 ? 25.0 : -25.0);
      EXPECT_EQ(c.attributes[side][i].extent, 10.0);
    }
  }
  // applied over the photo: brighter just inside the disc's edge, darker just outside, the rest kept
  const strokes::ShadeOverResult over = strokes::shade_over(s.photo(), d);
  auto lum = [](const photo::Photo& p, int x, int y) { return p.pixel(x, y)[0] + p.pixel(x, y)[1] + p.pixel(x, y)[2]; };
  EXPECT_GT(lum(over.image, 80, 75 - 37), lum(s.photo(), 80, 75 - 37) + 0.05f);  // 3 px inside the top of the edge
  EXPECT_LT(lum(over.image, 80, 75 - 43), lum(s.photo(), 80, 75 - 43) - 0.05f);  // 3 px outside
  EXPECT_EQ(lum(over.image, 80, 75), lum(s.photo(), 80, 75));                    // the disc's centre
  EXPECT_EQ(lum(over.image, 195, 5), lum(s.photo(), 195, 5));                    // a far corner
  // no curves (a stroke over no edge): refused, naming why
  CornsweetSession flat;
  flat.open(photo_path.string());
  flat.add_stroke(line(BrushRole::Edge, 10, {{10, 130}, {60, 130}}));
  flat.update();
  EXPECT_THROW(flat.export_shading_curves((t.dir / "none.json").string()), InputError);
  EXPECT_FALSE(fs::exists(t.dir / "none.json"));
}

TEST(CornsweetSession, PaintedStrokesAreRoundCappedPathsInPhotoPixels) {
  PaintedStroke p = line(BrushRole::TextureLower, 8.5, {{10.25, 20.5}});
  const std::string svg = painted_stroke_svg(p);
  EXPECT_NE(svg.find("M 10.25 20.50 L 10.25 20.50"), std::string::npos) << svg;
  EXPECT_NE(svg.find("stroke=\"#0000ff\""), std::string::npos) << svg;
  EXPECT_NE(svg.find("stroke-width=\"8.50\""), std::string::npos) << svg;
  const std::string doc = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"40\" height=\"40\">" + svg + "</svg>";
  const strokes::StrokeSet set = strokes::svg_strokes(svg::parse_svg(doc, "t.svg"), 40, 40);
  ASSERT_EQ(set.strokes.size(), 1u);
  EXPECT_EQ(set.strokes[0].role, strokes::Role::Texture);
  EXPECT_EQ(set.strokes[0].strength, -1);
  // a disc of radius 4.25 about (10.25, 20.5): pixel centres within it
  int inside = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) inside += std::hypot(x + 0.5 - 10.25, y + 0.5 - 20.5) <= 4.25;
  EXPECT_EQ(static_cast<int>(set.strokes[0].pixels.size()), inside);
}

}  // namespace
}  // namespace surf2d::viewer

namespace surf2d::viewer {
namespace {

/// SURF2D_MEMORY_LIMIT set for one scope.
struct MemoryLimit {
  explicit MemoryLimit(const char* value) { ::setenv("SURF2D_MEMORY_LIMIT", value, 1); }
  ~MemoryLimit() { ::unsetenv("SURF2D_MEMORY_LIMIT"); }
};

TEST(CornsweetSession, APhotoBeyondTheMemoryLimitIsRefusedFromItsHeader) {
  Temp t;
  const fs::path photo_path = t.dir / "scene.png";
  photo::write_photo(scene(), photo_path);
  // the estimate: the viewer plus the pipeline's bytes per pixel
  const MemoryEstimate e = CornsweetSession::memory_estimate(kW, kH);
  EXPECT_GT(e.bytes(), double(kW) * kH * CornsweetSession::kBytesPerPixel);
  CornsweetSession s;
  s.open(photo_path.string());
  ASSERT_TRUE(s.loaded());
  {
    // a limit below the estimate (but above the photo's own pixels): refused
    // with the estimate, the limit, where it comes from and what to do; the
    // session keeps its photo
    MemoryLimit limit("100M");
    try {
      s.open(photo_path.string());
      FAIL() << "opened a photo beyond the memory limit";
    } catch (const InputError& err) {
      const std::string m = err.what();
      EXPECT_NE(m.find("scene.png"), std::string::npos) << m;
      EXPECT_NE(m.find(format_bytes(e.bytes())), std::string::npos) << m;
      EXPECT_NE(m.find("100.0 MiB"), std::string::npos) << m;
      EXPECT_NE(m.find("SURF2D_MEMORY_LIMIT"), std::string::npos) << m;
      EXPECT_NE(m.find("smaller copy"), std::string::npos) << m;
    }
    EXPECT_TRUE(s.loaded());
    EXPECT_EQ(s.photo().width, kW);
  }
  {
    MemoryLimit limit("64G");
    CornsweetSession big;
    big.open(photo_path.string());
    EXPECT_TRUE(big.loaded());
  }
  {
    // a malformed limit is a usage error naming the variable
    MemoryLimit limit("lots");
    CornsweetSession other;
    EXPECT_THROW(other.open(photo_path.string()), ArgumentError);
    EXPECT_FALSE(other.loaded());
  }
}

}  // namespace
}  // namespace surf2d::viewer
