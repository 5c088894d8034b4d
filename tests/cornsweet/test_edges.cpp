// Edges (§7.3.1): detection on synthetic images, and linking into chains with
// junctions: T-junctions, loops, spurs, thick lines.
#include <gtest/gtest.h>

#include <cmath>

#include "cornsweet/colour.h"
#include "cornsweet/edges.h"
#include "halfedge/errors.h"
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
  Mask m = draw(160, 120, {{{0, 60}, {40, 60}}});
  for (int k = 0; k < 900; ++k) {
    const double a = k * M_PI / 450;
    m.at(static_cast<int>(std::lround(80 + 40 * std::cos(a))), static_cast<int>(std::lround(60 + 40 * std::sin(a)))) = 1;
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
