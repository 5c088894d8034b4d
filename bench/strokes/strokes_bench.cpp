// surf2d_bench_strokes [--threads K] [--repeat N] [--size PX]
//
// On a synthetic PX x PX photo (default 1000: 1 MP; a bright disc of radius
// 0.3 PX on a darker ramp, light noise) with one edge stroke over the disc's
// edge (an SVG ring 16 px wide, 6 px off the edge), on K threads (default 2):
//   - the stroke-driven pipeline (strokes::enhance): reading the strokes,
//     skeleton + snapping + junctions, fitting, Solution 1, surfaces, D, the
//     output, per stage;
//   - the automatic pipeline of chapter 7 (cornsweet::enhance) on the same
//     photo, whose detector finds the same edge (and no other);
// best of N runs (this machine's speed drifts by 40 %), wall and CPU, and
// their ratio. Then the issue #16 target: the updated result after one new
// edge stroke <= 100 ms on 2 threads. There is no incremental path yet: the
// "update" is the whole stroke-driven pipeline, so that is what is compared.
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>

#include "bench/harness.h"
#include "cornsweet/cornsweet.h"
#include "strokes/strokes.h"

using namespace surf2d;

namespace {

using Timing = bench::BestTiming;
const auto& best_of = bench::best_of_runs;

}  // namespace

int main(int argc, char** argv) {
  bench::PhotoBenchArgs args;
  if (!bench::parse_photo_bench_args(argc, argv, &args, "surf2d_bench_strokes [--threads K] [--repeat N] [--size PX]")) return 2;
  const int threads = args.threads, repeat = args.repeat, size = args.size;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const int W = size, H = size;
  const double R = 0.3 * size;
  photo::Photo p = photo::make_photo(W, H, 3, 8);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.01);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const bool in = std::hypot(x + 0.5 - W / 2.0, y + 0.5 - H / 2.0) < R;
      for (int c = 0; c < 3; ++c) {
        const double v = (in ? 0.75 - 0.1 * c : 0.2 + 0.2 * x / W) + noise(rng);
        p.pixel(x, y)[c] = static_cast<float>(std::round(std::clamp(v, 0.0, 1.0) * 255) / 255);
      }
    }
  p.source = "synthetic";
  const std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(W) + "\" height=\"" +
                          std::to_string(H) + "\"><circle cx=\"" + std::to_string(W / 2.0) + "\" cy=\"" +
                          std::to_string(H / 2.0) + "\" r=\"" + std::to_string(R + 6) +
                          "\" fill=\"none\" stroke=\"#00ff00\" stroke-width=\"16\"/></svg>";
  strokes::Result sr;
  const Timing ts = best_of(repeat, [&] {
    const strokes::StrokeSet set = strokes::svg_strokes(svg::parse_svg(svg, "stroke.svg"), W, H);
    sr = strokes::enhance(p, set, strokes::Options{});
  });
  cornsweet::Result cr;
  const Timing tc = best_of(repeat, [&] { cr = cornsweet::enhance(p); });
  std::printf("surf2d_bench_strokes: %d x %d (%.2f MP), %d thread(s), best of %d\n", W, H, W * H / 1e6, threads, repeat);
  std::printf("  strokes pipeline (1 edge stroke):   %8.1f ms wall  %8.1f ms CPU   curves %zu, surfaces %zu\n",
              1e3 * ts.wall, 1e3 * ts.cpu, sr.r.curves.curves.size(), sr.r.surfaces.size());
  std::printf("  automatic pipeline (chapter 7):     %8.1f ms wall  %8.1f ms CPU   curves %zu, surfaces %zu\n",
              1e3 * tc.wall, 1e3 * tc.cpu, cr.curves.curves.size(), cr.surfaces.size());
  std::printf("  ratio strokes / automatic:          %8.2f wall     %8.2f CPU\n", ts.wall / tc.wall, ts.cpu / tc.cpu);
  std::printf("  strokes stages (ms wall):");
  for (const auto& st : sr.r.times.list()) std::printf(" %s %.1f", st.first.c_str(), st.second);
  std::printf("\n");
  std::printf("%s update after one new edge stroke <= 100 ms on %d threads: %.1f ms (no incremental path: the whole "
              "photo is recomputed)\n",
              1e3 * ts.wall <= 100 ? "PASS" : "MISS", threads, 1e3 * ts.wall);
  return 0;
}
