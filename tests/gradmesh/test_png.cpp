#include <gtest/gtest.h>
#include <png.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "core/errors.h"
#include "gradmesh/png.h"

namespace surf2d {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("surf2d_gradmesh_png_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Image random_image(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  Image img(w, h);
  for (float& v : img.pixels) v = u(rng);
  return img;
}

std::vector<unsigned char> slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Image(w, h, threads): the same transparent-black image whatever the
// threads (large images have their pages made present first, core/huge_pages.h).
TEST(Image, ThreadedConstructionIsAllZero) {
  for (int threads : {0, 1, 2}) {
    Image img(1500, 1000, threads);  // 24 MB: over the huge-page threshold
    ASSERT_EQ(img.pixels.size(), size_t{1500} * 1000 * 4);
    size_t nonzero = 0;
    for (float v : img.pixels) nonzero += v != 0.0f;
    EXPECT_EQ(nonzero, 0u) << "threads " << threads;
  }
  EXPECT_THROW(Image(4, 4, -1), ArgumentError);
  EXPECT_THROW(Image(-1, 4, 2), ArgumentError);
}

TEST(Png, EightBitRoundTripIsExact) {
  const fs::path dir = temp_dir("rt8");
  const Image img = random_image(37, 23, 1);
  write_png(img, dir / "a.png", 8);
  int depth = 0;
  const Image back = read_png(dir / "a.png", &depth);
  EXPECT_EQ(depth, 8);
  ASSERT_EQ(back.width, 37);
  ASSERT_EQ(back.height, 23);
  EXPECT_EQ(to_rgba8(back), to_rgba8(img));
  // Quantisation is round-to-nearest.
  for (size_t i = 0; i < img.pixels.size(); ++i) ASSERT_NEAR(back.pixels[i], img.pixels[i], 0.5 / 255 + 1e-6);
  fs::remove_all(dir);
}

TEST(Png, SixteenBitRoundTripIsExact) {
  const fs::path dir = temp_dir("rt16");
  const Image img = random_image(19, 41, 2);
  write_png(img, dir / "b.png", 16);
  int depth = 0;
  const Image back = read_png(dir / "b.png", &depth);
  EXPECT_EQ(depth, 16);
  EXPECT_EQ(to_rgba16(back), to_rgba16(img));
  for (size_t i = 0; i < img.pixels.size(); ++i) ASSERT_NEAR(back.pixels[i], img.pixels[i], 0.5 / 65535 + 1e-7);
  // Re-encoding the decoded image reproduces the file byte for byte.
  EXPECT_EQ(encode_png(back, 16), slurp(dir / "b.png"));
  fs::remove_all(dir);
}

TEST(Png, OverwritesAtomically) {
  const fs::path dir = temp_dir("over");
  write_png(random_image(5, 5, 3), dir / "c.png");
  const Image second = random_image(6, 4, 4);
  write_png(second, dir / "c.png");
  EXPECT_EQ(to_rgba8(read_png(dir / "c.png")), to_rgba8(second));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  fs::remove_all(dir);
}

TEST(Png, UnwritablePathThrowsIoErrorAndLeavesNoTemp) {
  const fs::path dir = temp_dir("unwritable");
  { std::ofstream(dir / "plain_file") << "x"; }
  const fs::path target = dir / "plain_file" / "out.png";  // parent is not a directory
  try {
    write_png(random_image(4, 4, 5), target);
    FAIL() << "no throw";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_png(random_image(4, 4, 5), dir / "missing_dir" / "x.png"), IoError);
  // Only the plain file remains.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"plain_file"});
  fs::remove_all(dir);
}

TEST(Png, RejectsBadArguments) {
  EXPECT_THROW(encode_png(random_image(2, 2, 6), 12), ArgumentError);
  EXPECT_THROW(encode_png(Image(0, 3), 8), ArgumentError);
}

TEST(Png, CorruptFilesGiveClearErrors) {
  const std::vector<unsigned char> good = encode_png(random_image(30, 30, 7), 8);
  // Not a PNG at all.
  const std::string text = "hello, not a png file";
  try {
    decode_png(reinterpret_cast<const unsigned char*>(text.data()), text.size(), "notes.png");
    FAIL() << "no throw";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("notes.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a PNG"), std::string::npos) << e.what();
  }
  // Truncated in the middle of the image data.
  try {
    decode_png(good.data(), good.size() / 2, "half.png");
    FAIL() << "no throw";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("half.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("corrupt PNG"), std::string::npos) << e.what();
  }
  // Truncated inside the header.
  EXPECT_THROW(decode_png(good.data(), 20, "hdr.png"), ParseError);
  // A flipped byte in the pixel data (CRC or zlib error).
  std::vector<unsigned char> flipped = good;
  flipped[flipped.size() / 2] ^= 0x5a;
  EXPECT_THROW(decode_png(flipped.data(), flipped.size(), "flip.png"), ParseError);
  // Missing file: IoError.
  EXPECT_THROW(read_png("/nonexistent/surf2d/nothing.png"), IoError);
}

// Writes a PNG in another sample layout with libpng's simplified API.
std::vector<unsigned char> encode_with_format(png_uint_32 format, int w, int h, const std::vector<unsigned char>& px) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = w;
  image.height = h;
  image.format = format;
  png_alloc_size_t size = 0;
  EXPECT_TRUE(png_image_write_to_memory(&image, nullptr, &size, 0, px.data(), 0, nullptr));
  std::vector<unsigned char> out(size);
  EXPECT_TRUE(png_image_write_to_memory(&image, out.data(), &size, 0, px.data(), 0, nullptr));
  out.resize(size);
  return out;
}

TEST(Png, ReadsGrayAndRgb) {
  const std::vector<unsigned char> gray = {0, 51, 102, 255, 17, 200};
  const auto g = encode_with_format(PNG_FORMAT_GRAY, 3, 2, gray);
  const Image gi = decode_png(g.data(), g.size(), "gray.png");
  ASSERT_EQ(gi.width, 3);
  for (int i = 0; i < 6; ++i) {
    const auto p = gi.at(i % 3, i / 3);
    EXPECT_FLOAT_EQ(p[0], gray[i] / 255.0f);
    EXPECT_FLOAT_EQ(p[1], gray[i] / 255.0f);
    EXPECT_FLOAT_EQ(p[2], gray[i] / 255.0f);
    EXPECT_EQ(p[3], 1.0f);
  }
  const std::vector<unsigned char> rgb = {255, 0, 10, 1, 2, 3};
  const auto c = encode_with_format(PNG_FORMAT_RGB, 2, 1, rgb);
  const Image ci = decode_png(c.data(), c.size(), "rgb.png");
  EXPECT_EQ(to_rgba8(ci), (std::vector<std::uint8_t>{255, 0, 10, 255, 1, 2, 3, 255}));
}

}  // namespace
}  // namespace surf2d
