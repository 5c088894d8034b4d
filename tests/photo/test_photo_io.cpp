// photo/: every layout round-trips exactly (PNG, TIFF) or closely (JPEG); ICC
// profiles and EXIF survive; orientation is applied; bad files are refused
// with messages naming them, before any pixel buffer is allocated.
#include <gtest/gtest.h>

#include <exiv2/exiv2.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "photo/io.h"

using namespace surf2d;
using namespace surf2d::photo;

namespace {

const char* kAstronaut = "/usr/lib/python3/dist-packages/skimage/data/astronaut.png";  // has an iCCP chunk
const char* kMinolta = "/usr/share/doc/opencv-doc/examples/text/scenetext02.jpg";     // EXIF from a camera
const char* kHubble = "/usr/lib/python3/dist-packages/skimage/data/hubble_deep_field.jpg";  // ICC + EXIF

void need(const char* path) {
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " is missing: run scripts/install-deps.sh";
}

Photo random_photo(int w, int h, int channels, int depth, unsigned seed) {
  Photo p = make_photo(w, h, channels, depth);
  std::mt19937 rng(seed);
  const int max = depth == 16 ? 65535 : 255;
  std::uniform_int_distribution<int> code(0, max);
  for (float& v : p.samples) v = code(rng) / float(max);
  return p;
}

std::filesystem::path temp(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / "surf2d_photo_tests";
  std::filesystem::create_directories(dir);
  return dir / name;
}

std::vector<std::uint8_t> file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void expect_same_codes(const Photo& a, const Photo& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.channels, b.channels);
  ASSERT_EQ(a.bit_depth, b.bit_depth);
  for (std::size_t i = 0; i < a.samples.size(); ++i)
    ASSERT_EQ(to_code(a.samples[i], a.bit_depth), to_code(b.samples[i], b.bit_depth)) << "sample " << i;
}

}  // namespace

TEST(PhotoIo, PngAndTiffRoundTripEveryLayoutExactly) {
  for (Format f : {Format::Png, Format::Tiff})
    for (int channels = 1; channels <= 4; ++channels)
      for (int depth : {8, 16}) {
        SCOPED_TRACE(std::string(format_name(f)) + " channels " + std::to_string(channels) + " depth " +
                     std::to_string(depth));
        const Photo p = random_photo(37, 23, channels, depth, 7 * channels + depth);
        const auto bytes = encode_photo(p, f);
        ASSERT_EQ(format_from_signature(bytes.data(), bytes.size()), f);
        const PhotoInfo info = probe_photo(bytes.data(), bytes.size(), "mem");
        EXPECT_EQ(info.width, 37);
        EXPECT_EQ(info.height, 23);
        EXPECT_EQ(info.channels, channels);
        EXPECT_EQ(info.bit_depth, depth);
        const Photo q = decode_photo(bytes.data(), bytes.size(), "mem");
        expect_same_codes(p, q);
      }
}

TEST(PhotoIo, DepthConversionOnWrite) {
  const Photo p = random_photo(16, 9, 3, 16, 3);
  WriteOptions o;
  o.bit_depth = 8;
  const auto bytes = encode_photo(p, Format::Png, o);
  const Photo q = decode_photo(bytes.data(), bytes.size(), "mem");
  EXPECT_EQ(q.bit_depth, 8);
  for (std::size_t i = 0; i < p.samples.size(); ++i) EXPECT_NEAR(q.samples[i], p.samples[i], 0.5 / 255 + 1e-6);
}

TEST(PhotoIo, TiffAssociatedAlphaIsStraightInMemoryAndPremultipliedOnDisk) {
  Photo p = make_photo(4, 1, 4, 16);
  const float px[4][4] = {{1, 0.5f, 0.25f, 1}, {1, 0.5f, 0.25f, 0.5f}, {0.2f, 0.4f, 0.6f, 0.25f}, {0, 0, 0, 0}};
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) p.samples[i * 4 + c] = px[i][c];
  p.meta.premultiplied_alpha = true;
  const auto bytes = encode_photo(p, Format::Tiff);
  const Photo q = decode_photo(bytes.data(), bytes.size(), "mem");
  EXPECT_TRUE(q.meta.premultiplied_alpha);
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(q.samples[i * 4 + c], px[i][c], 3.0 / 65535) << i << "," << c;
}

