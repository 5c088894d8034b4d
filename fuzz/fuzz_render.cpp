// Refines and renders whatever parses, in-process through the commands:
// `surf2d render FILE -o tiny.png` (8..39 pixels a side) or `surf2d refine
// FILE -o out.{obj,ply,gmesh.json}`, with levels, scheme, colour space and
// flags chosen from the input. What they write must read back: the PNG
// decodes to the size asked for, the refined mesh reads and validates.
#include "fuzz/cli_runner.h"
#include "gradmesh/png.h"
#include "halfedge/io.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  using namespace surf2d::fuzz;
  const std::string input = write_scratch("render" + mesh_extension(data), data).string();
  static const char* const schemes[] = {"ternary", "binary", "catmull-clark"};
  static const char* const spaces[] = {"lab", "srgb", "linear"};
  const unsigned a = choice(data, 1), b = choice(data, 2);
  std::vector<std::string> args;
  std::string output;
  int width = 0, height = 0;
  if (a % 2 == 0) {
    width = 8 + static_cast<int>(b % 32);
    height = 8 + static_cast<int>((b / 32) * 4 + a % 4);
    output = (scratch_dir() / "out.png").string();
    args = {"render", input, "-o", output, "-W", std::to_string(width), "-H", std::to_string(height)};
    if ((a / 2) % 4 != 0) args.insert(args.end(), {"--levels", std::to_string((a / 2) % 4)});
    if ((a / 8) % 4 == 0) args.push_back("--16bit");
  } else {
    static const char* const ext[] = {".obj", ".ply", ".gmesh.json"};
    output = (scratch_dir() / (std::string("out") + ext[b % 3])).string();
    args = {"refine", input, "-o", output, "-q", "--levels", std::to_string((a / 2) % 3)};
    if ((a / 8) % 4 == 0) args.push_back("--limit");
    if (b % 3 == 1 && (b / 3) % 2) args.push_back("--binary");
  }
  args.insert(args.end(), {"--scheme", schemes[(a / 32) % 3], "--space", spaces[(b / 96) % 3]});
  if ((a / 96) % 3 == 0) args.push_back("--interpolate-positions");
  std::error_code ec;
  std::filesystem::remove(output, ec);
  const CliRun r = run_command(args);
  check_command(r, input, args[0]);
  if (r.code != 0) return;
  if (args[0] == "render") {
    Image image;
    try {
      image = read_png(output);
    } catch (const std::exception& e) {
      finding(std::string("render wrote a PNG that does not decode: ") + e.what());
    }
    expect(image.width == width && image.height == height,
           "render wrote " + std::to_string(image.width) + "x" + std::to_string(image.height) + ", asked for " +
               std::to_string(width) + "x" + std::to_string(height));
  } else {
    try {
      read_mesh(output);
    } catch (const std::exception& e) {
      finding(std::string("refine wrote a mesh that does not read back: ") + e.what());
    }
  }
}
