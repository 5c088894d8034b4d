// Validation of drawings: crossing curves and control polygons (sort and
// sweep over sampled segments), the numeric range, and per-point checks.
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "offset/drawing.h"
#include "offset/drawing_json.h"
#include "offset/geometry.h"

namespace surf2d::offset {

namespace {

std::string fmt(double v) { return json_io::format_number(v); }
std::string fmt(Vec2 p) { return json_io::format_point(p); }

}  // namespace

namespace {

/// Sort-and-sweep over segment bounding boxes; calls f(i, j) for each pair
/// whose boxes overlap.
template <class F>
void sweep_pairs(const std::vector<Segment>& segs, F&& f) {
  std::vector<int> order(segs.size());
  for (size_t i = 0; i < segs.size(); ++i) order[i] = static_cast<int>(i);
  auto x0 = [&](int i) { return std::min(segs[i].a.x, segs[i].b.x); };
  auto x1 = [&](int i) { return std::max(segs[i].a.x, segs[i].b.x); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return x0(a) < x0(b); });
  std::vector<int> active;
  for (int i : order) {
    const double xi = x0(i);
    active.erase(std::remove_if(active.begin(), active.end(), [&](int k) { return x1(k) < xi; }), active.end());
    const double y0 = std::min(segs[i].a.y, segs[i].b.y), y1 = std::max(segs[i].a.y, segs[i].b.y);
    for (int k : active) {
      const double ky0 = std::min(segs[k].a.y, segs[k].b.y), ky1 = std::max(segs[k].a.y, segs[k].b.y);
      if (ky1 < y0 || ky0 > y1) continue;
      if (!f(std::min(i, k), std::max(i, k))) return;
    }
    active.push_back(i);
  }
}

/// A touch at a point that is an end point of both segments, exactly
/// coincident, is fine between consecutive segments of one curve and, at a
/// junction, at a piece end (open-curve end point or tagged corner) of both.
struct TouchRules {
  std::vector<int> last_index;   ///< per curve: largest segment index
  std::vector<bool> closed;
  std::vector<std::set<std::pair<double, double>>> ends;  ///< per curve: piece-end points
};

bool allowed_touch(const Segment& s, const Segment& t, Vec2 p, const TouchRules& r) {
  if (!((p == s.a || p == s.b) && (p == t.a || p == t.b))) return false;
  if (s.curve == t.curve) {
    const int d = std::abs(s.index - t.index);
    if (d == 1) return true;
    if (r.closed[s.curve] && d == r.last_index[s.curve]) return true;
  }
  const std::pair<double, double> key{p.x, p.y};
  return r.ends[s.curve].count(key) && r.ends[t.curve].count(key) && s.curve != t.curve;
}

void crossings_of(const std::vector<Segment>& segs, const TouchRules& rules, bool polygon, int limit,
                  std::vector<Crossing>& out) {
  sweep_pairs(segs, [&](int i, int k) {
    const Segment &s = segs[i], &t = segs[k];
    Vec2 w;
    const SegmentContact c = segment_contact(s.a, s.b, t.a, t.b, &w);
    if (c == SegmentContact::None) return true;
    if (c == SegmentContact::Touch && allowed_touch(s, t, w, rules)) return true;
    out.push_back({std::min(s.curve, t.curve), std::max(s.curve, t.curve), w, polygon});
    return static_cast<int>(out.size()) < limit;
  });
}

}  // namespace

std::vector<Crossing> find_crossings(const Drawing& drawing, int limit) {
  std::vector<Segment> curve_segs, poly_segs;
  const int nc = static_cast<int>(drawing.curves.size());
  TouchRules sampled, polys;
  for (TouchRules* r : {&sampled, &polys}) {
    r->last_index.assign(nc, 0);
    r->closed.assign(nc, false);
    r->ends.resize(nc);
  }
  for (int c = 0; c < nc; ++c) {
    const Curve& cv = drawing.curves[c].curve;
    auto s = sample(cv, c, 8);
    auto p = control_polygon(cv, c);
    sampled.last_index[c] = static_cast<int>(s.size()) - 1;
    polys.last_index[c] = static_cast<int>(p.size()) - 1;
    sampled.closed[c] = polys.closed[c] = cv.closed;
    const int n = static_cast<int>(cv.points.size());
    for (int i = 0; i < n; ++i)
      if (cv.corner[i] || (!cv.closed && (i == 0 || i == n - 1))) {
        sampled.ends[c].insert({cv.points[i].x, cv.points[i].y});
        polys.ends[c].insert({cv.points[i].x, cv.points[i].y});
      }
    curve_segs.insert(curve_segs.end(), s.begin(), s.end());
    poly_segs.insert(poly_segs.end(), p.begin(), p.end());
  }
  std::vector<Crossing> out;
  crossings_of(curve_segs, sampled, false, limit, out);
  if (static_cast<int>(out.size()) < limit) crossings_of(poly_segs, polys, true, limit, out);
  return out;
}

