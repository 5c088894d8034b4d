#pragma once
// A plain timing harness for surf2d_bench: median of N runs, N adaptive.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

namespace surf2d::bench {

/// Wall-clock seconds since an arbitrary epoch (steady clock).
inline double now_seconds() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

/// CPU seconds used by the whole process (all threads) since an arbitrary epoch.
inline double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The best (least wall time) of n runs of f, with that run's process CPU
/// time: for the photo benches, whose runs take long enough to time alone.
struct BestTiming {
  double wall = 1e300, cpu = 0;  ///< seconds
};
inline BestTiming best_of_runs(int n, const std::function<void()>& f) {
  BestTiming best;
  for (int k = 0; k < n; ++k) {
    const double t0 = now_seconds(), c0 = cpu_seconds();
    f();
    const double t = now_seconds() - t0;
    if (t < best.wall) best = {t, cpu_seconds() - c0};
  }
  return best;
}

/// The options of the photo benches (surf2d_bench_strokes,
/// surf2d_bench_viewer_cornsweet): --threads K, --repeat N, --size PX.
/// False (after printing `usage`) for anything else.
struct PhotoBenchArgs {
  int threads = 2, repeat = 3, size = 1000;
};
inline bool parse_photo_bench_args(int argc, char** argv, PhotoBenchArgs* args, const char* usage);

/// One timed run: `seconds` covers only the measured operation (set-up such
/// as building a peer's mesh is outside it); the counts describe its output.
struct Run {
  double seconds = 0;
  double cpu_seconds = 0;  ///< process CPU time over the same interval (all threads)
  std::int64_t faces_out = 0;
  std::int64_t vertices_out = 0;
};

/// Median and minimum of the runs, and the last run's output counts.
struct Measurement {
  double median_s = 0;
  double min_s = 0;
  double median_cpu_s = 0;  ///< median of the runs' process CPU times
  int runs = 0;
  std::int64_t faces_out = 0;
  std::int64_t vertices_out = 0;
  bool valid() const { return runs > 0; }
};

/// How many runs: at least `min_runs`, then more until the timed total reaches
/// `budget_s` or `max_runs` is hit.
struct Budget {
  int min_runs = 3;
  int max_runs = 31;
  double budget_s = 1.0;
};

/// Runs `once` until the budget is used (one untimed warm-up run first when a
/// single run is short) and returns the median.
inline double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline Measurement measure(const std::function<Run()>& once, const Budget& budget) {
  std::vector<double> times, cpu;
  Run last = once();  // warm-up; also the first sample when runs are long
  if (last.seconds >= 0.5 * budget.budget_s) {
    times.push_back(last.seconds);
    cpu.push_back(last.cpu_seconds);
  }
  double total = 0;
  for (double t : times) total += t;
  while (static_cast<int>(times.size()) < budget.max_runs &&
         (static_cast<int>(times.size()) < budget.min_runs || total < budget.budget_s)) {
    last = once();
    times.push_back(last.seconds);
    cpu.push_back(last.cpu_seconds);
    total += last.seconds;
  }
  Measurement m;
  m.runs = static_cast<int>(times.size());
  m.median_s = median_of(times);
  m.median_cpu_s = median_of(cpu);
  m.min_s = *std::min_element(times.begin(), times.end());
  m.faces_out = last.faces_out;
  m.vertices_out = last.vertices_out;
  return m;
}

/// Times `fn` alone (no set-up) and reports it as a Run.
template <class F>
Run timed(F&& fn) {
  double c0 = cpu_seconds();
  double t0 = now_seconds();
  fn();
  double t1 = now_seconds();
  return Run{t1 - t0, cpu_seconds() - c0, 0, 0};
}

/// The contents of /proc/loadavg ("?" where unavailable).
std::string load_average();

/// Resets the process's peak-RSS mark (Linux /proc/self/clear_refs) so that
/// peak_rss_mib() reports the peak of the phase that follows.
void reset_peak_rss();
/// Peak resident set size in MiB since the last reset_peak_rss() (VmHWM), or
/// since process start (getrusage) where /proc is unavailable.
double peak_rss_mib();

inline bool parse_photo_bench_args(int argc, char** argv, PhotoBenchArgs* a, const char* usage) {
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) a->threads = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) a->repeat = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--size") && i + 1 < argc) a->size = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: %s\n", usage);
      return false;
    }
  }
  return true;
}

}  // namespace surf2d::bench
