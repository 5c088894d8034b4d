#include "strokes/edge_strokes.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "cornsweet/raster.h"
#include "cornsweet/svg_edges.h"

namespace surf2d::strokes {

namespace cs = cornsweet;

namespace {

/// The plane blurred by a Gaussian of 1 px inside `roi` (the pixels around
/// it taken as they are, so the values equal a blur of the whole plane);
/// zero outside.
cs::Plane blurred(const cs::Plane& p, const cv::Rect& roi) {
  cs::Plane out(p.width, p.height);
  const cv::Mat src(p.height, p.width, CV_32F, const_cast<float*>(p.v.data()));
  cv::Mat dst(p.height, p.width, CV_32F, out.v.data());
  cv::Mat d = dst(roi);
  cv::GaussianBlur(src(roi), d, cv::Size(0, 0), 1.0, 1.0, cv::BORDER_REPLICATE);
  return out;
}

Vec2 unit(Vec2 v) {
  const double n = norm(v);
  return n > 0 ? (1 / n) * v : Vec2{0, 0};
}

/// Unit normals (left of the direction of travel) from central differences
/// over +-2 points.
std::vector<Vec2> normals(const std::vector<Vec2>& p, bool closed) {
  const int n = static_cast<int>(p.size());
  std::vector<Vec2> out(p.size());
  for (int i = 0; i < n; ++i) {
    auto at = [&](int k) {
      if (closed) return p[static_cast<std::size_t>(((k % n) + n) % n)];
      return p[static_cast<std::size_t>(std::clamp(k, 0, n - 1))];
    };
    const Vec2 t = unit(at(i + 2) - at(i - 2));
    out[static_cast<std::size_t>(i)] = {-t.y, t.x};
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Distance from p to segment a-b and the parameter of the nearest point.
double segment_distance(Vec2 p, Vec2 a, Vec2 b, double* t) {
  const Vec2 d = b - a;
  const double l2 = dot(d, d);
  *t = l2 > 0 ? std::clamp(dot(p - a, d) / l2, 0.0, 1.0) : 0.0;
  return norm(p - (a + *t * d));
}

}  // namespace

EdgeField edge_field(const cs::LinearImage& image, const Box2& box) {
  const int W = image.width, H = image.height;
  EdgeField f;
  // the pixels of `box` and a margin that covers the contrast's reach and the blur
  constexpr int kMargin = 12;
  const int x0 = box.empty() ? 0 : std::clamp(static_cast<int>(std::floor(box.x0)) - kMargin, 0, W);
  const int y0 = box.empty() ? 0 : std::clamp(static_cast<int>(std::floor(box.y0)) - kMargin, 0, H);
  const int x1 = box.empty() ? W : std::clamp(static_cast<int>(std::ceil(box.x1)) + kMargin, 0, W);
  const int y1 = box.empty() ? H : std::clamp(static_cast<int>(std::ceil(box.y1)) + kMargin, 0, H);
  const cv::Rect roi(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0));
  f.L = blurred(image.lstar, roi);
  if (image.grey) {
    f.a = cs::Plane(W, H);
    f.b = cs::Plane(W, H);
  } else {
    cs::Plane a, b;
    cs::lab_opponents(image, a, b);
    f.a = blurred(a, roi);
    f.b = blurred(b, roi);
  }
  f.gradient = cs::Plane(W, H);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      float g = 0;
      for (const cs::Plane* p : {&f.L, &f.a, &f.b}) {
        const float gx = 0.5f * (p->at(std::min(x1 - 1, x + 1), y) - p->at(std::max(x0, x - 1), y));
        const float gy = 0.5f * (p->at(x, std::min(y1 - 1, y + 1)) - p->at(x, std::max(y0, y - 1)));
        g = std::max(g, std::sqrt(gx * gx + gy * gy));
      }
      f.gradient.at(x, y) = g;
    }
  return f;
}

Box2 edge_stroke_box(const StrokeSet& set) {
  Box2 b;
  for (const Stroke& s : set.strokes)
    if (s.role == Role::Edge && !s.pixels.empty()) {
      b.add({double(s.x0), double(s.y0)});
      b.add({double(s.x1), double(s.y1)});
    }
  return b;
}

StrokeMask::StrokeMask(const Stroke& s, int image_width)
    : x0(s.x0), y0(s.y0), width(std::max(0, s.x1 - s.x0)), height(std::max(0, s.y1 - s.y0)),
      on(std::size_t(width) * height, 0) {
  for (std::int32_t p : s.pixels) {
    const int x = p % image_width, y = p / image_width;
    on[std::size_t(y - y0) * width + (x - x0)] = 1;
  }
}

std::vector<Vec2> resample(const std::vector<Vec2>& in, bool closed, double spacing) {
  std::vector<Vec2> pts = in;
  if (pts.size() < 2) return pts;
  if (closed) pts.push_back(pts.front());
  std::vector<double> arc(pts.size(), 0);
  for (std::size_t i = 1; i < pts.size(); ++i) arc[i] = arc[i - 1] + norm(pts[i] - pts[i - 1]);
  const double total = arc.back();
  if (!(total > 0)) return {in.front()};
  const int n = std::max(1, static_cast<int>(std::round(total / spacing)));
  std::vector<Vec2> out;
  std::size_t seg = 1;
  for (int k = 0; k <= n; ++k) {
    if (closed && k == n) break;
    const double s = total * k / n;
    while (seg + 1 < pts.size() && arc[seg] < s) ++seg;
    const double len = arc[seg] - arc[seg - 1];
    const double t = len > 0 ? std::clamp((s - arc[seg - 1]) / len, 0.0, 1.0) : 0.0;
    out.push_back(pts[seg - 1] + t * (pts[seg] - pts[seg - 1]));
  }
  if (!closed) out.back() = in.back();
  return out;
}

std::vector<double> chain_contrast(const std::vector<Vec2>& p, bool closed, const EdgeField& f, double reach) {
  const std::vector<Vec2> nrm = normals(p, closed);
  std::vector<double> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 a = p[i] + reach * nrm[i], b = p[i] - reach * nrm[i];
    double c = 0;
    for (const cs::Plane* pl : {&f.L, &f.a, &f.b})
      c = std::max(c, double(std::fabs(cs::sample_bilinear(*pl, a.x, a.y) - cs::sample_bilinear(*pl, b.x, b.y))));
    out[i] = c;
  }
  return out;
}

