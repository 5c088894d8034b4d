#include "cornsweet/svg_edges.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "distance/segment.h"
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
  // ends bucketed in cells of size tol: the neighbours of an end are in the
  // 3 x 3 cells around it (O(ends) for any number of paths)
  const double cell = std::max(tol, 1e-6);
  auto key = [&](Vec2 p) {
    return std::pair<long long, long long>{static_cast<long long>(std::floor(p.x / cell)),
                                           static_cast<long long>(std::floor(p.y / cell))};
  };
  std::map<std::pair<long long, long long>, std::vector<std::size_t>> grid;
  for (std::size_t a = 0; a < ends.size(); ++a) grid[key(pos(ends[a]))].push_back(a);
  for (std::size_t a = 0; a < ends.size(); ++a) {
    if (group[a] >= 0) continue;
    std::vector<std::size_t> members{a};
    const auto [ka, kb] = key(pos(ends[a]));
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy) {
        const auto it = grid.find({ka + dx, kb + dy});
        if (it == grid.end()) continue;
        for (std::size_t b : it->second)
          if (b > a && group[b] < 0 && norm(pos(ends[a]) - pos(ends[b])) <= tol) members.push_back(b);
      }
    std::sort(members.begin() + 1, members.end());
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

namespace {

struct OverBudget {};

/// The box of the photo's pixel centres, where detected edges lie too (and
/// offset/ wants every point inside the photo).
struct Clip {
  double x0, y0, x1, y1;
  bool outside(const svg::Cubic& c) const {
    const double lx = std::min({c.p0.x, c.p1.x, c.p2.x, c.p3.x}), hx = std::max({c.p0.x, c.p1.x, c.p2.x, c.p3.x});
    const double ly = std::min({c.p0.y, c.p1.y, c.p2.y, c.p3.y}), hy = std::max({c.p0.y, c.p1.y, c.p2.y, c.p3.y});
    return hx < x0 || lx > x1 || hy < y0 || ly > y1;
  }
};

/// Flattens the part of a cubic (photo pixels) that can reach the clip box to
/// `tol`: pieces whose control polygon lies outside it are dropped (ending
/// the current polyline), so a huge or far-away path costs only what lies on
/// the photo. Points go to `line`; finished polylines to `lines`.
struct Flattener {
  Clip clip;
  double tol;
  std::size_t budget;  ///< points left before the SVG is refused
  double max_length;   ///< pixels of path on the photo before it is refused
  double length = 0;
  std::vector<std::vector<Vec2>>* lines;
  std::vector<bool>* closed;
  std::vector<Vec2> line = {};
  bool broken = false;  ///< a piece was dropped (a closed subpath is then open)

  void end_line() {
    if (line.size() >= 2) {
      lines->push_back(std::move(line));
      closed->push_back(false);
    }
    line.clear();
  }
  /// The line a-b clipped to the box (distance::clip_to_box, Liang-Barsky);
  /// a clipped end breaks the polyline there.
  void segment(Vec2 a, Vec2 b) {
    Vec2 pa = a, pb = b;
    bool cut_a = false, cut_b = false;
    if (!distance::clip_to_box(Box2{clip.x0, clip.y0, clip.x1, clip.y1}, pa, pb, &cut_a, &cut_b)) {
      broken = true;
      end_line();
      return;
    }
    // (a point the clip computed can miss the box by a rounding error: 0.5
    // - 1e-17; chains must lie on the photo)
    for (Vec2* p : {&pa, &pb}) {
      p->x = std::clamp(p->x, clip.x0, clip.x1);
      p->y = std::clamp(p->y, clip.y0, clip.y1);
    }
    if (cut_a) {
      broken = true;
      end_line();
    }
    if (line.empty()) line.push_back(pa);
    line.push_back(pb);
    length += norm(pb - pa);
    if (budget == 0 || length > max_length) throw OverBudget{};
    --budget;
    if (cut_b) {
      broken = true;
      end_line();
    }
  }
  void add(const svg::Cubic& c, int depth) {
    if (clip.outside(c)) {
      broken = true;
      end_line();
      return;
    }
    const Vec2 chord = c.p3 - c.p0;
    const double len = norm(chord);
    double dist = std::max(norm(c.p1 - c.p0), norm(c.p2 - c.p0));
    if (len > 0) {
      dist = std::max(std::fabs(cross(chord, c.p1 - c.p0)), std::fabs(cross(chord, c.p2 - c.p0))) / len;
      const double t1 = dot(c.p1 - c.p0, chord) / (len * len), t2 = dot(c.p2 - c.p0, chord) / (len * len);
      if (t1 < 0 || t1 > 1 || t2 < 0 || t2 > 1) dist = std::max(dist, std::max(norm(c.p1 - c.p0), norm(c.p2 - c.p3)));
    }
    if (depth >= 40 || 0.75 * dist <= tol) {
      segment(c.p0, c.p3);
      return;
    }
    const Vec2 a = 0.5 * (c.p0 + c.p1), b = 0.5 * (c.p1 + c.p2), e = 0.5 * (c.p2 + c.p3);
    const Vec2 ab = 0.5 * (a + b), be = 0.5 * (b + e), m = 0.5 * (ab + be);
    add(svg::Cubic{c.p0, a, ab, m, c.source, c.command}, depth + 1);
    add(svg::Cubic{m, be, e, c.p3, c.source, c.command}, depth + 1);
  }
};

}  // namespace

