// `surf2d cornsweet IN -o OUT` in-process on any bytes as a photograph
// (named .png, .jpg or .tif after its first bytes, as a user's file would be;
// at most 0.01 MP), with the method and a few options chosen from the input:
// exit 0 or 1 only, errors naming the file, nothing leaked, and an output
// that reads back with the input's size when the command succeeded.
#include "fuzz/cli_runner.h"
#include "photo/io.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  using namespace surf2d::fuzz;
  const auto fmt = photo::format_from_signature(reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
  const char* ext = !fmt || *fmt == photo::Format::Png ? ".png" : *fmt == photo::Format::Jpeg ? ".jpg" : ".tif";
  const std::string input = write_scratch(std::string("photo") + ext, data).string();
  const unsigned c = choice(data, 5);
  const char* methods[] = {"cornsweet", "cornsweet", "unsharp", "trentacoste", "local-laplacian"};
  const std::string output = (scratch_dir() / ((c / 8) % 2 ? "out.tif" : "out.png")).string();
  std::vector<std::string> args = {"cornsweet", input, "-o", output, "--max-megapixels", "0.01", "-q",
                                   "--method", methods[c % 5]};
  if ((c / 16) % 2) args.push_back("--measures");
  if ((c / 32) % 3 == 0) args.insert(args.end(), {"--sigma", "6"});
  std::error_code ec;
  std::filesystem::remove(output, ec);
  const CliRun r = run_command(args);
  check_command(r, input, "cornsweet");
  if (r.code == 0) {
    expect(std::filesystem::exists(output), "surf2d cornsweet: exit 0 without an output");
    const photo::PhotoInfo in = photo::probe_photo(reinterpret_cast<const std::uint8_t*>(data.data()), data.size(), input);
    const photo::PhotoInfo out = photo::probe_photo(output);
    const bool swapped = in.orientation >= 5 && in.orientation <= 8;
    expect(out.width == (swapped ? in.height : in.width) && out.height == (swapped ? in.width : in.height),
           "surf2d cornsweet: the output's size differs from the (upright) input's");
  }
}
