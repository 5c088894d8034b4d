// core/heap.h: reserve_huge_page_heap() marks the heap range it grows for
// transparent huge pages (VmFlags "hg" in /proc/self/smaps) without touching
// it, and the allocator serves the next big blocks from there.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/heap.h"
#include "tests/core/smaps.h"

namespace {

/// Resident pages of this process (/proc/self/statm, second field), in bytes.
long long resident_bytes() {
  std::ifstream f("/proc/self/statm");
  long long size = 0, resident = 0;
  f >> size >> resident;
  return resident * 4096;
}

}  // namespace

TEST(Heap, ReservedRangeIsMarkedForHugePagesAndNotTouched) {
  surf2d::keep_freed_memory(surf2d::kKeepFreedMemoryCommand);
  const long long before = resident_bytes();
  surf2d::reserve_huge_page_heap(std::size_t{96} << 20);
  const long long grown = resident_bytes() - before;
  std::vector<char> v(std::size_t{64} << 20, 1);  // from the reserved heap range
  EXPECT_EQ(v[std::size_t{40} << 20], 1);
  const std::string flags = surf2d::test::vm_flags_of(v.data() + (std::size_t{32} << 20));
  ASSERT_FALSE(flags.empty()) << "no mapping holds the vector";
  // glibc's heap (below the program break), not a sanitizer's allocator
  // (mmap, with shadow memory of its own)
  const bool heap = reinterpret_cast<std::uintptr_t>(v.data()) < reinterpret_cast<std::uintptr_t>(sbrk(0));
  if (heap) EXPECT_LT(grown, 8LL << 20) << "the reservation touched its pages";
  if (heap && std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled"))
    EXPECT_NE(flags.find(" hg"), std::string::npos) << flags;
  else  // no THP in the kernel, or another allocator: nothing is marked, allocation works as before
    EXPECT_EQ(flags.find(" hg"), std::string::npos) << flags;
}
