#pragma once
// The one parallel-loop helper and the one convention for choosing threads.
//
// Every options struct that can run in parallel has `int threads`:
//   0  all cores (TBB's default arena, or the arena the caller runs in);
//   1  serial: every loop runs on the calling thread, in order;
//   K  a tbb::task_arena of K threads (K > 1).
// Results never depend on the choice: loops built on for_range() give every
// index range to exactly one body call and the bodies write disjoint outputs
// in a fixed order, so serial == parallel bit for bit (each module tests it).
//
// Cost: for_range() with threads == 1 or n <= grain is a plain call; otherwise
// one tbb::parallel_for. with_threads() creates an arena only for K > 1 and
// when the calling thread is not already in an arena of that size.
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>

#include "core/errors.h"

namespace surf2d {

/// How for_range() cuts [0, n) when it runs in parallel.
enum class Chunks {
  Auto,   ///< TBB's auto partitioner: pieces of at least `grain`, merged as load allows
  Grain,  ///< tbb::simple_partitioner: halves the range until a piece holds at most `grain`
          ///< indices (so grain/2 to grain each, none merged), for uneven work
};

/// Throws ArgumentError naming `where` (a function, or an options field such
/// as "RenderOptions::threads") unless threads >= 0.
inline void check_threads(int threads, const char* where) {
  if (threads < 0)
    throw ArgumentError(std::string(where) + ": threads must be 0 (all cores), 1 (serial) or more, not " +
                        std::to_string(threads));
}

/// `threads` limited to what TBB may run at once (tbb::global_control's
/// max_allowed_parallelism: the cores, unless the program lowered it). A
/// request for more threads than that runs on all of them (the results are
/// the same for any count) instead of making TBB print a warning.
inline int capped_threads(int threads) {
  const std::size_t cap = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  return threads > 1 && static_cast<std::size_t>(threads) > cap ? static_cast<int>(cap) : threads;
}

/// Runs f() with `threads` as above: inline for 0 and 1, in a task arena of
/// capped_threads(threads) threads otherwise (unless the caller already runs
/// in one of that size). Returns what f returns.
template <class F>
decltype(auto) with_threads(int threads, F&& f) {
  threads = capped_threads(threads);
  if (threads <= 1 || tbb::this_task_arena::max_concurrency() == threads) return std::forward<F>(f)();
  tbb::task_arena arena(threads);
  return arena.execute(std::forward<F>(f));
}

/// body(begin, end) over [0, n): one call on the calling thread when
/// threads == 1 or n <= grain, else in parallel pieces (see Chunks). With
/// threads > 1 the loop runs in an arena of that many threads (with_threads).
template <class Index, class Body>
void for_range(int threads, Index n, Index grain, const Body& body, Chunks chunks = Chunks::Auto) {
  static_assert(std::is_integral_v<Index>);
  if (!(n > Index{0})) return;
  if (threads == 1 || n <= grain) {
    body(Index{0}, n);
    return;
  }
  with_threads(threads, [&] {
    const tbb::blocked_range<Index> range(Index{0}, n, grain < 1 ? Index{1} : grain);
    auto run = [&](const tbb::blocked_range<Index>& r) { body(r.begin(), r.end()); };
    if (chunks == Chunks::Grain)
      tbb::parallel_for(range, run, tbb::simple_partitioner());
    else
      tbb::parallel_for(range, run);
  });
}

/// f(i) for every i in [0, n), in the pieces for_range() cuts (for loops
/// whose iterations are independent and need no per-piece state).
template <class Index, class F>
void for_each_index(int threads, Index n, Index grain, const F& f, Chunks chunks = Chunks::Auto) {
  for_range(
      threads, n, grain,
      [&](Index b, Index e) {
        for (Index i = b; i < e; ++i) f(i);
      },
      chunks);
}

}  // namespace surf2d
