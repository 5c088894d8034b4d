// Stroke-driven processing (chapter 8) on synthetic photographs: an edge
// stroke beside a step finds the step within 1 px; crossing strokes make a
// junction; a stroke over no edge warns and gives no curve; nothing changes
// beyond a barrier stroke; a texture stroke raises T to its top under the
// stroke and nowhere else, and the heights by the factor it documents; the
// readers' bad inputs are InputErrors naming the file and what to do.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/color.h"
#include "core/errors.h"
#include "cornsweet/color.h"
#include "cornsweet/surfaces.h"
#include "offset/curve.h"
#include "strokes/strokes.h"
#include "tests/cornsweet/synthetic.h"

using namespace surf2d;
using namespace surf2d::strokes;

namespace {

std::string svg(int w, int h, const std::string& body) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(w) + "\" height=\"" + std::to_string(h) +
         "\" viewBox=\"0 0 " + std::to_string(w) + " " + std::to_string(h) + "\">" + body + "</svg>";
}

StrokeSet svg_set(int w, int h, const std::string& body) {
  return svg_strokes(svg::parse_svg(svg(w, h, body), "strokes.svg"), w, h);
}

Options opts(double lambda = 1) {
  Options o;
  o.cornsweet.surface.lambda = lambda;
  return o;
}

/// Largest distance from the curve's samples to the vertical line x = x0
/// over samples with y in [ya, yb].
double worst_offset_from_vertical(const cornsweet::CurveSet& cs, double x0, double ya, double yb) {
  double worst = 0;
  for (const auto& fc : cs.curves)
    for (const auto& seg : offset::sample(fc.curve, 0, 8))
      for (const Vec2& q : {seg.a, seg.b})
        if (q.y >= ya && q.y <= yb) worst = std::max(worst, std::abs(q.x - x0));
  return worst;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StrokeSet, SvgRolesFromColorOrAttributeWithWidthsInPixels) {
  const StrokeSet s = svg_set(100, 80,
                              "<path d=\"M10 10 L90 10\" stroke=\"#00ff00\" stroke-width=\"6\" fill=\"none\"/>"
                              "<path d=\"M10 40 L90 40\" stroke=\"red\" stroke-width=\"4\" fill=\"none\"/>"
                              "<g data-surf2d-role=\"edge\"><line x1=\"10\" y1=\"60\" x2=\"90\" y2=\"60\" stroke=\"#ffd700\" stroke-width=\"2\"/></g>"
                              "<circle cx=\"50\" cy=\"70\" r=\"5\" fill=\"#0000ff\"/>");
  ASSERT_EQ(s.strokes.size(), 4u);
  EXPECT_EQ(s.strokes[0].role, Role::Edge);
  EXPECT_EQ(s.strokes[1].role, Role::Barrier);
  EXPECT_EQ(s.strokes[2].role, Role::Edge);
  EXPECT_EQ(s.strokes[3].role, Role::Texture);
  EXPECT_EQ(s.strokes[3].strength, -1);
  // the attribute's edge keeps its paint as the halo colour; a colour-coded one is white
  EXPECT_NEAR(s.strokes[2].color[1], 0xd7 / 255.0, 1e-3);
  EXPECT_EQ(s.strokes[0].color, (Color3{1, 1, 1}));
  // a 6-wide stroke over 80 px covers 6 rows (pixel centres within 3 of y = 10) plus round caps
  EXPECT_EQ(s.strokes[0].y0, 7);
  EXPECT_EQ(s.strokes[0].y1, 13);
  EXPECT_NEAR(double(s.strokes[0].pixels.size()), 80 * 6 + M_PI * 9, 12);
  // the filled circle: its area
  EXPECT_NEAR(double(s.strokes[3].pixels.size()), M_PI * 25, 8);
}

