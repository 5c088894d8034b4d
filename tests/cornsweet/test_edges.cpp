// Edges (§7.3.1): detection on synthetic images, and linking into chains with
// junctions: T-junctions, loops, spurs, thick lines.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cornsweet/color.h"
#include "cornsweet/edge_image.h"
#include "cornsweet/edges.h"
#include "cornsweet/svg_edges.h"
#include "core/errors.h"
#include "tests/cornsweet/synthetic.h"

using namespace surf2d;
using namespace surf2d::cornsweet;

namespace {

Mask draw(int w, int h, const std::vector<std::pair<Pixel, Pixel>>& lines, int thickness = 1) {
  Mask m(w, h);
  for (auto [a, b] : lines) {
    const int n = std::max(std::abs(b.x - a.x), std::abs(b.y - a.y));
    for (int k = 0; k <= n; ++k) {
      const int x = a.x + (b.x - a.x) * k / std::max(1, n), y = a.y + (b.y - a.y) * k / std::max(1, n);
      for (int dy = 0; dy < thickness; ++dy)
        for (int dx = 0; dx < thickness; ++dx)
          if (m.inside(x + dx, y + dy)) m.at(x + dx, y + dy) = 1;
    }
  }
  return m;
}

}  // namespace

TEST(Link, TJunctionGivesThreeChainsMeetingAtOnePoint) {
  const Mask m = draw(120, 120, {{{10, 60}, {110, 60}}, {{60, 61}, {60, 110}}});
  const EdgeNetwork net = link_edges(m);
  ASSERT_EQ(net.junctions.size(), 1u);
  ASSERT_EQ(net.chains.size(), 3u);
  const Vec2 j = net.junctions[0];
  EXPECT_NEAR(j.x, 60.5, 1.5);
  EXPECT_NEAR(j.y, 60.5, 1.5);
  for (const Chain& c : net.chains) {
    EXPECT_FALSE(c.closed);
    const bool at_front = c.junction[0] == 0, at_back = c.junction[1] == 0;
    ASSERT_TRUE(at_front != at_back);
    EXPECT_EQ(at_front ? c.points.front() : c.points.back(), j);  // exactly the shared point
    EXPECT_GT(c.length(), 40);
  }
}

TEST(Link, ShortSpursArePrunedAndTheRestJoined) {
  const Mask m = draw(200, 80, {{{10, 40}, {190, 40}}, {{100, 41}, {100, 46}}});
  const EdgeNetwork net = link_edges(m);
  ASSERT_EQ(net.chains.size(), 1u);
  EXPECT_TRUE(net.chains[0].junction[0] < 0 && net.chains[0].junction[1] < 0);
  EXPECT_NEAR(net.chains[0].length(), 180, 2);
}

TEST(Link, RingsAreClosedChainsAndShortBitsDisappear) {
  Mask m(100, 100);
  for (int k = 0; k < 720; ++k) {
    const double a = k * M_PI / 360;
    m.at(static_cast<int>(50 + 30 * std::cos(a)), static_cast<int>(50 + 30 * std::sin(a))) = 1;
  }
  m.at(5, 5) = m.at(6, 5) = 1;  // a two-pixel fleck
  const EdgeNetwork net = link_edges(m);
  ASSERT_EQ(net.chains.size(), 1u);
  EXPECT_TRUE(net.chains[0].closed);
  EXPECT_TRUE(net.junctions.empty());
  EXPECT_NEAR(net.chains[0].length(), 2 * M_PI * 30, 12);
}

TEST(Link, ThickAndStaircaseLinesBecomeOneChainWithoutJunctions) {
  const Mask thick = draw(200, 100, {{{10, 20}, {190, 80}}}, 3);
  const EdgeNetwork a = link_edges(thick);
  ASSERT_EQ(a.chains.size(), 1u);
  EXPECT_TRUE(a.junctions.empty());
  const Mask stairs = draw(200, 100, {{{10, 10}, {190, 70}}});
  const EdgeNetwork b = link_edges(stairs);
  ASSERT_EQ(b.chains.size(), 1u);
  EXPECT_TRUE(b.junctions.empty());
  for (std::size_t i = 1; i < b.chains[0].points.size(); ++i)  // 8-connected, minimal
    EXPECT_LE(norm(b.chains[0].points[i] - b.chains[0].points[i - 1]), std::sqrt(2.0) + 1e-9);
}

