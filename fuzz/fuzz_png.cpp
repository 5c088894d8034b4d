// The PNG decoder (gradmesh/png.cpp, libpng): any bytes as a PNG. A PNG that
// decodes must re-encode (at its depth) and decode to the same samples.
#include "fuzz/harness.h"
#include "gradmesh/png.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  Image image;
  int depth = 0;
  if (!fuzz::expect_input_errors([&] {
        image = decode_png(reinterpret_cast<const unsigned char*>(data.data()), data.size(), fuzz::kInputName, &depth);
      }))
    return;
  fuzz::expect(depth == 8 || depth == 16, "decoded depth " + std::to_string(depth));
  const std::vector<unsigned char> bytes = encode_png(image, depth);
  int depth2 = 0;
  const Image back = decode_png(bytes.data(), bytes.size(), "round-trip", &depth2);
  fuzz::expect(depth2 == depth && back.width == image.width && back.height == image.height &&
                   back.pixels == image.pixels,
               "a decoded PNG changed when encoded and decoded again");
}
