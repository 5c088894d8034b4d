// Which kernel path the EDT takes (detail/edt.h): the widest the CPU has, or
// a narrower one named by the environment variable SURF2D_EDT_ISA ("scalar",
// "avx2", "avx512"; any other value, or none: the widest; read on every
// transform, never wider than the CPU allows). Every path gives the same
// result bit for bit; the variable exists so that tests can prove it.
#include <algorithm>
#include <cstdlib>
#include <string>

#include "distance/detail/edt.h"

namespace surf2d::distance::detail {

namespace {

enum class EdtIsa { kScalar, kAvx2, kAvx512 };

EdtIsa edt_isa() {
  EdtIsa best = EdtIsa::kScalar;
#if defined(SURF2D_EDT_X86_DISPATCH)
  if (__builtin_cpu_supports("avx512f")) best = EdtIsa::kAvx512;
  else if (__builtin_cpu_supports("avx2")) best = EdtIsa::kAvx2;
#endif
  if (const char* want = std::getenv("SURF2D_EDT_ISA")) {
    const std::string w = want;
    const EdtIsa asked = w == "scalar" ? EdtIsa::kScalar : w == "avx2" ? EdtIsa::kAvx2 : EdtIsa::kAvx512;
    best = std::min(best, asked);
  }
  return best;
}

}  // namespace

EdtKernels edt_kernels() {
  EdtKernels k;  // scalar: the envelope for every row (faster than a scalar window scan)
#if defined(SURF2D_EDT_X86_DISPATCH)
  switch (edt_isa()) {
    case EdtIsa::kAvx512:
      k.seed_segment = seed_segment_avx512;
      k.row_distances = row_distances_avx512;
      k.row_window = row_window_avx512;
      k.row_window_group = row_window_group_avx512;
      break;
    case EdtIsa::kAvx2:
      k.row_distances = row_distances_avx2;
      k.row_window = row_window_avx2;
      break;
    case EdtIsa::kScalar:
      break;
  }
#endif
  return k;
}

}  // namespace surf2d::distance::detail
