// surf2d_bench_distance — one run prints:
//  1. Our labelled exact EDT (distance_transform, labels and exact distances
//     included) on 1 and 2 threads, into fresh arrays and reusing a field
//     (distance_transform_into), vs OpenCV distanceTransform(DIST_L2, DIST_MASK_PRECISE) (no
//     labels: OpenCV's labelled variant does not support the precise mask) on
//     the same 1 MP raster of curves. For OpenCV the input is a binary image
//     with the curve pixels zero (cv::polylines, thickness 1, no anti-aliasing).
//     Also printed: OpenCV's labelled variant (DIST_MASK_5, approximate).
//  2. Our Voronoi diagram (CGAL Segment_Delaunay_graph_2, plus our edge
//     extraction and sampling) vs Boost.Polygon construct_voronoi on the same
//     segments. Boost needs integer coordinates: every coordinate is scaled by
//     kBoostScale (1024) and rounded; the rounded segments still do not cross
//     (the curves are well separated), so both build the diagram of the same
//     configuration up to 1/1024 px. Time per 1k segments.
// Times are medians of repeated runs (wall clock). Options: --edt-only,
// --dump FILE, --repeat N (see main).
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "distance/distance_field.h"
#include "distance/voronoi.h"

#ifdef SURF2D_BENCH_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif
#ifdef SURF2D_BENCH_HAVE_BOOST_POLYGON
#include <boost/polygon/voronoi.hpp>

struct BPoint {
  int x, y;
};
struct BSegment {
  BPoint p0, p1;
};
namespace boost::polygon {
template <>
struct geometry_concept<BPoint> {
  typedef point_concept type;
};
template <>
struct point_traits<BPoint> {
  typedef int coordinate_type;
  static coordinate_type get(const BPoint& p, orientation_2d o) { return o == HORIZONTAL ? p.x : p.y; }
};
template <>
struct geometry_concept<BSegment> {
  typedef segment_concept type;
};
template <>
struct segment_traits<BSegment> {
  typedef int coordinate_type;
  typedef BPoint point_type;
  static point_type get(const BSegment& s, direction_1d d) { return d.to_int() ? s.p1 : s.p0; }
};
}  // namespace boost::polygon
#endif

using namespace surf2d;
using namespace surf2d::distance;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Process CPU time (all threads), seconds: not inflated by other load on the machine.
double cpu_now() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Median process CPU time of the runs of the last median_time call.
double g_last_cpu = 0;

// Median wall time of fn over at least `min_runs` runs and ~`budget` seconds
// (the median CPU time of the same runs goes to g_last_cpu).
double median_time(const std::function<void()>& fn, int min_runs = 5, double budget = 1.0) {
  fn();  // warm-up
  std::vector<double> t, c;
  double total = 0;
  while (int(t.size()) < min_runs || (total < budget && t.size() < 51)) {
    const double t0 = now(), c0 = cpu_now();
    fn();
    t.push_back(now() - t0);
    c.push_back(cpu_now() - c0);
    total += t.back();
  }
  std::sort(t.begin(), t.end());
  std::sort(c.begin(), c.end());
  g_last_cpu = c[c.size() / 2];
  return t[t.size() / 2];
}

// Closed wobbly blobs, one per cell of a cells x cells grid over [0, size)^2: they never touch.
std::vector<Segment> blobs(double size, int cells, int samples, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Segment> segs;
  const double cell = size / cells;
  int curve = 0;
  for (int cy = 0; cy < cells; ++cy)
    for (int cx = 0; cx < cells; ++cx, ++curve) {
      const Vec2 c{(cx + 0.5) * cell, (cy + 0.5) * cell};
      const double R = cell * (0.25 + 0.1 * u(rng));
      const int k = 2 + int(u(rng) * 5);
      const double amp = 0.25 * u(rng), ph = 6.283 * u(rng);
      std::vector<Vec2> p;
      for (int i = 0; i < samples; ++i) {
        const double th = 6.283185307179586 * i / samples;
        const double r = R * (1 + amp * std::sin(k * th + ph));
        p.push_back(c + Vec2{r * std::cos(th), r * std::sin(th)});
      }
      const auto s = polyline_segments(p, true, curve, 0);
      segs.insert(segs.end(), s.begin(), s.end());
    }
  return segs;
}

}  // namespace