TEST(Link, LoopThroughAJunctionIsSplitInTwo) {
  // a ring touched by a line: the ring's chain would start and end at the junction
  Mask m = draw(200, 120, {{{0, 60}, {60, 60}}});
  for (int k = 0; k < 900; ++k) {
    const double a = k * M_PI / 450;
    m.at(static_cast<int>(std::lround(100 + 40 * std::cos(a))), static_cast<int>(std::lround(60 + 40 * std::sin(a)))) = 1;
  }
  const EdgeNetwork net = link_edges(m);
  for (const Chain& c : net.chains)
    if (!c.closed) EXPECT_FALSE(c.junction[0] >= 0 && c.junction[0] == c.junction[1]);
  EXPECT_GE(net.chains.size(), 3u);
}

TEST(Detect, StepEdgeIsFoundOnceAndInPlace) {
  const photo::Photo p = test::step_photo(160, 100, 80, 0.25, 0.7);
  const LinearImage lin = linearize(p);
  const Mask m = detect_edges(lin.lstar);
  int on = 0;
  for (int y = 5; y < 95; ++y)
    for (int x = 0; x < 160; ++x)
      if (m.at(x, y)) {
        ++on;
        EXPECT_NEAR(x, 79.5, 1.0) << "row " << y;
      }
  EXPECT_GE(on, 85);
  EXPECT_LE(on, 95);
  // a flat image has no edges; bad thresholds are refused
  const photo::Photo flat = test::synthetic(50, 50, [](double, double) { return 0.4; });
  EXPECT_EQ(detect_edges(linearize(flat).lstar).count(), 0u);
  EdgeOptions bad;
  bad.low = 5;
  bad.high = 2;
  EXPECT_THROW(detect_edges(lin.lstar, bad), ArgumentError);
}

TEST(SvgEdges, PathsBecomeChainsInPhotoPixelsWithJunctions) {
  const auto file = std::filesystem::temp_directory_path() / "surf2d_cornsweet_edges.svg";
  {
    std::ofstream out(file);
    // a 100 x 50 page mapped onto a 200 x 100 photo; two paths meeting at (50, 25), one circle
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 100 50\">"
           "<path d=\"M 10 25 L 50 25\"/><path d=\"M 50 25 L 90 10\" fill=\"none\" stroke=\"red\"/>"
           "<circle cx=\"75\" cy=\"35\" r=\"10\"/></svg>";
  }
  Warnings w;
  const EdgeNetwork net = read_svg_edges(file, 200, 100, &w);
  std::filesystem::remove(file);
  ASSERT_EQ(net.chains.size(), 3u);
  ASSERT_EQ(net.junctions.size(), 1u);
  EXPECT_NEAR(net.junctions[0].x, 100, 1e-9);
  EXPECT_NEAR(net.junctions[0].y, 50, 1e-9);
  int closed = 0;
  for (const Chain& c : net.chains) {
    closed += c.closed;
    for (std::size_t i = 1; i < c.points.size(); ++i) EXPECT_LE(norm(c.points[i] - c.points[i - 1]), 1.2);
    if (c.closed) {
      for (Vec2 p : c.points) EXPECT_NEAR(std::hypot((p.x - 150) / 2, (p.y - 70) / 2), 10, 0.05);
    } else {
      EXPECT_TRUE(c.junction[0] == 0 || c.junction[1] == 0);
    }
  }
  EXPECT_EQ(closed, 1);
}

TEST(SvgEdges, AnSvgWithoutPathsIsRefused) {
  const auto file = std::filesystem::temp_directory_path() / "surf2d_cornsweet_empty.svg";
  {
    std::ofstream out(file);
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 10 10\"><title>nothing</title></svg>";
  }
  EXPECT_THROW(read_svg_edges(file, 10, 10), InputError);
  std::filesystem::remove(file);
}

TEST(SvgEdges, PartsOffThePhotoAreDroppedAndAClosedPathLeavingItOpens) {
  // a 100 x 100 photo; a circle of radius 60 about (0, 50) leaves the box of
  // the pixel centres through its top and bottom; a path wholly outside is dropped
  const std::string text =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 100 100\">"
      "<circle cx=\"0\" cy=\"50\" r=\"60\"/><path d=\"M 300 300 L 400 400 C 500 300 600 800 900 900\"/></svg>";
  const EdgeNetwork net = parse_svg_edges(text, "clip.svg", 100, 100);
  ASSERT_EQ(net.chains.size(), 1u);
  const Chain& c = net.chains[0];
  EXPECT_FALSE(c.closed);
  for (Vec2 p : c.points) {  // exactly inside (chains must lie on the photo)
    EXPECT_GE(p.x, 0.5);
    EXPECT_LE(p.x, 99.5);
    EXPECT_GE(p.y, 0.5);
    EXPECT_LE(p.y, 99.5);
    EXPECT_NEAR(std::hypot(p.x, p.y - 50), 60, 0.1);
  }
  // what stays inside [0.5, 99.5]^2 is the arc |angle| <= asin(49.5 / 60) (y leaves the box before x does)
  EXPECT_NEAR(c.length(), 60 * 2 * std::asin(49.5 / 60), 1.0);
}