std::vector<Vec2> snap_chain(const cs::Chain& chain, const EdgeField& f, const StrokeMask& mask,
                             const EdgeStrokeOptions& o) {
  std::vector<Vec2> p = resample(chain.points, chain.closed);
  if (p.size() < 2) return p;
  constexpr double kStep = 0.5;  // offsets along the normal
  constexpr int kReach = 400;    // at most 200 px each way (the stroke bounds it first)
  constexpr int kJump = 1;       // neighbouring offsets differ by at most one step (0.5 px)
  const double smooth = o.smoothness;
  auto g_at = [&](Vec2 q) -> double {
    return mask.inside(static_cast<int>(std::floor(q.x)), static_cast<int>(std::floor(q.y)))
               ? cs::sample_bilinear(f.gradient, q.x, q.y)
               : -1.0;
  };
  for (int it = 0; it < o.iterations; ++it) {
    const std::size_t n = p.size();
    const std::vector<Vec2> nrm = normals(p, chain.closed);
    // the gradient magnitude at every offset inside the stroke (-1: outside)
    int lo = 0, hi = 0;
    std::vector<std::vector<double>> g(n);
    std::vector<int> first(n);
    for (std::size_t i = 0; i < n; ++i) {
      int a = 0, b = 0;
      while (a > -kReach && g_at(p[i] + ((a - 1) * kStep) * nrm[i]) >= 0) --a;
      while (b < kReach && g_at(p[i] + ((b + 1) * kStep) * nrm[i]) >= 0) ++b;
      first[i] = a;
      for (int k = a; k <= b; ++k) g[i].push_back(std::max(0.0, g_at(p[i] + (k * kStep) * nrm[i])));
      lo = std::min(lo, a), hi = std::max(hi, b);
    }
    double gmax = 0;
    for (const auto& gi : g)
      for (double v : gi) gmax = std::max(gmax, v);
    if (!(gmax > 0)) break;
    // Dynamic programming over the offsets (an active contour solved
    // globally, as Amini et al.): maximise the sum of the normalised
    // gradient minus smooth * (difference of neighbouring offsets in px)^2,
    // neighbours at most 0.5 px apart. A loop is solved twice: the second
    // time from the first one's offset at point 0, ending next to it.
    const int K = hi - lo + 1;
    constexpr double kNone = -1e300;
    std::vector<double> score(std::size_t(n) * K, kNone);
    std::vector<int> from(std::size_t(n) * K, 0);
    auto G = [&](std::size_t i, int k) -> double {
      const int j = k - first[i];
      return j >= 0 && j < static_cast<int>(g[i].size()) ? g[i][static_cast<std::size_t>(j)] / gmax : -1.0;
    };
    // one pass: the best offsets with point 0 free (start < lo) or fixed at
    // `start`, and the last point within one step of `close_to` (a loop)
    std::vector<int> choice(n);
    auto solve = [&](int start, int close_to) -> bool {
      std::fill(score.begin(), score.end(), kNone);
      for (int k = lo; k <= hi; ++k)
        if (G(0, k) >= 0 && (start < lo || k == start)) score[static_cast<std::size_t>(k - lo)] = G(0, k);
      for (std::size_t i = 1; i < n; ++i)
        for (int k = lo; k <= hi; ++k) {
          const double gi = G(i, k);
          if (gi < 0) continue;
          double best = kNone;
          int arg = 0;
          for (int d = -kJump; d <= kJump; ++d) {
            const int k0 = k + d;
            if (k0 < lo || k0 > hi) continue;
            const double s0 = score[(i - 1) * K + static_cast<std::size_t>(k0 - lo)];
            if (s0 == kNone) continue;
            const double v = s0 - smooth * (d * kStep) * (d * kStep);
            if (v > best) best = v, arg = k0;
          }
          if (best == kNone) continue;
          score[i * K + static_cast<std::size_t>(k - lo)] = best + gi;
          from[i * K + static_cast<std::size_t>(k - lo)] = arg;
        }
      int k_end = 0;
      double best = kNone;
      for (int k = lo; k <= hi; ++k) {
        if (close_to >= lo && std::abs(k - close_to) > kJump) continue;
        const double v = score[(n - 1) * K + static_cast<std::size_t>(k - lo)];
        if (v > best || (v == best && std::abs(k) < std::abs(k_end))) best = v, k_end = k;
      }
      if (best == kNone) return false;
      choice[n - 1] = k_end;
      for (std::size_t i = n - 1; i > 0; --i) choice[i - 1] = from[i * K + static_cast<std::size_t>(choice[i] - lo)];
      return true;
    };
    if (!solve(lo - 1, lo - 1)) break;  // the stroke is pinched off somewhere: keep what we have
    if (chain.closed && !solve(choice[0], choice[0])) break;  // the loop closed on itself
    for (std::size_t i = 0; i < n; ++i) {
      double t = choice[i] * kStep;
      // sub-pixel: the parabola through the neighbouring samples at a local maximum
      const double gc = G(i, choice[i]), gm = G(i, choice[i] - 1), gp = G(i, choice[i] + 1);
      if (gm >= 0 && gp >= 0 && gc >= gm && gc >= gp) {
        const double den = gm - 2 * gc + gp;
        if (den < 0) t += std::clamp(0.5 * kStep * (gm - gp) / den, -0.5 * kStep, 0.5 * kStep);
      }
      p[i] = p[i] + t * nrm[i];
    }
    p = resample(p, chain.closed);
  }
  return p;
}

