// core/huge_pages.h: the hint never changes a buffer's contents, whatever
// its alignment and size, and ignores small or null buffers.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "core/huge_pages.h"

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

TEST(HugePages, SmallOrNullBuffersAreLeftAlone) {
  advise_huge_pages(nullptr, std::size_t{64} << 20);
  std::vector<float> small(1000, 1.5f);
  advise_huge_pages(small.data(), small.size() * sizeof(float));
  for (float v : small) ASSERT_EQ(v, 1.5f);
}

}  // namespace
}  // namespace surf2d
