#include "shading/fit.h"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>

namespace surf2d::shading {
namespace {

/// Uniform cubic B-spline basis at t in [0, 1] (and derivatives).
void basis(double t, double b[4], double d[4], double dd[4]) {
  const double s = 1 - t;
  b[0] = s * s * s / 6;
  b[1] = (3 * t * t * t - 6 * t * t + 4) / 6;
  b[2] = (-3 * t * t * t + 3 * t * t + 3 * t + 1) / 6;
  b[3] = t * t * t / 6;
  d[0] = -s * s / 2;
  d[1] = (3 * t * t - 4 * t) / 2;
  d[2] = (-3 * t * t + 2 * t + 1) / 2;
  d[3] = t * t / 2;
  dd[0] = s;
  dd[1] = 3 * t - 2;
  dd[2] = -3 * t + 1;
  dd[3] = t;
}

/// The curve at u as weights on the control points: `idx` / `w` (up to 6
/// terms: the phantom points of an open polygon are 2 P_0 - P_1 and
/// 2 P_n - P_{n-1}).
struct Terms {
  int n = 0;
  int idx[8];
  double w[8], wd[8], wdd[8];
};

Terms terms(int count, bool closed, double u) {
  Terms out;
  const int spans = closed ? count : count - 1;
  u = closed ? u - std::floor(u / spans) * spans : std::clamp(u, 0.0, static_cast<double>(spans));
  int j = std::min(static_cast<int>(std::floor(u)), spans - 1);
  const double t = u - j;
  double b[4], d[4], dd[4];
  basis(t, b, d, dd);
  auto add = [&](int i, double wb, double wd, double wdd) {
    for (int k = 0; k < out.n; ++k)
      if (out.idx[k] == i) {
        out.w[k] += wb;
        out.wd[k] += wd;
        out.wdd[k] += wdd;
        return;
      }
    out.idx[out.n] = i;
    out.w[out.n] = wb;
    out.wd[out.n] = wd;
    out.wdd[out.n] = wdd;
    ++out.n;
  };
  for (int k = 0; k < 4; ++k) {
    // Extended index e = j + k: e = 0 is the phantom before P_0, e = count + 1 after P_{count-1}.
    if (closed) {
      add(((j + k - 1) % count + count) % count, b[k], d[k], dd[k]);
      continue;
    }
    const int e = j + k;
    if (e == 0) {
      add(0, 2 * b[k], 2 * d[k], 2 * dd[k]);
      add(1, -b[k], -d[k], -dd[k]);
    } else if (e == count + 1) {
      add(count - 1, 2 * b[k], 2 * d[k], 2 * dd[k]);
      add(count - 2, -b[k], -d[k], -dd[k]);
    } else {
      add(e - 1, b[k], d[k], dd[k]);
    }
  }
  return out;
}

struct Sample {
  Vec2 p;
  double s;  ///< arc length fraction in [0, 1]
};

/// The target by arc length: a fine table of (segment, t, cumulative
/// length); samples at given arc-length fractions are evaluated on the
/// Béziers themselves (t interpolated within the table).
class Target {
 public:
  explicit Target(const std::vector<svg::Cubic>& segs) : segs_(segs) {
    constexpr int kPer = 256;
    double len = 0;
    Vec2 prev = segs.front().p0;
    table_.push_back({0, 0.0, 0.0});
    for (int k = 0; k < static_cast<int>(segs.size()); ++k)
      for (int i = 1; i <= kPer; ++i) {
        const double t = static_cast<double>(i) / kPer;
        const Vec2 q = svg::evaluate(segs[k], t);
        len += norm(q - prev);
        prev = q;
        table_.push_back({k, t, len});
      }
    length_ = len;
  }
  double length() const { return length_; }
  /// The point at arc-length fraction f in [0, 1].
  Vec2 at(double f) const {
    const double want = std::clamp(f, 0.0, 1.0) * length_;
    auto it = std::lower_bound(table_.begin(), table_.end(), want,
                               [](const Entry& e, double v) { return e.len < v; });
    if (it == table_.begin()) return segs_.front().p0;
    if (it == table_.end()) return segs_.back().p3;
    const Entry& b = *it;
    const Entry& a = *(it - 1);
    const double w = b.len > a.len ? (want - a.len) / (b.len - a.len) : 0;
    if (a.seg == b.seg) return svg::evaluate(segs_[b.seg], a.t + w * (b.t - a.t));
    return svg::evaluate(segs_[b.seg], w * b.t);
  }
  std::vector<Sample> samples(int n) const {
    std::vector<Sample> out(n);
    for (int k = 0; k < n; ++k) {
      const double f = n > 1 ? static_cast<double>(k) / (n - 1) : 0;
      out[k] = {at(f), f};
    }
    return out;
  }

