// surf2d_bench_shade_over [--threads K] [--repeat N] [--size PX]
//
// Shading curves on a photograph (§8.1.2, strokes/shade_photo.h) on a
// synthetic PX x PX photo (default 1000: 1 MP; a ramp with light noise) with
// a shading drawing of two curves: a closed one around the middle (radius
// 0.3 PX, both sides, +20 / -20 L*) and an open one-sided arc (left side
// only), extents 3 % of the diagonal. On K threads (default 2), best of N
// runs (this machine's speed drifts by 40 %), wall and CPU:
//   - shade_over() with the side correction (chapter 7's zeroing and fill);
//   - shade_over() without it (the heights as rendered), in the same run;
//   - their ratio, and the correction alone (side_corrected_heights() on a
//     rendered scene) against the scene's render.
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

#include "bench/harness.h"
#include "shading/drawing.h"
#include "strokes/shade_photo.h"

using namespace surf2d;

namespace {

using Timing = bench::BestTiming;
const auto& best_of = bench::best_of_runs;

std::string point(double x, double y) {
  char b[64];
  std::snprintf(b, sizeof b, "[%.6f, %.6f]", x, y);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  bench::PhotoBenchArgs args;
  if (!bench::parse_photo_bench_args(argc, argv, &args, "surf2d_bench_shade_over [--threads K] [--repeat N] [--size PX]"))
    return 2;
  const int threads = args.threads, repeat = args.repeat, W = args.size, H = args.size;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  photo::Photo p = photo::make_photo(W, H, 3, 8);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.01);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      for (int c = 0; c < 3; ++c) {
        const double v = 0.25 + 0.3 * x / W + 0.1 * c + noise(rng);
        p.pixel(x, y)[c] = static_cast<float>(std::round(std::clamp(v, 0.0, 1.0) * 255) / 255);
      }
  p.source = "synthetic";
  const double R = 0.3 * W, cx = W / 2.0, cy = H / 2.0;
  std::string ring, arc;
  for (int k = 0; k < 12; ++k) {
    const double a = 2 * M_PI * k / 12;
    if (k) ring += ", ";
    ring += point(cx + R * std::cos(a), cy + R * std::sin(a));
  }
  for (int k = 0; k < 6; ++k) {
    const double a = M_PI * (0.2 + 0.6 * k / 5);
    if (k) arc += ", ";
    arc += point(cx + 1.4 * R * std::cos(a), cy + 1.4 * R * std::sin(a));
  }
  const std::string drawing = "{\"domain\": [0, 0, " + std::to_string(W) + ", " + std::to_string(H) +
                              "], \"curves\": [{\"name\": \"ring\", \"closed\": true, \"left\": {\"height\": 20}, "
                              "\"right\": {\"height\": -20}, \"points\": [" + ring +
                              "]}, {\"name\": \"arc\", \"height\": 20, \"right\": {\"enabled\": false}, \"points\": [" +
                              arc + "]}]}";
  const shading::ShadingDrawing d = shading::parse_drawing(drawing, "bench.json");
  strokes::ShadeOverResult on, off;
  const Timing t_on = best_of(repeat, [&] { on = strokes::shade_over(p, d); });
  const Timing t_off = best_of(repeat, [&] { off = strokes::shade_over(p, d, {}, false); });
  // the correction alone on a rendered scene
  shading::ShadingDrawing nd = d;
  strokes::prepare_over(nd);
  shading::Scene scene(nd);
  scene.set_view(View{0, 0, double(W), double(H)}, W, H);
  const Timing t_render = best_of(1, [&] { scene.render(); });
  const Timing t_sides = best_of(repeat, [&] { (void)strokes::side_corrected_heights(scene); });
  std::printf("surf2d_bench_shade_over: %d x %d (%.2f MP), %d thread(s), best of %d\n", W, H, W * H / 1e6, threads,
              repeat);
  std::printf("  shade_over, sides corrected:     %8.1f ms wall  %8.1f ms CPU   %lld zeroed, %lld filled\n",
              1e3 * t_on.wall, 1e3 * t_on.cpu, on.sides.wrong_side, on.sides.filled);
  std::printf("  shade_over, as rendered:         %8.1f ms wall  %8.1f ms CPU\n", 1e3 * t_off.wall, 1e3 * t_off.cpu);
  std::printf("  ratio corrected / as rendered:   %8.2f wall     %8.2f CPU\n", t_on.wall / t_off.wall,
              t_on.cpu / t_off.cpu);
  std::printf("  the correction alone:            %8.1f ms wall  %8.1f ms CPU   (the scene's first render %.1f ms)\n",
              1e3 * t_sides.wall, 1e3 * t_sides.cpu, 1e3 * t_render.wall);
  return 0;
}
