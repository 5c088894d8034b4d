// SVG documents as shading drawings (shading/svg_import.cpp on svg/: regions
// from filled shapes, data-surf2d curve attributes parsed as JSON, layers
// from groups, the Bézier-chain fitting): any bytes as an SVG file. Only
// InputErrors naming the input may come out; every warning must be a good
// message; what imports must validate or be refused by validate() with an
// InputError, and write as a shading drawing that reads back.
#include <cmath>
#include <exception>
#include <string>

#include "fuzz/harness.h"
#include "shading/svg_import.h"
#include "svg/document.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  shading::ShadingDrawing d;
  Warnings warnings;
  if (!fuzz::expect_input_errors([&] {
        const svg::Document doc = svg::parse_svg(data, fuzz::kInputName);
        warnings = doc.warnings;
        d = shading::from_svg(doc, {}, warnings);
      }))
    return;
  for (const std::string& w : warnings) fuzz::check_message(w, fuzz::kInputName);
  for (const shading::Layer& l : d.layers)
    for (const offset::DrawingCurve& c : l.curves.curves)
      for (Vec2 p : c.curve.points)
        fuzz::expect(std::isfinite(p.x) && std::isfinite(p.y), "an imported curve with a non-finite point");
  if (!fuzz::expect_input_errors([&] { shading::validate(d); })) return;
  try {
    (void)shading::parse_drawing(shading::to_json(d), "round-trip");
  } catch (const std::exception& e) {
    fuzz::finding(std::string("an imported SVG does not read back as a shading drawing: ") + e.what());
  }
}
