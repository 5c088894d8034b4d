// surf2d_bench_cornsweet [--threads K] [--repeat N] [--lambda L] [--sigma S] [--malloc-defaults] [IMAGE...]
//
// For each photograph (default: the ~1 MP ones Debian ships with opencv-doc
// and python3-skimage), on K threads (default 2):
//   - read (decode), the Cornsweet pipeline stage by stage, write (JPEG q95);
//   - the unsharp mask, Trentacoste et al. and the fast local Laplacian on the
//     same decoded image (their D), each followed by the same output step;
//   - the measures of every method: newly clipped pixels, contrast gain across
//     the edges, halo beyond the reach.
// Times are the best of N runs (this machine's speed drifts by 40 %), also as
// ratios to the baselines measured in the same run. The allocator is set as
// `surf2d cornsweet` sets it (core/heap.h: freed memory kept, the photo's
// working set reserved in huge pages; --malloc-defaults: glibc's defaults, as
// this bench had before session 10). Then the issue #15 checks:
//   end to end (read + pipeline + write) <= 1 s per megapixel on 2 threads,
//   Cornsweet clips no pixel the input did not have at an end, and fewer than
//   the unsharp mask at the same lambda.
#include <sys/resource.h>
#include <time.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/heap.h"
#include "cornsweet/baselines.h"
#include "cornsweet/cornsweet.h"
#include "cornsweet/measures.h"
#include "photo/io.h"

using namespace surf2d;
using namespace surf2d::cornsweet;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

/// The CPU seconds (all threads) of the last best_of() run with the best wall time.
double g_cpu = 0;

double best_of(int n, const std::function<void()>& f) {
  double best = HUGE_VAL;
  for (int k = 0; k < n; ++k) {
    const double t0 = now(), c0 = cpu_now();
    f();
    const double t = now() - t0;
    if (t < best) {
      best = t;
      g_cpu = cpu_now() - c0;
    }
  }
  return best;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

const char* kDefaults[] = {
    "/usr/share/doc/opencv-doc/examples/data/aloeL.jpg",
    "/usr/share/doc/opencv-doc/examples/text/scenetext02.jpg",
    "/usr/share/doc/opencv-doc/examples/text/scenetext05.jpg",
    "/usr/lib/python3/dist-packages/skimage/data/hubble_deep_field.jpg",
    "/usr/share/doc/opencv-doc/examples/data/building.jpg",
    "/usr/lib/python3/dist-packages/skimage/data/coffee.png",
    "/usr/lib/python3/dist-packages/skimage/data/astronaut.png",
};

}  // namespace

