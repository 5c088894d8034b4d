// The SVG stroke-set reader (`surf2d cornsweet --strokes STROKES.svg`,
// strokes/stroke_set.cpp: roles from data-surf2d-role or the paint, widths,
// strengths, stroked and filled shapes painted into pixel sets, the budget)
// and the pipeline after it on a 64 x 48 photo (fuzz/strokes_target.h says
// what must hold). The channel is chosen from the input's last byte.
#include "fuzz/strokes_target.h"
#include "strokes/stroke_set.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  constexpr int kWidth = 64, kHeight = 48;
  strokes::StrokeSet set;
  if (!fuzz::expect_input_errors(
          [&] { set = strokes::svg_strokes(svg::parse_svg(data, fuzz::kInputName), kWidth, kHeight); }))
    return;
  fuzz::check_stroke_set(set, kWidth, kHeight);
  if (set.count(strokes::Role::Edge) == 0) return;
  fuzz::run_strokes(fuzz::cornsweet_test_photo(kWidth, kHeight), set,
                    data.empty() ? 0 : static_cast<unsigned char>(data.back()));
}
