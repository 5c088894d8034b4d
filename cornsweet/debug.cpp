#include "cornsweet/debug.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/atomic_file.h"
#include "nlohmann/json.hpp"
#include "offset/svg.h"
#include "photo/io.h"

namespace surf2d::cornsweet {
namespace {

void write_grey(const Plane& p, double lo, double hi, const std::filesystem::path& path) {
  photo::Photo out = photo::make_photo(p.width, p.height, 1, 8);
  for (std::size_t i = 0; i < p.v.size(); ++i)
    out.samples[i] = static_cast<float>(std::clamp((p.v[i] - lo) / (hi - lo), 0.0, 1.0));
  photo::write_photo(out, path);
}

}  // namespace

std::string curves_svg(const Result& r, int W, int H, const std::string& background) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(2);
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"" << W
     << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << " " << H << "\">\n";
  if (!background.empty())
    os << "<image href=\"" << background << "\" xlink:href=\"" << background << "\" width=\"" << W << "\" height=\""
       << H << "\" opacity=\"0.55\"/>\n";
  os << "<g fill=\"none\" stroke=\"#555\" stroke-width=\"0.6\">\n";
  for (const Chain& c : r.network.chains) {
    os << "<polyline points=\"";
    for (Vec2 p : c.points) os << p.x << "," << p.y << " ";
    if (c.closed && !c.points.empty()) os << c.points.front().x << "," << c.points.front().y;
    os << "\"/>\n";
  }
  os << "</g>\n<g fill=\"none\" stroke=\"#e0201c\" stroke-width=\"1\">\n";
  for (const FittedCurve& fc : r.curves.curves) {
    os << "<polyline points=\"";
    const auto ps = offset::pieces(fc.curve);
    for (const auto& pc : ps)
      for (int k = 0; k <= 16 * pc.count; ++k) {
        const Vec2 q = offset::evaluate(fc.curve, pc, double(k) / (16 * pc.count)).position;
        os << q.x << "," << q.y << " ";
      }
    os << "\"/>\n";
  }
  os << "</g>\n<g>\n";
  for (const FittedCurve& fc : r.curves.curves)
    for (std::size_t i = 0; i < fc.curve.points.size(); ++i) {
      const Vec2 q = fc.curve.points[i];
      if (fc.curve.corner[i])
        os << "<rect x=\"" << q.x - 1.6 << "\" y=\"" << q.y - 1.6 << "\" width=\"3.2\" height=\"3.2\" fill=\"#1f4fd8\"/>\n";
      else
        os << "<circle cx=\"" << q.x << "\" cy=\"" << q.y << "\" r=\"1\" fill=\"#e0201c\"/>\n";
    }
  for (Vec2 j : r.network.junctions)
    os << "<circle cx=\"" << j.x << "\" cy=\"" << j.y << "\" r=\"2\" fill=\"#1aa31a\"/>\n";
  os << "</g>\n</svg>\n";
  return os.str();
}

void write_debug(const std::filesystem::path& dir, const photo::Photo& input, const Result& r) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir, ec))
    throw IoError("--debug " + dir.string() + ": cannot create the directory");
  const int W = input.width, H = input.height;
  photo::WriteOptions plain;
  plain.bit_depth = 8;
  plain.keep_metadata = false;
  photo::write_photo(input, dir / "input.png", plain);
  Plane edges(W, H);
  for (std::size_t i = 0; i < edges.v.size(); ++i) edges.v[i] = r.edges.v.size() == edges.v.size() ? r.edges.v[i] : 0;
  write_grey(edges, 0, 1, dir / "edges.png");
  write_bytes_atomic(dir / "curves.svg", curves_svg(r, W, H, "input.png"));
  if (!r.drawing.curves.empty()) offset::write_debug_svg(r.drawing, r.meshes, dir / "meshes.svg");
  if (!r.texture.empty()) write_grey(r.texture, 1, 1.2, dir / "textureness.png");
  float big = 1e-6f;
  for (float d : r.depth.D.v) big = std::max(big, std::abs(d));
  photo::Photo dep = photo::make_photo(W, H, 3, 8);
  for (std::size_t i = 0; i < r.depth.D.v.size(); ++i) {
    const float d = r.depth.D.v[i] / big;
    dep.samples[3 * i + 0] = d > 0 ? d : 0;
    dep.samples[3 * i + 2] = d < 0 ? -d : 0;
    dep.samples[3 * i + 1] = r.edges.v.size() == r.depth.D.v.size() && r.edges.v[i] ? 0.35f : 0.0f;
  }
  photo::write_photo(dep, dir / "depth.png", plain);
  nlohmann::json j;
  std::size_t points = 0, corners = 0;
  for (const auto& fc : r.curves.curves) {
    points += fc.curve.points.size();
    for (bool c : fc.curve.corner) corners += c;
  }
  std::size_t extended = 0;  // curves the drawing continues beyond the photo border (issue 15)
  for (std::size_t c = 0; c < r.drawing.curves.size() && c < r.curves.curves.size(); ++c)
    extended += r.drawing.curves[c].curve.points.size() > r.curves.curves[c].curve.points.size();
  j["image"] = {{"width", W}, {"height", H}};
  j["edges"] = {{"pixels", r.edges.count()}, {"chains", r.network.chains.size()}, {"junctions", r.network.junctions.size()}};
  j["curves"] = {{"count", r.curves.curves.size()}, {"control_points", points}, {"corners", corners},
                 {"crossing_repairs_densified", r.curves.densified}, {"crossing_repairs_polyline", r.curves.polylines},
                 {"dropped", r.curves.dropped}, {"extended_beyond_border", extended}};
  j["meshes"] = {{"count", r.surfaces.size()}, {"safety_net_columns", r.meshes.safety_net_columns},
                 {"conditions_hold", r.meshes.check.ok()}};
  if (!r.drawing.domain.empty())
    j["meshes"]["domain"] = {r.drawing.domain.x0, r.drawing.domain.y0, r.drawing.domain.x1, r.drawing.domain.y1};
  j["depth"] = {{"max_abs", big}, {"wrong_side_zeroed", r.stats.wrong_side}, {"filled", r.stats.filled},
                {"guarded", r.stats.guarded}};
  nlohmann::json t;
  for (const auto& [name, ms] : r.times.list()) t[name] = ms;
  t["total"] = r.times.total();
  j["times_ms"] = t;
  j["warnings"] = r.warnings;
  write_bytes_atomic(dir / "report.json", j.dump(2) + "\n");
}

}  // namespace surf2d::cornsweet
