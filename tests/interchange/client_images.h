#pragma once
// Helpers of the client tests (test_clients*.cpp): scratch directories,
// running a client (a missing client fails the test, it is not skipped),
// pictures over white, PSNR and the mask without the outline band.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "gradmesh/image.h"

namespace surf2d::clients {

namespace fs = std::filesystem;

inline fs::path scratch() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "_" + info->name();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  fs::path p = fs::temp_directory_path() / ("surf2d_clients_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

inline std::string quote(const fs::path& p) { return "'" + p.string() + "'"; }

/// Runs a client; fails the test (not skips) when the program is missing.
inline void run(const std::string& program, const std::string& args) {
  const std::string which = "command -v " + program + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(which.c_str()), 0)
      << program << " is not installed: run scripts/install-deps.sh (poppler-utils, mupdf-tools, ghostscript, inkscape)";
  const std::string cmd = program + " " + args + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

/// RGB over white, 0..255.
struct Rgb {
  int w = 0, h = 0;
  std::vector<double> v;  // 3 per pixel
  std::vector<float> alpha;
  const double* at(int x, int y) const { return v.data() + 3 * (static_cast<size_t>(y) * w + x); }
};

inline Rgb over_white(const Image& im) {
  Rgb r;
  r.w = im.width;
  r.h = im.height;
  r.v.resize(3 * static_cast<size_t>(r.w) * r.h);
  r.alpha.resize(static_cast<size_t>(r.w) * r.h);
  for (int y = 0; y < r.h; ++y)
    for (int x = 0; x < r.w; ++x) {
      const auto p = im.at(x, y);
      r.alpha[static_cast<size_t>(y) * r.w + x] = p[3];
      for (int c = 0; c < 3; ++c)
        r.v[3 * (static_cast<size_t>(y) * r.w + x) + c] = 255.0 * (p[c] * p[3] + (1 - p[3]));
    }
  return r;
}

inline Rgb box_down(const Image& big, int factor) {
  Image small(big.width / factor, big.height / factor);
  for (int y = 0; y < small.height; ++y)
    for (int x = 0; x < small.width; ++x) {
      double acc[4] = {0, 0, 0, 0};
      for (int j = 0; j < factor; ++j)
        for (int i = 0; i < factor; ++i) {
          const auto p = big.at(x * factor + i, y * factor + j);
          for (int c = 0; c < 3; ++c) acc[c] += p[c] * p[3] + (1 - p[3]);  // over white
        }
      float* q = small.pixel(x, y);
      for (int c = 0; c < 3; ++c) q[c] = static_cast<float>(acc[c] / (factor * factor));
      q[3] = 1;
    }
  return over_white(small);
}

/// PSNR over the pixels where mask is true.
inline double psnr(const Rgb& a, const Rgb& b, const std::vector<char>& mask) {
  double se = 0;
  long long n = 0;
  for (int y = 0; y < a.h; ++y)
    for (int x = 0; x < a.w; ++x) {
      if (!mask[static_cast<size_t>(y) * a.w + x]) continue;
      for (int c = 0; c < 3; ++c) {
        const double d = a.at(x, y)[c] - b.at(x, y)[c];
        se += d * d;
      }
      n += 3;
    }
  if (n == 0) return 0;
  const double mse = se / n;
  return mse <= 0 ? 99.0 : 10 * std::log10(255.0 * 255.0 / mse);
}

/// Pixels not within one pixel of a partially covered pixel of the reference.
inline std::vector<char> inner_mask(const Rgb& ref) {
  std::vector<char> m(static_cast<size_t>(ref.w) * ref.h, 1);
  for (int y = 0; y < ref.h; ++y)
    for (int x = 0; x < ref.w; ++x) {
      const float a = ref.alpha[static_cast<size_t>(y) * ref.w + x];
      if (a > 0 && a < 1)
        for (int j = -1; j <= 1; ++j)
          for (int i = -1; i <= 1; ++i) {
            const int xx = x + i, yy = y + j;
            if (xx >= 0 && yy >= 0 && xx < ref.w && yy < ref.h) m[static_cast<size_t>(yy) * ref.w + xx] = 0;
          }
    }
  return m;
}

}  // namespace surf2d::clients