cs::EdgeNetwork stroke_skeleton(const Stroke& s, int width, int height) {
  const StrokeMask m(s, width);
  // the stroke's half width, from its distance transform
  double half_width = 0;
  {
    cv::Mat img(m.height + 2, m.width + 2, CV_8U, cv::Scalar(0));
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x)
        if (m.on[std::size_t(y) * m.width + x]) img.at<std::uint8_t>(y + 1, x + 1) = 255;
    cv::Mat dist;
    cv::distanceTransform(img, dist, cv::DIST_L2, 3);
    cv::minMaxLoc(dist, nullptr, &half_width);
  }
  // A margin of the half width and more; where the stroke runs off the
  // photo it is extruded into the margin, so that its skeleton reaches the
  // border instead of ending half a width before it (the edge goes on).
  const int M = static_cast<int>(std::ceil(half_width)) + 2;
  const int W = m.width + 2 * M, H = m.height + 2 * M;
  cv::Mat img(H, W, CV_8U, cv::Scalar(0));
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      if (!m.on[std::size_t(y) * m.width + x]) continue;
      img.at<std::uint8_t>(y + M, x + M) = 255;
      const int px = x + m.x0, py = y + m.y0;
      for (int k = 1; k <= M; ++k) {
        if (px == 0) img.at<std::uint8_t>(y + M, x + M - k) = 255;
        if (px == width - 1) img.at<std::uint8_t>(y + M, x + M + k) = 255;
        if (py == 0) img.at<std::uint8_t>(y + M - k, x + M) = 255;
        if (py == height - 1) img.at<std::uint8_t>(y + M + k, x + M) = 255;
      }
    }
  // link_edges() thins the mask first (Zhang-Suen on the set pixels, as
  // OpenCV's ximgproc::thinning does it, which is not linked: libopencv_ximgproc
  // pulls in imgcodecs, dnn, GDAL, ... — 100 libraries and 45 MiB in every
  // surf2d process)
  cs::Mask mask(W, H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) mask.at(x, y) = img.at<std::uint8_t>(y, x) ? 1 : 0;
  cs::LinkOptions lo;
  lo.min_length = std::max(3, static_cast<int>(std::ceil(half_width)) + 1);  // spurs of the stroke's round ends
  cs::EdgeNetwork net = cs::link_edges(mask, lo);
  // back to photo pixels; what lies beyond the border is cut at it
  const Vec2 shift{double(m.x0 - M), double(m.y0 - M)};
  auto in_photo = [&](Vec2 q) { return q.x >= 0.5 && q.y >= 0.5 && q.x <= width - 0.5 && q.y <= height - 0.5; };
  auto clamp = [&](Vec2 q) { return Vec2{std::clamp(q.x, 0.5, width - 0.5), std::clamp(q.y, 0.5, height - 0.5)}; };
  std::vector<cs::Chain> kept;
  for (cs::Chain& c : net.chains) {
    for (Vec2& q : c.points) q = q + shift;
    std::size_t b = 0, e = c.points.size();
    if (!c.closed) {
      while (b < e && !in_photo(c.points[b])) ++b;
      while (e > b && !in_photo(c.points[e - 1])) --e;
      if (b > 0) --b;  // the last point outside, clamped onto the border
      if (e < c.points.size()) ++e;
    }
    std::vector<Vec2> pts;
    for (std::size_t i = b; i < e; ++i) {
      const Vec2 q = clamp(c.points[i]);
      if (pts.empty() || norm(q - pts.back()) > 0.5) pts.push_back(q);
    }
    if (pts.size() < 2) continue;
    if (b > 0) c.junction[0] = -1;
    if (e < c.points.size()) c.junction[1] = -1;
    c.points = std::move(pts);
    kept.push_back(std::move(c));
  }
  net.chains = std::move(kept);
  for (Vec2& j : net.junctions) j = clamp(j + shift);
  net.width = width;
  net.height = height;
  return net;
}