int main(int argc, char** argv) {
  // --edt-only: only our EDT rows (no OpenCV, no Voronoi); --dump FILE: write
  // the serial EDT's labels and distances (raw int32 then float arrays) to
  // FILE first (then the segments as x0 y0 x1 y1 doubles), for bit-for-bit
  // comparisons between builds; --repeat N: only N serial transforms into one
  // field (a fixed amount of work, for `perf stat` cycle counts under load).
  bool edt_only = false;
  int repeat = 0;
  const char* dump = nullptr;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--edt-only") {
      edt_only = true;
    } else if (arg == "--repeat" && a + 1 < argc) {
      repeat = std::atoi(argv[++a]);
    } else if (arg == "--dump" && a + 1 < argc) {
      dump = argv[++a];
    } else {
      std::printf("usage: %s [--edt-only] [--dump FILE] [--repeat N]\n", argv[0]);
      return arg == "--help" ? 0 : 2;
    }
  }
  const int W = 1024, H = 1024;
  const std::vector<Segment> segs = blobs(W, 8, 256, 1);
  const Grid grid{{0, 0}, 1.0, W, H};
  const double npx = double(W) * H;
  std::printf("surf2d_bench_distance\n");
  if (repeat > 0) {
    DistanceField keep;
    for (int r = 0; r < repeat; ++r) distance_transform_into(keep, grid, segs, {.seed_radius = 1.5, .threads = 1});
    std::printf("%d serial transforms\n", repeat);
    return 0;
  }
  if (dump) {
    const DistanceField f = distance_transform(grid, segs, {.seed_radius = 1.5, .threads = 1});
    std::FILE* out = std::fopen(dump, "wb");
    if (!out) { std::printf("cannot write %s\n", dump); return 1; }
    std::fwrite(f.labels().data(), sizeof(std::int32_t), f.labels().size(), out);
    std::fwrite(f.distances().data(), sizeof(float), f.distances().size(), out);
    for (const Segment& sg : segs) {
      const double c[4] = {sg.a.x, sg.a.y, sg.b.x, sg.b.y};
      std::fwrite(c, sizeof(double), 4, out);
    }
    std::fclose(out);
  }
  std::printf("EDT: %d x %d raster, %zu segments (64 closed curves)\n", W, H, segs.size());

  // "fresh": distance_transform returns new arrays (allocation and first-touch
  // page faults of 8 MB included); "reuse": distance_transform_into a field of
  // the same size (no allocation), the analogue of OpenCV writing into an
  // existing dst below.
  // Wall-clock medians, and in brackets the median process CPU time (for 2
  // threads the sum over both), which other load on the machine does not inflate.
  double ours[3] = {0, 0, 0}, reuse[3] = {0, 0, 0};
  for (int threads : {1, 2}) {
    tbb::task_arena arena(threads);
    double cf = 0, cr = 0;
    arena.execute([&] {
      ours[threads] = median_time([&] { (void)distance_transform(grid, segs); });
      cf = g_last_cpu;
      DistanceField keep;
      reuse[threads] = median_time([&] { distance_transform_into(keep, grid, segs); });
      cr = g_last_cpu;
    });
    std::printf("  surf2d distance_transform (labels + exact distances), %d thread%s: fresh %6.2f ms %6.2f ns/px (cpu %6.2f)"
                "   reuse %6.2f ms %6.2f ns/px (cpu %6.2f)\n", threads, threads > 1 ? "s" : " ", ours[threads] * 1e3,
                ours[threads] / npx * 1e9, cf / npx * 1e9, reuse[threads] * 1e3, reuse[threads] / npx * 1e9,
                cr / npx * 1e9);
  }
  {
    const double t = median_time([&] { (void)distance_transform(grid, segs, {.seed_radius = 1.5, .threads = 1}); });
    const double cf = g_last_cpu;
    DistanceField keep;
    const double tr = median_time([&] { distance_transform_into(keep, grid, segs, {.seed_radius = 1.5, .threads = 1}); });
    std::printf("  surf2d distance_transform (labels + exact distances), serial switch: fresh %6.2f ms %6.2f ns/px (cpu %6.2f)"
                "   reuse %6.2f ms %6.2f ns/px (cpu %6.2f)\n", t * 1e3, t / npx * 1e9, cf / npx * 1e9, tr * 1e3,
                tr / npx * 1e9, g_last_cpu / npx * 1e9);
  }
  if (edt_only) return 0;
