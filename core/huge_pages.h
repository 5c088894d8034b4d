#pragma once
// Transparent huge pages for large buffers that are about to be written
// whole (the rasteriser's float image, the PNG scanlines): the first write to
// a fresh page costs a page fault, and in a virtual machine a fault is
// expensive (the 33 MB float image of a 1920x1080 render() took ~8000
// faults of 4 KiB, a third of render()'s serial time in the profile of
// issue 14, session 10); with 2 MiB pages it takes ~16. Only a hint: on
// systems without madvise(MADV_HUGEPAGE), or where transparent huge pages
// are off ("never"), nothing changes. Memory that is already in use (reused
// from the allocator) is not affected.
#include <cstddef>

namespace surf2d {

/// Buffers at least this large get the hint (smaller ones gain nothing).
inline constexpr std::size_t kHugePageHintBytes = std::size_t{4} << 20;

/// Asks the kernel to back the 2 MiB-aligned part of [p, p + bytes) with
/// huge pages (madvise MADV_HUGEPAGE) when bytes >= kHugePageHintBytes.
/// Call it before the first write. Never fails (a refused hint is ignored).
void advise_huge_pages(void* p, std::size_t bytes);

/// advise_huge_pages(), then the pages of [p, p + bytes) are made present
/// (madvise MADV_POPULATE_WRITE, 2 MiB at a time) by `threads` threads
/// (core/parallel.h), so the kernel's zeroing of fresh pages is shared out
/// instead of falling on the one thread that writes first (a std::vector's
/// zero fill). Contents are unchanged. Without MADV_POPULATE_WRITE (Linux <
/// 5.14, other systems) only the hint is given. Never fails.
void prefault_pages(void* p, std::size_t bytes, int threads);

}  // namespace surf2d