namespace {

struct Line {
  std::vector<Vec2> points;
  bool closed = false;
  int stroke = -1;
};

/// Splits line `k` of `lines` at segment `seg`, parameter t: the point J is
/// inserted and the line becomes two (a closed one becomes one open line from
/// J round to J). Near an end (within `snap`) nothing is split and the end
/// is returned.
Vec2 split_line(std::vector<Line>& lines, std::size_t k, std::size_t seg, double t, double snap) {
  Line& L = lines[k];
  const std::size_t n = L.points.size();
  const Vec2 a = L.points[seg], b = L.points[(seg + 1) % n];
  Vec2 J = a + t * (b - a);
  if (!L.closed) {
    if (norm(J - L.points.front()) <= snap) return L.points.front();
    if (norm(J - L.points.back()) <= snap) return L.points.back();
  }
  // snap J onto an existing vertex when it is nearly one
  std::size_t at = seg + 1;  // J goes before index `at`
  bool vertex = false;
  if (norm(J - a) < 0.25) J = a, at = seg, vertex = true;
  else if (norm(J - b) < 0.25) J = b, at = (seg + 1) % n, vertex = true;
  if (L.closed) {
    std::vector<Vec2> open;
    open.push_back(J);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 q = L.points[(at + i) % n];
      if (!(vertex && i == 0)) open.push_back(q);
    }
    open.push_back(J);
    L.points = std::move(open);
    L.closed = false;
    return J;
  }
  std::vector<Vec2> first(L.points.begin(), L.points.begin() + static_cast<std::ptrdiff_t>(at));
  std::vector<Vec2> second(L.points.begin() + static_cast<std::ptrdiff_t>(at + (vertex ? 1 : 0)), L.points.end());
  first.push_back(J);
  second.insert(second.begin(), J);
  Line tail{std::move(second), false, L.stroke};
  L.points = std::move(first);
  lines.push_back(std::move(tail));
  return J;
}