// Lines through the photo from far outside, at odd slopes: the clipped end
// points land exactly on or inside the box of the pixel centres, never a
// rounding error outside it (fuzz/regressions/svg_edges).
TEST(SvgEdges, ClippedEndsLieExactlyOnThePhoto) {
  std::string text = "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 64 48\">";
  unsigned r = 12345;
  auto next = [&] {
    r = r * 1103515245u + 12345u;
    return static_cast<double>((r >> 8) % 100000) / 100000.0;
  };
  for (int k = 0; k < 150; ++k) {  // (about 60 px each: within the 4 x pixels budget)
    const double a = 6.283185307179586 * next();
    const double cx = 8 + 48 * next(), cy = 6 + 36 * next();
    char buf[200];
    std::snprintf(buf, sizeof buf, "<path d=\"M %.9f %.9f L %.9f %.9f\"/>", cx - 90 * std::cos(a), cy - 90 * std::sin(a),
                  cx + 90 * std::cos(a), cy + 90 * std::sin(a));
    text += buf;
  }
  text += "</svg>";
  const EdgeNetwork net = parse_svg_edges(text, "lines.svg", 64, 48);
  ASSERT_FALSE(net.chains.empty());
  int points = 0;
  for (const Chain& c : net.chains)
    for (Vec2 p : c.points) {
      ++points;
      ASSERT_TRUE(p.x >= 0.5 && p.x <= 63.5 && p.y >= 0.5 && p.y <= 47.5) << "(" << p.x << ", " << p.y << ")";
    }
  EXPECT_GT(points, 150);
}

TEST(SvgEdges, PathsOnlyOffThePhotoOrAWrongPageAreRefusedWithTheFile) {
  try {
    parse_svg_edges("<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 10 10\"><path d=\"M 20 20 L 30 30\"/></svg>",
                    "outside.svg", 10, 10);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside.svg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside it"), std::string::npos) << e.what();
  }
  // a tiny page: one user unit is 10^6 photo pixels, and a dense zig-zag of
  // paths across the photo is far longer than 4 x its pixel count
  std::string zigzag = "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 0.00001 0.00001\"><path d=\"M 0 0";
  for (int k = 0; k < 3000; ++k) zigzag += k % 2 ? " L 0 0" : " L 0.00001 0.00001";
  zigzag += "\"/></svg>";
  try {
    parse_svg_edges(zigzag, "page.svg", 40, 30);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("page.svg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("viewBox"), std::string::npos) << e.what();
  }
}

TEST(SvgEdges, ManyTouchingPathsBecomeOneJunctionEach) {
  // 200 short paths in a row, each ending where the next starts: 199 junctions of two ends
  std::string text = "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 1000 100\">";
  for (int k = 0; k < 200; ++k)
    text += "<path d=\"M " + std::to_string(5 * k) + " 50 L " + std::to_string(5 * k + 5) + " 50\"/>";
  text += "</svg>";
  const EdgeNetwork net = parse_svg_edges(text, "row.svg", 1000, 100);
  EXPECT_EQ(net.chains.size(), 200u);
  ASSERT_EQ(net.junctions.size(), 199u);
  for (std::size_t j = 0; j < net.junctions.size(); ++j) EXPECT_NEAR(net.junctions[j].x, 5.0 * (j + 1), 1e-9);
}

TEST(EdgeImage, MinorityPixelsAreTheEdgesAndAFlatImageIsRefused) {
  photo::Photo e = photo::make_photo(20, 10, 2, 16);  // grey + alpha, 16-bit: alpha is ignored
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 20; ++x) {
      e.pixel(x, y)[0] = x == 7 ? 0.0f : 1.0f;  // a dark line on white
      e.pixel(x, y)[1] = 0.0f;
    }
  const Mask m = edge_mask_from_photo(e, 20, 10, "lines.png");
  EXPECT_EQ(m.count(), 10u);
  for (int y = 0; y < 10; ++y) EXPECT_EQ(m.at(7, y), 1);
  try {
    edge_mask_from_photo(e, 10, 20, "lines.png");
    FAIL() << "no exception";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("lines.png: the edge image is 20 x 10, the photo 10 x 20"), std::string::npos)
        << err.what();
  }
  for (int y = 0; y < 10; ++y) e.pixel(7, y)[0] = 1.0f;
  try {
    edge_mask_from_photo(e, 20, 10, "flat.png");
    FAIL() << "no exception";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("flat.png: the edge image has no edge pixels"), std::string::npos)
        << err.what();
  }
}
