#pragma once
// Allocations kept alive while something is built, for tests that a result
// does not depend on the heap layout (tests/distance/voronoi_layout_test.cpp,
// tests/offset/test_layout.cpp): `count` blocks of random sizes (16 B to
// 64 KiB), every other one freed again, so later allocations fill holes of
// assorted sizes in an order set by the seed.
#include <cstddef>
#include <memory>
#include <random>
#include <vector>

namespace surf2d::test {

class HeapNoise {
 public:
  HeapNoise(unsigned seed, int count) {
    std::mt19937 rng(seed);
    std::vector<std::unique_ptr<char[]>> all;
    for (int i = 0; i < count; ++i) {
      const std::size_t size = 16u << (rng() % 13);
      all.emplace_back(new char[size + rng() % size]);
      all.back()[0] = char(i);  // touched: not optimised away
    }
    for (std::size_t i = 0; i < all.size(); ++i)
      if (rng() % 2) keep_.push_back(std::move(all[i]));
  }

 private:
  std::vector<std::unique_ptr<char[]>> keep_;
};

}  // namespace surf2d::test
