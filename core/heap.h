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

#include "core/huge_pages.h"

#if defined(__GLIBC__)
#include <malloc.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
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

/// Grows the heap by `bytes` now and asks the kernel to back that part with
/// transparent huge pages (madvise MADV_HUGEPAGE; in the kernel's THP mode
/// "madvise", the usual default, only such ranges get them). A one-shot
/// command that knows its working set (`surf2d cornsweet`: about 160 bytes
/// per pixel, from the photo's header) then takes its fresh memory in 2 MiB
/// pages: one page fault instead of 512, and fewer TLB misses (bench/README.md,
/// session 10). Nothing is touched here: memory counts only once it is used.
/// Call it after keep_freed_memory() with a threshold above `bytes` (the
/// block must come from the heap, not from mmap, and stay there after
/// free()), from the main thread (other threads allocate from arenas of
/// their own). No effect without glibc, or below kHugePageHintBytes
/// (core/huge_pages.h, which gives the hint).
inline void reserve_huge_page_heap(std::size_t bytes) {
#if defined(__GLIBC__)
  if (bytes < kHugePageHintBytes) return;
  void* p = std::malloc(bytes);
  if (p == nullptr) return;
  const auto end = reinterpret_cast<std::uintptr_t>(p) + bytes;
  if (end <= reinterpret_cast<std::uintptr_t>(sbrk(0))) advise_huge_pages(p, bytes);  // (the heap, not an mmap)
  std::free(p);  // (back into the heap's top, not trimmed: keep_freed_memory())
#else
  (void)bytes;
#endif
}

}  // namespace surf2d