namespace {

/// The numeric range the construction's tolerances handle (docs/drawing.md,
/// "Numeric range"): coordinates up to kMaxCoordinate in magnitude, a drawing
/// (and domain) at least kMinSize across, a domain at most kMaxDomainRatio
/// times the curves' size, coordinates at most kMaxOffsetRatio times the
/// working scale away from the origin (else rounding swallows the geometry),
/// and consecutive control points at least kMinSpacing times the scale apart.
constexpr double kMaxCoordinate = 1e15;
constexpr double kMinSize = 1e-9;  // the tolerances are relative; this keeps squared lengths normal
constexpr double kMaxDomainRatio = 1e6;
constexpr double kMaxOffsetRatio = 1e6;
constexpr double kMinSpacing = 1e-8;

double diagonal(const Box2& b) { return std::hypot(b.x1 - b.x0, b.y1 - b.y0); }

void check_scale(const Drawing& drawing) {
  const std::string& src = drawing.source;
  auto point_path = [](size_t c, size_t i) {
    return "$.curves[" + std::to_string(c) + "].points[" + std::to_string(i) + "]";
  };
  Box2 box;
  double far = 0;  // largest coordinate magnitude
  for (size_t c = 0; c < drawing.curves.size(); ++c)
    for (size_t i = 0; i < drawing.curves[c].curve.points.size(); ++i) {
      const Vec2 q = drawing.curves[c].curve.points[i];
      if (std::abs(q.x) > kMaxCoordinate || std::abs(q.y) > kMaxCoordinate)
        throw InputError(src + ": " + point_path(c, i) + ": " + fmt(q) + " is too far from the origin (|x|, |y| must be <= " +
                         fmt(kMaxCoordinate) + "); translate or scale the drawing");
      box.add(q);
      far = std::max({far, std::abs(q.x), std::abs(q.y)});
    }
  for (size_t b = 0; b < drawing.barriers.size(); ++b)
    for (size_t i = 0; i < drawing.barriers[b].size(); ++i) {
      const Vec2 q = drawing.barriers[b][i];
      if (std::abs(q.x) > kMaxCoordinate || std::abs(q.y) > kMaxCoordinate)
        throw InputError(src + ": $.barriers[" + std::to_string(b) + "][" + std::to_string(i) + "]: " + fmt(q) +
                         " is too far from the origin (|x|, |y| must be <= " + fmt(kMaxCoordinate) + ")");
    }
  for (const auto& [a, b] : drawing.mask_segments)
    for (Vec2 q : {a, b})
      if (std::abs(q.x) > kMaxCoordinate || std::abs(q.y) > kMaxCoordinate)
        throw InputError(src + ": $.barrier_mask: pixel corner " + fmt(q) + " is too far from the origin (|x|, |y| must be <= " +
                         fmt(kMaxCoordinate) + "); check origin and pixel_size");
  const double size = diagonal(box);
  if (!(size >= kMinSize))
    throw InputError(src + ": $.curves: the control points span only " + fmt(size) + " (bounding-box diagonal); at least " +
                     fmt(kMinSize) + " is needed for the tolerances: scale the drawing up");
  double scale = size;
  if (!drawing.domain.empty()) {
    const Box2& d = drawing.domain;
    std::string dom = "[";  // appended piecewise (GCC 12 -Wrestrict false positive on "[" + std::string)
    dom.append(fmt(d.x0)).append(", ").append(fmt(d.y0)).append(", ").append(fmt(d.x1)).append(", ").append(fmt(d.y1));
    dom.append("]");
    for (double v : {d.x0, d.y0, d.x1, d.y1})
      if (std::abs(v) > kMaxCoordinate)
        throw InputError(src + ": $.domain: " + dom + " reaches too far from the origin (|x|, |y| must be <= " +
                         fmt(kMaxCoordinate) + ")");
    const double dd = diagonal(d);
    if (!(dd >= kMinSize))
      throw InputError(src + ": $.domain: " + dom + " is only " + fmt(dd) + " across; at least " + fmt(kMinSize) +
                       " is needed for the tolerances: scale the drawing up");
    if (dd > kMaxDomainRatio * size)
      throw InputError(src + ": $.domain: " + dom + " is " + fmt(dd / size) + " times the size of the curves (at most " +
                       fmt(kMaxDomainRatio) + " is supported); give a smaller domain or omit it");
    scale = std::max(scale, dd);
    far = std::max({far, std::abs(d.x0), std::abs(d.y0), std::abs(d.x1), std::abs(d.y1)});
  }
  if (far > kMaxOffsetRatio * scale)
    throw InputError(src + ": $.curves: the drawing is " + fmt(size) + " across but lies " + fmt(far) +
                     " from the origin; rounding would swallow its geometry: translate it nearer the origin");
  for (size_t c = 0; c < drawing.curves.size(); ++c) {
    const Curve& cv = drawing.curves[c].curve;
    const size_t n = cv.points.size();
    for (size_t i = 0; i + 1 < n + (cv.closed ? 1 : 0); ++i) {
      const size_t k = (i + 1) % n;
      const double gap = norm(cv.points[k] - cv.points[i]);
      if (gap < kMinSpacing * scale)
        throw InputError(src + ": " + point_path(c, k) + ": lies only " + fmt(gap) + " from the previous control point " +
                         fmt(cv.points[i]) + " (at least " + fmt(kMinSpacing) + " x the drawing's size " + fmt(scale) +
                         " is needed); merge or move the points");
    }
  }
}

}  // namespace

