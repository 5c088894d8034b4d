// core/huge_pages.h: the hint marks the 2 MiB-aligned part of a large
// buffer for huge pages (VmFlags "hg"), leaves small or null buffers alone,
// and never changes a buffer's contents, whatever its alignment and size.
#include <gtest/gtest.h>
#include <sys/mman.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/huge_pages.h"
#include "tests/core/smaps.h"

namespace surf2d {
namespace {

TEST(HugePages, HintKeepsTheContents) {
  for (std::size_t offset : {0, 1, 4095, 12345}) {
    std::vector<std::uint8_t> buffer(offset + (std::size_t{9} << 20));
    for (std::size_t i = 0; i < buffer.size(); ++i) buffer[i] = static_cast<std::uint8_t>(i * 2654435761u >> 24);
    advise_huge_pages(buffer.data() + offset, buffer.size() - offset);
    for (std::size_t i = 0; i < buffer.size(); i += 997)
      ASSERT_EQ(buffer[i], static_cast<std::uint8_t>(i * 2654435761u >> 24)) << "offset " << offset << " byte " << i;
    // Written after the hint: still ordinary memory.
    buffer.back() = 7;
    EXPECT_EQ(buffer.back(), 7);
  }
}

// Anonymous mappings of their own (not the allocator's, which a sanitizer
// replaces), so the flags seen are the hint's alone.
struct Mapping {
  explicit Mapping(std::size_t n) : bytes(n) {
    p = static_cast<char*>(mmap(nullptr, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
  }
  ~Mapping() {
    if (p != MAP_FAILED) munmap(p, bytes);
  }
  std::size_t bytes;
  char* p;
};

bool kernel_has_thp() { return std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled"); }

constexpr std::size_t kHuge = std::size_t{2} << 20;

char* first_huge_boundary(char* p) {
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  return p + (kHuge - a % kHuge) % kHuge;
}

bool marked(const void* p) { return test::vm_flags_of(p).find(" hg") != std::string::npos; }

TEST(HugePages, ALargeBufferIsMarkedWhereItHoldsWholeHugePages) {
  Mapping m(8 * kHuge);
  ASSERT_NE(m.p, MAP_FAILED);
  char* aligned = first_huge_boundary(m.p);
  EXPECT_FALSE(marked(aligned + kHuge)) << "marked before the hint";
  advise_huge_pages(m.p, m.bytes);
  // (a kernel without transparent huge pages refuses the hint: nothing marked)
  EXPECT_EQ(marked(aligned + kHuge), kernel_has_thp()) << test::vm_flags_of(aligned + kHuge);
}

TEST(HugePages, SmallOrNullBuffersAreLeftAlone) {
  advise_huge_pages(nullptr, std::size_t{64} << 20);
  // 3 MiB from a 2 MiB boundary: one whole huge page inside, but below the
  // 4 MiB threshold
  Mapping m(8 * kHuge);
  ASSERT_NE(m.p, MAP_FAILED);
  char* aligned = first_huge_boundary(m.p);
  const std::size_t n = kHugePageHintBytes - (std::size_t{1} << 20);
  for (std::size_t i = 0; i < n; i += 4096) aligned[i] = 3;
  advise_huge_pages(aligned, n);
  EXPECT_FALSE(marked(aligned + (std::size_t{1} << 20))) << test::vm_flags_of(aligned);
  for (std::size_t i = 0; i < n; i += 4096) ASSERT_EQ(aligned[i], 3);
}

}  // namespace
}  // namespace surf2d