TEST(PhotoIo, JpegGreyAndRgbAreCloseAtHighQuality) {
  for (int channels : {1, 3}) {
    // a smooth image (JPEG is for photographs, not noise)
    Photo p = make_photo(64, 48, channels, 8);
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x)
        for (int c = 0; c < channels; ++c)
          p.pixel(x, y)[c] = to_code(0.5f + 0.4f * std::sin(0.1f * x + 0.07f * y + c), 8) / 255.0f;
    WriteOptions o;
    o.jpeg_quality = 95;
    const auto bytes = encode_photo(p, Format::Jpeg, o);
    const Photo q = decode_photo(bytes.data(), bytes.size(), "mem");
    ASSERT_EQ(q.channels, channels);
    double se = 0;
    for (std::size_t i = 0; i < p.samples.size(); ++i) se += std::pow(p.samples[i] - q.samples[i], 2);
    const double psnr = 10 * std::log10(1.0 / (se / p.samples.size()));
    EXPECT_GT(psnr, 40) << "channels " << channels;
  }
}

TEST(PhotoIo, JpegWarnsAboutAlphaAndSixteenBits) {
  const Photo p = random_photo(8, 8, 4, 16, 1);
  Warnings w;
  const auto bytes = encode_photo(p, Format::Jpeg, {}, &w);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("8 bits"), std::string::npos);
  EXPECT_NE(w[1].find("alpha"), std::string::npos);
  EXPECT_EQ(decode_photo(bytes.data(), bytes.size(), "mem").channels, 3);
}

TEST(PhotoIo, IccProfileIsCarriedToEveryFormat) {
  need(kAstronaut);
  const Photo in = read_photo(kAstronaut);
  ASSERT_GT(in.meta.icc.size(), 100u);
  for (Format f : {Format::Png, Format::Jpeg, Format::Tiff}) {
    Warnings w;
    const auto bytes = encode_photo(in, f, {}, &w);
    EXPECT_TRUE(w.empty()) << format_name(f) << ": " << (w.empty() ? "" : w[0]);
    const Photo out = decode_photo(bytes.data(), bytes.size(), "mem");
    EXPECT_EQ(out.meta.icc, in.meta.icc) << format_name(f);
  }
  WriteOptions strip;
  strip.keep_metadata = false;
  const auto bytes = encode_photo(in, Format::Png, strip);
  EXPECT_TRUE(decode_photo(bytes.data(), bytes.size(), "mem").meta.icc.empty());
}

namespace {
std::string exif_value(const std::vector<std::uint8_t>& bytes, const char* key) {
  auto image = Exiv2::ImageFactory::open(bytes.data(), static_cast<long>(bytes.size()));
  image->readMetadata();
  auto it = image->exifData().findKey(Exiv2::ExifKey(key));
  return it == image->exifData().end() ? std::string("<none>") : it->toString();
}
}  // namespace

TEST(PhotoIo, ExifIsCarriedAndOrientationIsAppliedThenReset) {
  need(kMinolta);
  const Photo in = read_photo(kMinolta);
  ASSERT_TRUE(in.meta.has_exif);
  EXPECT_EQ(in.meta.orientation, 1);
  // the same photo claiming orientation 6 (stored rotated: turn 90 degrees clockwise to view)
  Photo rotated = in;
  rotated.meta.orientation = 6;
  for (Format f : {Format::Jpeg, Format::Png, Format::Tiff}) {
    SCOPED_TRACE(format_name(f));
    const auto bytes = encode_photo(rotated, f);
    EXPECT_NE(exif_value(bytes, "Exif.Image.Make").find("MINOLTA"), std::string::npos);
    Photo back = decode_photo(bytes.data(), bytes.size(), "mem");
    EXPECT_EQ(back.meta.orientation, 6);
    const int w = back.width, h = back.height;
    const float corner = back.pixel(0, h - 1)[0];  // the stored bottom-left pixel is the viewed top-left
    apply_orientation(back);
    EXPECT_EQ(back.width, h);
    EXPECT_EQ(back.height, w);
    EXPECT_EQ(back.meta.orientation, 1);
    EXPECT_EQ(back.pixel(0, 0)[0], corner);
    const auto again = encode_photo(back, f);
    EXPECT_EQ(exif_value(again, "Exif.Image.Orientation"), "1");
    EXPECT_NE(exif_value(again, "Exif.Image.Make").find("MINOLTA"), std::string::npos);
    EXPECT_EQ(decode_photo(again.data(), again.size(), "mem").meta.orientation, 1);
  }
}