void validate_drawing(const Drawing& drawing) {
  const std::string& src = drawing.source;
  if (drawing.curves.empty()) throw InputError(src + ": the drawing is empty: give at least one curve");
  for (size_t c = 0; c < drawing.curves.size(); ++c) {
    const DrawingCurve& dc = drawing.curves[c];
    const std::string cp = "$.curves[" + std::to_string(c) + "]";
    const size_t n = dc.curve.points.size();
    if (n < (dc.curve.closed ? 3u : 2u))
      throw InputError(src + ": " + cp + ": too few control points (" + std::to_string(n) + ")");
    if (dc.curve.corner.size() != n || dc.attributes[0].size() != n || dc.attributes[1].size() != n)
      throw InputError(src + ": " + cp + ": corner tags / attributes do not match the " + std::to_string(n) +
                       " control points");
    for (size_t i = 0; i < n; ++i) {
      const Vec2 q = dc.curve.points[i];
      if (!std::isfinite(q.x) || !std::isfinite(q.y))
        throw InputError(src + ": " + cp + ".points[" + std::to_string(i) + "]: coordinates must be finite");
      for (int s = 0; s < 2; ++s)
        json_io::check_attributes(dc.attributes[s][i], cp + ".points[" + std::to_string(i) + "]." + side_name(Side(s)), src);
    }
  }
  check_scale(drawing);
  if (!drawing.domain.empty())
    for (size_t c = 0; c < drawing.curves.size(); ++c)
      for (size_t i = 0; i < drawing.curves[c].curve.points.size(); ++i) {
        const Vec2 q = drawing.curves[c].curve.points[i];
        const Box2& b = drawing.domain;
        if (q.x < b.x0 || q.x > b.x1 || q.y < b.y0 || q.y > b.y1)
          throw InputError(src + ": $.curves[" + std::to_string(c) + "].points[" + std::to_string(i) + "]: " +
                           fmt(q) + " lies outside the domain [" + fmt(b.x0) + ", " + fmt(b.y0) + ", " + fmt(b.x1) +
                           ", " + fmt(b.y1) + "]; enlarge \"domain\" or move the point");
      }
  const std::vector<Crossing> xs = find_crossings(drawing, 4);
  if (!xs.empty()) {
    std::string msg = src + ": ";
    std::vector<std::string> seen;  // one crossing can be found on several segment pairs
    for (size_t k = 0; k < xs.size(); ++k) {
      const Crossing& x = xs[k];
      const std::string a = drawing.curves[x.curve_a].label(x.curve_a);
      const std::string what = x.control_polygon ? "the control polygon of " : "";
      // a T-junction: an open curve's end point on the other curve, away from
      // its end points and corners
      auto open_end = [&](int c) {
        const Curve& cv = drawing.curves[c].curve;
        if (cv.closed) return false;
        const double tol = 1e-9 * (1 + std::abs(x.point.x) + std::abs(x.point.y));
        return norm(cv.points.front() - x.point) <= tol || norm(cv.points.back() - x.point) <= tol;
      };
      std::string item;
      if (x.curve_a == x.curve_b) {
        item = what + a + " crosses or touches itself at " + fmt(x.point);
      } else if (open_end(x.curve_a) != open_end(x.curve_b)) {
        const int end = open_end(x.curve_a) ? x.curve_a : x.curve_b, other = end == x.curve_a ? x.curve_b : x.curve_a;
        // (the same for the curve and its control polygon: reported once)
        const std::string b = drawing.curves[other].label(other);
        item = "the end point " + fmt(x.point) + " of " + drawing.curves[end].label(end) + " lies on " + b +
               " (a T-junction, not supported: give " + b + " a control point at " + fmt(x.point) +
               " tagged as a corner, so that the curves meet at a shared corner, or move the end point off it)";
      } else {
        item = what + a + " and " + what + drawing.curves[x.curve_b].label(x.curve_b) + " cross at " + fmt(x.point);
      }
      if (std::find(seen.begin(), seen.end(), item) != seen.end()) continue;
      msg += (seen.empty() ? "" : "; ") + item;
      seen.push_back(item);
    }
    msg += ". Curves may meet only at shared end points or corners (junctions); split crossing curves at the "
           "crossing (both must have a control point there, tagged as a corner or as an end point).";
    throw InputError(msg);
  }
}

}  // namespace surf2d::offset
