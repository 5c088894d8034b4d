// surf2d_bench_offset — how `surf2d offset` (make_control_meshes, exact
// mode, serial) scales with the size of one curve, in one run:
//  1. One open curve of N control points (a sine wave, three periods across
//     1000 units, amplitude 200, extent 40 on both sides: the concave side's
//     rays cross dozens of their neighbours), N = 500, 1000, 2000, 5000, for
//     Solutions 1 and 2. Issue #10 measured 0.5 s at 500, 12 s at 2,000 and
//     74 s at 5,000 control points: quadratic. The check is the growth of the
//     time per control point from 500 to 5000 (speed-independent): at most
//     3x (n log n and the columns' local work; quadratic would be 10x),
//     measured on CPU time (this process is serial; on a shared machine its
//     wall time is mostly waiting).
//  2. The 9-point, nearly straight curve of
//     fuzz/regressions/offset/cgal-sigfpe-nearly-collinear-edge.json
//     (coordinates 119.5 / 119.49999999999994) against the same curve bent
//     visibly (x += 0.5 at every other point), Solution 2: the straight one
//     took 2.4 s (40-115 s under ASan) because the distance query's grid of
//     segments was one cell wide; the check is straight / bent <= 3.
// No other program makes these meshes, so the peer of each measurement is
// the same program on a smaller or a regular input in the same run (this
// machine's speed drifts by 40 %). Times are medians of repeated runs (wall
// clock, and CPU time, which the checks use). Option: --quick (N up to 2000, for CI).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "bench/harness.h"
#include "offset/drawing.h"
#include "offset/offset.h"

using namespace surf2d;
using namespace surf2d::offset;

namespace {

double g_last_cpu = 0;

// Median wall time of at least min_runs runs (more while under budget
// seconds; bench/harness.h); the median CPU time goes to g_last_cpu.
double median_time(const std::function<void()>& fn, int min_runs, double budget) {
  const bench::Measurement m = bench::measure([&] { return bench::timed(fn); }, {min_runs, 21, budget});
  g_last_cpu = m.median_cpu_s;
  return m.median_s;
}

std::string sine_curve(int n) {
  std::string s = "[[";
  char buf[96];
  for (int i = 0; i < n; ++i) {
    const double x = 10 + 980.0 * i / (n - 1), y = 500 + 200 * std::sin(6 * M_PI * i / (n - 1));
    std::snprintf(buf, sizeof buf, "%s[%.17g, %.17g, 40, 1]", i ? ", " : "", x, y);
    s += buf;
  }
  return s + "]]";
}

// The regression drawing's 9 points (x exactly as in the file), bent by
// `bend` at every other point.
std::string straight_curve(double bend) {
  const double xs[9] = {119.5, 119.49999999999994, 119.49999999999999, 119.49999999999999, 119.49999999999999,
                        119.49999999999999, 119.49999999999999, 119.49999999999999, 119.5};
  const double ys[9] = {0.5, 15.499999999999998, 30.499999999999996, 45.5, 60.500000000000014, 75.5,
                        90.49999999999999, 105.5, 119.5};
  std::string s = "{\"version\": 1, \"profile\": \"cornsweet\", \"domain\": [0, 0, 240, 120], \"curves\": [{\"points\": [";
  char buf[96];
  for (int i = 0; i < 9; ++i) {
    std::snprintf(buf, sizeof buf, "%s[%.17g, %.17g, 50, 1]", i ? ", " : "", xs[i] + (i % 2 ? bend : 0.0), ys[i]);
    s += buf;
  }
  return s + "]}]}";
}

const char* verdict(bool ok) { return ok ? "PASS" : "MISS"; }

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  std::printf("surf2d_bench_offset: make_control_meshes, exact, 1 thread\n");
  std::printf("One open curve of N control points (sine wave, extent 40 both sides):\n");
  bool all = true;
  for (const Solution solution : {Solution::Rays, Solution::Particles}) {
    const char* name = solution == Solution::Rays ? "Solution 1" : "Solution 2";
    std::vector<int> sizes = {500, 1000, 2000};
    if (!quick) sizes.push_back(5000);
    double per_first = 0, per_last = 0;
    for (int n : sizes) {
      const Drawing d = parse_drawing(sine_curve(n), "sine" + std::to_string(n));
      OffsetOptions o;
      o.solution = solution;
      o.threads = 1;
      std::size_t faces = 0;
      const double t = median_time([&] {
        faces = 0;
        for (const ControlMesh& m : make_control_meshes(d, o).meshes) faces += m.mesh.num_faces();
      }, n >= 5000 ? 1 : 3, 2.0);
      const double per = g_last_cpu / n * 1e3;
      if (n == sizes.front()) per_first = per;
      per_last = per;
      std::printf("  %s  N = %5d: %8.1f ms (cpu %8.1f)  %6.3f cpu ms/point  %zu faces\n", name, n, t * 1e3,
                  g_last_cpu * 1e3, per, faces);
    }
    const double growth = per_last / per_first;
    all = all && growth <= 3;
    std::printf("  %s  cpu time per point, N = %d vs %d: x%.2f (target <= 3; quadratic would be x%.0f) %s\n", name,
                sizes.back(), sizes.front(), growth, double(sizes.back()) / sizes.front(), verdict(growth <= 3));
  }
  std::printf("The 9-point nearly straight curve (fuzz regression), Solution 2, vs the same curve bent:\n");
  {
    OffsetOptions o;
    o.solution = Solution::Particles;
    o.threads = 1;
    double t[2];
    for (int bent = 0; bent < 2; ++bent) {
      const Drawing d = parse_drawing(straight_curve(bent ? 0.5 : 0.0), bent ? "bent" : "straight");
      (void)median_time([&] { (void)make_control_meshes(d, o); }, 5, 1.0);
      t[bent] = g_last_cpu;
      std::printf("  %-8s cpu %8.2f ms\n", bent ? "bent" : "straight", t[bent] * 1e3);
    }
    const double ratio = t[0] / t[1];  // cpu
    all = all && ratio <= 3;
    std::printf("  straight / bent (cpu) = %.2f (target <= 3) %s\n", ratio,
                verdict(ratio <= 3));
  }
  std::printf("overall %s\n", verdict(all));
  return 0;
}