TEST(PhotoIo, EveryOrientationTurnsAKnownPatternUpright) {
  // upright 3 x 2 image with distinct values; orientation o stores it transformed
  const float up[2][3] = {{1, 2, 3}, {4, 5, 6}};
  struct Case {
    int o, w, h;
    float stored[6];
  };
  const Case cases[] = {{1, 3, 2, {1, 2, 3, 4, 5, 6}}, {2, 3, 2, {3, 2, 1, 6, 5, 4}}, {3, 3, 2, {6, 5, 4, 3, 2, 1}},
                        {4, 3, 2, {4, 5, 6, 1, 2, 3}}, {5, 2, 3, {1, 4, 2, 5, 3, 6}}, {6, 2, 3, {3, 6, 2, 5, 1, 4}},
                        {7, 2, 3, {6, 3, 5, 2, 4, 1}}, {8, 2, 3, {4, 1, 5, 2, 6, 3}}};
  for (const Case& c : cases) {
    Photo p = make_photo(c.w, c.h, 1, 8);
    for (int i = 0; i < 6; ++i) p.samples[i] = c.stored[i];
    p.meta.orientation = c.o;
    apply_orientation(p);
    ASSERT_EQ(p.width, 3) << c.o;
    ASSERT_EQ(p.height, 2) << c.o;
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 3; ++x) EXPECT_EQ(p.pixel(x, y)[0], up[y][x]) << "orientation " << c.o;
  }
}

TEST(PhotoIo, CameraJpegWithIccAndExifReadsAndProbes) {
  need(kHubble);
  const PhotoInfo info = probe_photo(kHubble);
  EXPECT_EQ(info.format, Format::Jpeg);
  EXPECT_EQ(info.width, 1000);
  EXPECT_EQ(info.height, 872);
  const Photo p = read_photo(kHubble);
  EXPECT_FALSE(p.meta.icc.empty());
  EXPECT_TRUE(p.meta.has_exif);
}

TEST(PhotoIo, BadFilesAreRefusedWithTheirName) {
  const Photo p = random_photo(40, 30, 3, 8, 5);
  for (Format f : {Format::Png, Format::Jpeg, Format::Tiff}) {
    SCOPED_TRACE(format_name(f));
    auto bytes = encode_photo(p, f);
    const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + bytes.size() / 2);
    try {
      decode_photo(cut.data(), cut.size(), "cut.img");
      ADD_FAILURE() << "a truncated file was accepted";
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("cut.img"), std::string::npos) << e.what();
    }
  }
  const std::uint8_t text[] = "hello, not an image";
  EXPECT_THROW(decode_photo(text, sizeof text, "t.png"), ParseError);
  EXPECT_THROW(decode_photo(text, 0, "empty.png"), ParseError);
  // a file that does not exist, and a directory
  EXPECT_THROW(read_photo(temp("missing.png")), IoError);
  EXPECT_THROW(read_photo(std::filesystem::temp_directory_path()), IoError);
}

TEST(PhotoIo, HugeImageIsRefusedFromItsHeaderWithAnEstimate) {
  // a PNG header claiming 100000 x 100000 pixels, and no pixel data
  Photo small = random_photo(2, 2, 3, 8, 1);
  auto bytes = encode_photo(small, Format::Png);
  // IHDR width / height live at bytes 16..23 (big-endian); the CRC is then wrong,
  // which libpng only notices after the limit check... so patch the CRC too.
  auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) bytes[at + k] = std::uint8_t(v >> (24 - 8 * k));
  };
  put32(16, 100000);
  put32(20, 100000);
  std::uint32_t crc = 0xffffffffu;
  for (std::size_t i = 12; i < 29; ++i) {
    crc ^= bytes[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  put32(29, ~crc);
  ReadOptions o;
  o.max_pixels = 100e6;
  o.bytes_per_pixel = 40;
  try {
    decode_photo(bytes.data(), bytes.size(), "huge.png", o);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("huge.png"), std::string::npos) << m;
    EXPECT_NE(m.find("10000 megapixels"), std::string::npos) << m;
    EXPECT_NE(m.find("GiB"), std::string::npos) << m;
  }
}

TEST(PhotoIo, WriteIsAtomicAndRefusesUnknownExtensions) {
  const Photo p = random_photo(8, 8, 3, 8, 2);
  const auto path = temp("atomic.png");
  write_photo(p, path);
  const auto before = file_bytes(path);
  EXPECT_THROW(write_photo(p, temp("x.bmp")), ArgumentError);
  Photo bad = p;
  bad.samples.pop_back();
  EXPECT_THROW(write_photo(bad, path), ArgumentError);
  EXPECT_EQ(file_bytes(path), before);  // the previous version is intact
}
