#include "cornsweet/svg_edges.h"

#include <algorithm>
#include <cmath>

#include "svg/document.h"

namespace surf2d::cornsweet {

EdgeNetwork network_from_polylines(const std::vector<std::vector<Vec2>>& lines, const std::vector<bool>& closed,
                                   int width, int height, double spacing, double tol) {
  EdgeNetwork net;
  net.width = width;
  net.height = height;
  // resample each polyline at `spacing` along its length
  std::vector<Chain> chains;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const auto& L = lines[k];
    if (L.size() < 2) continue;
    const bool cl = closed[k] && L.size() >= 3;
    std::vector<Vec2> pts = L;
    if (cl && norm(pts.front() - pts.back()) < 1e-9) pts.pop_back();
    if (cl) pts.push_back(pts.front());
    double total = 0;
    for (std::size_t i = 1; i < pts.size(); ++i) total += norm(pts[i] - pts[i - 1]);
    if (total < 2) continue;
    const int n = std::max(2, static_cast<int>(std::round(total / spacing)));
    Chain c;
    c.closed = cl;
    std::size_t seg = 1;
    double at = 0;  // arc length at pts[seg - 1]
    for (int s = 0; s < n + (cl ? 0 : 1); ++s) {
      const double want = total * s / n;
      while (seg + 1 < pts.size() && at + norm(pts[seg] - pts[seg - 1]) < want) {
        at += norm(pts[seg] - pts[seg - 1]);
        ++seg;
      }
      const double len = norm(pts[seg] - pts[seg - 1]);
      const double t = len > 0 ? std::clamp((want - at) / len, 0.0, 1.0) : 0;
      c.points.push_back(pts[seg - 1] + t * (pts[seg] - pts[seg - 1]));
    }
    if (!cl) c.points.back() = pts.back();
    chains.push_back(std::move(c));
  }
  // junctions: open ends within tol of each other share one point
  struct End {
    int chain, which;
  };
  std::vector<End> ends;
  for (int c = 0; c < static_cast<int>(chains.size()); ++c)
    if (!chains[c].closed) ends.push_back({c, 0}), ends.push_back({c, 1});
  auto pos = [&](const End& e) -> Vec2& {
    auto& p = chains[e.chain].points;
    return e.which == 0 ? p.front() : p.back();
  };
  std::vector<int> group(ends.size(), -1);
  for (std::size_t a = 0; a < ends.size(); ++a) {
    if (group[a] >= 0) continue;
    std::vector<std::size_t> members{a};
    for (std::size_t b = a + 1; b < ends.size(); ++b)
      if (group[b] < 0 && norm(pos(ends[a]) - pos(ends[b])) <= tol) members.push_back(b);
    if (members.size() < 2) continue;
    Vec2 mean{0, 0};
    for (std::size_t m : members) mean = mean + pos(ends[m]);
    mean = (1.0 / members.size()) * mean;
    const int j = static_cast<int>(net.junctions.size());
    net.junctions.push_back(mean);
    for (std::size_t m : members) {
      group[m] = j;
      pos(ends[m]) = mean;
      chains[ends[m].chain].junction[ends[m].which] = j;
    }
  }
  for (Chain& c : chains)
    if (c.points.size() >= (c.closed ? 3u : 2u)) net.chains.push_back(std::move(c));
  return net;
}

EdgeNetwork read_svg_edges(const std::filesystem::path& path, int width, int height, Warnings* warnings) {
  const svg::Document doc = svg::read_svg(path);
  if (warnings)
    for (const auto& w : doc.warnings) warnings->push_back(w);
  const Box2 page = doc.page;
  const double sx = page.empty() || page.x1 <= page.x0 ? 1 : width / (page.x1 - page.x0);
  const double sy = page.empty() || page.y1 <= page.y0 ? 1 : height / (page.y1 - page.y0);
  const Vec2 origin = page.empty() ? Vec2{0, 0} : Vec2{page.x0, page.y0};
  std::vector<std::vector<Vec2>> lines;
  std::vector<bool> closed;
  for (const svg::Shape& s : doc.shapes)
    for (const svg::Subpath& sub : s.path.subpaths) {
      if (sub.segments.empty()) continue;
      std::vector<Vec2> pts = svg::flatten(sub, 0.1 / std::max(sx, sy));
      for (Vec2& p : pts) p = {(p.x - origin.x) * sx, (p.y - origin.y) * sy};
      lines.push_back(std::move(pts));
      closed.push_back(sub.closed);
    }
  if (lines.empty()) throw InputError(path.string() + ": no paths or shapes to use as edges");
  EdgeNetwork net = network_from_polylines(lines, closed, width, height);
  if (net.chains.empty()) throw InputError(path.string() + ": its paths are all shorter than 2 pixels on the photo");
  return net;
}

}  // namespace surf2d::cornsweet
