// The photo border is no shape (issue 15). A fitted curve that leaves the
// photo at a slant used to stop at its last edge pixel, and Solution 1's
// rays at the photo border: the mesh ended at the curve's end ray, leaving a
// triangle between that ray and the border without a profile on one side,
// and on the other side the rays near the end, cut by the border, squeezed
// the profile to nothing. Here the drawing's domain is the photo grown by a
// margin and such curves go on beyond the border along their end tangent, as
// the edge does beyond the frame: Solution 1 then meshes them as if the photo
// were a crop of a larger one (its Voronoi cells still keep every mesh to its
// own curve), and the render clips to the photo.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <set>

#include "core/errors.h"
#include "cornsweet/surfaces.h"

namespace surf2d::cornsweet {
namespace {

/// The parameter t >= 0 where o + t d (d a unit vector) leaves box b.
double exit_at(const Box2& b, Vec2 o, Vec2 d) {
  double t = HUGE_VAL;
  if (d.x > 0) t = std::min(t, (b.x1 - o.x) / d.x);
  if (d.x < 0) t = std::min(t, (b.x0 - o.x) / d.x);
  if (d.y > 0) t = std::min(t, (b.y1 - o.y) / d.y);
  if (d.y < 0) t = std::min(t, (b.y0 - o.y) / d.y);
  return std::max(t, 0.0);
}

Vec2 snapped(Vec2 p) { return {std::round(p.x * 256) / 256, std::round(p.y * 256) / 256}; }

/// An end's tangent must leave the photo at least this steeply (the sine of
/// 10 degrees to the border it is near): one running along the border, or
/// back into the photo, does not leave it there.
constexpr double kMinExitSine = 0.17;

/// The length of the curve's end whose direction the extension follows.
constexpr double kTangentSpan = 32;

/// Whether unit tangent t at q (within kBorderReach of the border) points
/// out of the photo through a border side near q.
bool aims_out(Vec2 q, Vec2 t, int width, int height) {
  const double s = kMinExitSine;
  return (q.x <= kBorderReach && -t.x >= s) || (q.y <= kBorderReach && -t.y >= s) ||
         (q.x >= width - kBorderReach && t.x >= s) || (q.y >= height - kBorderReach && t.y >= s);
}

/// One extendable end: its curve, which end, its unit tangent (outward) and
/// the length out to the domain's edge.
struct End {
  int curve = 0;
  bool back = true;
  Vec2 tangent;
  double length = 0;
};

/// Rebuilds curve `dc` from its unextended copy with the extensions of its
/// two ends scaled by scale[0] (front), scale[1] (back) (0: none).
std::array<std::size_t, 2> build(offset::DrawingCurve& dc, const offset::DrawingCurve& base, const End* ends[2],
                                 const double scale[2]) {
  dc = base;
  std::array<std::size_t, 2> added{0, 0};
  for (int k = 0; k < 2; ++k) {
    const End* e = ends[k];
    if (!e || !(scale[k] > 0)) continue;
    const double len = e->length * scale[k];
    const int count = std::max(1, static_cast<int>(std::ceil(len / kExtensionSpacing)));
    const std::size_t at = e->back ? base.curve.points.size() - 1 : 0;
    const Vec2 q = base.curve.points[at];
    std::vector<Vec2> pts;
    std::vector<offset::SideAttributes> attr[2];
    for (int j = 1; j <= count; ++j) {
      const Vec2 p = snapped(q + (len * j / count) * e->tangent);
      if (p == (pts.empty() ? q : pts.back())) continue;
      pts.push_back(p);
      // the extent falls to a pixel at the extension's end, as fast as the
      // distance to it: its end ray (which on one side points back across
      // the photo) leaves no step in D where it would reach the photo (not
      // to 0: a zero-length column has no height, which the threshold step
      // would carry back into the photo)
      const double to_end = len * (count - j) / count;
      for (int s = 0; s < 2; ++s) {
        attr[s].push_back(base.attributes[s][at]);
        attr[s].back().extent = std::min(attr[s].back().extent, std::max(1.0, std::floor(to_end)));
      }
    }
    added[k] = pts.size();
    if (e->back) {
      dc.curve.points.insert(dc.curve.points.end(), pts.begin(), pts.end());
      dc.curve.corner.insert(dc.curve.corner.end(), pts.size(), false);
      for (int s = 0; s < 2; ++s) dc.attributes[s].insert(dc.attributes[s].end(), attr[s].begin(), attr[s].end());
    } else {
      dc.curve.points.insert(dc.curve.points.begin(), pts.rbegin(), pts.rend());
      dc.curve.corner.insert(dc.curve.corner.begin(), pts.size(), false);
      for (int s = 0; s < 2; ++s) dc.attributes[s].insert(dc.attributes[s].begin(), attr[s].rbegin(), attr[s].rend());
    }
  }
  return added;
}

Box2 box_of(const std::vector<Vec2>& pts, std::size_t from, std::size_t to) {
  Box2 b{HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (std::size_t i = from; i < to; ++i) {
    b.x0 = std::min(b.x0, pts[i].x), b.y0 = std::min(b.y0, pts[i].y);
    b.x1 = std::max(b.x1, pts[i].x), b.y1 = std::max(b.y1, pts[i].y);
  }
  return b;
}

bool meet(const Box2& a, const Box2& b) { return a.x0 <= b.x1 && b.x0 <= a.x1 && a.y0 <= b.y1 && b.y0 <= a.y1; }

/// The curves of `d` an extension can cross: the extended ones, and those
/// whose control points' box (which holds the curve and its control
/// polygon) meets the box of an extension's points with the last three
/// points before it (the spans the extension changes). `added`: per curve,
/// the points added at its front and back. Ascending.
std::vector<int> crossing_candidates(const offset::Drawing& d, const std::vector<std::array<std::size_t, 2>>& added) {
  std::vector<Box2> ext;
  std::vector<int> ids;
  for (std::size_t c = 0; c < d.curves.size(); ++c) {
    const auto& pts = d.curves[c].curve.points;
    const std::size_t n = pts.size(), front = added[c][0], back = added[c][1];
    if (front + back == 0) continue;
    ids.push_back(static_cast<int>(c));
    if (front) ext.push_back(box_of(pts, 0, std::min(n, front + 3)));
    if (back) ext.push_back(box_of(pts, n - std::min(n, back + 3), n));
  }
  if (ids.empty()) return ids;
  std::vector<int> out;
  std::size_t k = 0;
  for (std::size_t c = 0; c < d.curves.size(); ++c) {
    if (k < ids.size() && ids[k] == static_cast<int>(c)) {
      out.push_back(ids[k++]);
      continue;
    }
    const Box2 b = box_of(d.curves[c].curve.points, 0, d.curves[c].curve.points.size());
    for (const Box2& e : ext)
      if (meet(b, e)) {
        out.push_back(static_cast<int>(c));
        break;
      }
  }
  return out;
}

}  // namespace

double border_margin(const SurfaceOptions& o, int width, int height) {
  if (std::isnan(o.border_margin) || std::isinf(o.border_margin))
    throw ArgumentError("cornsweet: the border margin must be finite (or < 0 for automatic)");
  if (o.border_margin >= 0) return std::ceil(o.border_margin);
  const double m = std::min(o.extent, kAutoMarginFraction * std::max(width, height));
  return m > 0 ? std::ceil(m) : 0;
}

Vec2 photo_exit(Vec2 q, Vec2 t, int width, int height) {
  const Vec2 p = q + exit_at(Box2{0, 0, double(width), double(height)}, q, t) * t;
  return {std::clamp(p.x, 0.0, double(width)), std::clamp(p.y, 0.0, double(height))};
}

bool on_photo_border(Vec2 q, int width, int height) {
  return q.x <= 1.5 || q.y <= 1.5 || q.x >= width - 1.5 || q.y >= height - 1.5;
}

Vec2 on_photo(Vec2 p, int width, int height) {
  return {std::clamp(p.x, 0.25, width - 0.25), std::clamp(p.y, 0.25, height - 0.25)};
}

std::optional<Vec2> leaving_tangent(const FittedCurve& fc, int end, int width, int height) {
  const offset::Curve& cv = fc.curve;
  const std::size_t n = cv.points.size();
  if (cv.closed || n < 2 || fc.junction[end]) return std::nullopt;  // offset/'s junction rule decides those
  const Vec2 q = on_photo(cv.points[end ? n - 1 : 0], width, height);
  if (!(q.x <= kBorderReach || q.y <= kBorderReach || q.x >= width - kBorderReach || q.y >= height - kBorderReach))
    return std::nullopt;
  // The direction of the edge at its end: the least-squares line through
  // the control points of the last kTangentSpan px (up to a corner), not the
  // last leg alone, whose two points (a pixel centre at the end) are each
  // up to half a pixel off a digital straight edge: degrees of error there,
  // pixels where the extension's rays come back into the photo.
  std::vector<Vec2> pts{q};
  for (std::size_t k = 1; k < n; ++k) {
    const std::size_t i = end ? n - 1 - k : k;
    const Vec2 p = on_photo(cv.points[i], width, height);
    if (pts.size() >= 2 && norm(p - q) > kTangentSpan) break;
    pts.push_back(p);
    if (cv.corner[i]) break;
  }
  Vec2 mean{0, 0};
  for (const Vec2& p : pts) mean = mean + p;
  mean = (1.0 / pts.size()) * mean;
  double sxx = 0, sxy = 0, syy = 0;
  for (const Vec2& p : pts) {
    const Vec2 d = p - mean;
    sxx += d.x * d.x, sxy += d.x * d.y, syy += d.y * d.y;
  }
  if (!(sxx + syy > 1e-12)) return std::nullopt;
  const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
  Vec2 t{std::cos(angle), std::sin(angle)};
  if (dot(t, q - pts.back()) < 0) t = -1.0 * t;  // outward, the way the curve goes
  if (!aims_out(q, t, width, height)) return std::nullopt;
  return t;
}

std::vector<std::uint8_t> extend_border_ends(offset::Drawing& d, const std::vector<FittedCurve>& curves, int width,
                                             int height) {
  std::vector<std::uint8_t> extended(2 * d.curves.size(), 0);
  const Box2 inner{d.domain.x0 + 0.25, d.domain.y0 + 0.25, d.domain.x1 - 0.25, d.domain.y1 - 0.25};
  if (!(inner.x0 < 0 && inner.y0 < 0 && inner.x1 > width && inner.y1 > height)) return extended;  // no margin
  std::vector<End> ends;
  for (std::size_t c = 0; c < d.curves.size(); ++c)
    for (int k = 0; k < 2; ++k) {
      const std::optional<Vec2> t = leaving_tangent(curves[c], k, width, height);
      if (!t) continue;
      const offset::Curve& cv = d.curves[c].curve;
      const double reach = exit_at(inner, k ? cv.points.back() : cv.points.front(), *t);
      if (reach >= 1) ends.push_back({static_cast<int>(c), k == 1, *t, reach});
    }
  if (ends.empty()) return extended;
  // per curve: its ends (front, back) and their scales
  std::vector<const End*> of(2 * d.curves.size(), nullptr);
  std::vector<double> scale(2 * d.curves.size(), 0);
  for (const End& e : ends) {
    of[2 * e.curve + (e.back ? 1 : 0)] = &e;
    scale[2 * e.curve + (e.back ? 1 : 0)] = 1;
  }
  const std::vector<offset::DrawingCurve> base(d.curves.begin(), d.curves.end());
  std::vector<std::array<std::size_t, 2>> added(d.curves.size(), {0, 0});
  std::set<int> touched;
  for (const End& e : ends) touched.insert(e.curve);
  // An extension that crosses another curve (or another extension) is halved,
  // twice at most, then dropped: the ends inside the photo stay as the
  // fit made them, which crossed nothing.
  constexpr int kTries = 3;  // full, half, quarter
  for (int round = 0;; ++round) {
    for (int c : touched) {
      const End* e2[2] = {of[2 * c], of[2 * c + 1]};
      const double s2[2] = {scale[2 * c], scale[2 * c + 1]};
      added[c] = build(d.curves[c], base[c], e2, s2);
    }
    touched.clear();
    const std::vector<int> ids = crossing_candidates(d, added);
    if (ids.empty()) break;
    offset::Drawing sub;
    sub.domain = d.domain;
    for (int c : ids) sub.curves.push_back(d.curves[c]);
    for (const auto& x : offset::find_crossings(sub, 1 << 20))
      for (int c : {ids[x.curve_a], ids[x.curve_b]})
        if (scale[2 * c] > 0 || scale[2 * c + 1] > 0) touched.insert(c);
    if (touched.empty()) break;
    for (int c : touched)
      for (int k = 0; k < 2; ++k) {
        double& s = scale[2 * c + k];
        s = round + 1 >= kTries ? 0 : s * 0.5;
      }
  }
  for (std::size_t k = 0; k < scale.size(); ++k) extended[k] = scale[k] > 0;
  return extended;
}

}  // namespace surf2d::cornsweet
