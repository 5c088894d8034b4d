// surf2d_bench_viewer_cornsweet [--threads K] [--repeat N] [--size PX] [--updates-only M] [--camera]
//
// The viewer's Cornsweet mode (viewer/cornsweet_session.h), in process (no
// window: the update is what a stroke costs; the texture upload is printed by
// the viewer's own "stats" action). On a synthetic PX x PX photo (default
// 1000: 1 MP; a bright disc of radius 0.3 PX, a dark bar on the right, a
// ramp, light noise), K threads (default 2):
//   - open: the photo-wide stages (linearize, edge field, textureness, headroom);
//   - the first edge stroke (a ring over the disc's edge);
//   - one NEW edge stroke (over the bar's left edge) with the ring kept: the
//     issue #16 target, <= 100 ms on 2 threads;
//   - a texture stroke, a lambda change, erasing the new stroke;
// with sigma inf (the viewer's default) and sigma 40 px;
// each against the whole stroke-driven pipeline (strokes::enhance) on the
// same strokes in the same run (its peer), best of N (the machine's speed
// drifts by 40 %), wall and CPU, with the ratio, and the stages of the update.
//
// --camera: a photograph instead: skimage's camera (512 x 512) scaled to
// PX x PX, the first edge stroke along the back and the NEW one along the
// head, which meets it (examples/strokes/camera.svg's stroke in two), the
// texture stroke over the sky behind the back.
//
// --updates-only M: no timing; the sigma inf session is opened, the ring
// painted, then the bar's stroke added and erased M times (2M updates of
// the kind), for a profiler or an instruction count (callgrind:
// the difference between M and 0 is the work of 2M updates).
#include <opencv2/imgproc.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "bench/harness.h"
#include "core/heap.h"
#include "photo/io.h"
#include "strokes/strokes.h"
#include "svg/document.h"
#include "viewer/cornsweet_session.h"

using namespace surf2d;
namespace fs = std::filesystem;

namespace {

struct Timing {
  double wall = HUGE_VAL, cpu = 0;
};

void print(const char* what, const Timing& t, const Timing& full, const strokes::PipelineUpdate* u) {
  std::printf("  %-34s %8.1f ms wall %8.1f ms CPU | full pipeline %8.1f / %8.1f | ratio %.3f wall %.3f CPU\n", what,
              1e3 * t.wall, 1e3 * t.cpu, 1e3 * full.wall, 1e3 * full.cpu, t.wall / full.wall,
              full.cpu > 0 ? t.cpu / full.cpu : 0);
  if (u)
    std::printf("      stages (ms wall): snap %.1f chains %.1f texture %.1f meshes %.1f side map %.1f%s surfaces %.1f D %.1f finish "
                "%.1f output %.1f; %d snapped, %d kept%s%s%s\n",
                u->snap_ms, u->chains_ms, u->texture_ms, u->meshes_ms, u->sides_ms,
                u->sides_alongside ? (" (alongside, waited " + std::to_string(std::lround(10 * u->sides_wait_ms) / 10) + "." +
                                      std::to_string(std::lround(10 * u->sides_wait_ms) % 10) + ")").c_str()
                                   : "",
                u->surfaces_ms, u->render_ms, u->finish_ms,
                u->output_ms, u->strokes_snapped, u->strokes_kept, u->chains ? ", chains" : "", u->texture ? ", T" : "",
                u->meshes ? ", meshes" : "");
  if (u)
    std::printf("      per-pixel stages %s: D rendered on %.3f MP, finished and output on %.3f MP%s\n",
                u->local ? "local" : "on the whole photo", u->render_pixels / 1e6, u->finish_pixels / 1e6,
                !u->local                ? ""
                : u->faces_whole_early ? "; face matching stopped early (D's window whole)"
                                         : ("; " + std::to_string(u->faces_matched) + " faces matched by content").c_str());
}

// The synthetic PX x PX photo: a bright disc of radius 0.3 PX, a dark bar
// on the right, a ramp, light noise.
photo::Photo synthetic_photo(int size) {
  const int W = size, H = size;
  const double R = 0.3 * size;
  photo::Photo p = photo::make_photo(W, H, 3, 8);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.01);
  const int bar_x = static_cast<int>(0.85 * size);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const bool in = std::hypot(x + 0.5 - 0.4 * W, y + 0.5 - H / 2.0) < R;
      const bool bar = x >= bar_x && y >= 0.2 * H && y < 0.8 * H;
      for (int c = 0; c < 3; ++c) {
        const double v = (in ? 0.75 - 0.1 * c : bar ? 0.12 : 0.2 + 0.2 * x / W) + noise(rng);
        p.pixel(x, y)[c] = static_cast<float>(std::round(std::clamp(v, 0.0, 1.0) * 255) / 255);
      }
    }
  return p;
}

