// core/fill_vector.h: resize() of a FillVector touches no page of a large
// block (a std::vector's zero fill touches them all), large blocks get the
// huge-page hint, and everything else behaves as std::vector.
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <numeric>
#include <vector>

#include "core/fill_vector.h"
#include "tests/core/dirty_heap.h"
#include "tests/core/smaps.h"

namespace surf2d {
namespace {

/// Resident pages of [p, p + bytes) (mincore), in bytes.
std::size_t resident(const void* p, std::size_t bytes) {
  const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t begin = a & ~(page - 1), end = (a + bytes + page - 1) & ~(page - 1);
  std::vector<unsigned char> in((end - begin) / page);
  if (mincore(reinterpret_cast<void*>(begin), end - begin, in.data()) != 0) return static_cast<std::size_t>(-1);
  std::size_t n = 0;
  for (unsigned char c : in) n += (c & 1) ? page : 0;
  return n;
}

constexpr std::size_t kDoubles = std::size_t{8} << 20;  // 64 MiB: a block of its own (mmap), fresh pages

TEST(FillVector, ResizeTouchesNoPage) {
  std::vector<double> zeroed(kDoubles);
  // The check sees a value-initialised vector's pages (all written).
  EXPECT_GE(resident(zeroed.data(), kDoubles * sizeof(double)), kDoubles * sizeof(double));
  FillVector<double> v;
  v.resize(kDoubles);
  // At most the allocator's header (one page, or one huge page where the
  // kernel gives every aligned anonymous range huge pages) and a sanitizer's
  // fill of the first bytes: not the 64 MiB a zero fill touches.
  EXPECT_LE(resident(v.data(), kDoubles * sizeof(double)), (std::size_t{2} << 20) + (std::size_t{64} << 10));
  for (std::size_t i = 0; i < v.size(); i += 4096) v[i] = static_cast<double>(i);
  EXPECT_GE(resident(v.data(), kDoubles * sizeof(double)), kDoubles * sizeof(double) / 2);
  for (std::size_t i = 0; i < v.size(); i += 4096) ASSERT_EQ(v[i], static_cast<double>(i));
}

TEST(FillVector, LargeBlocksAreMarkedForHugePages) {
  FillVector<float> big(kDoubles);
  const std::string flags = test::vm_flags_of(big.data() + big.size() / 2);
  ASSERT_FALSE(flags.empty()) << "no mapping holds the vector";
  // (a kernel without transparent huge pages refuses the hint: nothing marked)
  EXPECT_EQ(flags.find(" hg") != std::string::npos,
            std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled"))
      << flags;
}

TEST(FillVector, BehavesAsAStdVectorOtherwise) {
  FillVector<int> a(1000, 7);  // (a value given: written)
  for (int x : a) ASSERT_EQ(x, 7);
  a.assign(10, 3);
  EXPECT_EQ(a, FillVector<int>(10, 3));
  FillVector<int> b;
  for (int i = 0; i < 100000; ++i) b.push_back(i);  // (reallocations move what was written)
  for (int i = 0; i < 100000; ++i) ASSERT_EQ(b[i], i);
  const FillVector<int> c = b;
  EXPECT_EQ(c, b);
  b.insert(b.end(), a.begin(), a.end());
  EXPECT_EQ(b.size(), 100010u);
  EXPECT_EQ(b.back(), 3);
  FillVector<double> d;
  d.resize(5);
  std::iota(d.begin(), d.end(), 1.0);
  d.resize(8, 9.0);  // (new elements take the value given)
  EXPECT_EQ(d, (FillVector<double>{1, 2, 3, 4, 5, 9, 9, 9}));
  d.resize(2);
  EXPECT_EQ(d, (FillVector<double>{1, 2}));
}

// fill_in_blocks: write() sees ascending, adjacent blocks covering [0, n)
// exactly once, each block already inside the vector's size, the storage is
// allocated once, and a large array gets the huge-page hint.
TEST(FillInBlocks, FillsAscendingBlocksOnceIntoOneAllocation) {
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{999}, std::size_t{1000}, std::size_t{4097}}) {
    std::vector<int> v(3, -5);  // (old contents are discarded)
    std::size_t next = 0;
    const int* data = nullptr;
    fill_in_blocks(v, n, 1000, [&](std::size_t i0, std::size_t i1) {
      ASSERT_EQ(i0, next);
      ASSERT_GT(i1, i0);
      ASSERT_LE(i1 - i0, 1000u);
      ASSERT_EQ(v.size(), i1);
      if (data == nullptr) data = v.data();
      ASSERT_EQ(v.data(), data);  // (no reallocation)
      for (std::size_t i = i0; i < i1; ++i) v[i] = static_cast<int>(3 * i + 1);
      next = i1;
    });
    EXPECT_EQ(next, n);
    ASSERT_EQ(v.size(), n);
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(v[i], static_cast<int>(3 * i + 1));
  }
  std::vector<double> big;
  fill_in_blocks(big, kDoubles, 1 << 16, [&](std::size_t i0, std::size_t i1) {
    for (std::size_t i = i0; i < i1; ++i) big[i] = static_cast<double>(i);
  });
  ASSERT_EQ(big.size(), kDoubles);
  EXPECT_EQ(big[kDoubles - 1], static_cast<double>(kDoubles - 1));
  const std::string flags = test::vm_flags_of(big.data() + big.size() / 2);
  EXPECT_EQ(flags.find(" hg") != std::string::npos,
            std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled"))
      << flags;
}

TEST(FillVector, TheDirtyHeapHandsOutNonZeroBytes) {
  // (tests/core/dirty_heap.h, which the tests of the arrays' writers use)
  test::DirtyHeap dirty;
  FillVector<unsigned char> v;
  v.resize(std::size_t{1} << 20);
  std::size_t zero = 0;
  for (unsigned char c : v) zero += c == 0;
  if (test::kDirtyHeapDirties)
    EXPECT_EQ(zero, 0u);
  else
    (void)zero;  // another allocator (ASan's): only the behaviour above is checked
}

}  // namespace
}  // namespace surf2d