TEST(StrokeSet, PictureStrokesArePatchesOfTheFourColorsInRasterOrder) {
  photo::Photo pic = photo::make_photo(40, 30, 4, 8);  // transparent background
  auto paint = [&](int x0, int y0, int x1, int y1, Color3 c) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        float* p = pic.pixel(x, y);
        p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = 1;
      }
  };
  paint(5, 20, 35, 24, {1, 0, 0});         // barrier, lower
  paint(2, 2, 30, 6, {0, 1, 0});           // edge, first in raster order
  paint(2, 6, 30, 7, {0, 0.5f, 0});        // its anti-aliased fringe: still green
  paint(32, 2, 36, 6, {0.9f, 0.9f, 0.9f});  // texture (raise)
  const StrokeSet s = picture_strokes(pic, 40, 30, "s.png");
  ASSERT_EQ(s.strokes.size(), 3u);
  EXPECT_EQ(s.strokes[0].role, Role::Edge);
  EXPECT_EQ(s.strokes[0].pixels.size(), 28u * 5);
  EXPECT_EQ(s.strokes[1].role, Role::Texture);
  EXPECT_EQ(s.strokes[1].strength, 1);
  EXPECT_EQ(s.strokes[2].role, Role::Barrier);
  EXPECT_EQ(s.strokes[2].pixels.size(), 30u * 4);
  const auto m = role_mask(s, Role::Barrier);
  EXPECT_EQ(m[21 * 40 + 10], 1);
  EXPECT_EQ(m[10 * 40 + 10], 0);
}

TEST(StrokeSet, BadInputsAreInputErrorsNamingTheFileAndWhatToDo) {
  photo::Photo pic = photo::make_photo(40, 30, 3, 8);
  std::string m = message_of([&] { picture_strokes(pic, 41, 30, "s.png"); });
  EXPECT_NE(m.find("s.png"), std::string::npos) << m;
  EXPECT_NE(m.find("40 x 30"), std::string::npos) << m;
  EXPECT_NE(m.find("41 x 30"), std::string::npos) << m;
  m = message_of([&] { picture_strokes(pic, 40, 30, "s.png"); });
  EXPECT_NE(m.find("no strokes"), std::string::npos) << m;
  pic.pixel(7, 3)[0] = 1, pic.pixel(7, 3)[1] = 1;  // yellow
  m = message_of([&] { picture_strokes(pic, 40, 30, "s.png"); });
  EXPECT_NE(m.find("(7, 3)"), std::string::npos) << m;
  EXPECT_NE(m.find("#ffff00"), std::string::npos) << m;
  EXPECT_NE(m.find("green #00ff00 edge"), std::string::npos) << m;
  m = message_of([] { svg_set(50, 50, "<path id=\"p\" d=\"M0 0 L50 50\" stroke=\"#ff8800\"/>"); });
  EXPECT_NE(m.find("strokes.svg:1: <path id=\"p\">"), std::string::npos) << m;
  EXPECT_NE(m.find("data-surf2d-role"), std::string::npos) << m;
  m = message_of([] { svg_set(50, 50, "<path id=\"p\" d=\"M0 0 L50 50\" stroke=\"red\" data-surf2d-role=\"halo\"/>"); });
  EXPECT_NE(m.find("'halo' is not edge, barrier or texture"), std::string::npos) << m;
  m = message_of([] { svg_set(50, 50, ""); });
  EXPECT_NE(m.find("strokes.svg: no strokes"), std::string::npos) << m;
  m = message_of([] { svg_set(50, 50, "<path d=\"M100 100 L200 200\" stroke=\"lime\" stroke-width=\"2\"/>"); });
  EXPECT_NE(m.find("covers a pixel"), std::string::npos) << m;
  m = message_of([] { svg_set(50, 50, "<path d=\"M0 0 L50 50\" stroke=\"lime\" stroke-width=\"100000\"/>"); });
  EXPECT_NE(m.find("wider than the photo"), std::string::npos) << m;
  m = message_of([] { svg_set(50, 50, "<path d=\"M0 0 L50 50\" stroke=\"white\" data-surf2d-strength=\"2\"/>"); });
  EXPECT_NE(m.find("from -1 to 1"), std::string::npos) << m;
}