// --camera: skimage's camera photograph (512 x 512, grey; Debian's
// python3-skimage, scripts/install-deps.sh) scaled to PX x PX (OpenCV's
// bilinear resize, on 8-bit levels), as RGB.
photo::Photo camera_photo(int size) {
  const fs::path path = "/usr/lib/python3/dist-packages/skimage/data/camera.png";
  if (!fs::exists(path)) {
    std::fprintf(stderr, "surf2d_bench_viewer_cornsweet: %s not found (python3-skimage; run scripts/install-deps.sh)\n",
                 path.c_str());
    std::exit(2);
  }
  const photo::Photo src = photo::read_photo(path);
  // (the first channel: the file is grey; OpenCV's bilinear resize, then 8-bit levels)
  cv::Mat grey(src.height, src.width, CV_32F), big;
  for (int y = 0; y < src.height; ++y)
    for (int x = 0; x < src.width; ++x)
      grey.at<float>(y, x) = src.samples[(static_cast<size_t>(y) * src.width + x) * src.channels];
  cv::resize(grey, big, cv::Size(size, size), 0, 0, cv::INTER_LINEAR);
  photo::Photo p = photo::make_photo(size, size, 3, 8);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const float q = std::round(std::clamp(big.at<float>(y, x), 0.0f, 1.0f) * 255) / 255;
      for (int c = 0; c < 3; ++c) p.pixel(x, y)[c] = q;
    }
  return p;
}

