// Solution 1, step 2 (§4.2.3): the crossing pairs of the rays and their
// truncation, lowest intersection count first (detail/crossings.h).
//
// The order of truncation is that of the implementations before (a lazy
// priority queue of (count, i, k), then an indexed heap re-keyed on every
// change), which the outputs depend on, including one quirk: after a
// truncation at I the pair itself is dropped even where rounding still
// reports a crossing at t ~ 1, and that drop lowers the counts of the pairs
// behind it on both rays without a re-key. Such a pair keeps the key of its
// old count (count + 1, "frozen"); when it comes first it is found stale and
// leaves the queue ("absent") until one of its rays is touched again by a
// truncation, which re-keys every pair on the rays it touches (the two rays
// and their partners). So a live pair is, at any time, exact (key = count),
// frozen (key = count + 1) or absent, and that is all the state kept here.
//
// What made it quadratic was the re-keying: a truncation touches h rays of
// h crossings each, and re-keyed all h² pairs (25 million binary searches
// and heap updates for one open curve of 5,000 control points). Here the
// queue holds only the candidates: the live, queued pairs whose count on
// both rays is at most C (a pair's count is at least its count on either
// ray, so if the queue's least key is <= C it is the least of all pairs).
// After a truncation only the first C + 1 ranks of a touched ray can change
// their membership or key, except on the truncated rays themselves and where
// a partner's parameter moved by rounding (those are walked in full). When
// the least key exceeds C (or the queue runs dry while pairs remain), C is
// doubled and the candidates rebuilt. On curves the least count is almost
// always 0.
#include <algorithm>
#include <array>
#include <set>
#include <vector>

#include "core/geometry.h"
#include "offset/detail/crossings.h"

namespace surf2d::offset::detail {

bool rays_cross(const Ray& a, const Ray& b, double& ta, double& tb) {
  if (a.q == b.q || a.outer == b.outer || a.outer == a.q || b.outer == b.q) return false;
  const auto hit = line_intersection(a.q, a.outer - a.q, b.q, b.outer - b.q);
  if (!hit) return false;
  ta = hit->t;
  tb = hit->u;
  const double eps = 1e-12;
  return ta > eps && ta <= 1 && tb > eps && tb <= 1;
}

std::vector<std::pair<int, int>> crossing_pairs(const std::vector<Ray>& rays) {
  const int n = static_cast<int>(rays.size());
  std::vector<std::pair<int, int>> out;
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  auto x0 = [&](int i) { return std::min(rays[i].q.x, rays[i].outer.x); };
  auto x1 = [&](int i) { return std::max(rays[i].q.x, rays[i].outer.x); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return x0(a) < x0(b); });
  std::vector<int> active;
  for (int i : order) {
    active.erase(std::remove_if(active.begin(), active.end(), [&](int k) { return x1(k) < x0(i); }), active.end());
    const double y0 = std::min(rays[i].q.y, rays[i].outer.y), y1 = std::max(rays[i].q.y, rays[i].outer.y);
    for (int k : active) {
      if (std::max(rays[k].q.y, rays[k].outer.y) < y0 || std::min(rays[k].q.y, rays[k].outer.y) > y1) continue;
      double a, b;
      if (rays_cross(rays[i], rays[k], a, b)) out.push_back({std::min(i, k), std::max(i, k)});
    }
    active.push_back(i);
  }
  return out;
}

namespace {

struct Hit {
  int other;
  int slot;  // the pair's index (the same in both rays' hits)
  double t;  // parameter along this ray
  double u;  // parameter along the other ray
};

bool hit_order(const Hit& a, const Hit& b) { return a.t < b.t || (a.t == b.t && a.other < b.other); }

/// The hits on a ray (sorted by (t, other)) before parameter t: the pair's
/// count on that ray. Hits at the same parameter share their count.
int count_before(const std::vector<Hit>& h, double t) {
  return static_cast<int>(std::partition_point(h.begin(), h.end(), [t](const Hit& x) { return x.t < t; }) - h.begin());
}

struct Pair {
  int lo = 0, hi = 0;        // the rays, lo < hi
  double t_lo = 0, t_hi = 0;  // the crossing's parameter on each (as in their hits)
  bool alive = true;         // still crossing
  bool queued = true;        // not absent
  bool frozen = false;       // key = count + 1
  int key = -1;              // its key in the candidate queue, -1 when not a candidate
};

class Truncation {
 public:
  explicit Truncation(std::vector<Ray>& rays) : rays_(rays), n_(static_cast<int>(rays.size())), hits_(rays.size()) {}

