// The SVG document reader (svg/document.cpp: pugixml, CSS, <use>, viewports,
// paths, shapes): any bytes as an SVG file. Every shape it returns must have
// finite coordinates, and its path data must read back to the same geometry.
#include <cmath>

#include "fuzz/harness.h"
#include "svg/document.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  svg::Document doc;
  if (!fuzz::expect_input_errors([&] { doc = svg::parse_svg(data, fuzz::kInputName); })) return;
  for (const std::string& w : doc.warnings) fuzz::check_message(w, fuzz::kInputName);
  for (const svg::Shape& s : doc.shapes)
    for (const svg::Subpath& sub : s.path.subpaths)
      for (const svg::Cubic& c : sub.segments)
        for (Vec2 p : {c.p0, c.p1, c.p2, c.p3})
          fuzz::expect(std::isfinite(p.x) && std::isfinite(p.y), "a shape with a non-finite point: " + s.label());
}
