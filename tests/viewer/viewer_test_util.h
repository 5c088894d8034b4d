#pragma once
// Helpers of the tests that run surf2d-view under xvfb-run (Mesa llvmpipe).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "gradmesh/image.h"
#include "gradmesh/view.h"

namespace surf2d::viewer_test {

namespace fs = std::filesystem;

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

inline std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

inline int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Runs the viewer headless with `args` (a time limit guards against a script
/// that never quits); stdout and stderr go to `log`. Returns the exit code.
/// xvfb-run gets an X authority file of ours (`-f`): without one it makes a
/// temporary folder and exits 5, whatever the viewer returned, when it cannot
/// remove it (seen once in CI, sanitized, two tests at a time). Xvfb's own
/// messages (`-e`) are appended to the log when the run fails. Both files
/// live in the system's temporary folder and are removed afterwards.
inline int run_viewer(const std::string& args, const fs::path& log, const std::string& exe, const std::string& xvfb) {
  static int runs = 0;
  const std::string stem = "surf2d_xvfb_" + std::to_string(::getpid()) + "_" + std::to_string(runs++);
  const fs::path auth = fs::temp_directory_path() / (stem + ".xauth"), errors = fs::temp_directory_path() / (stem + ".log");
  std::ofstream{auth};  // xauth warns about a missing file
  const int code = run("timeout 300 " + xvfb + " -a -f " + q(auth) + " -e " + q(errors) +
                       " -s '-screen 0 1280x1024x24' " + exe + " " + args + " > " + q(log) + " 2>&1");
  if (code != 0) std::ofstream(log, std::ios::app) << slurp(errors);
  std::error_code ec;
  fs::remove(auth, ec);
  fs::remove(errors, ec);
  return code;
}

/// The view and size a "cache" screenshot logged ("cache screenshot PATH (WxH) view x0 y0 x1 y1").
struct LoggedShot {
  int width = 0, height = 0;
  View view;
  bool found = false;
};
inline LoggedShot logged_shot(const std::string& log, const fs::path& path) {
  LoggedShot s;
  const std::string key = "cache screenshot " + path.string() + " (";
  const size_t at = log.find(key);
  if (at == std::string::npos) return s;
  std::istringstream in(log.substr(at + key.size()));
  char x = 0, paren = 0;
  std::string word;
  in >> s.width >> x >> s.height >> paren >> word >> s.view.x0 >> s.view.y0 >> s.view.x1 >> s.view.y1;
  s.found = static_cast<bool>(in) && word == "view";
  return s;
}

/// PSNR over RGB and alpha, colours weighted by alpha (identical: 200).
inline double psnr(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height) return -1;
  double se = 0;
  long n = 0;
  for (int r = 0; r < a.height; ++r)
    for (int c = 0; c < a.width; ++c) {
      const auto x = a.at(c, r), y = b.at(c, r);
      for (int k = 0; k < 3; ++k) {
        const double d = double(x[k]) * x[3] - double(y[k]) * y[3];
        se += d * d;
      }
      se += double(x[3] - y[3]) * (x[3] - y[3]);
      n += 4;
    }
  const double mse = se / n;
  return mse == 0 ? 200 : 10 * std::log10(1 / mse);
}

/// Number of pixels that differ in any channel.
inline long differing_pixels(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height) return -1;
  long n = 0;
  for (int r = 0; r < a.height; ++r)
    for (int c = 0; c < a.width; ++c) {
      const auto x = a.at(c, r), y = b.at(c, r);
      if (x[0] != y[0] || x[1] != y[1] || x[2] != y[2] || x[3] != y[3]) ++n;
    }
  return n;
}

/// A fresh temporary folder named after `prefix`, the process and the
/// running test, removed with everything in it at the end of the scope.
struct TempDir {
  fs::path dir;
  explicit TempDir(const std::string& prefix) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          (prefix + "_" + std::to_string(::getpid()) + "_" + (info ? info->name() : std::string("test")));
    fs::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

}  // namespace surf2d::viewer_test
