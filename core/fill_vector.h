#pragma once
// std::vector for large arrays that are written in full after they are
// sized (patch arrays, lattices): resize(n) and vector(n) default-initialise
// the new elements instead of value-initialising them, so for trivial types
// (double, float, int) nothing is written and no page is touched until the
// code that fills the array writes it, often in parallel (core/parallel.h)
// instead of one serial zero fill on the thread that sizes it. Blocks of at
// least kHugePageHintBytes also get the transparent-huge-page hint
// (core/huge_pages.h) before their first write: one page fault per 2 MiB
// instead of 512.
//
// The contract: after resize() every new element of a trivial type holds an
// indeterminate value until it is written; the caller must write every one
// before reading it (or use assign(n, value), which writes them). Copies,
// push_back, insert, assign and comparisons behave as std::vector's.
#include <algorithm>
#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/huge_pages.h"

namespace surf2d {

/// Hint: give large blocks the huge-page hint (FillVector) or not
/// (FillVectorNoHint).
template <class T, bool Hint = true>
class FillAllocator : public std::allocator<T> {
 public:
  using value_type = T;
  template <class U>
  struct rebind {
    using other = FillAllocator<U, Hint>;
  };
  FillAllocator() noexcept = default;
  template <class U>
  FillAllocator(const FillAllocator<U, Hint>&) noexcept {}

  T* allocate(std::size_t n) {
    T* p = std::allocator<T>::allocate(n);
    if constexpr (Hint) advise_huge_pages(p, n * sizeof(T));
    return p;
  }
  /// Default-initialisation: nothing written for trivial types.
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T, class U, bool Hint>
bool operator==(const FillAllocator<T, Hint>&, const FillAllocator<U, Hint>&) noexcept {
  return true;
}

/// A std::vector whose resize() leaves trivial elements unwritten (above).
template <class T>
using FillVector = std::vector<T, FillAllocator<T>>;
/// The same without the huge-page hint, for arrays that stay alive while a
/// program makes small allocations and edits (a Refiner's levels and
/// tables in the viewer): measured in surf2d_bench_viewer (session 12), the
/// hint on those made each local edit update 0.2-1.2 ms slower.
template <class T>
using FillVectorNoHint = std::vector<T, FillAllocator<T, false>>;

/// For a plain std::vector (an API type, whose resize() value-initialises):
/// sizes `v` to n elements that `write(i0, i1)` fills, in ascending blocks of
/// `block` elements; each block is value-initialised right before write()
/// fills it, while it is still in cache, instead of one initialising pass
/// over the whole array before (for a large array that pass costs a second
/// trip through memory: zeroed pages evicted before the real writes come).
/// The storage is allocated once (reserve) and, with `huge_pages`, gets the
/// huge-page hint before its first write. write(i0, i1) must write elements
/// [i0, i1).
template <class T, class A, class Write>
void fill_in_blocks(std::vector<T, A>& v, std::size_t n, std::size_t block, Write&& write, bool huge_pages = true) {
  v.clear();
  v.reserve(n);
  if (huge_pages) advise_huge_pages(v.data(), n * sizeof(T));
  if (block == 0) block = 1;
  for (std::size_t i = 0; i < n; i += block) {
    const std::size_t j = std::min(n, i + block);
    v.resize(j);
    write(i, j);
  }
}

}  // namespace surf2d