// A cubic Bezier (in the 512-px SVG's units) as 17 points scaled by k.
std::vector<Vec2> cubic_points(const std::vector<Vec2>& b, double k) {
  std::vector<Vec2> out;
  for (int i = 0; i <= 16; ++i) {
    const double t = i / 16.0, u = 1 - t;
    const Vec2 q = u * u * u * b[0] + 3 * u * u * t * b[1] + 3 * u * t * t * b[2] + t * t * t * b[3];
    out.push_back(k * q);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  keep_freed_memory(kKeepFreedMemoryInteractive);  // the allocator as surf2d-view sets it (viewer/main.cpp)
  bench::PhotoBenchArgs args;
  int updates_only = -1;
  bool camera = false;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--updates-only") && i + 1 < argc) updates_only = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--camera")) camera = true;
    else rest.push_back(argv[i]);
  }
  if (!bench::parse_photo_bench_args(static_cast<int>(rest.size()), rest.data(), &args,
                                     "surf2d_bench_viewer_cornsweet [--threads K] [--repeat N] [--size PX] [--updates-only M] [--camera]"))
    return 2;
  const int threads = args.threads, repeat = args.repeat, size = args.size;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const int W = size, H = size;
  const double R = 0.3 * size;
  photo::Photo p = camera ? camera_photo(size) : synthetic_photo(size);
  const fs::path dir = fs::temp_directory_path() / ("surf2d_bench_viewer_cornsweet_" + std::to_string(size) +
                                                    (camera ? "_camera" : ""));
  fs::create_directories(dir);
  const fs::path photo_path = dir / "photo.png";
  photo::write_photo(p, photo_path);

  viewer::PaintedStroke ring;
  viewer::PaintedStroke bar;
  viewer::PaintedStroke tex;
  tex.role = viewer::BrushRole::TextureRaise;
  if (camera) {
    // examples/strokes/camera.svg's edge stroke (the back and the head
    // against the sky) in two: the first stroke is the back, the NEW one the
    // head, which meets it (a junction); the texture stroke is
    // camera-barrier-texture.svg's, over the sky behind the back.
    const double k = size / 512.0;
    ring.width = bar.width = 16 * k;
    ring.points = cubic_points({{-5, 172}, {30, 152}, {64, 136}, {110, 127}}, k);
    const auto a2 = cubic_points({{110, 127}, {140, 122}, {152, 120}, {160, 104}}, k);
    ring.points.insert(ring.points.end(), a2.begin() + 1, a2.end());
    bar.points = cubic_points({{160, 104}, {166, 85}, {178, 68}, {200, 65}}, k);
    const auto b2 = cubic_points({{200, 65}, {225, 62}, {248, 70}, {258, 92}}, k);
    bar.points.insert(bar.points.end(), b2.begin() + 1, b2.end());
    bar.points.push_back({266 * k, 112 * k});
    tex.width = 32 * k;
    tex.points = {{45 * k, 122 * k}, {105 * k, 122 * k}};
  } else {
    ring.width = 16;
    for (int k = 0; k <= 128; ++k) {
      const double a = 2 * M_PI * k / 128;
      ring.points.push_back({0.4 * W + (R + 6) * std::cos(a), H / 2.0 + (R + 6) * std::sin(a)});
    }
    const int bar_x = static_cast<int>(0.85 * size);
    bar.width = 16;
    bar.points = {{bar_x - 5.0, 0.22 * H}, {bar_x - 5.0, 0.5 * H}, {bar_x - 5.0, 0.78 * H}};
    tex.width = 40;
    tex.points = {{0.3 * W, 0.15 * H}, {0.5 * W, 0.15 * H}};
  }
  // where the erase tool removes the new stroke: its middle point (far from the junction)
  const auto bar_middle = bar.points[bar.points.size() / 2];

  // the case (sigma inf, the viewer's default: the bar's meshes
  // reach the ring's, whose outer surface changes where the bar's cell cuts
  // it) and a local extent (sigma 40 px: the change stays near the bar)
  if (updates_only >= 0) {
    viewer::CornsweetSettings settings;
    settings.threads = threads;
    settings.sigma = HUGE_VAL;
    viewer::CornsweetSession s;
    s.open(photo_path.string(), {}, settings);
    s.add_stroke(ring), s.update();
    for (int k = 0; k < updates_only; ++k) {
      s.add_stroke(bar), s.update();
      s.erase(bar_middle, 3), s.update();
    }
    std::error_code ec;
    fs::remove_all(dir, ec);
    return 0;
  }
  auto scenario = [&](double sigma) {
    viewer::CornsweetSettings settings;
    settings.threads = threads;
    settings.sigma = sigma;
    char sig[32];
    std::snprintf(sig, sizeof sig, "%g", sigma);
    Timing open, first, stroke, texture, lambda, erase;
    Timing full_first, full_two, full_tex, full_lambda;
    strokes::PipelineUpdate u_first, u_stroke, u_texture, u_lambda, u_erase;
    auto timed = [](Timing& best, const std::function<void()>& f) {
      const double t0 = bench::now_seconds(), c0 = bench::cpu_seconds();
      f();
      const double t = bench::now_seconds() - t0;
      if (t < best.wall) best = {t, bench::cpu_seconds() - c0};
    };
    for (int rep = 0; rep < repeat; ++rep) {
      viewer::CornsweetSession s;
      timed(open, [&] { s.open(photo_path.string(), {}, settings); });
      strokes::PipelineUpdate u;
      Timing t1;
      timed(t1, [&] { s.add_stroke(ring), u = s.update(); });
      if (t1.wall <= first.wall) first = t1, u_first = u;
      Timing t2;
      timed(t2, [&] { s.add_stroke(bar), u = s.update(); });
      if (t2.wall <= stroke.wall) stroke = t2, u_stroke = u;
      Timing t3;
      timed(t3, [&] { s.add_stroke(tex), u = s.update(); });
      if (t3.wall <= texture.wall) texture = t3, u_texture = u;
      viewer::CornsweetSettings st = s.settings();
      st.lambda = 2;
      Timing t4;
      timed(t4, [&] { s.set_settings(st), u = s.update(); });
      if (t4.wall <= lambda.wall) lambda = t4, u_lambda = u;
      Timing t5;
      timed(t5, [&] { s.erase(bar_middle, 3), u = s.update(); });
      if (t5.wall <= erase.wall) erase = t5, u_erase = u;
      // the peers: the whole pipeline (as `surf2d cornsweet --strokes`) on the same strokes
      const photo::Photo& photo = s.photo();
      auto full = [&](Timing& best, const std::vector<viewer::PaintedStroke>& list, double l) {
        viewer::CornsweetSession q;
        q.open(photo_path.string(), {}, settings);
        for (const auto& x : list) q.add_stroke(x);
        const std::string svg = q.strokes_svg();
        strokes::Options o;
        o.cornsweet.surface.lambda = l;
        o.cornsweet.threads = threads;
        o.cornsweet.surface.extent = sigma;
        timed(best, [&] {
          const strokes::StrokeSet set = strokes::svg_strokes(svg::parse_svg(svg, "strokes.svg"), W, H);
          const strokes::Result r = strokes::enhance(photo, set, o);
          if (r.r.output.samples.empty()) std::abort();
        });
      };
      full(full_first, {ring}, 1);
      full(full_two, {ring, bar}, 1);
      full(full_tex, {ring, bar, tex}, 1);
      full(full_lambda, {ring, bar, tex}, 2);
    }
    std::printf("surf2d_bench_viewer_cornsweet: %d x %d (%.2f MP), %d thread(s), best of %d, sigma %s\n", W, H,
                W * H / 1e6, threads, repeat, std::isinf(sigma) ? "inf (as far as the shapes allow)" : sig);
    print("open (photo-wide stages)", open, full_first, nullptr);
    print(camera ? "first edge stroke (the back)" : "first edge stroke (ring)", first, full_first, &u_first);
    print(camera ? "one new edge stroke (the head)" : "one new edge stroke (bar)", stroke, full_two, &u_stroke);
    print("a texture stroke", texture, full_tex, &u_texture);
    print("lambda 1 -> 2", lambda, full_lambda, &u_lambda);
    print(camera ? "erase the head's stroke" : "erase the bar's stroke", erase, full_tex, &u_erase);
    std::printf("%s updated result after one new edge stroke <= 100 ms on %d threads (%s), sigma %s: %.1f ms wall, %.1f ms "
                "CPU (full pipeline %.1f ms, ratio %.2f)\n",
                1e3 * stroke.wall <= 100 ? "PASS" : "MISS", threads, camera ? "camera photograph" : "synthetic photo", sig,
                1e3 * stroke.wall, 1e3 * stroke.cpu, 1e3 * full_two.wall, stroke.wall / full_two.wall);
  };
  scenario(HUGE_VAL);
  scenario(40);
  std::error_code ec;
  fs::remove_all(dir, ec);
  return 0;
}
