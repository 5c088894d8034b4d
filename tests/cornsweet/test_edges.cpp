// Edges (§7.3.1): detection on synthetic images, and linking into chains with
// junctions: T-junctions, loops, spurs, thick lines.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cornsweet/colour.h"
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