TEST(EdgeStrokes, AThickStrokeBesideAStepFindsTheStepWithinOnePixel) {
  // step at x = 60; the stroke's centre line 5 px to its left, 18 px wide
  const photo::Photo p = test::step_photo(120, 100, 60, 0.3, 0.6);
  const StrokeSet s = svg_set(120, 100, "<path d=\"M55 15 C54 40 56 60 55 85\" stroke=\"lime\" stroke-width=\"18\" fill=\"none\"/>");
  const cornsweet::LinearImage lin = cornsweet::linearize(p);
  const EdgeStrokeResult e = edge_network(s, edge_field(lin));
  ASSERT_EQ(e.network.chains.size(), 1u);
  EXPECT_TRUE(e.warnings.empty());
  // the skeleton was where the stroke is, 5 px off
  for (const Vec2& q : e.skeletons[0].chains.at(0).points)
    if (q.y > 25 && q.y < 75) EXPECT_GT(std::abs(q.x - 60), 3.5);
  for (const Vec2& q : e.network.chains[0].points) EXPECT_LT(std::abs(q.x - 60), 1.0) << q.y;
  const Result r = enhance(p, s, opts());
  ASSERT_EQ(r.r.curves.curves.size(), 1u);
  EXPECT_LT(worst_offset_from_vertical(r.r.curves, 60, 20, 80), 1.0);
  // and the Cornsweet profile is there: darker left, brighter right of the step
  const cornsweet::LinearImage out = cornsweet::linearize(r.r.output);
  EXPECT_LT(out.L.at(56, 50) - lin.L.at(56, 50), -0.03);
  EXPECT_GT(out.L.at(63, 50) - lin.L.at(63, 50), 0.03);
}

TEST(EdgeStrokes, CrossingStrokesMakeAJunctionOfFourChains) {
  // quadrants of four greys: a vertical edge at x = 50 and a horizontal one at y = 50
  const photo::Photo p = test::synthetic(100, 100, [](double x, double y) {
    return (x < 50 ? 0.2 : 0.5) + (y < 50 ? 0.0 : 0.3);
  });
  const StrokeSet s = svg_set(100, 100,
                              "<path d=\"M52 8 L52 92\" stroke=\"lime\" stroke-width=\"12\" fill=\"none\"/>"
                              "<path d=\"M8 47 L92 47\" stroke=\"lime\" stroke-width=\"12\" fill=\"none\"/>");
  const EdgeStrokeResult e = edge_network(s, edge_field(cornsweet::linearize(p)));
  ASSERT_EQ(e.network.junctions.size(), 1u);
  EXPECT_NEAR(e.network.junctions[0].x, 50, 1.5);
  EXPECT_NEAR(e.network.junctions[0].y, 50, 1.5);
  int ends = 0;
  for (const auto& c : e.network.chains) ends += (c.junction[0] == 0) + (c.junction[1] == 0);
  EXPECT_EQ(ends, 4);
  EXPECT_EQ(e.network.chains.size(), 4u);
  // both strokes are represented: two chains of each
  int first = 0, second = 0;
  for (int k : e.chain_stroke) (k == 0 ? first : second) += 1;
  EXPECT_EQ(first, 2);
  EXPECT_EQ(second, 2);
  // and the whole pipeline accepts the network (Solution 1 with a junction)
  const Result r = enhance(p, s, opts());
  EXPECT_EQ(r.r.curves.curves.size(), 4u);
  EXPECT_FALSE(r.r.surfaces.empty());
}

TEST(EdgeStrokes, AStrokeOverNoEdgeWarnsAndGivesNoCurve) {
  const photo::Photo p = test::synthetic(80, 60, [](double, double) { return 0.4; });
  const StrokeSet s = svg_set(80, 60, "<path id=\"nothing\" d=\"M10 30 L70 30\" stroke=\"lime\" stroke-width=\"10\"/>");
  const Result r = enhance(p, s, opts());
  EXPECT_TRUE(r.r.curves.curves.empty());
  ASSERT_FALSE(r.r.warnings.empty());
  bool named = false;
  for (const auto& w : r.r.warnings) named = named || (w.find("<path id=\"nothing\">") != std::string::npos && w.find("no edge") != std::string::npos);
  EXPECT_TRUE(named);
  EXPECT_EQ(r.r.output.samples, p.samples);
}

