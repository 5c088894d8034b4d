#include "core/huge_pages.h"

#include <algorithm>
#include <cstdint>

#include "core/parallel.h"
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace surf2d {

void advise_huge_pages(void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (p == nullptr || bytes < kHugePageHintBytes) return;
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p, (void)bytes;
#endif
}

void prefault_pages(void* p, std::size_t bytes, int threads) {
  advise_huge_pages(p, bytes);
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  if (p == nullptr || bytes < kHugePageHintBytes) return;
  constexpr std::uintptr_t kPage = 4096, kChunk = std::uintptr_t{2} << 20;
  const std::uintptr_t begin = reinterpret_cast<std::uintptr_t>(p) & ~(kPage - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes + kPage - 1) & ~(kPage - 1);
  const std::size_t chunks = (end - begin + kChunk - 1) / kChunk;
  for_range(threads, chunks, std::size_t{1}, [&](std::size_t c0, std::size_t c1) {
    const std::uintptr_t a = begin + c0 * kChunk, b = std::min<std::uintptr_t>(end, begin + c1 * kChunk);
    (void)madvise(reinterpret_cast<void*>(a), b - a, MADV_POPULATE_WRITE);  // (refused: the first write faults)
  });
#else
  (void)threads;
#endif
}

}  // namespace surf2d
