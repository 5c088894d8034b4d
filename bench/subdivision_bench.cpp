// surf2d_bench: one process, the same meshes, our refinement against
// OpenMesh's and CGAL's Catmull-Clark, plus ternary refinement, colour-only
// re-evaluation after an edit and rasterisation. Prints a table and the
// PASS/MISS verdict for each target of issues #2 and #14. See bench/README.md.
#include "core/heap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include <tbb/global_control.h>

#include "bench/harness.h"
#include "tests/meshes/meshes.h"
#include "bench/peers.h"

#if SURF2D_BENCH_HAVE_SUBDIVIDE
#include "core/color.h"
#include "halfedge/validate.h"
#include "subdivide/refine.h"
#include "subdivide/refiner.h"
#endif
#if SURF2D_BENCH_HAVE_GRADMESH
#include "gradmesh/rasterize.h"
#endif
#if SURF2D_BENCH_HAVE_EDITS
#include "edits/evaluator.h"
#endif

namespace surf2d::bench {
namespace {

const char* kUsage =
    "usage: surf2d_bench [--quick] [--budget SECONDS] [--no-peers] [--all-peers] [--big-only] [--only LIST]\n"
    "  --quick       one timed run per measurement (after a warm-up run)\n"
    "  --budget S    keep repeating a measurement until S seconds of timed work (default 1)\n"
    "  --no-peers    skip OpenMesh and CGAL\n"
    "  --all-peers   also time CGAL Polyhedron_3 on the 100k-quad grid (about 30 s)\n"
    "  --big-only    only the 316x316 grid for the refinement phases\n"
    "  --only LIST   comma-separated phases among cc,ternary,colour,edit,raster\n";

struct Config {
  Budget budget;
  bool peers = true;
  bool all_peers = false;
  bool big_only = false;
  std::string only;  ///< comma-separated phases to run (empty: all)
  bool runs(const std::string& phase) const {
    return only.empty() || ("," + only + ",").find("," + phase + ",") != std::string::npos;
  }
};

struct BenchMesh {
  std::string name;
  Mesh mesh;
};

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

// ---------------------------------------------------------------- table ----

struct Row {
  std::string mesh, impl;
  int threads = 1;
  std::int64_t faces_in = 0;
  Measurement m;
  std::string ratio;
  double rss_mib = 0;
};

void print_header(const char* title) {
  std::printf("\n== %s ==\n", title);
  std::printf("(thr 1 = threads = 1, serial; thr 2 = TBB limited to 2 threads; peers are single-threaded)\n");
  std::printf("%-14s %-38s %3s %8s %9s %10s %9s %9s %4s  %-26s %8s\n", "mesh", "implementation", "thr", "faces in",
              "faces out", "median ms", "min ms", "cpu ms", "runs", "ratio (other / this)", "peak RSS");
  std::fflush(stdout);
}

void print_row(const Row& r) {
  std::printf("%-14s %-38s %3d %8lld %9lld %10.2f %9.2f %9.2f %4d  %-26s %6.0fMB\n", r.mesh.c_str(),
              r.impl.c_str(), r.threads, static_cast<long long>(r.faces_in), static_cast<long long>(r.m.faces_out),
              1e3 * r.m.median_s, 1e3 * r.m.min_s, 1e3 * r.m.median_cpu_s, r.m.runs, r.ratio.c_str(), r.rss_mib);
  std::fflush(stdout);
}

/// Measures `once` with a fresh peak-RSS mark and returns the row (unprinted).
Row measure_row(const BenchMesh& bm, const std::string& impl, int threads, const std::function<Run()>& once,
                const Budget& budget) {
  reset_peak_rss();
  Row r;
  r.mesh = bm.name;
  r.impl = impl;
  r.threads = threads;
  r.faces_in = bm.mesh.num_faces();
  r.m = measure(once, budget);
  r.rss_mib = peak_rss_mib();
  return r;
}

// -------------------------------------------------------------- targets ----

struct Target {
  std::string what, measured, goal;
  std::optional<bool> pass;  // nullopt: not measured
  std::string by_cpu;        // the same figure from process CPU times (robust to other load)
};
std::vector<Target> g_targets;

// ------------------------------------------------------------- our side ----

#if SURF2D_BENCH_HAVE_SUBDIVIDE
/// Our refine() timed with `threads` threads (1: serial).
Row refine_row(const BenchMesh& bm, Scheme scheme, int levels, int threads, const Config& cfg) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  RefineOptions opt;
  opt.scheme = scheme;
  opt.levels = levels;
  opt.threads = threads;
  std::string impl = "surf2d refine " + to_string(scheme);
  return measure_row(
      bm, impl, threads,
      [&] {
        RefinedMesh out;
        Run r = timed([&] { out = refine(bm.mesh, opt); });
        r.faces_out = out.num_faces();
        r.vertices_out = out.num_vertices();
        return r;
      },
      cfg.budget);
}
#endif

// -------------------------------------------------------------- phases -----

using PeerFn = Run (*)(const Mesh&, int, std::vector<Vec2>*);

/// Fraction of the points of `a` that have a point of `b` within `tol`
/// (grid hash with cell `tol`, 3x3 neighbourhood).
double coincident_fraction(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double tol) {
  std::unordered_multimap<std::uint64_t, Vec2> grid;
  auto key = [&](long long i, long long j) {
    return static_cast<std::uint64_t>(i) * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(j);
  };
  grid.reserve(b.size());
  for (Vec2 p : b) grid.emplace(key(std::llround(p.x / tol), std::llround(p.y / tol)), p);
  size_t hits = 0;
  for (Vec2 p : a) {
    long long i = std::llround(p.x / tol), j = std::llround(p.y / tol);
    bool found = false;
    for (long long di = -1; di <= 1 && !found; ++di)
      for (long long dj = -1; dj <= 1 && !found; ++dj) {
        auto [lo, hi] = grid.equal_range(key(i + di, j + dj));
        for (auto it = lo; it != hi && !found; ++it) found = norm(it->second - p) <= tol;
      }
    hits += found;
  }
  return a.empty() ? 0.0 : static_cast<double>(hits) / a.size();
}

void catmull_clark_phase(const std::vector<BenchMesh>& meshes, const Config& cfg, std::vector<Row>& cc_rows) {
  print_header("Catmull-Clark, 3 levels (peers: xyz positions only; ours: xy + colour)");
  for (const BenchMesh& bm : meshes) {
    std::vector<Row> ours, peers;
#if SURF2D_BENCH_HAVE_SUBDIVIDE
    for (int threads : {1, 2}) ours.push_back(refine_row(bm, Scheme::CatmullClark, 3, threads, cfg));
#endif
    if (cfg.peers) {
      auto peer = [&](const char* name, PeerFn fn) {
        peers.push_back(measure_row(bm, name, 1, [&] { return fn(bm.mesh, 3, nullptr); }, cfg.budget));
      };
      peer("OpenMesh CatmullClarkT", &openmesh_catmull_clark);
#if SURF2D_BENCH_HAVE_CGAL
      peer("CGAL Surface_mesh", &cgal_surface_mesh_catmull_clark);
      if (cfg.all_peers || bm.mesh.num_faces() < 50000) peer("CGAL Polyhedron_3", &cgal_polyhedron_catmull_clark);
#endif
    }
    const Row* best = nullptr;
    for (const Row& p : peers)
      if (!best || p.m.median_s < best->m.median_s) best = &p;
    for (Row& p : peers) {
      if (&p != best) p.ratio = fmt("%.2fx", best->m.median_s / p.m.median_s) + " (best peer / this)";
      print_row(p);
    }
    for (Row& o : ours) {
      if (best) {
        double ratio = best->m.median_s / o.m.median_s;
        std::string peer_name = best->impl.substr(0, best->impl.find(" ("));
        o.ratio = fmt("%.1fx", ratio) + " vs " + peer_name;
        if (bm.mesh.num_faces() >= 90000)
          g_targets.push_back({"CC 3 levels, " + bm.name + ", " + std::to_string(o.threads) +
                                   " thr: best peer (1 thr) / ours",
                               fmt("%.1fx", ratio), o.threads == 1 ? ">= 10x" : "(info)",
                               o.threads == 1 ? std::optional<bool>(ratio >= 10.0) : std::nullopt,
                               fmt("%.1fx", best->m.median_cpu_s / o.m.median_cpu_s)});
      }
      // Issue 14's target: against CGAL's Surface_mesh in this run (the ratio
      // is robust to this machine's drifting speed), one thread.
      for (const Row& p : peers)
        if (p.impl == "CGAL Surface_mesh" && bm.mesh.num_faces() >= 90000 && o.threads == 1) {
          const double r = p.m.median_s / o.m.median_s;
          g_targets.push_back({"CC 3 levels, " + bm.name + ", 1 thr: CGAL Surface_mesh / ours, same run (issue 14)",
                               fmt("%.2fx", r), ">= 5x", std::optional<bool>(r >= 5.0),
                               fmt("%.2fx", p.m.median_cpu_s / o.m.median_cpu_s)});
        }
      print_row(o);
      if (best && o.m.faces_out != best->m.faces_out)
        std::printf("   !! face count differs from %s (%lld)\n", best->impl.c_str(),
                    static_cast<long long>(best->m.faces_out));
      cc_rows.push_back(o);
    }
#if SURF2D_BENCH_HAVE_SUBDIVIDE
    // Same computation? Share of our finest-level vertices that coincide with
    // a peer's vertex (tolerance 1e-9 of the mesh size), for both corner rules.
    if (cfg.peers && bm.mesh.num_faces() < 50000) {
      Box2 box;
      for (Vec2 p : bm.mesh.positions) box.add(p);
      double tol = 1e-9 * std::max(box.x1 - box.x0, box.y1 - box.y0);
      std::vector<std::pair<const char*, PeerFn>> check = {{"OpenMesh", &openmesh_catmull_clark}};
#if SURF2D_BENCH_HAVE_CGAL
      check.push_back({"CGAL", &cgal_surface_mesh_catmull_clark});
#endif
      std::string line = "   agreement (share of our level-3 vertices found in the peer's):";
      for (CornerRule rule : {CornerRule::Sharp, CornerRule::Smooth}) {
        RefineOptions ro;
        ro.scheme = Scheme::CatmullClark;
        ro.levels = 3;
        ro.corner_rule = rule;
        std::vector<Vec2> ours_p = refine(bm.mesh, ro).positions;
        for (auto [name, fn] : check) {
          std::vector<Vec2> peer_p;
          fn(bm.mesh, 3, &peer_p);
          const double share = coincident_fraction(ours_p, peer_p, tol);
          line += std::string(" ") + name + (rule == CornerRule::Sharp ? "/sharp-corners " : "/smooth-corners ") +
                  fmt("%.2f%%", 100.0 * share);
          if (rule == CornerRule::Smooth && std::string(name) == "CGAL")
            g_targets.push_back({"CC 3 levels, " + bm.name + ": our positions = CGAL's (smooth corners, 1e-9 of size)",
                                 fmt("%.4f%%", 100.0 * share), "100%", std::optional<bool>(share == 1.0), "-"});
        }
      }
      std::printf("%s\n", line.c_str());
    }
#endif
  }
#if !SURF2D_BENCH_HAVE_SUBDIVIDE
  std::printf("(surf2d_subdivide was not built: our rows are missing)\n");
  g_targets.push_back({"CC 3 levels, 100k quads, 1 thread: fastest peer / ours", "-", ">= 10x", std::nullopt});
#endif
}

void ternary_phase(const std::vector<BenchMesh>& meshes, const Config& cfg, const std::vector<Row>& cc_rows) {
#if SURF2D_BENCH_HAVE_SUBDIVIDE
  print_header("Ternary, 3 levels = ternary step + 2 Catmull-Clark steps (ours; xy + colour)");
  for (const BenchMesh& bm : meshes) {
    for (int threads : {1, 2}) {
      Row r = refine_row(bm, Scheme::Ternary, 3, threads, cfg);
      for (const Row& cc : cc_rows)
        if (cc.mesh == bm.name && cc.threads == threads)
          r.ratio = fmt("%.2fx", cc.m.median_s / r.m.median_s) + " (our CC / this)";
      print_row(r);
    }
  }
#else
  (void)meshes;
  (void)cfg;
  (void)cc_rows;
#endif
}

void color_phase(const std::vector<BenchMesh>& meshes, const Config& cfg) {
#if SURF2D_BENCH_HAVE_SUBDIVIDE
  print_header("Colour-only re-evaluation after an edit, Catmull-Clark 3 levels (ours; ratio = full refine / this)");
  for (const BenchMesh& bm : meshes) {
    for (int threads : {1, 2}) {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
      RefineOptions opt;
      opt.scheme = Scheme::CatmullClark;
      opt.levels = 3;
      opt.threads = threads;
      Row full = measure_row(
          bm, "refine() from scratch", threads,
          [&] {
            RefinedMesh out;
            Run r = timed([&] { out = refine(bm.mesh, opt); });
            r.faces_out = out.num_faces();
            return r;
          },
          cfg.budget);
      std::unique_ptr<Refiner> refiner;
      Row build = measure_row(
          bm, "Refiner build (topology + tables)", threads,
          [&] {
            refiner.reset();
            Run r = timed([&] { refiner = std::make_unique<Refiner>(bm.mesh, opt); });
            r.faces_out = refiner->num_faces(refiner->levels());
            return r;
          },
          cfg.budget);
      // The edit: one control vertex changes colour (cycling through a few
      // vertices and colours), then the colours of every level are
      // re-evaluated from level 0 through the cached tables.
      std::vector<double> colors = Refiner::control_colors(bm.mesh);
      int edit = 0;
      auto apply_edit = [&](std::vector<double>& buf) {
        int v = (edit * 7919) % bm.mesh.num_vertices();
        Color3 c{static_cast<float>((edit % 5) / 4.0), 0.5f, static_cast<float>(1.0 - (edit % 3) / 2.0)};
        auto w = srgb_to_working(c, bm.mesh.space);
        std::copy(w.begin(), w.end(), buf.begin() + 3 * v);
        ++edit;
      };
      Row recolor = measure_row(
          bm, "recolour all levels: evaluate_all", threads,
          [&] {
            std::vector<std::vector<double>> levels;
            Run r = timed([&] {
              apply_edit(colors);
              levels = refiner->evaluate_all(Channel::Color, colors, 3);
            });
            r.faces_out = refiner->num_faces(refiner->levels());
            r.vertices_out = static_cast<std::int64_t>(levels.back().size() / 3);
            return r;
          },
          cfg.budget);
      Row finest = measure_row(
          bm, "recolour finest level: evaluate", threads,
          [&] {
            std::vector<double> last;
            Run r = timed([&] {
              apply_edit(colors);
              last = refiner->evaluate(Channel::Color, colors, 3, refiner->levels());
            });
            r.faces_out = refiner->num_faces(refiner->levels());
            return r;
          },
          cfg.budget);
      // The same through Refiner::apply() into buffers kept between edits (how
      // an editor holds the levels): no allocation in the timed part.
      std::vector<std::vector<double>> bufs(refiner->levels() + 1);
      bufs[0] = colors;
      for (int k = 1; k <= refiner->levels(); ++k) bufs[k].assign(3 * static_cast<size_t>(refiner->num_vertices(k)), 0.0);
      Row reuse = measure_row(
          bm, "recolour all levels: apply, own bufs", threads,
          [&] {
            Run r = timed([&] {
              apply_edit(bufs[0]);
              for (int k = 0; k < refiner->levels(); ++k) refiner->apply(k, Channel::Color, bufs[k], bufs[k + 1], 3);
            });
            r.faces_out = refiner->num_faces(refiner->levels());
            return r;
          },
          cfg.budget);
      print_row(full);
      build.ratio = fmt("%.2fx", full.m.median_s / build.m.median_s);
      print_row(build);
      double ratio = full.m.median_s / recolor.m.median_s;
      recolor.ratio = fmt("%.1fx", ratio);
      print_row(recolor);
      finest.ratio = fmt("%.1fx", full.m.median_s / finest.m.median_s);
      print_row(finest);
      double reuse_ratio = full.m.median_s / reuse.m.median_s;
      reuse.ratio = fmt("%.1fx", reuse_ratio);
      print_row(reuse);
      if (bm.mesh.num_faces() >= 90000) {
        g_targets.push_back({"recolour all levels (apply, own buffers), " + bm.name + ", " +
                                 std::to_string(threads) + " thr: refine / re-eval",
                             fmt("%.1fx", reuse_ratio), threads == 1 ? ">= 5x" : "(info)",
                             threads == 1 ? std::optional<bool>(reuse_ratio >= 5.0) : std::nullopt,
                             fmt("%.1fx", full.m.median_cpu_s / reuse.m.median_cpu_s)});
        g_targets.push_back({"recolour all levels (evaluate_all), " + bm.name + ", " + std::to_string(threads) +
                                 " thr: refine / re-eval",
                             fmt("%.1fx", ratio), "(info)", std::nullopt,
                             fmt("%.1fx", full.m.median_cpu_s / recolor.m.median_cpu_s)});
      }
    }
  }
#else
  (void)meshes;
  (void)cfg;
  std::printf("\n(surf2d_subdivide was not built: no colour re-evaluation figures)\n");
  g_targets.push_back({"colour-only re-eval vs full refine", "-", ">= 5x", std::nullopt});
#endif
}

void edit_phase(const Config& cfg) {
#if SURF2D_BENCH_HAVE_EDITS
  print_header("Local update after one edit, 10k-face grid, ternary 3 levels, limit on (ratio = full / this)");
  const BenchMesh bm{"grid 100x100", test::jittered_grid(100, 100, 1000.0, 1000.0, 1)};
  for (int threads : {1, 2}) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
    RefineOptions opt;
    opt.scheme = Scheme::Ternary;
    opt.levels = 3;
    opt.limit = true;
    opt.threads = threads;
    // Full: a fresh EditEvaluator (refinement of every level plus the limit).
    std::unique_ptr<EditEvaluator> eval;
    Row full = measure_row(
        bm, "full: EditEvaluator construction", threads,
        [&] {
          eval.reset();
          Run r = timed([&] { eval = std::make_unique<EditEvaluator>(bm.mesh, Edits{}, opt); });
          r.faces_out = eval->topology(3).num_faces();
          return r;
        },
        cfg.budget);
    const Refiner refiner(bm.mesh, opt);
    // The previous behaviour: whole levels from the edited one on, then the
    // whole limit (what EditEvaluator did before local updates).
    std::vector<std::vector<double>> bufs(4);
    for (int k = 0; k <= 3; ++k) bufs[k].assign(3 * static_cast<size_t>(refiner.num_vertices(k)), 0.0);
    bufs[0] = Refiner::control_colors(bm.mesh);
    for (int k = 0; k < 3; ++k) refiner.apply(k, Channel::Color, bufs[k], bufs[k + 1], 3);
    std::vector<double> lim(bufs[3].size());
    Row whole = measure_row(
        bm, "before: whole levels 2..3 + limit", threads,
        [&] {
          Run r = timed([&] {
            bufs[2][3 * 1234] += 1.0;
            refiner.apply(2, Channel::Color, bufs[2], bufs[3], 3);
            refiner.limit(3, Channel::Color, bufs[3], lim, 3);
          });
          r.faces_out = refiner.num_faces(3);
          return r;
        },
        cfg.budget);
    // Local updates (each includes the limit pass; color_edit() is timed too).
    const int v2 = eval->topology(2).num_vertices / 2 + 17;
    int turn = 0;
    Row color = measure_row(
        bm, "local: level-2 colour edit", threads,
        [&] {
          const Color3 c{turn % 2 ? 0.9f : 0.1f, 0.4f, 0.6f};
          ++turn;
          Run r = timed([&] { eval->set_edit(2, v2, color_edit(*eval, 2, v2, c, ColorEditMode::Offset)); });
          r.faces_out = eval->last_update().limit_colors_recomputed;  // limit values recomputed
          return r;
        },
        cfg.budget);
    const int v0 = 101 * 50 + 50;
    Row move = measure_row(
        bm, "local: level-0 move", threads,
        [&] {
          VertexEdit e;
          e.move = {turn % 2 ? 1.0 : -1.0, 0.5};
          ++turn;
          Run r = timed([&] { eval->set_edit(0, v0, e); });
          r.faces_out = eval->last_update().limit_positions_recomputed;
          return r;
        },
        cfg.budget);
    const int a = 101 * 40 + 40, b = a + 1;
    Row weight = measure_row(
        bm, "local: weight change", threads,
        [&] {
          const double d = clamp_weight(eval->control(), a, b, turn % 2 ? 0.3 : 0.9);
          ++turn;
          Run r = timed([&] { eval->set_weight(a, b, d); });
          r.faces_out = eval->last_update().limit_positions_recomputed + eval->last_update().limit_colors_recomputed;
          return r;
        },
        cfg.budget);
    print_row(full);
    whole.ratio = fmt("%.1fx", full.m.median_s / whole.m.median_s);
    print_row(whole);
    for (Row* r : {&color, &move, &weight}) {
      r->ratio = fmt("%.0fx", full.m.median_s / r->m.median_s) + fmt(" (before/this %.0fx)", whole.m.median_s / r->m.median_s);
      print_row(*r);
    }
    g_targets.push_back({"level-2 colour edit, 10k faces, ternary 3 + limit, " + std::to_string(threads) +
                             " thr: local update ms",
                         fmt("%.2f ms", 1e3 * color.m.median_s), "< 16 ms",
                         std::optional<bool>(color.m.median_s < 0.016),
                         fmt("%.2f ms", 1e3 * color.m.median_cpu_s)});
    g_targets.push_back({"level-2 colour edit, 10k faces, " + std::to_string(threads) + " thr: full / local",
                         fmt("%.0fx", full.m.median_s / color.m.median_s), "(info)", std::nullopt,
                         fmt("%.0fx", full.m.median_cpu_s / color.m.median_cpu_s)});
  }
  std::printf("(faces out = limit values the update recomputed; full rows: faces of level 3)\n");
#else
  (void)cfg;
  std::printf("\n(surf2d_edits was not built: no edit-update figures)\n");
#endif
}

