#include <gtest/gtest.h>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

#include "core/errors.h"
#include "core/parallel.h"

using namespace surf2d;

namespace {

// Runs for_range and checks that every index is visited exactly once.
template <class Index>
void expect_each_index_once(int threads, Index n, Index grain, Chunks chunks) {
  std::vector<std::atomic<int>> seen(static_cast<size_t>(n));
  for_range(threads, n, grain, [&](Index b, Index e) {
    EXPECT_LE(b, e);
    for (Index i = b; i < e; ++i) seen[static_cast<size_t>(i)]++;
  }, chunks);
  for (Index i = 0; i < n; ++i) ASSERT_EQ(seen[static_cast<size_t>(i)].load(), 1) << "index " << i;
}

}  // namespace

TEST(Parallel, EveryIndexOnceForAnyThreadsGrainAndChunking) {
  for (int threads : {0, 1, 2, 3})
    for (Chunks chunks : {Chunks::Auto, Chunks::Grain}) {
      SCOPED_TRACE("threads " + std::to_string(threads));
      for (int n : {0, 1, 7, 1000, 100003}) {
        expect_each_index_once<int>(threads, n, 1, chunks);
        expect_each_index_once<int>(threads, n, 4096, chunks);
      }
      expect_each_index_once<std::size_t>(threads, 50000, 64, chunks);
    }
}

TEST(Parallel, SerialIsOneCallOnTheCallingThread) {
  const auto me = std::this_thread::get_id();
  int calls = 0;
  for_range(1, 1000000, 1, [&](int b, int e) {
    ++calls;
    EXPECT_EQ(b, 0);
    EXPECT_EQ(e, 1000000);
    EXPECT_EQ(std::this_thread::get_id(), me);
  });
  EXPECT_EQ(calls, 1);
  // n <= grain: one call as well, whatever the threads.
  calls = 0;
  for_range(0, 100, 100, [&](int, int) { ++calls; });
  EXPECT_EQ(calls, 1);
  // n == 0: no call.
  calls = 0;
  for_range(0, 0, 1, [&](int, int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(Parallel, GrainChunksAreNeverMerged) {
  // Chunks::Grain is tbb::simple_partitioner: ranges are halved until they
  // hold at most `grain` indices and never merged, so every piece holds
  // between grain / 2 and grain indices, whatever the load.
  std::atomic<int> calls{0}, covered{0};
  for_range(0, 1000, 10, [&](int b, int e) {
    ++calls;
    covered += e - b;
    EXPECT_LE(e - b, 10);
    EXPECT_GE(e - b, 5);
  }, Chunks::Grain);
  EXPECT_EQ(covered.load(), 1000);
  EXPECT_GE(calls.load(), 100);
  EXPECT_LE(calls.load(), 200);
}

TEST(Parallel, WithThreadsRunsInAnArenaOfThatSize) {
  // Up to TBB's allowed parallelism; a lower global limit caps the request
  // (so that 3 and 5 are tested on a 2-core machine too).
  const tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 5);
  EXPECT_EQ(with_threads(3, [] { return tbb::this_task_arena::max_concurrency(); }), 3);
  EXPECT_EQ(with_threads(5, [] { return tbb::this_task_arena::max_concurrency(); }), 5);
  {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    EXPECT_EQ(capped_threads(5), 2);
    EXPECT_EQ(capped_threads(2), 2);
    EXPECT_EQ(capped_threads(1), 1);
    EXPECT_EQ(capped_threads(0), 0);
    EXPECT_EQ(with_threads(5, [] { return tbb::this_task_arena::max_concurrency(); }), 2);
  }
  const int all = tbb::this_task_arena::max_concurrency();
  EXPECT_EQ(with_threads(0, [] { return tbb::this_task_arena::max_concurrency(); }), all);
  // Nested: an arena of the same size is not created again; loops inside
  // with threads = 0 use the arena they run in.
  with_threads(3, [] {
    EXPECT_EQ(with_threads(3, [] { return tbb::this_task_arena::max_concurrency(); }), 3);
    for_range(0, 100000, 10, [](int, int) { EXPECT_LE(tbb::this_task_arena::max_concurrency(), 3); });
  });
  // void bodies work too.
  int ran = 0;
  with_threads(2, [&] { ++ran; });
  EXPECT_EQ(ran, 1);
}

TEST(Parallel, NegativeThreadsAreRejectedWithTheCallersName) {
  EXPECT_NO_THROW(check_threads(0, "f"));
  EXPECT_NO_THROW(check_threads(64, "f"));
  try {
    check_threads(-2, "RenderOptions::threads");
    FAIL() << "no exception";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("RenderOptions::threads"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-2"), std::string::npos) << e.what();
  }
}