TEST(Barriers, NothingChangesBeyondABarrierStroke) {
  // an edge at x = 40; the bright side would be enhanced up to the right border
  const photo::Photo p = test::step_photo(160, 100, 40, 0.25, 0.5);
  const std::string edge = "<path d=\"M40 -5 L40 105\" stroke=\"lime\" stroke-width=\"10\"/>";
  const Result free = enhance(p, svg_set(160, 100, edge), opts());
  long long beyond_free = 0;
  for (int y = 0; y < 100; ++y)
    for (int x = 84; x < 160; ++x) beyond_free += free.r.output.pixel(x, y)[0] != p.pixel(x, y)[0];
  ASSERT_GT(beyond_free, 1000);  // the test would see a leak
  // a barrier stroke at x = 80, 6 wide, over the whole height
  const Result walled =
      enhance(p, svg_set(160, 100, edge + "<path d=\"M80 -5 L80 105\" stroke=\"red\" stroke-width=\"6\"/>"), opts());
  long long changed_near = 0;
  for (int y = 0; y < 100; ++y) {
    for (int x = 77; x < 160; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(walled.r.output.pixel(x, y)[c], p.pixel(x, y)[c]) << x << "," << y;
    changed_near += walled.r.output.pixel(45, y)[0] != p.pixel(45, y)[0];
  }
  EXPECT_GT(changed_near, 80);  // the enhancement is still there before the barrier
}

TEST(Barriers, TheWallsAreThePixelEdgesBetweenBarrierAndFreePixelsRowsThenColumns) {
  // Random blobs of barrier pixels (touching the border too). The segments
  // are exactly the maximal runs of pixel edges between a barrier pixel and a
  // free one: horizontal ones row by row, then vertical ones column by
  // column, each from its top / left end; counted here by a plain scan of
  // each row and then of each column.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const int W = 7 + static_cast<int>(rng() % 60), H = 5 + static_cast<int>(rng() % 50);
    std::vector<std::uint8_t> m(std::size_t(W) * H, 0);
    const int blobs = static_cast<int>(rng() % 6);
    for (int b = 0; b < blobs; ++b) {
      const int x0 = static_cast<int>(rng() % W), y0 = static_cast<int>(rng() % H);
      const int x1 = std::min(W, x0 + 1 + static_cast<int>(rng() % 12)), y1 = std::min(H, y0 + 1 + static_cast<int>(rng() % 12));
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) m[std::size_t(y) * W + x] = (rng() % 5) ? 1 : 0;
    }
    auto on = [&](int x, int y) { return m[std::size_t(y) * W + x] != 0; };
    std::vector<std::pair<Vec2, Vec2>> want;
    for (int row = 1; row < H; ++row)
      for (int x = 0; x < W;) {
        if (on(x, row - 1) == on(x, row)) { ++x; continue; }
        int e = x;
        while (e < W && on(e, row - 1) != on(e, row)) ++e;
        want.push_back({{double(x), double(row)}, {double(e), double(row)}});
        x = e;
      }
    for (int col = 1; col < W; ++col)
      for (int y = 0; y < H;) {
        if (on(col - 1, y) == on(col, y)) { ++y; continue; }
        int e = y;
        while (e < H && on(col - 1, e) != on(col, e)) ++e;
        want.push_back({{double(col), double(y)}, {double(col), double(e)}});
        y = e;
      }
    const auto got = barrier_segments(m, W, H);
    ASSERT_EQ(got.size(), want.size()) << "trial " << trial << " (" << W << " x " << H << ", " << blobs << " blobs)";
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].first.x, want[k].first.x) << "trial " << trial << " segment " << k;
      EXPECT_EQ(got[k].first.y, want[k].first.y) << "trial " << trial << " segment " << k;
      EXPECT_EQ(got[k].second.x, want[k].second.x) << "trial " << trial << " segment " << k;
      EXPECT_EQ(got[k].second.y, want[k].second.y) << "trial " << trial << " segment " << k;
    }
  }
  // no barrier pixel, or no mask: no wall; a mask of another size is refused
  EXPECT_TRUE(barrier_segments(std::vector<std::uint8_t>(12, 0), 4, 3).empty());
  EXPECT_TRUE(barrier_segments({}, 4, 3).empty());
  EXPECT_THROW(barrier_segments(std::vector<std::uint8_t>(11, 1), 4, 3), ArgumentError);
}

