// The shading drawing reader (shading/drawing.cpp on offset/drawing_json.cpp:
// layers, regions, loops of curve references, colours, composition, blend
// modes, the §5.4 defaults) and validate(): any bytes as a shading drawing.
// A drawing that reads must write back (to_json) to text that reads to the
// same text again (the writer is explicit, so the second write is a fixed
// point), with the same layers, curves, roles and regions.
#include <exception>
#include <string>

#include "fuzz/harness.h"
#include "shading/drawing.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  shading::ShadingDrawing d;
  if (!fuzz::expect_input_errors([&] {
        d = shading::parse_drawing(std::string(data), fuzz::kInputName);
        shading::validate(d);
      }))
    return;
  std::string once, twice;
  shading::ShadingDrawing back;
  try {
    once = shading::to_json(d);
    back = shading::parse_drawing(once, "round-trip");
    twice = shading::to_json(back);
  } catch (const std::exception& e) {
    fuzz::finding(std::string("a shading drawing that reads does not read back after writing: ") + e.what());
  }
  fuzz::expect(once == twice, "to_json(parse(to_json(d))) != to_json(d)");
  fuzz::expect(back.layers.size() == d.layers.size(), "layers changed (round trip)");
  for (size_t l = 0; l < d.layers.size(); ++l) {
    const shading::Layer &x = d.layers[l], &y = back.layers[l];
    fuzz::expect(x.blend == y.blend && x.roles == y.roles && x.curves.curves.size() == y.curves.curves.size() &&
                     x.regions.size() == y.regions.size(),
                 "layer " + std::to_string(l) + " changed (round trip)");
    for (size_t c = 0; c < x.curves.curves.size(); ++c)
      fuzz::expect(x.curves.curves[c].curve.points == y.curves.curves[c].curve.points &&
                       x.curves.curves[c].curve.closed == y.curves.curves[c].curve.closed,
                   "curve " + std::to_string(c) + " of layer " + std::to_string(l) + " changed (round trip)");
    for (size_t r = 0; r < x.regions.size(); ++r)
      fuzz::expect(x.regions[r].boundary == y.regions[r].boundary && x.regions[r].holes == y.regions[r].holes &&
                       x.regions[r].fill == y.regions[r].fill,
                   "region " + std::to_string(r) + " of layer " + std::to_string(l) + " changed (round trip)");
  }
}
