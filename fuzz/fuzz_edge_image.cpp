// The edge-image reader (`surf2d cornsweet --edges EDGES.png|jpg|tif`,
// cornsweet/edge_image.cpp) and the pipeline after it: any bytes as an edge
// picture (at most 96 x 96), its mask used as the edges of the picture
// itself (grey, alpha, 16-bit: whatever it decodes to), then the whole
// Cornsweet pipeline (fuzz/cornsweet_target.h says what must hold).
#include "cornsweet/edge_image.h"
#include "fuzz/cornsweet_target.h"
#include "photo/io.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  photo::ReadOptions ro;
  ro.max_pixels = 96 * 96;
  photo::Photo e;
  if (!fuzz::expect_input_errors([&] {
        e = photo::decode_photo(reinterpret_cast<const std::uint8_t*>(data.data()), data.size(), fuzz::kInputName, ro);
      }))
    return;
  photo::apply_orientation(e);
  cornsweet::Mask m;
  if (!fuzz::expect_input_errors([&] { m = cornsweet::edge_mask_from_photo(e, e.width, e.height, fuzz::kInputName); }))
    return;
  fuzz::expect(m.width == e.width && m.height == e.height && m.count() > 0, "an edge mask of the wrong size, or empty");
  cornsweet::UserEdges u;
  u.mask = &m;
  fuzz::run_cornsweet(e, u);
}