TEST(Texture, AStrokeRaisesTToItsTopUnderItAndNowhereElseAndTheHeightsByThatFactor) {
  const photo::Photo p = test::step_photo(140, 240, 40, 0.25, 0.45);
  const std::string edge = "<path d=\"M40 -5 L40 245\" stroke=\"lime\" stroke-width=\"10\"/>";
  // a wide texture stroke on the bright side from y = 80 to 160, x from 41 to 97
  const std::string tex = "<rect x=\"41\" y=\"80\" width=\"56\" height=\"80\" fill=\"white\"/>";
  Options o = opts();
  o.cornsweet.surface.extent = 80;
  const Result plain = enhance(p, svg_set(140, 240, edge), o);
  const StrokeSet with_set = svg_set(140, 240, edge + tex);
  const Result raised = enhance(p, with_set, o);
  const auto under = role_mask(with_set, Role::Texture);
  ASSERT_EQ(plain.r.texture.v.size(), raised.r.texture.v.size());
  for (std::size_t i = 0; i < under.size(); ++i) {
    if (under[i]) ASSERT_FLOAT_EQ(raised.r.texture.v[i], 1.2f) << i;
    else ASSERT_EQ(raised.r.texture.v[i], plain.r.texture.v[i]) << i;
  }
  // the meshes are the same; each column's height is in proportion to its
  // mean T over M_i (Eq. 7.3), which the stroke raises to nearly 1.2 in the
  // middle (M_i runs from the edge, x = 40, into the stroke)
  ASSERT_EQ(plain.r.surfaces.size(), raised.r.surfaces.size());
  int middle = 0;
  for (std::size_t k = 0; k < plain.r.surfaces.size(); ++k) {
    const auto& a = plain.r.surfaces[k];
    const auto& b = raised.r.surfaces[k];
    ASSERT_EQ(a.columns.size(), b.columns.size());
    for (std::size_t c = 0; c < a.columns.size(); ++c) {
      const Vec2 q = a.columns[c].base;
      if (a.z[c] == 0) continue;
      if (q.y > 105 && q.y < 135 && a.z[c] > 0) {  // the bright side, the stroke's middle
        ++middle;
        EXPECT_GT(b.texture[c], 1.18) << q.y;
        EXPECT_NEAR(b.z[c] / a.z[c], b.texture[c] / a.texture[c], 1e-6) << q.y;
        EXPECT_GT(b.z[c] / a.z[c], 1.12) << q.y;
      }
      if (q.y < 40 || q.y > 200 || a.z[c] < 0) EXPECT_EQ(b.z[c], a.z[c]) << q.y;
    }
  }
  EXPECT_GE(middle, 2);
  for (int y = 110; y <= 130; y += 5)
    for (int x = 46; x <= 60; x += 7) {
      const double a = plain.r.depth.D.at(x, y), b = raised.r.depth.D.at(x, y);
      ASSERT_GT(a, 0.02) << x << "," << y;
      EXPECT_GT(b / a, 1.12) << x << "," << y;
      EXPECT_LT(b / a, 1.2 + 1e-6) << x << "," << y;
    }
  // ... and the same far from it, and on the other side of the edge
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 140; ++x)
      if (y < 20 || y > 220 || x < 36) ASSERT_EQ(raised.r.depth.D.at(x, y), plain.r.depth.D.at(x, y)) << x << "," << y;
}

