// The PNG reader's designed limits: an image larger than 2^28 pixels (or 2^20
// a side) is refused naming the size and the limit, and so is a header that
// claims more pixels than the file's bytes could hold even fully compressed,
// before the pixels are allocated (a 100-byte file used to ask for GiBs).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/errors.h"
#include "gradmesh/png.h"

using namespace surf2d;

namespace {

std::uint32_t crc32(const unsigned char* p, size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

void put32(unsigned char* p, std::uint32_t v) {
  p[0] = static_cast<unsigned char>(v >> 24);
  p[1] = static_cast<unsigned char>(v >> 16);
  p[2] = static_cast<unsigned char>(v >> 8);
  p[3] = static_cast<unsigned char>(v);
}

/// A valid 4 x 3 PNG whose IHDR then claims width x height (CRC fixed).
std::vector<unsigned char> png_claiming(std::uint32_t width, std::uint32_t height) {
  Image img(4, 3);
  std::vector<unsigned char> png = encode_png(img, 8);
  // signature (8) + length (4) + "IHDR" (4): width at 16, height at 20, CRC at 29.
  put32(&png[16], width);
  put32(&png[20], height);
  put32(&png[29], crc32(&png[12], 17));
  return png;
}

std::string parse_error(const std::vector<unsigned char>& png) {
  try {
    decode_png(png.data(), png.size(), "claims.png");
  } catch (const ParseError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ParseError";
  return {};
}

TEST(PngLimits, TheOriginalDecodes) {
  const std::vector<unsigned char> png = png_claiming(4, 3);
  const Image img = decode_png(png.data(), png.size(), "ok.png");
  EXPECT_EQ(img.width, 4);
  EXPECT_EQ(img.height, 3);
}

TEST(PngLimits, ImagesBeyondTheLimitAreRefusedNamingTheLimit) {
  std::string m = parse_error(png_claiming(60000, 60000));
  EXPECT_NE(m.find("claims.png: the PNG is 60000 x 60000 pixels; surf2d reads images of at most 268435456 pixels"),
            std::string::npos)
      << m;
  m = parse_error(png_claiming(1u << 21, 1));
  EXPECT_NE(m.find("1048576 pixels a side"), std::string::npos) << m;
}

TEST(PngLimits, AHeaderClaimingMoreThanTheDataCanHoldIsRefusedBeforeAllocating) {
  // 16000 x 16000 RGBA is within the limits (2.56e8 pixels, 1 GiB of samples)
  // but no ~100-byte file can hold it.
  const std::string m = parse_error(png_claiming(16000, 16000));
  EXPECT_NE(m.find("claims.png: the PNG header claims 16000 x 16000 pixels, more than its"), std::string::npos) << m;
  EXPECT_NE(m.find("truncated or corrupt"), std::string::npos) << m;
}

}  // namespace
