// The whole `surf2d check FILE` path in-process (apps/cmd_check.cpp: read,
// edits, validation, analysis, refinement, fold detection, the report): any
// bytes as a mesh file, named *.ply, *.off, *.gmesh.json or *.obj after its
// first bytes. Levels and scheme are chosen from the input (reproducible).
#include "fuzz/cli_runner.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d::fuzz;
  const std::string input = write_scratch("check" + mesh_extension(data), data).string();
  static const char* const schemes[] = {"ternary", "binary", "catmull-clark"};
  const unsigned c = choice(data, 0);
  std::vector<std::string> args = {"check", input, "--levels", std::to_string(c % 4), "--scheme", schemes[(c / 4) % 3]};
  if ((c / 12) % 4 == 0) args.push_back("--interpolate-positions");
  check_command(run_command(args), input, "check");
}