namespace {

/// A colour step: a saturated red disc on a duller, darker red ground.
photo::Photo color_photo() {
  photo::Photo p = photo::make_photo(120, 100, 3, 8);
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 120; ++x) {
      const bool in = std::hypot(x + 0.5 - 60, y + 0.5 - 50) < 30;
      const float c[3] = {in ? 0.80f : 0.55f, in ? 0.25f : 0.35f, in ? 0.20f : 0.30f};
      for (int k = 0; k < 3; ++k) p.pixel(x, y)[k] = std::round(c[k] * 255) / 255;
    }
  return p;
}

const std::string kDiscStroke = "<circle cx=\"60\" cy=\"50\" r=\"31\" fill=\"none\" stroke=\"lime\" stroke-width=\"10\"/>";

std::array<double, 3> lab_of(const float* s) {
  return linear_to_lab({srgb_to_linear(s[0]), srgb_to_linear(s[1]), srgb_to_linear(s[2])});
}

}  // namespace

TEST(Channels, ChromaChangesOnlyChromaWithinTheGamut) {
  const photo::Photo p = color_photo();
  Options o = opts(2);
  o.channel = Channel::Chroma;
  const Result r = enhance(p, svg_set(120, 100, kDiscStroke), o);
  ASSERT_FALSE(r.r.curves.curves.empty());
  int raised = 0, lowered = 0;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 120; ++x) {
      const float* a = p.pixel(x, y);
      const float* b = r.r.output.pixel(x, y);
      for (int c = 0; c < 3; ++c) ASSERT_TRUE(b[c] >= 0 && b[c] <= 1);
      if (r.r.depth.D.at(x, y) == 0) {
        for (int c = 0; c < 3; ++c) ASSERT_EQ(a[c], b[c]);
        continue;
      }
      // 8-bit codes: L* and hue within their rounding
      const auto la = lab_of(a), lb = lab_of(b);
      EXPECT_NEAR(la[0], lb[0], 0.6) << x << "," << y;
      const double ha = std::atan2(la[2], la[1]), hb = std::atan2(lb[2], lb[1]);
      EXPECT_NEAR(std::remainder(ha - hb, 2 * M_PI), 0, 0.03) << x << "," << y;
      const double ca = std::hypot(la[1], la[2]), cb = std::hypot(lb[1], lb[2]);
      raised += cb > ca + 2;
      lowered += cb < ca - 2;
    }
  // the more colourful disc gains chroma inside its edge, the ground loses it outside
  EXPECT_GT(raised, 100);
  EXPECT_GT(lowered, 100);
  EXPECT_GT(lab_of(r.r.output.pixel(60, 22))[1], lab_of(p.pixel(60, 22))[1] + 2);  // inside, near the top edge
}

TEST(Channels, SaturationKeepsHueAndValueAndBoundedGainStaysInRange) {
  const photo::Photo p = color_photo();
  Options o = opts(3);
  o.channel = Channel::Saturation;
  const Result r = enhance(p, svg_set(120, 100, kDiscStroke), o);
  int changed = 0;
  for (std::size_t i = 0; i < p.pixel_count(); ++i) {
    const float* a = p.samples.data() + 3 * i;
    const float* b = r.r.output.samples.data() + 3 * i;
    const float va = std::max({a[0], a[1], a[2]}), vb = std::max({b[0], b[1], b[2]});
    EXPECT_EQ(va, vb);
    // hue: the ratio (mid - min) / (max - min) is kept
    const float na = std::min({a[0], a[1], a[2]}), nb = std::min({b[0], b[1], b[2]});
    const float ma = a[0] + a[1] + a[2] - va - na, mb = b[0] + b[1] + b[2] - vb - nb;
    if (vb - nb > 0.05f) EXPECT_NEAR((ma - na) / (va - na), (mb - nb) / (vb - nb), 1e-5);
    changed += a[1] != b[1] || a[2] != b[2];
  }
  EXPECT_GT(changed, 200);
  // the bounded gain: g c / (1 + (g - 1) c) never leaves [0, 1] and is the gain g for small c
  for (double g : {0.01, 0.5, 2.0, 100.0})
    for (double c = 0; c <= 1; c += 0.125) {
      EXPECT_GE(bounded_gain(c, g), 0);
      EXPECT_LE(bounded_gain(c, g), 1 + 1e-12);
    }
  EXPECT_NEAR(bounded_gain(1e-6, 3) / 1e-6, 3, 1e-4);
  EXPECT_DOUBLE_EQ(bounded_gain(1, 3), 1);
}

