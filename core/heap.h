#pragma once
// How much freed memory a surf2d program keeps in its heap. glibc's malloc
// serves every block above its dynamic mmap threshold (128 KiB at start) with
// a fresh mmap and unmaps it on free(), so a phase that allocates big arrays
// again and again (a refinement, a stroke update's per-pixel planes) pays
// page faults and kernel zero-filling for all of them every time; the
// threshold rises only after big blocks have been freed, so the same work
// costs up to twice as much early in a process as later (bench/README.md,
// "The grid anomaly"). keep_freed_memory(B) serves blocks below B from the
// heap and keeps up to B of freed memory there for the next phase.
#include <cstddef>  // (first: it defines __GLIBC__)

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace surf2d {

/// One-shot commands: everything they free may be needed again.
inline constexpr int kKeepFreedMemoryCommand = 1 << 30;
/// Long-running programs (the viewer): the per-update planes of a large
/// photo, without holding on to more than 256 MiB after a big document closes.
inline constexpr int kKeepFreedMemoryInteractive = 1 << 28;

/// Sets glibc's mmap and trim thresholds to `bytes` (no effect elsewhere).
inline void keep_freed_memory(int bytes) {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, bytes);
  mallopt(M_TRIM_THRESHOLD, bytes);
#else
  (void)bytes;
#endif
}

}  // namespace surf2d
