// The drawing reader of offset/ (drawing.cpp: parse, attribute checks,
// validate_drawing's scale and crossing tests): any bytes as a drawing file.
// A drawing that reads must write back (drawing_to_json) to the same drawing.
#include <cstring>

#include "fuzz/harness.h"
#include "offset/drawing.h"

namespace {

using namespace surf2d;

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_attributes(const offset::SideAttributes& a, const offset::SideAttributes& b) {
  return same(a.extent, b.extent) && same(a.height, b.height) && same(a.alpha2, b.alpha2) && same(a.beta2, b.beta2) &&
         same(a.alpha3, b.alpha3) && same(a.beta3, b.beta3) && same(a.weight, b.weight);
}

}  // namespace

SURF2D_FUZZ_TARGET(std::string_view data) {
  offset::Drawing d;
  if (!fuzz::expect_input_errors([&] { d = offset::parse_drawing(std::string(data), fuzz::kInputName); })) return;
  offset::Drawing back;
  try {
    back = offset::parse_drawing(offset::drawing_to_json(d), "round-trip");
  } catch (const std::exception& e) {
    fuzz::finding(std::string("a drawing that reads does not read back after writing: ") + e.what());
  }
  fuzz::expect(d.curves.size() == back.curves.size() && d.profile == back.profile, "curves changed (round trip)");
  fuzz::expect(d.barriers.size() + d.mask_segments.size() == back.barriers.size(), "barriers changed (round trip)");
  for (size_t c = 0; c < d.curves.size(); ++c) {
    const auto &x = d.curves[c], &y = back.curves[c];
    fuzz::expect(x.name == y.name && x.kind == y.kind && x.ends == y.ends && x.enabled[0] == y.enabled[0] &&
                     x.enabled[1] == y.enabled[1] && x.curve.closed == y.curve.closed &&
                     x.curve.points == y.curve.points && x.curve.corner == y.curve.corner,
                 "curve " + std::to_string(c) + " changed (round trip)");
    for (int s = 0; s < 2; ++s)
      for (size_t i = 0; i < x.attributes[s].size(); ++i)
        fuzz::expect(same_attributes(x.attributes[s][i], y.attributes[s][i]),
                     "attributes of curve " + std::to_string(c) + " point " + std::to_string(i) + " changed");
  }
}
