// `surf2d offset DRAWING --solution 1|2 [--raster] [--fix-folds]` in-process
// on whatever parses as a drawing (offset/: Solutions 1 and 2, CGAL's segment
// Voronoi diagram, the distance transform, the checker), options chosen from
// the input.
#include "fuzz/cli_runner.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  using namespace surf2d::fuzz;
  const std::string input = write_scratch("drawing.json", data).string();
  const std::string output = (scratch_dir() / "meshes.obj").string();
  const unsigned c = choice(data, 3);
  std::vector<std::string> args = {"offset", input, "--solution", c % 2 ? "1" : "2", "-o", output};
  if ((c / 2) % 3 == 0) args.push_back("--raster");
  if ((c / 6) % 2) args.push_back("--fix-folds");
  if ((c / 12) % 4 == 0) args.push_back("--no-merge");
  std::error_code ec;
  std::filesystem::remove(output, ec);
  const CliRun r = run_command(args);
  check_command(r, input, "offset");
}