 private:
  struct Entry {
    int seg;
    double t, len;
  };
  std::vector<svg::Cubic> segs_;
  std::vector<Entry> table_;
  double length_ = 0;
};

Vec2 eval(const std::vector<Vec2>& P, const Terms& t, Vec2* d = nullptr, Vec2* dd = nullptr) {
  Vec2 p, pd, pdd;
  for (int k = 0; k < t.n; ++k) {
    p = p + t.w[k] * P[t.idx[k]];
    pd = pd + t.wd[k] * P[t.idx[k]];
    pdd = pdd + t.wdd[k] * P[t.idx[k]];
  }
  if (d) *d = pd;
  if (dd) *dd = pdd;
  return p;
}

double distance_to_polyline(Vec2 q, const std::vector<Vec2>& pts, size_t hint, size_t window) {
  double best = INFINITY;
  const size_t n = pts.size();
  const size_t lo = hint > window ? hint - window : 0, hi = std::min(n - 1, hint + window);
  for (size_t i = lo; i < hi; ++i) {
    const Vec2 a = pts[i], e = pts[i + 1] - a;
    const double l2 = dot(e, e);
    const double t = l2 > 0 ? std::clamp(dot(q - a, e) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, norm(q - (a + t * e)));
  }
  return best;
}

}  // namespace

Vec2 subdivision_curve_point(const std::vector<Vec2>& points, bool closed, double u) {
  if (!closed && points.size() == 2) {
    const double t = std::clamp(u, 0.0, 1.0);
    return (1 - t) * points[0] + t * points[1];
  }
  return eval(points, terms(static_cast<int>(points.size()), closed, u));
}

namespace {
FitResult fit_centred(const std::vector<svg::Cubic>& segs, bool closed, const FitOptions& o);
}

FitResult fit_subdivision_curve(const std::vector<svg::Cubic>& segs_in, bool closed, const FitOptions& o) {
  if (segs_in.empty()) return {};
  Vec2 c;
  int count = 0;
  for (const auto& s : segs_in) {
    c = c + s.p0 + s.p3;
    count += 2;
  }
  c = (1.0 / count) * c;
  std::vector<svg::Cubic> segs = segs_in;
  for (auto& s : segs) {
    s.p0 = s.p0 - c;
    s.p1 = s.p1 - c;
    s.p2 = s.p2 - c;
    s.p3 = s.p3 - c;
  }
  FitResult out = fit_centred(segs, closed, o);
  for (Vec2& p : out.points) p = p + c;
  // The fixed ends exactly as given (no rounding from the shift).
  if (!closed && !out.points.empty()) {
    out.points.front() = segs_in.front().p0;
    out.points.back() = segs_in.back().p3;
  }
  return out;
}

namespace {

FitResult fit_centred(const std::vector<svg::Cubic>& segs, bool closed, const FitOptions& o) {
  FitResult out;
  const Vec2 a = segs.front().p0, b = segs.back().p3;
  // A straight open target (all control points on the chord, in order) is a line.
  if (!closed) {
    bool straight = true;
    const Vec2 ab = b - a;
    const double len = norm(ab);
    for (const auto& c : segs)
      for (Vec2 q : {c.p1, c.p2, c.p3})
        if (len == 0 || std::fabs(cross(ab, q - a)) > 1e-9 * len * len) straight = false;
    if (straight) {
      // Monotone along the chord too, or the line would not cover the path.
      double last = 0;
      for (const auto& c : segs)
        for (Vec2 q : {c.p0, c.p3}) {
          const double t = dot(q - a, ab) / (len * len);
          if (t < last - 1e-12) straight = false;
          last = t;
        }
    }
    if (straight) {
      out.points = {a, b};
      return out;
    }
  }
  const Target target(segs);
  // The error is measured against a dense sampling of the target (and its
  // chords, 4096 of them, are far finer than any tolerance asked for here).
  const std::vector<Sample> dense = target.samples(std::max<int>(4096, 64 * static_cast<int>(segs.size())));
  std::vector<Vec2> dense_pts;
  for (const auto& s : dense) dense_pts.push_back(s.p);
  int n = closed ? std::max(4, static_cast<int>(segs.size()) * 2) : std::max(2, static_cast<int>(segs.size()) + 1);
  for (;;) {
    const int spans = closed ? n : n - 1;
    // Least-squares samples: 12 per span, by arc length.
    std::vector<Sample> smp = target.samples(std::max(12 * spans + 1, 40));
    if (closed) smp.pop_back();  // the start again
    std::vector<double> u(smp.size());
    for (size_t k = 0; k < smp.size(); ++k) u[k] = smp[k].s * spans;
    std::vector<Vec2> P(n);
    for (int round = 0; round < 3; ++round) {
      // Free unknowns: all points (closed) or P_1..P_{n-2} (open, ends fixed).
      const int first = closed ? 0 : 1, count = closed ? n : n - 2;
      if (!closed) {
        P[0] = a;
        P[n - 1] = b;
      }
      if (count > 0) {
        std::vector<Eigen::Triplet<double>> trip;
        Eigen::MatrixXd Atb = Eigen::MatrixXd::Zero(count, 2);
        double trace = 0;
        for (size_t k = 0; k < smp.size(); ++k) {
          const Terms t = terms(n, closed, u[k]);
          Vec2 rhs = smp[k].p;
          for (int q = 0; q < t.n; ++q)
            if (t.idx[q] < first || t.idx[q] >= first + count) rhs = rhs - t.w[q] * P[t.idx[q]];
          for (int q = 0; q < t.n; ++q) {
            const int iq = t.idx[q] - first;
            if (iq < 0 || iq >= count) continue;
            Atb(iq, 0) += t.w[q] * rhs.x;
            Atb(iq, 1) += t.w[q] * rhs.y;
            for (int r = 0; r < t.n; ++r) {
              const int ir = t.idx[r] - first;
              if (ir >= 0 && ir < count) {
                trip.emplace_back(iq, ir, t.w[q] * t.w[r]);
                if (iq == ir) trace += t.w[q] * t.w[r];
              }
            }
          }
        }
        // A tiny ridge keeps spans without samples defined; the fit runs in
        // coordinates relative to the target's centroid, so it pulls towards
        // the curve's middle, not towards the origin.
        const double lambda = 1e-9 * trace / count;
        for (int i = 0; i < count; ++i) trip.emplace_back(i, i, lambda);
        Eigen::SparseMatrix<double> AtA(count, count);
        AtA.setFromTriplets(trip.begin(), trip.end());
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(AtA);
        const Eigen::MatrixXd X = solver.solve(Atb);
        for (int i = 0; i < count; ++i) P[first + i] = {X(i, 0), X(i, 1)};
      }
      if (round == 2) break;
      // Parameter correction: one Newton step of |C(u) - X|^2 per sample.
      for (size_t k = 0; k < smp.size(); ++k) {
        Vec2 d, dd;
        const Vec2 c = eval(P, terms(n, closed, u[k]), &d, &dd);
        const Vec2 e = c - smp[k].p;
        const double den = dot(d, d) + dot(e, dd);
        if (den > 0) u[k] -= dot(e, d) / den;
        if (!closed) u[k] = std::clamp(u[k], 0.0, static_cast<double>(spans));
      }
    }
    // Error, both ways, on dense samples.
    std::vector<Vec2> fitted;
    const int per_span = 32;
    for (int k = 0; k <= spans * per_span; ++k) {
      if (closed && k == spans * per_span) {
        fitted.push_back(fitted.front());
        break;
      }
      fitted.push_back(eval(P, terms(n, closed, static_cast<double>(k) / per_span)));
    }
    const size_t window_f = static_cast<size_t>(per_span) * 3 + fitted.size() / 8 + 2;
    const size_t window_t = dense_pts.size() / 8 + 100;
    double err = 0;
    for (size_t i = 0; i < dense_pts.size(); ++i) {
      const size_t hint = static_cast<size_t>(static_cast<double>(i) / (dense_pts.size() - 1) * (fitted.size() - 1));
      err = std::max(err, distance_to_polyline(dense_pts[i], fitted, hint, window_f));
    }
    for (size_t i = 0; i < fitted.size(); ++i) {
      const size_t hint = static_cast<size_t>(static_cast<double>(i) / (fitted.size() - 1) * (dense_pts.size() - 1));
      err = std::max(err, distance_to_polyline(fitted[i], dense_pts, hint, window_t));
    }
    // Chord sagitta at the rendering level.
    double sag = 0;
    if (o.chord_tolerance > 0) {
      const int per = 1 << o.levels;
      for (int k = 1; k < spans * per; ++k) {
        const Vec2 p0 = eval(P, terms(n, closed, static_cast<double>(k - 1) / per));
        const Vec2 p1 = eval(P, terms(n, closed, static_cast<double>(k) / per));
        const Vec2 p2 = eval(P, terms(n, closed, static_cast<double>(k + 1) / per));
        sag = std::max(sag, norm(p0 - 2.0 * p1 + p2) / 4);
      }
    }
    out.points = P;
    out.error = err;
    if ((err <= o.tolerance && (o.chord_tolerance <= 0 || sag <= o.chord_tolerance)) || n >= o.max_points) {
      out.converged = err <= o.tolerance;
      return out;
    }
    n = std::min(o.max_points, n + std::max(1, n / 2));
  }
}

}  // namespace

}  // namespace surf2d::shading