TEST(Channels, RgbWithARedHaloChangesOnlyRedAndWhiteIsLuminance) {
  const photo::Photo p = test::step_photo(120, 80, 60, 0.3, 0.5);
  const std::string red = "<path data-surf2d-role=\"edge\" d=\"M60 -5 L60 85\" stroke=\"#ff0000\" stroke-width=\"10\"/>";
  Options o = opts(1);
  o.channel = Channel::Rgb;
  const Result r = enhance(p, svg_set(120, 80, red), o);
  int red_changed = 0;
  for (std::size_t i = 0; i < p.pixel_count(); ++i) {
    ASSERT_EQ(r.r.output.samples[3 * i + 1], p.samples[3 * i + 1]);
    ASSERT_EQ(r.r.output.samples[3 * i + 2], p.samples[3 * i + 2]);
    red_changed += r.r.output.samples[3 * i] != p.samples[3 * i];
  }
  EXPECT_GT(red_changed, 500);
  // a white halo is the luminance channel exactly
  const std::string white = "<path data-surf2d-role=\"edge\" d=\"M60 -5 L60 85\" stroke=\"#ffffff\" stroke-width=\"10\"/>";
  const Result w = enhance(p, svg_set(120, 80, white), o);
  Options lum = opts(1);
  const Result l = enhance(p, svg_set(120, 80, white), lum);
  for (std::size_t i = 0; i < p.samples.size(); ++i) ASSERT_NEAR(w.r.output.samples[i], l.r.output.samples[i], 1e-6);
}

TEST(Channels, GreyGivesAGreyPictureAndChromaOfAGreyPhotoIsRefused) {
  const photo::Photo p = color_photo();
  Options o = opts(1);
  o.channel = Channel::Grey;
  const Result r = enhance(p, svg_set(120, 100, kDiscStroke), o);
  EXPECT_EQ(r.r.output.channels, 1);
  EXPECT_FALSE(r.r.curves.curves.empty());
  photo::Photo g = test::synthetic(120, 100, [](double x, double y) { return std::hypot(x - 60, y - 50) < 30 ? 0.7 : 0.3; }, 1);
  g.source = "grey.png";
  o.channel = Channel::Chroma;
  const std::string m = message_of([&] { enhance(g, svg_set(120, 100, kDiscStroke), o); });
  EXPECT_NE(m.find("grey.png"), std::string::npos) << m;
  EXPECT_NE(m.find("--channel luminance"), std::string::npos) << m;
}

TEST(EdgeStrokes, TheFieldOfABoxEqualsTheWholePhotosInsideIt) {
  const photo::Photo p = color_photo();
  const cornsweet::LinearImage lin = cornsweet::linearize(p);
  const EdgeField whole = edge_field(lin), part = edge_field(lin, Box2{30, 20, 90, 80});
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 120; ++x) {
      if (x >= 30 && x < 90 && y >= 20 && y < 80) {
        ASSERT_NEAR(part.gradient.at(x, y), whole.gradient.at(x, y), 1e-4) << x << "," << y;
        ASSERT_NEAR(part.a.at(x, y), whole.a.at(x, y), 1e-4) << x << "," << y;
      } else if (x < 15 || y < 5 || x >= 105 || y >= 95) {
        ASSERT_EQ(part.gradient.at(x, y), 0) << x << "," << y;  // not computed there
      }
    }
}
