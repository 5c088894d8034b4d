#pragma once
// Crease and corner sharpness as the rules see it. As in OpenSubdiv
// (Sdc::Crease::SHARPNESS_INFINITE), a sharpness of 10 or more is infinitely
// sharp: a semi-sharp feature stays sharp for about s Catmull-Clark steps,
// and no output refines 10 levels deep, so larger finite values could only
// ask for refinements of 4^s times the mesh (and for s beyond 2^31, an
// integer overflow where the number of steps is counted).
#include <limits>

namespace surf2d {

inline constexpr double kSharpnessInfinite = 10.0;

/// `s` as the subdivision rules use it: +inf from kSharpnessInfinite on.
inline double effective_sharpness(double s) {
  return s >= kSharpnessInfinite ? std::numeric_limits<double>::infinity() : s;
}

}  // namespace surf2d
