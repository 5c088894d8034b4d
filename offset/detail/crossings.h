#pragma once
// Solution 1, step 2 on plain rays (offset/solution1_crossings.cpp): the
// crossing pairs of the rays Q_i -> L_i and the truncation of the remaining
// crossings pair by pair, lowest intersection count first (§4.2.3). The
// Mesher (solution1.cpp) applies Eq. 4.4 to the tagged rays' crossings
// itself and hands the rays to truncate_crossings(). Not installed (detail/).
#include <utility>
#include <vector>

#include "core/types.h"

namespace surf2d::offset::detail {

/// One ray of step 2: from its base point q to its outer point (the
/// column's P_{i,m}); tagged rays (corners, junctions, ends) are truncated
/// only where they cross another tagged ray.
struct Ray {
  Vec2 q, outer;
  bool tagged = false;
};

/// The rays cross at parameters ta along a and tb along b, both in
/// (1e-12, 1]; rays from the same base point, to the same outer point or of
/// zero length never cross. The argument order is kept as it always was
/// (a contracted multiply-add would make the parameters depend on it).
bool rays_cross(const Ray& a, const Ray& b, double& ta, double& tb);

/// Every pair of crossing rays as (min, max) index pairs, in the order of a
/// sweep over x (by the rays' lower x; a box test before rays_cross). The
/// order is part of the results of Eq. 4.4 (first lowest parameter wins).
std::vector<std::pair<int, int>> crossing_pairs(const std::vector<Ray>& rays);

/// What truncate_crossings() did (for tests and benches).
struct TruncationStats {
  long pairs = 0;        ///< crossing pairs at the start
  long truncations = 0;  ///< pairs truncated (at most 4 n + 10)
  long stale = 0;        ///< pairs popped with a count changed without a re-key (see the .cpp)
  int bound = 0;         ///< the final candidate bound C (counts above it were never looked at)
};

/// Step 2(b): repeatedly truncates the crossing pair with the lowest count
/// (the crossings on both rays between their base points and the pair's
/// intersection; ties by the lower index, then the higher) at their
/// intersection I: untagged rays end at I, a tagged ray only when both are
/// tagged. Cost O((P + T·h·C) log P) for P crossing pairs, T truncations,
/// h crossings per ray and C the largest count needed (0 or 1 on curves),
/// against O(T·h² log h) for re-keying every pair of every ray touched.
/// Gives the same outer points, bit for bit, as the plain simulation in
/// tests/offset/test_crossings.cpp.
TruncationStats truncate_crossings(std::vector<Ray>& rays);

}  // namespace surf2d::offset::detail