void raster_phase(const Config& cfg) {
#if SURF2D_BENCH_HAVE_GRADMESH
  print_header("Rasterisation of a refined mesh (time of rasterize() only; ratio = ns per pixel)");
  struct Size {
    int w, h;
  };
  for (Size s : {Size{1920, 1080}, Size{4096, 4096}}) {
    // A jittered grid with ~30 px cells covering the whole image (one cell of
    // margin), ternary-refined 3 levels: refined edges of ~2.5 px.
    int nx = s.w / 30 + 2, ny = s.h / 30 + 2;
    double cx = static_cast<double>(s.w) / (s.w / 30), cy = static_cast<double>(s.h) / (s.h / 30);
    BenchMesh bm{std::to_string(s.w) + "x" + std::to_string(s.h),
                 test::jittered_grid(nx, ny, nx * cx, ny * cy, 10 + s.w)};
    for (Vec2& p : bm.mesh.positions) p = p - Vec2{cx, cy};
    validate(bm.mesh, bm.name);
    RefineOptions ro;
    ro.scheme = Scheme::Ternary;
    ro.levels = 3;
    RefinedMesh refined = refine(bm.mesh, ro);
    for (int threads : {1, 2}) {
      RasterOptions opt;
      opt.view = View{0, 0, static_cast<double>(s.w), static_cast<double>(s.h)};
      opt.width = s.w;
      opt.height = s.h;
      opt.threads = threads;
      opt.threads = threads == 1 ? 0 : threads;
      Row r = measure_row(
          bm, "surf2d rasterize", threads,
          [&] {
            Image img;
            Run run = timed([&] { img = rasterize(refined, opt); });
            run.faces_out = refined.num_faces();
            return run;
          },
          cfg.budget);
      r.faces_in = refined.num_faces();
      double ns_per_px = 1e9 * r.m.median_s / (static_cast<double>(s.w) * s.h);
      r.ratio = fmt("%.2f ns/pixel", ns_per_px);
      print_row(r);
      if (threads == 2)
        g_targets.push_back({"rasterise " + bm.name + ", 2 threads", fmt("%.2f ns/px", ns_per_px),
                             s.w == 1920 ? "< 5 ns/px" : "(info)",
                             s.w == 1920 ? std::optional<bool>(ns_per_px < 5.0) : std::nullopt,
                             fmt("%.2f ns/px", 1e9 * r.m.median_cpu_s / (static_cast<double>(s.w) * s.h))});
    }
  }
  std::printf("(faces in = faces of the refined mesh that is rasterised)\n");
#else
  (void)cfg;
  std::printf("\n(surf2d_gradmesh was not built: no rasterisation figures)\n");
  g_targets.push_back({"rasterise 1920x1080, 2 threads", "-", "< 5 ns/px", std::nullopt});
#endif
}

}  // namespace

