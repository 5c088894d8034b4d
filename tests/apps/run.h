#pragma once
// Runs the built `surf2d` binary from tests, in a scratch directory per test.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace surf2d::test {

namespace fs = std::filesystem;

struct RunResult {
  int code = -1;  ///< exit status, -1 when killed by a signal
  std::string out, err;
};

inline std::string quote(const fs::path& p) {
  std::string s = "'";
  for (char c : p.string()) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline fs::path example(const std::string& name) {
  return fs::path(SURF2D_SOURCE_DIR) / "examples" / (name + ".gmesh.json");
}

/// A fresh directory for the current test, removed by the destructor.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    path_ = fs::temp_directory_path() / ("surf2d_apps_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

/// Runs `surf2d ARGS` (ARGS already shell-quoted where needed) with stdout and
/// stderr captured into files of `dir`.
/// The progress display (apps/command_progress.h) is off unless `env` turns
/// it on: what it shows depends on the machine's speed. `env` is a prefix of
/// shell assignments ("SURF2D_PROGRESS=lines SURF2D_PROGRESS_DELAY=0").
inline RunResult run_surf2d_env(const std::string& env, const std::string& args, const ScratchDir& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = "SURF2D_PROGRESS=off " + env + " " + quote(SURF2D_EXE) + " " + args + " >" + quote(out) +
                          " 2>" + quote(err);
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

inline RunResult run_surf2d(const std::string& args, const ScratchDir& dir) { return run_surf2d_env("", args, dir); }

}  // namespace surf2d::test