int main(int argc, char** argv) {
  int threads = 2, repeat = 3;
  double lambda = 1, sigma = HUGE_VAL;
  bool malloc_defaults = false;
  std::vector<std::string> images;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--threads") threads = std::stoi(next());
    else if (a == "--repeat") repeat = std::max(1, std::stoi(next()));
    else if (a == "--lambda") lambda = std::stod(next());
    else if (a == "--sigma") sigma = std::stod(next());
    else if (a == "--malloc-defaults") malloc_defaults = true;
    else if (a == "--help" || a == "-h") {
      std::printf("usage: surf2d_bench_cornsweet [--threads K] [--repeat N] [--lambda L] [--sigma S] [--malloc-defaults] "
                  "[IMAGE...]\n");
      return 0;
    } else images.push_back(a);
  }
  if (images.empty())
    for (const char* d : kDefaults)
      if (std::filesystem::exists(d)) images.push_back(d);
  if (images.empty()) {
    std::fprintf(stderr, "no images: install python3-skimage and opencv-doc (scripts/install-deps.sh) or name some\n");
    return 1;
  }
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  if (!malloc_defaults) keep_freed_memory(kKeepFreedMemoryCommand);  // (apps/main.cpp)
  std::printf("surf2d_bench_cornsweet: %d thread(s), best of %d, lambda %g, sigma %g, allocator %s\n", threads, repeat,
              lambda, sigma, malloc_defaults ? "glibc defaults" : "as surf2d cornsweet");
  double total_mp = 0, total_e2e = 0, worst_spmp = 0, total_cpu = 0;
  long long total_clip_cs = 0, total_clip_usm = 0;
  bool clip_ok = true, fewer_ok = true;
  for (const std::string& path : images) {
    const auto bytes = [&] {
      std::FILE* f = std::fopen(path.c_str(), "rb");
      std::vector<std::uint8_t> b;
      if (!f) return b;
      std::uint8_t buf[1 << 16];
      std::size_t n;
      while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) b.insert(b.end(), buf, buf + n);
      std::fclose(f);
      return b;
    }();
    if (!malloc_defaults) {  // as apps/cmd_cornsweet.cpp: 160 bytes per pixel, from the header
      const photo::PhotoInfo info = photo::probe_photo(bytes.data(), bytes.size(), path);
      reserve_huge_page_heap(static_cast<std::size_t>(160.0 * info.width * info.height));
    }
    photo::Photo p;
    const double t_read = best_of(repeat, [&] {
      p = photo::decode_photo(bytes.data(), bytes.size(), path);
      photo::apply_orientation(p);
    });
    const double c_read = g_cpu;
    const double mp = p.pixel_count() / 1e6;
    Options o;
    o.surface.lambda = lambda;
    o.surface.extent = sigma;
    o.threads = threads;
    Result r;
    StageTimes best;
    bool first = true;
    const double t_cs = best_of(repeat, [&] {
      r = enhance(p, o);
      if (first || r.times.total() < best.total()) best = r.times;
      first = false;
    });
    const double c_cs = g_cpu;
    std::vector<std::uint8_t> jpeg;
    const double t_write = best_of(repeat, [&] { jpeg = photo::encode_photo(r.output, photo::Format::Jpeg); });
    const double e2e = t_read + t_cs + t_write, e2e_cpu = c_read + c_cs + g_cpu;
    total_cpu += e2e_cpu;
    total_mp += mp;
    total_e2e += e2e;
    worst_spmp = std::max(worst_spmp, e2e / mp);
    std::printf("\n%s: %d x %d (%.2f MP), %zu edge px, %zu curves, %zu control points, %zu meshes\n",
                std::filesystem::path(path).filename().c_str(), p.width, p.height, mp, r.edges.count(),
                r.curves.curves.size(), [&] {
                  std::size_t n = 0;
                  for (const auto& c : r.curves.curves) n += c.curve.points.size();
                  return n;
                }(),
                r.surfaces.size());
    std::printf("  cornsweet stages (ms):");
    for (const auto& [name, ms] : best.list()) std::printf(" %s %.0f", name.c_str(), ms);
    std::printf("\n  cornsweet stages, CPU (ms):");
    {
      const auto names = best.list();
      for (std::size_t k = 0; k < names.size(); ++k) std::printf(" %s %.0f", names[k].first.c_str(), best.cpu[k]);
    }
    std::printf("\n  read %.0f ms  cornsweet %.0f ms  write (JPEG q95) %.0f ms  end to end %.0f ms = %.2f s/MP"
                "  (CPU %.0f ms = %.2f CPU-s/MP)\n",
                t_read * 1e3, t_cs * 1e3, t_write * 1e3, e2e * 1e3, e2e / mp, e2e_cpu * 1e3, e2e_cpu / mp);
    // the baselines on the same image, same output step
    const double reach = std::isfinite(sigma) ? sigma : 0.25 * std::min(p.width, p.height);
    const LinearImage& lin = r.image;
    struct Method {
      const char* name;
      std::function<Plane()> depth;
    };
    const std::vector<Method> methods = {
        {"unsharp", [&] { return unsharp_mask(lin.L, reach / 3, lambda); }},
        {"trentacoste", [&] { return trentacoste(lin.L, lin.lstar, reach / 3, lambda); }},
        {"local-laplacian", [&] { return local_laplacian(lin.L, lambda); }},
    };
    const SideMap sides = side_map(r.curves.curves, r.network, p.width, p.height);
    const double t_lin = best_of(repeat, [&] { (void)linearize(p); });
    const Measures mc = measure(p, lin, r.output, r.curves.curves, sides, reach);
    std::printf("  %-16s %7.0f ms  %5.2f s/MP  CPU %5.2f s/MP  clipped %7lld px (%.3f %%)  contrast x%.3f  halo %.4f\n",
                "cornsweet", t_cs * 1e3, t_cs / mp, c_cs / mp, mc.clipped_pixels, 100 * mc.clipped, mc.contrast_gain,
                mc.halo);
    for (const Method& m : methods) {
      photo::Photo out;
      const double t = best_of(repeat, [&] {
        (void)linearize(p);
        out = apply_log_gain(p, lin, m.depth());
      });
      const Measures mm = measure(p, lin, out, r.curves.curves, sides, reach);
      const double c = g_cpu;
      std::printf("  %-16s %7.0f ms  %5.2f s/MP  CPU %5.2f s/MP  clipped %7lld px (%.3f %%)  contrast x%.3f  halo %.4f"
                  "  cornsweet/this %.2f (CPU %.2f)\n",
                  m.name, t * 1e3, t / mp, c / mp, mm.clipped_pixels, 100 * mm.clipped, mm.contrast_gain, mm.halo,
                  t_cs / t, c_cs / c);
      if (std::strcmp(m.name, "unsharp") == 0) {
        total_clip_usm += mm.clipped_pixels;
        if (!(mc.clipped_pixels < mm.clipped_pixels || (mm.clipped_pixels == 0 && mc.clipped_pixels == 0))) fewer_ok = false;
      }
    }
    (void)t_lin;
    total_clip_cs += mc.clipped_pixels;
    if (mc.clipped_pixels > 0) clip_ok = false;
  }
  std::printf("\npeak memory %.0f MiB\n", peak_rss_mib());
  std::printf("target (issue #15) end to end <= 1.00 s/MP on %d threads: mean %.2f s/MP, worst image %.2f s/MP %s\n",
              threads, total_e2e / total_mp, worst_spmp, worst_spmp <= 1.0 ? "PASS" : "MISS");
  std::printf("  (CPU: mean %.2f CPU-s/MP, all threads; an idle %d-core machine needs at least %.2f s/MP of wall time;"
              " this machine is shared, so compare the ratios to the baselines above)\n",
              total_cpu / total_mp, threads, total_cpu / total_mp / threads);
  std::printf("target (issue #15) cornsweet clips no pixel the input did not have at an end: %lld px %s\n", total_clip_cs,
              clip_ok ? "PASS" : "MISS");
  std::printf("target (issue #15) cornsweet clips fewer pixels than the unsharp mask at lambda %g: %lld vs %lld px %s\n",
              lambda, total_clip_cs, total_clip_usm, fewer_ok ? "PASS" : "MISS");
  return 0;
}
