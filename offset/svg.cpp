#include "offset/svg.h"

#include <cmath>
#include <sstream>

#include "core/atomic_file.h"

namespace surf2d::offset {

std::string debug_svg(const Drawing& drawing, const OffsetResult& result) {
  Box2 box = result.domain;
  for (const ControlMesh& cm : result.meshes)
    for (Vec2 p : cm.mesh.positions) box.add(p);
  const double w = box.x1 - box.x0, h = box.y1 - box.y0;
  const double stroke = std::hypot(w, h) / 1500.0;
  std::ostringstream os;
  os.precision(8);
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"" << box.x0 << ' ' << box.y0 << ' ' << w << ' ' << h
     << "\" width=\"1000\" height=\"" << (w > 0 ? 1000.0 * h / w : 1000.0) << "\">\n";
  os << "<rect x=\"" << box.x0 << "\" y=\"" << box.y0 << "\" width=\"" << w << "\" height=\"" << h
     << "\" fill=\"white\"/>\n";
  // meshes: faces filled lightly, one hue per mesh
  os << "<g id=\"meshes\" stroke-width=\"" << stroke << "\">\n";
  for (size_t k = 0; k < result.meshes.size(); ++k) {
    const ControlMesh& cm = result.meshes[k];
    const int hue = static_cast<int>((k * 137) % 360);
    os << "<g id=\"" << cm.name << "\" fill=\"hsl(" << hue << ",70%,75%)\" fill-opacity=\"0.5\" stroke=\"hsl(" << hue
       << ",60%,40%)\">\n";
    for (int f = 0; f < cm.mesh.num_faces(); ++f) {
      os << "<polygon points=\"";
      for (int v : cm.mesh.face(f)) os << cm.mesh.positions[v].x << ',' << cm.mesh.positions[v].y << ' ';
      os << "\"/>\n";
    }
    os << "</g>\n";
  }
  os << "</g>\n";
  os << "<g id=\"medial-axis\" fill=\"none\" stroke=\"green\" stroke-width=\"" << stroke << "\">\n";
  for (const auto& line : result.debug.medial_axis) {
    os << "<polyline points=\"";
    for (Vec2 p : line) os << p.x << ',' << p.y << ' ';
    os << "\"/>\n";
  }
  os << "</g>\n";
  os << "<g id=\"rays\" stroke-width=\"" << stroke << "\">\n";
  for (const auto& r : result.debug.rays)
    os << "<line x1=\"" << r.from.x << "\" y1=\"" << r.from.y << "\" x2=\"" << r.to.x << "\" y2=\"" << r.to.y
       << "\" stroke=\"" << (r.tagged ? "blue" : "orange") << "\"/>\n";
  os << "</g>\n";
  os << "<g id=\"normals\" stroke=\"gray\" stroke-width=\"" << stroke << "\">\n";
  for (const auto& [a, b] : result.debug.normals)
    os << "<line x1=\"" << a.x << "\" y1=\"" << a.y << "\" x2=\"" << b.x << "\" y2=\"" << b.y << "\"/>\n";
  os << "</g>\n";
  os << "<g id=\"curves\" fill=\"none\">\n";
  for (size_t c = 0; c < drawing.curves.size(); ++c) {
    const Curve& cv = drawing.curves[c].curve;
    os << "<polyline stroke=\"#bbbbbb\" stroke-dasharray=\"" << 4 * stroke << "\" stroke-width=\"" << stroke
       << "\" points=\"";
    for (Vec2 p : cv.points) os << p.x << ',' << p.y << ' ';
    if (cv.closed) os << cv.points[0].x << ',' << cv.points[0].y;
    os << "\"/>\n<polyline stroke=\"red\" stroke-width=\"" << 2 * stroke << "\" points=\"";
    const auto segs = sample(cv, static_cast<int>(c), 8);
    if (!segs.empty()) os << segs[0].a.x << ',' << segs[0].a.y << ' ';
    for (const auto& s : segs) os << s.b.x << ',' << s.b.y << ' ';
    os << "\"/>\n";
    for (size_t i = 0; i < cv.points.size(); ++i)
      os << "<circle cx=\"" << cv.points[i].x << "\" cy=\"" << cv.points[i].y << "\" r=\"" << 2 * stroke
         << "\" fill=\"" << (cv.corner[i] ? "blue" : "red") << "\"/>\n";
  }
  os << "</g>\n";
  os << "<g id=\"barriers\" fill=\"none\" stroke=\"black\" stroke-width=\"" << 2 * stroke << "\">\n";
  for (const auto& line : drawing.barriers) {
    os << "<polyline points=\"";
    for (Vec2 p : line) os << p.x << ',' << p.y << ' ';
    os << "\"/>\n";
  }
  for (const auto& [a, b] : drawing.mask_segments)
    os << "<line x1=\"" << a.x << "\" y1=\"" << a.y << "\" x2=\"" << b.x << "\" y2=\"" << b.y << "\"/>\n";
  os << "</g>\n</svg>\n";
  return os.str();
}

void write_debug_svg(const Drawing& drawing, const OffsetResult& result, const std::filesystem::path& path) {
  write_bytes_atomic(path, debug_svg(drawing, result));
}

}  // namespace surf2d::offset
