#include "cornsweet/curves.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <map>
#include <set>

namespace surf2d::cornsweet {
namespace {

/// Chain indices of fc's control points in [lo, hi] (along the chain,
/// wrapping for closed chains), as positions in fc.chain_index.
std::vector<int> positions_between(const FittedCurve& fc, bool closed, int lo, int hi) {
  std::vector<int> out;
  for (int k = 0; k < static_cast<int>(fc.chain_index.size()); ++k) {
    const int i = fc.chain_index[k];
    const bool in = closed ? ((hi >= lo) ? (i >= lo && i <= hi) : (i >= lo || i <= hi)) : (i >= lo && i <= hi);
    if (in) out.push_back(k);
  }
  return out;
}

/// Replaces the control points of fc by `indices` (chain indices, any
/// order), keeping corner tags of indices that stay and tagging `new_corner`.
void set_points(FittedCurve& fc, const Chain& chain, std::set<int> indices, const std::set<int>& corners) {
  std::map<int, bool> tag;
  for (std::size_t k = 0; k < fc.chain_index.size(); ++k) tag[fc.chain_index[k]] = fc.curve.corner[k];
  fc.chain_index.assign(indices.begin(), indices.end());
  fc.curve.points.clear();
  fc.curve.corner.clear();
  const int n = static_cast<int>(chain.points.size());
  for (int i : fc.chain_index) {
    fc.curve.points.push_back(chain.points[i]);
    const bool end = !fc.curve.closed && (i == 0 || i == n - 1);
    fc.curve.corner.push_back(!end && (corners.count(i) > 0 || (tag.count(i) && tag[i])));
  }
}

/// Repairs fc around point p: densify (mode 0) or polyline (mode 1).
void repair(FittedCurve& fc, const Chain& chain, Vec2 p, int mode, int adjust) {
  const int m = static_cast<int>(fc.chain_index.size());
  const int n = static_cast<int>(chain.points.size());
  const bool closed = fc.curve.closed;
  // the control point nearest to p, and a window of two control intervals on each side
  int best = 0;
  double bd = HUGE_VAL;
  for (int k = 0; k < m; ++k) {
    const double d = norm(fc.curve.points[k] - p);
    if (d < bd) {
      bd = d;
      best = k;
    }
  }
  auto at = [&](int k) {
    if (closed) return fc.chain_index[((k % m) + m) % m];
    return fc.chain_index[std::clamp(k, 0, m - 1)];
  };
  const int lo = at(best - 2), hi = at(best + 2);
  std::set<int> indices(fc.chain_index.begin(), fc.chain_index.end()), corners;
  auto each = [&](auto&& f) {  // chain indices lo..hi
    if (!closed || hi >= lo) {
      for (int i = lo; i <= hi; ++i) f(i);
    } else {
      for (int i = lo; i < n; ++i) f(i);
      for (int i = 0; i <= hi; ++i) f(i);
    }
  };
  if (mode == 1) {
    each([&](int i) {
      indices.insert(i);
      corners.insert(i);
    });
  } else {
    const std::vector<int> ks = positions_between(fc, closed, lo, hi);
    for (std::size_t t = 0; t + 1 < ks.size(); ++t) {
      const int a = fc.chain_index[ks[t]], b = fc.chain_index[ks[t + 1]];
      if (b - a >= 2) indices.insert((a + b) / 2);
    }
  }
  set_points(fc, chain, indices, corners);
  adjust_to_chain(fc, chain, adjust);
  snap_points(fc);
}

double curve_length(const FittedCurve& fc) {
  double s = 0;
  for (std::size_t k = 1; k < fc.curve.points.size(); ++k) s += norm(fc.curve.points[k] - fc.curve.points[k - 1]);
  return s;
}

}  // namespace

offset::Drawing curves_drawing(const std::vector<FittedCurve>& curves, int width, int height) {
  offset::Drawing d;
  d.profile = offset::Profile::Cornsweet;
  d.domain = {0, 0, double(width), double(height)};
  d.source = "edges";
  for (const FittedCurve& fc : curves) {
    offset::DrawingCurve dc;
    dc.curve = fc.curve;
    dc.name = "edge" + std::to_string(fc.chain);
    for (int s = 0; s < 2; ++s) dc.attributes[s].assign(fc.curve.points.size(), offset::SideAttributes{});
    d.curves.push_back(std::move(dc));
  }
  return d;
}

CurveSet fit_network(const EdgeNetwork& net, const FitOptions& o, bool parallel) {
  CurveSet out;
  std::vector<FittedCurve> fits(net.chains.size());
  auto fit_one = [&](std::size_t i) {
    fits[i] = fit_chain(net.chains[i], o);
    fits[i].chain = static_cast<int>(i);
  };
  if (parallel)
    tbb::parallel_for(std::size_t(0), fits.size(), fit_one);
  else
    for (std::size_t i = 0; i < fits.size(); ++i) fit_one(i);
  // repairs place control points on the same (smoothed) chain the fit used
  std::vector<Chain> smoothed(fits.size());
  auto smooth_one = [&](std::size_t i) { smoothed[i] = smooth_chain(net.chains[i], o.smoothing); };
  if (parallel)
    tbb::parallel_for(std::size_t(0), fits.size(), smooth_one);
  else
    for (std::size_t i = 0; i < fits.size(); ++i) smooth_one(i);
  std::vector<bool> alive(fits.size(), true);
  auto live_curves = [&](std::vector<int>* ids) {
    std::vector<FittedCurve> v;
    ids->clear();
    for (std::size_t i = 0; i < fits.size(); ++i)
      if (alive[i]) {
        v.push_back(fits[i]);
        ids->push_back(static_cast<int>(i));
      }
    return v;
  };
  constexpr int kDensifyRounds = 2, kPolylineRounds = 2;
  for (int round = 0;; ++round) {
    std::vector<int> ids;
    const std::vector<FittedCurve> live = live_curves(&ids);
    if (live.empty()) break;
    const auto xs = offset::find_crossings(curves_drawing(live, net.width, net.height), 1 << 20);
    if (xs.empty()) break;
    if (round >= kDensifyRounds + kPolylineRounds) {
      // last resort: drop the shorter curve of each crossing pair
      std::set<int> drop;
      for (const auto& x : xs) {
        const int a = ids[x.curve_a], b = ids[x.curve_b];
        if (drop.count(a) || drop.count(b)) continue;
        drop.insert(curve_length(fits[a]) <= curve_length(fits[b]) ? a : b);
      }
      for (int i : drop) alive[i] = false;
      out.dropped += static_cast<int>(drop.size());
      continue;
    }
    const int mode = round < kDensifyRounds ? 0 : 1;
    std::set<int> touched;
    for (const auto& x : xs)
      for (int c : {x.curve_a, x.curve_b}) {
        const int i = ids[c];
        repair(fits[i], smoothed[fits[i].chain], x.point, mode, o.adjust_iterations);
        touched.insert(i);
      }
    (mode == 0 ? out.densified : out.polylines) += static_cast<int>(touched.size());
  }
  for (std::size_t i = 0; i < fits.size(); ++i)
    if (alive[i]) out.curves.push_back(std::move(fits[i]));
  return out;
}

}  // namespace surf2d::cornsweet