  TruncationStats run() {
    for (auto [i, k] : crossing_pairs(rays_)) {
      double ti = 0, tk = 0;
      if (!rays_cross(rays_[i], rays_[k], ti, tk)) continue;
      const int slot = static_cast<int>(pairs_.size());
      pairs_.push_back({i, k, ti, tk});
      hits_[i].push_back({k, slot, ti, tk});
      hits_[k].push_back({i, slot, tk, ti});
    }
    for (auto& h : hits_) std::sort(h.begin(), h.end(), hit_order);
    stats_.pairs = static_cast<long>(pairs_.size());
    queued_live_ = stats_.pairs;
    unsettled_.resize(hits_.size());
    kind_.assign(hits_.size(), -1);
    for (int r = 0; r < n_; ++r) walk(r, false);
    while (stats_.truncations < 4L * n_ + 10) {
      while ((queue_.empty() || (*queue_.begin())[0] > bound_) && queued_live_ > 0) {
        bound_ = 2 * bound_ + 1;
        for (int r = 0; r < n_; ++r) walk(r, false);
      }
      if (queue_.empty()) break;
      const std::array<int, 4> top = *queue_.begin();
      const int slot = top[3];
      unqueue(slot);
      if (pairs_[slot].frozen) {  // stale: absent until a ray of it is touched
        ++stats_.stale;
        continue;
      }
      ++stats_.truncations;
      truncate(slot);
    }
    stats_.bound = bound_;
    return stats_;
  }

 private:
  std::vector<Ray>& rays_;
  int n_;
  std::vector<std::vector<Hit>> hits_;  // per ray, sorted by (t, other)
  std::vector<Pair> pairs_;
  std::set<std::array<int, 4>> queue_;  // candidates: (key, lo, hi, slot)
  int bound_ = 0;                       // C
  long queued_live_ = 0;                // live pairs not absent
  std::vector<std::vector<int>> unsettled_;  // per ray: slots made frozen or absent since it was last touched
  std::vector<int> kind_;                    // per touched ray: 0 same hits, 1 hits removed, 2 anything
  std::vector<int> touched_;
  TruncationStats stats_;

  void set_candidate(int slot, int key) {
    Pair& p = pairs_[slot];
    if (key == p.key) return;
    if (p.key >= 0) queue_.erase({p.key, p.lo, p.hi, slot});
    if (key >= 0) queue_.insert({key, p.lo, p.hi, slot});
    p.key = key;
  }
  /// The pair's place in the candidate queue from its current state.
  void sync(int slot) {
    const Pair& p = pairs_[slot];
    int key = -1;
    if (p.alive && p.queued) {
      const int a = count_before(hits_[p.lo], p.t_lo), b = count_before(hits_[p.hi], p.t_hi);
      if (a <= bound_ && b <= bound_) key = a + b + (p.frozen ? 1 : 0);
    }
    set_candidate(slot, key);
  }
  /// Syncs the pairs of ray r: all of them, or those of count <= C on r.
  void walk(int r, bool all) {
    const std::vector<Hit>& h = hits_[r];
    size_t rank = 0;
    for (size_t j = 0; j < h.size(); ++j) {
      if (j > 0 && h[j].t != h[j - 1].t) rank = j;
      if (!all && rank > static_cast<size_t>(bound_)) break;
      sync(h[j].slot);
    }
  }
  void unqueue(int slot) {
    Pair& p = pairs_[slot];
    set_candidate(slot, -1);
    if (p.alive && p.queued) --queued_live_;
    p.queued = false;
    unsettled_[p.lo].push_back(slot);
    unsettled_[p.hi].push_back(slot);
  }
  void kill(int slot) {
    Pair& p = pairs_[slot];
    set_candidate(slot, -1);
    if (p.alive && p.queued) --queued_live_;
    p.alive = false;
  }
  void touch(int r, int kind) {
    if (kind_[r] < 0) touched_.push_back(r);
    kind_[r] = std::max(kind_[r], kind);
  }