EdgeNetwork svg_edges(const svg::Document& doc, int width, int height, Warnings* warnings) {
  const std::string& source = doc.source;
  if (width < 1 || height < 1) throw ArgumentError("svg_edges: the photo must be at least 1 x 1");
  if (warnings)
    for (const auto& w : doc.warnings) warnings->push_back(w);
  const Box2 page = doc.page;
  const double sx = page.empty() || page.x1 <= page.x0 ? 1 : width / (page.x1 - page.x0);
  const double sy = page.empty() || page.y1 <= page.y0 ? 1 : height / (page.y1 - page.y0);
  const Vec2 origin = page.empty() ? Vec2{0, 0} : Vec2{page.x0, page.y0};
  if (!std::isfinite(sx) || !std::isfinite(sy) || !std::isfinite(origin.x) || !std::isfinite(origin.y))
    throw InputError(source + ": its page (viewBox or width x height) is too small or too far out to map onto the " +
                     std::to_string(width) + " x " + std::to_string(height) + " photo; give it the photo's size");
  auto map = [&](Vec2 p) { return Vec2{(p.x - origin.x) * sx, (p.y - origin.y) * sy}; };
  // Budget: an edge image cannot have more edge pixels than pixels; paths
  // much longer than that on the photo mean a wrong page mapping.
  const double pixels = double(width) * height;
  const std::size_t budget = static_cast<std::size_t>(std::min(4.0 * pixels + 4096.0, 4e8));
  std::vector<std::vector<Vec2>> lines;
  std::vector<bool> closed;
  Flattener f{Clip{0.5, 0.5, width - 0.5, height - 0.5}, 0.1, budget, static_cast<double>(budget), 0.0, &lines, &closed};
  std::size_t subpaths = 0;
  try {
    for (const svg::Shape& s : doc.shapes)
      for (const svg::Subpath& sub : s.path.subpaths) {
        if (sub.segments.empty()) continue;
        ++subpaths;
        f.broken = false;
        const std::size_t first = lines.size();
        for (const svg::Cubic& c0 : sub.segments) {
          const svg::Cubic c{map(c0.p0), map(c0.p1), map(c0.p2), map(c0.p3), c0.source, c0.command};
          for (Vec2 q : {c.p0, c.p1, c.p2, c.p3})
            if (!std::isfinite(q.x) || !std::isfinite(q.y))
              throw InputError(source + ": a path's coordinates are too large to map onto the photo");
          f.add(c, 0);
        }
        const bool whole = !f.broken && lines.size() == first;
        f.end_line();
        if (whole && sub.closed && lines.size() > first) closed[first] = true;
        // a closed subpath cut by the photo's border: its last piece continues into its first
        if (!whole && sub.closed && lines.size() >= first + 2 && norm(lines.back().back() - lines[first].front()) < 1e-9) {
          std::vector<Vec2>& last = lines.back();
          last.insert(last.end(), lines[first].begin() + 1, lines[first].end());
          lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(first));
          closed.erase(closed.begin() + static_cast<std::ptrdiff_t>(first));
        }
      }
  } catch (const OverBudget&) {
    throw InputError(source + ": its paths are longer than " + std::to_string(budget) + " px on the " +
                     std::to_string(width) + " x " + std::to_string(height) +
                     " photo (4 x its pixel count); is its page (viewBox, width, height) the photo's?");
  }
  if (subpaths == 0) throw InputError(source + ": no paths or shapes to use as edges");
  EdgeNetwork net = network_from_polylines(lines, closed, width, height);
  if (net.chains.empty())
    throw InputError(source + ": its paths are all shorter than 2 pixels on the photo, or outside it");
  return net;
}

EdgeNetwork parse_svg_edges(std::string_view text, const std::string& source, int width, int height,
                            Warnings* warnings) {
  return svg_edges(svg::parse_svg(text, source), width, height, warnings);
}

EdgeNetwork read_svg_edges(const std::filesystem::path& path, int width, int height, Warnings* warnings) {
  return svg_edges(svg::read_svg(path), width, height, warnings);
}

}  // namespace surf2d::cornsweet
