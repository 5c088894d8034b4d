#pragma once
// A heap that hands out dirty memory, for tests of code that sizes arrays
// without a zero fill (core/fill_vector.h) and must then write every entry:
// while a DirtyHeap lives, glibc fills every block malloc returns with a
// non-zero byte (mallopt M_PERTURB; blocks up to 32 MiB come from the heap,
// M_MMAP_THRESHOLD), so an entry left unwritten holds that byte instead of
// the zeros of fresh pages and changes the result. Elsewhere (another C
// library, a sanitizer's allocator) it changes nothing.
#include <cstddef>  // (first: it defines __GLIBC__)

#if defined(__GLIBC__)
#include <malloc.h>
#endif

// Whether the DirtyHeap below dirties anything: glibc's own malloc only.
// Under AddressSanitizer (GCC defines __SANITIZE_ADDRESS__, clang has
// __has_feature(address_sanitizer)) malloc is ASan's, which ignores
// mallopt (it fills only the first 4 KiB of a block, max_malloc_fill_size).
#if defined(__SANITIZE_ADDRESS__)
#define SURF2D_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SURF2D_TEST_ASAN 1
#endif
#endif

namespace surf2d::test {

#if defined(__GLIBC__) && !defined(SURF2D_TEST_ASAN)
inline constexpr bool kDirtyHeapDirties = true;
#else
inline constexpr bool kDirtyHeapDirties = false;
#endif

class DirtyHeap {
 public:
  DirtyHeap() {
#if defined(__GLIBC__)
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_PERTURB, 0x5a);
#endif
  }
  ~DirtyHeap() {
#if defined(__GLIBC__)
    mallopt(M_PERTURB, 0);
#endif
  }
  DirtyHeap(const DirtyHeap&) = delete;
  DirtyHeap& operator=(const DirtyHeap&) = delete;
};

}  // namespace surf2d::test
