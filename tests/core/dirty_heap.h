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

namespace surf2d::test {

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
