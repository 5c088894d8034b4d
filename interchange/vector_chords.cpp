// The chords that grow for centre-only failures (detail/vector_patches.h).
#include <algorithm>
#include <map>
#include <set>
#include <vector>

#include "interchange/detail/vector_patches.h"

namespace surf2d::detail::vector_export {

// Centre-only failures: a face whose bilinear colour fails only at
// sub-patch centres or corners is helped by a split in either direction,
// and a split grows a whole chord (every face along it). Greedy weighted
// set cover, serial and in index order (deterministic): repeatedly grow the
// chord that serves the most such faces per added patch (the sum of the
// other direction's counts along it); a face whose u or v chord already
// grows to its target (for an edge failure or another face) costs nothing.
void choose_centre_chords(const CentreChords& in) {
  const int nf = in.nf, ne = in.ne;
  const std::vector<int>&chord_u = in.chord_u, &chord_v = in.chord_v, &a_of = in.a_of, &b_of = in.b_of,
                   &count = in.count, &coarse_of = in.coarse_of, &target_u = in.target_u, &target_v = in.target_v;
  const std::vector<std::uint8_t>& centre_only = in.centre_only;
  std::vector<int>&need_u = in.need_u, &need_v = in.need_v;
  std::vector<long long> chord_cost(ne, 0);  // patches per unit of count, by chord root
  for (int f = 0; f < nf; ++f) {
    if (coarse_of[f] >= 0) continue;
    chord_cost[chord_u[f]] += b_of[f];
    chord_cost[chord_v[f]] += a_of[f];
  }
  // The counts the chords grow to so far (edge failures' needs).
  std::vector<int> grow_to(ne, 0);
  for (int f = 0; f < nf; ++f) {
    if (coarse_of[f] >= 0) continue;
    grow_to[chord_u[f]] = std::max(grow_to[chord_u[f]], need_u[f]);
    grow_to[chord_v[f]] = std::max(grow_to[chord_v[f]], need_v[f]);
  }
  std::vector<int> open;
  for (int f = 0; f < nf; ++f)
    if (centre_only[f] && grow_to[chord_u[f]] < target_u[f] && grow_to[chord_v[f]] < target_v[f]) open.push_back(f);
    else if (centre_only[f]) {  // covered for free: record the need on the chord that grows anyway
      if (grow_to[chord_u[f]] >= target_u[f]) need_u[f] = std::max(need_u[f], target_u[f]);
      else need_v[f] = std::max(need_v[f], target_v[f]);
    }
  // Candidates: the open faces' chords, ordered by (ratio desc, chord asc)
  // in a set that is updated as faces are served (each served face changes
  // the gain and maybe the target of its other chord only): O(F log F) for
  // F open faces, the same choices as re-scanning every candidate each step.
  std::map<int, std::vector<int>> faces_of;  // chord -> open faces on it (u or v)
  for (int f : open) {
    faces_of[chord_u[f]].push_back(f);
    if (chord_v[f] != chord_u[f]) faces_of[chord_v[f]].push_back(f);
  }
  struct Candidate {
    int served = 0;
    std::map<int, int> targets;  // count it must grow to -> open faces asking for it
    double ratio = 0;
  };
  std::map<int, Candidate> cand;
  auto target_on = [&](int f, int chord) { return chord_u[f] == chord ? target_u[f] : target_v[f]; };
  auto ratio_of = [&](int chord, const Candidate& c) {
    const int from = std::max(grow_to[chord], count[chord]);
    const int to = c.targets.rbegin()->first;
    const double cost = std::max(1.0, static_cast<double>(to - from) * static_cast<double>(chord_cost[chord]));
    return c.served / cost;
  };
  std::set<std::pair<double, int>> order;  // (-ratio, chord)
  for (const auto& [chord, fs] : faces_of) {
    Candidate& c = cand[chord];
    for (int f : fs) {
      ++c.served;
      ++c.targets[target_on(f, chord)];
    }
    c.ratio = ratio_of(chord, c);
    order.insert({-c.ratio, chord});
  }
  std::vector<std::uint8_t> is_open(nf, 0);
  for (int f : open) is_open[f] = 1;
  while (!order.empty()) {
    const int best = order.begin()->second;
    order.erase(order.begin());
    Candidate& cb = cand[best];
    grow_to[best] = std::max(grow_to[best], cb.targets.rbegin()->first);
    for (int f : faces_of[best]) {
      if (!is_open[f]) continue;
      is_open[f] = 0;
      if (chord_u[f] == best) need_u[f] = std::max(need_u[f], target_u[f]);
      else need_v[f] = std::max(need_v[f], target_v[f]);
      const int other = chord_u[f] == best ? chord_v[f] : chord_u[f];
      if (other == best) continue;
      Candidate& co = cand[other];
      order.erase({-co.ratio, other});
      --co.served;
      auto t = co.targets.find(target_on(f, other));
      if (--t->second == 0) co.targets.erase(t);
      if (co.served > 0) {
        co.ratio = ratio_of(other, co);
        order.insert({-co.ratio, other});
      }
    }
  }
}

}  // namespace surf2d::detail::vector_export
