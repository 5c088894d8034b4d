// The SVG edge reader (`surf2d cornsweet --edges EDGES.svg`,
// cornsweet/svg_edges.cpp: the svg module's paths mapped from the page onto
// the photo, clipped, flattened, resampled, ends joined into junctions) and
// the pipeline after it: any bytes as the edges of a 64 x 48 photo, then the
// whole Cornsweet pipeline (fuzz/cornsweet_target.h says what must hold).
#include "cornsweet/svg_edges.h"
#include "fuzz/cornsweet_target.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  constexpr int kWidth = 64, kHeight = 48;
  cornsweet::EdgeNetwork net;
  Warnings warnings;
  if (!fuzz::expect_input_errors(
          [&] { net = cornsweet::parse_svg_edges(data, fuzz::kInputName, kWidth, kHeight, &warnings); }))
    return;
  for (const auto& w : warnings) fuzz::check_message(w, "");
  fuzz::expect(!net.chains.empty() && net.width == kWidth && net.height == kHeight, "an empty or mis-sized network");
  for (const auto& c : net.chains) {
    fuzz::expect(c.points.size() >= 2, "a chain of fewer than 2 points");
    for (const Vec2& p : c.points)
      fuzz::expect(std::isfinite(p.x) && std::isfinite(p.y) && p.x >= 0.5 && p.y >= 0.5 && p.x <= kWidth - 0.5 &&
                       p.y <= kHeight - 0.5,
                   "a chain point off the photo: (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")");
  }
  cornsweet::UserEdges u;
  u.chains = &net;
  fuzz::run_cornsweet(fuzz::cornsweet_test_photo(kWidth, kHeight), u);
}
