// Golden images: a few examples rendered small through the CLI and compared
// with tests/apps/golden/NAME.png (PSNR >= 40 dB on premultiplied RGBA, and
// the same coverage). Regenerate after a deliberate change of the renderer
// with SURF2D_UPDATE_GOLDEN=1 (then look at the images before committing).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "gradmesh/png.h"
#include "tests/apps/run.h"

namespace surf2d::test {
namespace {

constexpr int kGoldenWidth = 96;
constexpr double kMinPsnr = 40.0;

fs::path golden_path(const std::string& name) {
  return fs::path(SURF2D_SOURCE_DIR) / "tests" / "apps" / "golden" / (name + ".png");
}

/// PSNR in dB over premultiplied RGBA in [0,1] (infinity when identical).
double psnr(const Image& a, const Image& b) {
  double se = 0;
  const size_t n = static_cast<size_t>(a.width) * a.height;
  for (size_t i = 0; i < n; ++i) {
    const float* p = &a.pixels[4 * i];
    const float* q = &b.pixels[4 * i];
    for (int k = 0; k < 3; ++k) se += std::pow(double(p[k]) * p[3] - double(q[k]) * q[3], 2);
    se += std::pow(double(p[3]) - q[3], 2);
  }
  const double mse = se / (4.0 * n);
  return mse == 0 ? INFINITY : 10 * std::log10(1.0 / mse);
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, RenderMatches) {
  const std::string name = GetParam();
  ScratchDir dir;
  const fs::path png = dir / (name + ".png");
  const RunResult r = run_surf2d("render " + quote(example(name)) + " -o " + quote(png) + " --width " +
                                     std::to_string(kGoldenWidth),
                                 dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const Image image = read_png(png);
  const char* update = std::getenv("SURF2D_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    fs::copy_file(png, golden_path(name), fs::copy_options::overwrite_existing);
    std::cout << "updated " << golden_path(name) << '\n';
  }
  ASSERT_TRUE(fs::exists(golden_path(name)))
      << golden_path(name) << " is missing; run with SURF2D_UPDATE_GOLDEN=1 to create it";
  EXPECT_LT(fs::file_size(golden_path(name)), 100u * 1024);
  const Image golden = read_png(golden_path(name));
  ASSERT_EQ(image.width, golden.width);
  ASSERT_EQ(image.height, golden.height);
  const double db = psnr(image, golden);
  EXPECT_GE(db, kMinPsnr) << name << ": " << db << " dB against " << golden_path(name);
  // Coverage: the count of (mostly) opaque pixels agrees to 1 %.
  long covered_a = 0, covered_b = 0;
  for (size_t i = 3; i < image.pixels.size(); i += 4) {
    covered_a += image.pixels[i] > 0.5f;
    covered_b += golden.pixels[i] > 0.5f;
  }
  EXPECT_NEAR(covered_a, covered_b, 0.01 * covered_b + 2) << name;
}

INSTANTIATE_TEST_SUITE_P(Examples, Golden, ::testing::Values("grid", "decagon", "creases", "flower"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace surf2d::test
