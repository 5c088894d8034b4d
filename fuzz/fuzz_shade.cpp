// `surf2d shade DRAWING -o OUT.png` in-process on whatever reads as a shading
// drawing (JSON, or SVG when the input starts like XML): meshing (Solution 2,
// or 1 / --raster as the input chooses), the surfaces, the rasteriser, the
// composition, on a tiny image — or (one input in six) `--over` a tiny photo
// (§8.1.2: the heights applied with chapter 7's side correction). Exit 0 or 1
// only, errors naming the input, and a written PNG exactly when the command
// succeeded.
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "fuzz/cli_runner.h"
#include "photo/io.h"

namespace {

// A 24 x 16 ramp photo in the scratch directory, written once.
const std::string& photo_path() {
  static const std::string path = [] {
    surf2d::photo::Photo p = surf2d::photo::make_photo(24, 16, 3, 8);
    for (std::size_t i = 0; i < p.pixel_count(); ++i)
      for (int c = 0; c < 3; ++c) p.samples[i * 3 + c] = static_cast<float>((40 + 9 * (i % 24) + 30 * c) / 255.0);
    const std::string out = (surf2d::fuzz::scratch_dir() / "photo.png").string();
    surf2d::photo::write_photo(p, out);
    return out;
  }();
  return path;
}

}  // namespace

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  using namespace surf2d::fuzz;
  const size_t start = data.find_first_not_of(" \t\r\n\xef\xbb\xbf");
  const bool svg = start != std::string_view::npos && data[start] == '<';
  const std::string input = write_scratch(svg ? "drawing.svg" : "drawing.json", data).string();
  const std::string output = (scratch_dir() / "shaded.png").string();
  const unsigned c = choice(data, 5);
  std::vector<std::string> args = {"shade", input, "-o", output, "--width", std::to_string(8 + c % 40)};
  if ((c / 40) % 3 == 0) args.insert(args.end(), {"--solution", "1"});
  else if ((c / 40) % 3 == 1) args.push_back("--raster");
  if ((c / 120) % 2) args.insert(args.end(), {"--levels", "1"});
  if (choice(data, 6) % 6 == 0) args = {"shade", input, "-o", output, "--over", photo_path()};
  std::error_code ec;
  std::filesystem::remove(output, ec);
  const CliRun r = run_command(args);
  check_command(r, input, "shade");
  const bool written = std::filesystem::exists(output, ec);
  if (r.code == 0 && !written) finding("surf2d shade exited 0 without writing " + output);
  if (r.code != 0 && written) finding("surf2d shade failed (exit " + std::to_string(r.code) + ") but wrote " + output);
}