#ifdef SURF2D_BENCH_HAVE_OPENCV
  {
    cv::Mat img(H, W, CV_8UC1, cv::Scalar(255));
    std::vector<std::vector<cv::Point>> polys;
    int cur = -1;
    for (const Segment& s : segs) {
      if (s.curve != cur) { polys.emplace_back(); cur = s.curve; }
      polys.back().emplace_back(int(std::lround(s.a.x - 0.5)), int(std::lround(s.a.y - 0.5)));
    }
    cv::polylines(img, polys, true, cv::Scalar(0), 1, cv::LINE_8);
    cv::Mat dst;
    for (int threads : {1, 2}) {
      cv::setNumThreads(threads);
      const double t = median_time([&] { cv::distanceTransform(img, dst, cv::DIST_L2, cv::DIST_MASK_PRECISE); });
      std::printf("  OpenCV distanceTransform(DIST_L2, DIST_MASK_PRECISE) (no labels, dst reused), %d thread%s: %6.2f ms"
                  " %6.2f ns/px (cpu %6.2f)   ratio OpenCV/surf2d(%d threads) = %.2f fresh, %.2f reuse\n",
                  threads, threads > 1 ? "s" : " ", t * 1e3, t / npx * 1e9, g_last_cpu / npx * 1e9, threads,
                  t / ours[threads], t / reuse[threads]);
      if (threads == 2) {
        // Issue #4's target: <= 4 ns/px on two threads, labels included, when
        // OpenCV took about 13.5 ns/px on this machine. This VM's speed drifts
        // (by 40 % within an hour), so the target is also checked as the
        // ratio to OpenCV measured in this run: >= 13.5 / 4.
        const double target = 4.0, ratio = 13.5 / 4.0;
        const double f = ours[2] / npx * 1e9, r = reuse[2] / npx * 1e9;
        std::printf("  target (issue #4) <= %.1f ns/px on 2 threads: fresh %.2f %s, reuse %.2f %s;"
                    " as a ratio to OpenCV in this run (>= %.2f): fresh %.2f %s, reuse %.2f %s\n",
                    target, f, f <= target ? "PASS" : "MISS", r, r <= target ? "PASS" : "MISS", ratio,
                    t / ours[2], t / ours[2] >= ratio ? "PASS" : "MISS", t / reuse[2],
                    t / reuse[2] >= ratio ? "PASS" : "MISS");
      }
    }
    // For reference: OpenCV's labelled variant (5x5 mask approximation; the precise mask does not support labels).
    cv::Mat labels;
    cv::setNumThreads(2);
    const double tl = median_time(
        [&] { cv::distanceTransform(img, dst, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL); });
    std::printf("  OpenCV distanceTransform(DIST_L2, DIST_MASK_5, DIST_LABEL_PIXEL) (approximate, labels): %7.2f ms  %6.2f ns/px\n",
                tl * 1e3, tl / npx * 1e9);
  }
#else
  std::printf("  (OpenCV not found: no distanceTransform baseline)\n");
#endif

  // Voronoi of the same segments.
  std::printf("Voronoi: %zu segments\n", segs.size());
  std::size_t edges = 0;
  const double tv = median_time([&] { edges = VoronoiDiagram(segs).edges().size(); }, 3, 2.0);
  std::printf("  surf2d VoronoiDiagram (CGAL SDG, exact; + edge extraction, parabola sampling): %8.2f ms  %6.2f ms/1k segments"
              "  (%zu edges)\n", tv * 1e3, tv * 1e3 / (segs.size() / 1000.0), edges);
#ifdef SURF2D_BENCH_HAVE_BOOST_POLYGON
  {
    constexpr double kBoostScale = 1024;
    std::vector<BSegment> bs;
    for (const Segment& s : segs)
      bs.push_back({{int(std::lround(s.a.x * kBoostScale)), int(std::lround(s.a.y * kBoostScale))},
                    {int(std::lround(s.b.x * kBoostScale)), int(std::lround(s.b.y * kBoostScale))}});
    std::size_t bedges = 0;
    const double tb = median_time([&] {
      boost::polygon::voronoi_diagram<double> vd;
      boost::polygon::construct_voronoi(bs.begin(), bs.end(), &vd);
      bedges = vd.num_edges() / 2;
    }, 3, 2.0);
    std::printf("  Boost.Polygon construct_voronoi (integer coords x%.0f):                      %8.2f ms  %6.2f ms/1k segments"
                "  (%zu edges)   ratio surf2d/Boost = %.2f\n",
                kBoostScale, tb * 1e3, tb * 1e3 / (segs.size() / 1000.0), bedges, tv / tb);
  }
#else
  std::printf("  (Boost.Polygon not found: no construct_voronoi baseline)\n");
#endif
  return 0;
}
