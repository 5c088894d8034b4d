// The colour-coded stroke picture reader (`surf2d cornsweet --strokes
// STROKES.png`, strokes/stroke_set.cpp: colour classes, 8-connected patches)
// on any bytes that decode as a picture of at most 96 x 96 (grey, alpha,
// 16-bit: whatever it decodes to), then the pipeline on a test photo of its
// size (fuzz/strokes_target.h says what must hold).
#include "fuzz/strokes_target.h"
#include "photo/io.h"
#include "strokes/stroke_set.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  photo::ReadOptions ro;
  ro.max_pixels = 96 * 96;
  photo::Photo pic;
  if (!fuzz::expect_input_errors([&] {
        pic = photo::decode_photo(reinterpret_cast<const std::uint8_t*>(data.data()), data.size(), fuzz::kInputName, ro);
      }))
    return;
  photo::apply_orientation(pic);
  strokes::StrokeSet set;
  if (!fuzz::expect_input_errors(
          [&] { set = strokes::picture_strokes(pic, pic.width, pic.height, fuzz::kInputName); }))
    return;
  fuzz::check_stroke_set(set, pic.width, pic.height);
  if (set.count(strokes::Role::Edge) == 0) return;
  fuzz::run_strokes(fuzz::cornsweet_test_photo(pic.width, pic.height), set,
                    data.empty() ? 0 : static_cast<unsigned char>(data.back()));
}
