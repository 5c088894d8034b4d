// The renderer's tile grid finds exactly the primitives whose box meets a
// query box, in ascending order, also after primitives moved (including
// beyond the grid's bounds and to non-finite places).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "viewer/tile_grid.h"

namespace surf2d::viewer {
namespace {

FBox box(float x, float y, float w, float h) {
  FBox b;
  b.add(x, y);
  b.add(x + w, y + h);
  return b;
}

std::vector<int> brute(const std::vector<FBox>& boxes, const FBox& q) {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(boxes.size()); ++i)
    if (!boxes[i].empty() && boxes[i].finite() && boxes[i].meets(q)) out.push_back(i);
  return out;
}

TEST(TileGrid, QueriesEqualABruteForceSearchAfterMoves) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> pos(-10, 110), size(0, 6);
  std::vector<FBox> boxes(2000);
  for (auto& b : boxes) b = box(pos(rng), pos(rng), size(rng), size(rng));
  TileGrid g;
  g.reset(box(0, 0, 100, 100), 16, static_cast<int>(boxes.size()));
  for (int i = 0; i < static_cast<int>(boxes.size()); ++i) g.add(i, boxes[i]);
  auto box_of = [&](int i) { return boxes[i]; };
  for (int round = 0; round < 50; ++round) {
    for (int k = 0; k < 40; ++k) {  // move some primitives, some far out, one to NaN
      const int i = static_cast<int>(rng() % boxes.size());
      FBox now = box(pos(rng) * (k % 7 == 0 ? 3 : 1), pos(rng), size(rng), size(rng));
      if (k == 13) now = box(std::numeric_limits<float>::quiet_NaN(), 0, 1, 1);
      g.move(i, boxes[i], now);
      boxes[i] = now;
    }
    const FBox q = box(pos(rng), pos(rng), size(rng) * 8, size(rng) * 8);
    EXPECT_EQ(g.query(q, box_of), brute(boxes, q)) << "round " << round;
  }
  // A box beyond the bounds is still found by a query there.
  g.move(5, boxes[5], box(500, 500, 1, 1));
  boxes[5] = box(500, 500, 1, 1);
  EXPECT_EQ(g.query(box(499, 499, 3, 3), box_of), std::vector<int>{5});
}

}  // namespace
}  // namespace surf2d::viewer
