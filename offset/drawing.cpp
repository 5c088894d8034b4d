// The drawing: labels, file reading and the explicit JSON form
// (drawing_json.cpp parses, drawing_validate.cpp validates).
#include "offset/drawing.h"

#include <algorithm>
#include <cmath>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "offset/drawing_json.h"

namespace surf2d::offset {

using json_io::json;

std::string DrawingCurve::label(int index) const {
  std::string s = "curves[" + std::to_string(index) + "]";
  if (!name.empty()) s += " " + quoted_text(name, 120);  // (printable: a name may hold any character)
  return s;
}

SideAttributes junction_mean(const SideAttributes& a, const SideAttributes& b) {
  SideAttributes avg;
  avg.extent = (std::isinf(a.extent) || std::isinf(b.extent)) ? std::min(a.extent, b.extent) : (a.extent + b.extent) / 2;
  avg.height = (a.height + b.height) / 2;
  avg.alpha2 = (a.alpha2 + b.alpha2) / 2;
  avg.beta2 = (a.beta2 + b.beta2) / 2;
  avg.alpha3 = (a.alpha3 + b.alpha3) / 2;
  avg.beta3 = (a.beta3 + b.beta3) / 2;
  avg.weight = (a.weight + b.weight) / 2;
  for (int k = 0; k < 3; ++k) avg.color[k] = (a.color[k] + b.color[k]) / 2;
  return avg;
}

Drawing read_drawing(const std::filesystem::path& path) {
  return parse_drawing(json_io::read_text_file(path), path.string());
}

std::string drawing_to_json(const Drawing& d) {
  json j;
  j["version"] = 1;
  j["profile"] = d.profile == Profile::Shading ? "shading" : "cornsweet";
  if (!d.domain.empty()) j["domain"] = {d.domain.x0, d.domain.y0, d.domain.x1, d.domain.y1};
  if (!d.barriers.empty() || !d.mask_segments.empty()) j["barriers"] = json_io::barriers_to_json(d);
  json jcs = json::array();
  for (const DrawingCurve& c : d.curves) jcs.push_back(json_io::curve_to_json(c));
  j["curves"] = jcs;
  return j.dump(1) + "\n";
}

void write_drawing(const Drawing& drawing, const std::filesystem::path& path) {
  const std::string text = drawing_to_json(drawing);
  write_bytes_atomic(path, text);
}

}  // namespace surf2d::offset