double length(const std::vector<Vec2>& p) {
  double s = 0;
  for (std::size_t i = 1; i < p.size(); ++i) s += norm(p[i] - p[i - 1]);
  return s;
}

}  // namespace

SnappedStroke snap_edge_stroke(const Stroke& s, int W, int H, const EdgeField& field, const EdgeStrokeOptions& o) {
  SnappedStroke res;
  if (s.role != Role::Edge) return res;
  res.skeleton = stroke_skeleton(s, W, H);
  const cs::EdgeNetwork& skel = res.skeleton;
  if (skel.chains.empty()) {
    res.problem = "too short to follow an edge (its skeleton is shorter than half its width); no curve";
    return res;
  }
  const StrokeMask mask(s, W);
  // snap every chain; chains meeting at a junction of the skeleton then
  // meet at the mean of their snapped ends
  struct Snapped {
    std::vector<Vec2> points;
    bool closed;
    int junction[2];
  };
  std::vector<Snapped> snapped;
  for (const cs::Chain& c : skel.chains) snapped.push_back({snap_chain(c, field, mask, o), c.closed, {c.junction[0], c.junction[1]}});
  std::map<int, std::pair<Vec2, int>> jsum;
  for (const Snapped& c : snapped)
    for (int e = 0; e < 2; ++e)
      if (c.junction[e] >= 0 && !c.points.empty()) {
        auto& entry = jsum[c.junction[e]];
        entry.first = entry.first + (e == 0 ? c.points.front() : c.points.back());
        ++entry.second;
      }
  double worst = HUGE_VAL;
  for (Snapped& c : snapped) {
    for (int e = 0; e < 2; ++e)
      if (c.junction[e] >= 0 && !c.points.empty()) {
        const auto& js = jsum[c.junction[e]];
        (e == 0 ? c.points.front() : c.points.back()) = (1.0 / js.second) * js.first;
      }
    if (c.points.size() < 2) continue;
    std::vector<double> contrast = chain_contrast(c.points, c.closed, field, o.contrast_reach);
    // trim free ends that lie over no edge
    std::size_t b = 0, e = c.points.size();
    if (!c.closed) {
      if (c.junction[0] < 0)
        while (b < e && contrast[b] < o.min_contrast) ++b;
      if (c.junction[1] < 0)
        while (e > b && contrast[e - 1] < o.min_contrast) --e;
    }
    if (e - b < 3) {
      worst = std::min(worst, median(contrast));
      continue;
    }
    std::vector<Vec2> pts(c.points.begin() + static_cast<std::ptrdiff_t>(b), c.points.begin() + static_cast<std::ptrdiff_t>(e));
    const double m = median(std::vector<double>(contrast.begin() + static_cast<std::ptrdiff_t>(b),
                                                 contrast.begin() + static_cast<std::ptrdiff_t>(e)));
    if (m < o.min_contrast) {
      worst = std::min(worst, m);
      continue;
    }
    res.lines.push_back(std::move(pts));
    res.closed.push_back(c.closed && b == 0 && e == c.points.size());
  }
  if (res.lines.empty()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f", std::isfinite(worst) ? worst : 0.0);
    res.problem = std::string("lies over no edge (the step across it is ") + buf + ", at least " +
                  std::to_string(static_cast<int>(std::round(o.min_contrast))) +
                  " CIELAB units needed: --stroke-contrast); no curve";
  }
  return res;
}

