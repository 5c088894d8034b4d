// The drawing: labels, file reading and the explicit JSON form
// (drawing_json.cpp parses, drawing_validate.cpp validates).
#include "offset/drawing.h"

#include <fstream>
#include <sstream>

#include "halfedge/atomic_file.h"
#include "offset/drawing_json.h"

namespace surf2d::offset {

using json_io::json;

std::string DrawingCurve::label(int index) const {
  std::string s = "curves[" + std::to_string(index) + "]";
  if (!name.empty()) s += " '" + name + "'";
  return s;
}

Drawing read_drawing(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError(path.string() + ": read failed");
  const std::string text = ss.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw ParseError(path.string(), 0, "empty file");
  return parse_drawing(text, path.string());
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