int bench_main(int argc, char** argv) {
  Config cfg;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--quick") {
      cfg.budget = Budget{1, 1, 0.0};
    } else if (a == "--budget" && i + 1 < argc) {
      cfg.budget.budget_s = std::atof(argv[++i]);
    } else if (a == "--no-peers") {
      cfg.peers = false;
    } else if (a == "--all-peers") {
      cfg.all_peers = true;
    } else if (a == "--only" && i + 1 < argc) {
      cfg.only = argv[++i];
      for (size_t b = 0; b <= cfg.only.size();) {
        size_t e = std::min(cfg.only.find(',', b), cfg.only.size());
        std::string phase = cfg.only.substr(b, e - b);
        if (phase != "cc" && phase != "ternary" && phase != "colour" && phase != "edit" && phase != "raster") {
          std::fprintf(stderr, "surf2d_bench: error: unknown phase '%s' in --only\n%s", phase.c_str(), kUsage);
          return 2;
        }
        b = e + 1;
      }
    } else if (a == "--big-only") {
      cfg.big_only = true;
    } else if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else {
      std::fprintf(stderr, "surf2d_bench: error: unknown argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }

  std::vector<BenchMesh> meshes;
  if (!cfg.big_only) meshes.push_back({"grid 100x100", test::jittered_grid(100, 100, 1000.0, 1000.0, 1)});
  meshes.push_back({"grid 316x316", test::jittered_grid(316, 316, 1000.0, 1000.0, 2)});
  if (!cfg.big_only) meshes.push_back({"irregular", test::irregular_mesh(100, 1000.0, 3)});

  std::printf("surf2d_bench: median of N timed runs after one warm-up (N >= %d, more until %.1f s, at most %d); "
              "%u hardware threads\n",
              cfg.budget.min_runs, cfg.budget.budget_s, cfg.budget.max_runs, std::thread::hardware_concurrency());
#if SURF2D_BENCH_HAVE_SUBDIVIDE
  // The generated meshes must be valid input (validate() throws otherwise).
  for (BenchMesh& bm : meshes) {
    Warnings warnings;
    validate(bm.mesh, bm.name, &warnings);
    for (const std::string& w : warnings) std::printf("warning: %s: %s\n", bm.name.c_str(), w.c_str());
  }
#endif
  std::printf("load average at start: %s (other processes share the cores: compare min and median)\n",
              load_average().c_str());
  std::printf("\n== Meshes (jitter +-0.2 cell, fixed seeds) ==\n");
  for (const BenchMesh& bm : meshes)
    std::printf("%-14s %7d vertices %7d faces  (%s)\n", bm.name.c_str(), bm.mesh.num_vertices(), bm.mesh.num_faces(),
                test::face_size_summary(bm.mesh).c_str());

  std::vector<Row> cc_rows;
  if (cfg.runs("cc")) catmull_clark_phase(meshes, cfg, cc_rows);
  if (cfg.runs("ternary")) ternary_phase(meshes, cfg, cc_rows);
  if (cfg.runs("colour")) color_phase(meshes, cfg);
  if (cfg.runs("edit")) edit_phase(cfg);
  if (cfg.runs("raster")) raster_phase(cfg);

  std::printf("\n== Targets (verdict from wall-clock medians; 'by cpu' = the same ratio from process CPU time,\n"
              "   which other load on the machine does not inflate; for 2 threads it sums both threads) ==\n");
  std::printf("%-80s %13s  %-10s %-6s %s\n", "target", "measured", "goal", "result", "by cpu");
  for (const Target& t : g_targets)
    std::printf("%-80s %13s  %-10s %-6s %s\n", t.what.c_str(), t.measured.c_str(), t.goal.c_str(),
                !t.pass ? "-" : *t.pass ? "PASS" : "MISS", t.by_cpu.c_str());
  std::printf("\nload average at end: %s\n", load_average().c_str());
  return 0;
}

}  // namespace surf2d::bench

int main(int argc, char** argv) {
  // Keep freed memory in the heap (glibc otherwise returns every block above
  // its dynamic mmap threshold, 128 KiB at start, to the kernel on free()):
  // without this, the phases measured first paid for fresh, zero-filled
  // pages on every run and later ones did not (glibc raises the threshold
  // after freeing big blocks), which made the 100x100 grid 2.5x slower by CPU
  // than the irregular mesh of the same output size (issue 14).
  surf2d::keep_freed_memory(surf2d::kKeepFreedMemoryCommand);  // (as the surf2d command does)
  try {
    return surf2d::bench::bench_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "surf2d_bench: error: %s\n", e.what());
    return 1;
  }
}