EdgeStrokeResult edge_network(const StrokeSet& set, const EdgeField& field, const EdgeStrokeOptions& o) {
  std::vector<SnappedStroke> snapped(set.strokes.size());
  std::vector<const SnappedStroke*> view(set.strokes.size());
  for (std::size_t si = 0; si < set.strokes.size(); ++si) {
    snapped[si] = snap_edge_stroke(set.strokes[si], set.width, set.height, field, o);
    view[si] = &snapped[si];
  }
  return join_edge_strokes(set, view, o);
}

EdgeStrokeResult join_edge_strokes(const StrokeSet& set, const std::vector<const SnappedStroke*>& snapped,
                                   const EdgeStrokeOptions& o) {
  if (snapped.size() != set.strokes.size())
    throw ArgumentError("join_edge_strokes: one snapped entry per stroke of the set is needed");
  EdgeStrokeResult res;
  const int W = set.width, H = set.height;
  res.skeletons.resize(set.strokes.size());
  std::vector<Line> lines;
  for (std::size_t si = 0; si < set.strokes.size(); ++si) {
    const Stroke& s = set.strokes[si];
    if (s.role != Role::Edge || !snapped[si]) continue;
    const SnappedStroke& ss = *snapped[si];
    res.skeletons[si] = ss.skeleton;
    if (!ss.problem.empty()) {
      res.warnings.push_back(set.source + ": edge stroke " + std::to_string(si + 1) + " (" + s.label + "): " + ss.problem);
      continue;
    }
    std::vector<Line> mine;
    for (std::size_t k = 0; k < ss.lines.size(); ++k) mine.push_back({ss.lines[k], ss.closed[k], static_cast<int>(si)});
    // split against the edges of earlier strokes
    const std::size_t earlier = lines.size();
    for (Line& c : mine) {
      const int n = static_cast<int>(c.points.size());
      std::vector<char> near(static_cast<std::size_t>(n), 0);
      std::vector<double> dist(static_cast<std::size_t>(n), HUGE_VAL);
      for (std::size_t k = 0; k < earlier; ++k) {
        Box2 box;
        for (Vec2 q : lines[k].points) box.add(q);
        const double r = o.junction_distance;
        for (int i = 0; i < n; ++i) {
          const Vec2 q = c.points[static_cast<std::size_t>(i)];
          if (q.x < box.x0 - r || q.x > box.x1 + r || q.y < box.y0 - r || q.y > box.y1 + r) continue;
          const auto& P = lines[k].points;
          const std::size_t segs = lines[k].closed ? P.size() : P.size() - 1;
          for (std::size_t sg = 0; sg < segs; ++sg) {
            double t;
            const double d = segment_distance(q, P[sg], P[(sg + 1) % P.size()], &t);
            if (d <= r) near[static_cast<std::size_t>(i)] = 1;
            dist[static_cast<std::size_t>(i)] = std::min(dist[static_cast<std::size_t>(i)], d);
          }
        }
      }
      if (std::find(near.begin(), near.end(), 1) == near.end()) {
        lines.push_back(std::move(c));
        continue;
      }
      // a closed chain is opened at the start of a near run
      std::vector<Vec2> pts = c.points;
      if (c.closed) {
        int start = 0;
        while (near[static_cast<std::size_t>(start)] == 0 || near[static_cast<std::size_t>((start + n - 1) % n)] == 1) {
          if (++start == n) break;
        }
        if (start == n) start = 0;
        std::rotate(pts.begin(), pts.begin() + start, pts.end());
        std::rotate(near.begin(), near.begin() + start, near.end());
        std::rotate(dist.begin(), dist.begin() + start, dist.end());
        pts.push_back(pts.front());
        near.push_back(near.front());
        dist.push_back(dist.front());
      }
      std::vector<Vec2> piece;
      Vec2 pending{};
      bool have_pending = false;
      auto flush = [&](bool with_end, Vec2 end) {
        if (have_pending) piece.insert(piece.begin(), pending);
        if (with_end) piece.push_back(end);
        if (piece.size() >= 2 && length(piece) >= 2) lines.push_back({piece, false, static_cast<int>(si)});
        piece.clear();
      };
      const int m = static_cast<int>(pts.size());
      for (int i = 0; i < m;) {
        if (!near[static_cast<std::size_t>(i)]) {
          piece.push_back(pts[static_cast<std::size_t>(i)]);
          ++i;
          continue;
        }
        int j = i;
        int best = i;
        while (j < m && near[static_cast<std::size_t>(j)]) {
          if (dist[static_cast<std::size_t>(j)] < dist[static_cast<std::size_t>(best)]) best = j;
          ++j;
        }
        // the nearest point of the earlier edges to the run's closest point
        const Vec2 q = pts[static_cast<std::size_t>(best)];
        double bd = HUGE_VAL, bt = 0;
        std::size_t bk = 0, bs = 0;
        for (std::size_t k = 0; k < lines.size(); ++k) {
          if (lines[k].stroke == static_cast<int>(si)) continue;
          const auto& P = lines[k].points;
          const std::size_t segs = lines[k].closed ? P.size() : P.size() - 1;
          for (std::size_t sg = 0; sg < segs; ++sg) {
            double t;
            const double d = segment_distance(q, P[sg], P[(sg + 1) % P.size()], &t);
            if (d < bd) bd = d, bt = t, bk = k, bs = sg;
          }
        }
        const Vec2 J = split_line(lines, bk, bs, bt, 1.0);
        flush(true, J);
        pending = J;
        have_pending = true;
        i = j;
      }
      flush(false, {});
    }
  }
  // the network (resampled at 1 px; ends at one point are junctions)
  std::vector<std::vector<Vec2>> polylines;
  std::vector<bool> closed;
  for (const Line& L : lines) {
    if (length(L.points) + (L.closed ? norm(L.points.front() - L.points.back()) : 0) < 3) continue;
    polylines.push_back(L.points);
    closed.push_back(L.closed);
    res.chain_stroke.push_back(L.stroke);
  }
  res.network = cs::network_from_polylines(polylines, closed, W, H, 1.0, 0.5);
  if (res.network.chains.size() != res.chain_stroke.size()) {
    // (network_from_polylines dropped a degenerate one): map by the first point
    std::vector<int> map;
    for (const cs::Chain& c : res.network.chains) {
      double bd = HUGE_VAL;
      int bi = -1;
      for (std::size_t k = 0; k < polylines.size(); ++k) {
        const double d = norm(polylines[k].front() - c.points.front());
        if (d < bd) bd = d, bi = res.chain_stroke[k];
      }
      map.push_back(bi);
    }
    res.chain_stroke = std::move(map);
  }
  return res;
}

}  // namespace surf2d::strokes
