#pragma once
// Runs a `surf2d` command in-process (apps/cli.h) for the command harnesses
// (fuzz_check, fuzz_render, fuzz_offset), with stdout and stderr captured, and
// checks what a user would see: exit 0 or 1 (a bad file is never a usage
// error, 2, and never a crash), every error naming the input file, and no
// message leaking library internals.
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "fuzz/harness.h"

namespace surf2d::fuzz {

struct CliRun {
  int code = -1;
  std::string out, err;
};

/// The memory guard's limit inside the harnesses: below libFuzzer's RSS limit
/// (scripts/fuzz.sh, 2560 MB), so an input the guard lets through but that
/// exhausts memory anyway is an OOM finding: the guard underestimated.
inline void limit_memory_for_fuzzing() {
  static const bool done = [] { return ::setenv("SURF2D_MEMORY_LIMIT", "1536M", 0) == 0; }();
  (void)done;
}

inline CliRun run_command(std::vector<std::string> args) {
  limit_memory_for_fuzzing();
  args.insert(args.begin(), "surf2d");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::ostringstream out, err;
  std::streambuf* old_out = std::cout.rdbuf(out.rdbuf());
  std::streambuf* old_err = std::cerr.rdbuf(err.rdbuf());
  CliRun r;
  r.code = app::run_cli(static_cast<int>(args.size()), argv.data());
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

/// The checks above; `input` is the path given to the command.
inline void check_command(const CliRun& r, const std::string& input, const std::string& command) {
  const std::string ctx = "surf2d " + command + " (exit " + std::to_string(r.code) + "): ";
  if (r.code == 2) finding(ctx + "a usage error caused by the file's contents: " + r.err);
  if (r.code != 0 && r.code != 1) finding(ctx + "unexpected exit code: " + r.err);
  std::istringstream lines(r.err);
  std::string line;
  bool any_error = false;
  while (std::getline(lines, line)) {
    const bool is_error = line.rfind("surf2d: error: ", 0) == 0;
    const bool is_warning = line.rfind("surf2d: warning: ", 0) == 0;
    if (!is_error && !is_warning) continue;
    any_error = any_error || is_error;
    if (const char* b = leaked_internal(line)) finding(ctx + "message leaks internals ('" + b + "'): " + line);
    if (is_error && line.find(input) == std::string::npos) finding(ctx + "the error does not name " + input + ": " + line);
  }
  if (r.code == 1 && !any_error) finding(ctx + "failed without an error message: " + r.err);
}

}  // namespace surf2d::fuzz
