#pragma once
// Valence-indexed constants of the Catmull-Clark masks, shared by the
// per-level kernel (subdivide/evaluate.cpp) and refine()'s last step
// (detail/catmark_output.cpp). They are computed by the same expressions as
// the per-element code would use, so every value is bit-identical to
// computing it in place (1 / n for face points, smooth_vertex_mask(n) for
// vertex points); larger valences fall back to computing in place.
#include "subdivide/rules.h"

namespace surf2d::detail {

struct ValenceTables {
  static constexpr int kSize = 32;
  double inv[kSize];
  SmoothVertexMask smooth[kSize];
  ValenceTables() {
    inv[0] = 0;
    smooth[0] = {0, 0, 0};
    for (int n = 1; n < kSize; ++n) {
      inv[n] = 1.0 / n;
      smooth[n] = smooth_vertex_mask(n);
    }
  }
  double inverse(int n) const { return n < kSize ? inv[n] : 1.0 / n; }
  SmoothVertexMask mask(int n) const { return n < kSize ? smooth[n] : smooth_vertex_mask(n); }
};

/// Built on first use (thread-safe), so no static-initialisation order matters.
inline const ValenceTables& valence_tables() {
  static const ValenceTables tables;
  return tables;
}

}  // namespace surf2d::detail