  /// Re-tests every pair of ray r after its outer point moved, as the
  /// implementations before did (the same rays_cross(r, partner) calls, so
  /// the same parameters; a pair that no longer crosses dies).
  void refresh(int r) {
    std::vector<Hit> old;
    old.swap(hits_[r]);
    touch(r, 2);
    for (const Hit& o : old) {
      auto& hk = hits_[o.other];
      auto at = std::lower_bound(hk.begin(), hk.end(), Hit{r, o.slot, o.u, 0.0}, hit_order);
      bool found_in_place = at != hk.end() && at->other == r;
      if (!found_in_place)  // (not where its twin says: search)
        at = std::find_if(hk.begin(), hk.end(), [&](const Hit& h) { return h.other == r; });
      const double was = at != hk.end() ? at->t : 0.0;
      if (at != hk.end()) hk.erase(at);
      double tr = 0, tk = 0;
      if (rays_cross(rays_[r], rays_[o.other], tr, tk)) {
        hits_[r].push_back({o.other, o.slot, tr, tk});
        const Hit h{r, o.slot, tk, tr};
        hk.insert(std::upper_bound(hk.begin(), hk.end(), h, hit_order), h);
        Pair& p = pairs_[o.slot];
        p.t_lo = r < o.other ? tr : tk;
        p.t_hi = r < o.other ? tk : tr;
        touch(o.other, found_in_place && tk == was ? 0 : 2);
      } else {
        kill(o.slot);
        touch(o.other, found_in_place ? 1 : 2);
      }
    }
    std::sort(hits_[r].begin(), hits_[r].end(), hit_order);
  }

  /// Drops pair `slot` from ray r's hits (the pair met at I); the pairs
  /// behind it on r keep the key of their old count: frozen.
  void drop(int r, int slot) {
    auto& h = hits_[r];
    const auto at = std::find_if(h.begin(), h.end(), [&](const Hit& x) { return x.slot == slot; });
    if (at == h.end()) return;
    const double t = at->t;
    h.erase(at);
    for (const Hit& x : h)
      if (x.t > t) {
        Pair& p = pairs_[x.slot];
        p.frozen = true;
        unsettled_[p.lo].push_back(x.slot);
        unsettled_[p.hi].push_back(x.slot);
      }
    kill(slot);
  }

  void truncate(int slot) {
    const int i = pairs_[slot].lo, k = pairs_[slot].hi;
    const Vec2 I = rays_[i].q + pairs_[slot].t_lo * (rays_[i].outer - rays_[i].q);
    const bool both = rays_[i].tagged && rays_[k].tagged;
    if (!rays_[i].tagged || both) rays_[i].outer = I;
    if (!rays_[k].tagged || both) rays_[k].outer = I;
    refresh(i);
    refresh(k);
    // every live pair on a touched ray is re-keyed: exact and queued
    std::vector<int> settled;
    for (int r : touched_) {
      for (int s : unsettled_[r]) {
        Pair& p = pairs_[s];
        if (!p.alive) continue;
        if (!p.queued) ++queued_live_;
        p.queued = true;
        p.frozen = false;
        settled.push_back(s);
      }
      unsettled_[r].clear();
    }
    // the pair now meets at I (an end point of at least one ray): resolved,
    // even where rounding still reports a crossing at t ~ 1
    drop(i, slot);
    drop(k, slot);
    for (int s : settled) sync(s);
    for (int r : touched_) {
      if (kind_[r] > 0) walk(r, kind_[r] == 2);
      kind_[r] = -1;
    }
    touched_.clear();
  }
};

}  // namespace

TruncationStats truncate_crossings(std::vector<Ray>& rays) { return Truncation(rays).run(); }

}  // namespace surf2d::offset::detail
