// surf2d_bench_render: rendering whose cost follows the pixels (issue 14).
// In one run, on one machine:
//  1. end to end (render_png(): render + PNG encoding) of examples/flower at 4096x4096
//     and 1920x1080: adaptive (the default) against uniform refinement to the
//     automatic level, with peak RSS and the PSNR between the two;
//  2. a 16x16-patch mesh at 1920x1080: our adaptive render() against Cairo's
//     mesh pattern painting the same Bezier patches (corner colours), per
//     pixel;
//  3. the PNG encoders on the 4096x4096 picture: ours (libdeflate, Up filter)
//     at levels 1, 6, 9 against libpng with zlib's default (what surf2d used
//     before), time and size.
// Prints PASS/MISS for the targets of issue 14 (see bench/README.md).
#include <cairo.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "bench/harness.h"
#include "core/progress.h"
#include "edits/mesh_file.h"
#include "gradmesh/png.h"
#include "gradmesh/render.h"
#include "subdivide/patches.h"
#include "subdivide/refiner.h"
#include "subdivide/tessellate.h"
#include "tests/meshes/meshes.h"

namespace surf2d::bench {
namespace {

struct Target {
  std::string what, measured, goal;
  std::optional<bool> pass;
};
std::vector<Target> g_targets;

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

double psnr(const Image& a, const Image& b) {
  if (a.pixels.size() != b.pixels.size() || a.pixels.empty()) return 0;
  double se = 0;
  for (size_t i = 0; i < a.pixels.size(); i += 4)
    for (int k = 0; k < 4; ++k) {
      const double x = k == 3 ? a.pixels[i + 3] : a.pixels[i + k] * a.pixels[i + 3];
      const double y = k == 3 ? b.pixels[i + 3] : b.pixels[i + k] * b.pixels[i + 3];
      se += (255 * (x - y)) * (255 * (x - y));
    }
  return se == 0 ? INFINITY : 10 * std::log10(255.0 * 255.0 / (se / a.pixels.size()));
}

Budget g_budget{1, 5, 2.0};

void end_to_end(const MeshWithEdits& file, const std::string& name, int w, int h) {
  std::printf("\n== %s at %dx%d: render_png() (default threads; what `surf2d render` runs) ==\n", name.c_str(), w, h);
  std::printf("%-28s %10s %10s %10s %5s %10s\n", "path", "median ms", "min ms", "cpu ms", "runs", "peak RSS");
  Image images[2];
  double median[2] = {0, 0}, peak[2] = {0, 0};
  for (int mode = 0; mode < 2; ++mode) {
    RenderOptions o;
    o.width = w, o.height = h;
    o.view = default_view(file.mesh);
    o.adaptive = mode == 0;
    reset_peak_rss();
    const Measurement m = measure(
        [&] {
          return timed([&] {
            const std::vector<unsigned char> png = render_png(file.mesh, file.edits, o);  // what `surf2d render` does
            if (png.size() < 8) std::printf("?");
          });
        },
        g_budget);
    peak[mode] = peak_rss_mib();
    images[mode] = render(file.mesh, file.edits, o);  // (for the PSNR, untimed)
    median[mode] = m.median_s;
    std::printf("%-28s %10.1f %10.1f %10.1f %5d %8.0fMB\n",
                mode == 0 ? "adaptive (default)" : ("uniform, " + std::to_string(plan_render(file.mesh, o).levels) +
                                                    " levels")
                                                       .c_str(),
                1e3 * m.median_s, 1e3 * m.min_s, 1e3 * m.median_cpu_s, m.runs, peak[mode]);
  }
  std::printf("uniform / adaptive: %.1fx time; PSNR adaptive vs uniform %.1f dB (premultiplied RGBA)\n",
              median[1] / median[0], psnr(images[0], images[1]));
  const bool big = w == 4096;
  const double goal_s = big ? 1.0 : 0.150;
  g_targets.push_back({name + " " + std::to_string(w) + "x" + std::to_string(h) + " end to end",
                       fmt("%.0f ms", 1e3 * median[0]), big ? "<= 1 s" : "<= 150 ms", median[0] <= goal_s});
  if (big)
    g_targets.push_back({name + " 4096x4096 peak RSS (process, incl. mesh + image)", fmt("%.0f MB", peak[0]),
                         "<= 300 MB", peak[0] <= 300});
  g_targets.push_back({name + " " + std::to_string(w) + "x" + std::to_string(h) + ": uniform / adaptive",
                       fmt("%.1fx", median[1] / median[0]), "(info)", std::nullopt});
  if (!big) {  // the binary scheme (adaptive since session 6) against its uniform refinement
    RenderOptions o;
    o.width = w, o.height = h;
    o.view = default_view(file.mesh);
    o.refine.scheme = Scheme::Binary;
    Edits e = file.edits;
    e.scheme = Scheme::Binary;
    const Image a = render(file.mesh, e, o);
    o.adaptive = false;
    const Image u = render(file.mesh, e, o);
    const double db = psnr(a, u);
    g_targets.push_back({name + " " + std::to_string(w) + "x" + std::to_string(h) +
                             ": binary adaptive vs uniform (" + std::to_string(plan_render(file.mesh, e, o).levels) +
                             " levels), PSNR",
                         fmt("%.1f dB", db), ">= 50 dB", db >= 50});
  }
}

// Cairo's mesh pattern painting Bezier patches (xy of the 16 points, corner
// colours in sRGB) into a w x h ARGB32 surface.
// Returns the wall-clock seconds of cairo_paint(); *cpu gets its process CPU seconds.
double cairo_paint(const BezierPatches& p, const std::vector<std::array<double, 3>>& corner_rgb, int w, int h,
                   double scale, double* cpu) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  cairo_t* cr = cairo_create(surface);
  cairo_pattern_t* mesh = cairo_pattern_create_mesh();
  static constexpr int cr_[4] = {0, 0, 3, 3}, cc_[4] = {0, 3, 3, 0};
  for (int f = 0; f < p.num_faces(); ++f) {
    auto pt = [&](int r, int c) {
      const double* x = p.point(f, r, c);
      return std::array<double, 2>{x[0] * scale, x[1] * scale};
    };
    cairo_mesh_pattern_begin_patch(mesh);
    auto a = pt(0, 0);
    cairo_mesh_pattern_move_to(mesh, a[0], a[1]);
    // Boundary: row 0 left to right, column 3 down, row 3 right to left, column 0 up.
    const int path[4][3][2] = {{{0, 1}, {0, 2}, {0, 3}}, {{1, 3}, {2, 3}, {3, 3}}, {{3, 2}, {3, 1}, {3, 0}},
                               {{2, 0}, {1, 0}, {0, 0}}};
    for (const auto& side : path) {
      const auto b = pt(side[0][0], side[0][1]), c = pt(side[1][0], side[1][1]), d = pt(side[2][0], side[2][1]);
      cairo_mesh_pattern_curve_to(mesh, b[0], b[1], c[0], c[1], d[0], d[1]);
    }
    const int inner[4][2] = {{1, 1}, {1, 2}, {2, 2}, {2, 1}};
    for (int k = 0; k < 4; ++k) {
      const auto q = pt(inner[k][0], inner[k][1]);
      cairo_mesh_pattern_set_control_point(mesh, k, q[0], q[1]);
      const auto& c = corner_rgb[4 * f + k];
      (void)cr_, (void)cc_;
      cairo_mesh_pattern_set_corner_color_rgb(mesh, k, c[0], c[1], c[2]);
    }
    cairo_mesh_pattern_end_patch(mesh);
  }
  cairo_set_source(cr, mesh);
  const double t0 = now_seconds(), c0 = cpu_seconds();
  cairo_paint(cr);
  cairo_surface_flush(surface);
  const double t = now_seconds() - t0;
  *cpu = cpu_seconds() - c0;
  cairo_pattern_destroy(mesh);
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  return t;
}

// Records when each progress stage begins (render()'s phases: refining,
// tessellating, rasterising, ...), for a breakdown of one run.
class StageClock : public ProgressSink {
 public:
  void begin(const std::string& what, long long) override { marks.push_back({what, now_seconds()}); }
  void update(long long) override {}
  std::vector<std::pair<std::string, double>> marks;
};

// One extra run of `fn` with the stage clock: the time from each stage's
// start to the next one's (the last to the end of `fn`).
template <class Fn>
void print_stages(const Fn& fn) {
  StageClock clock;
  ProgressSink* previous = set_progress_sink(&clock);
  const double t0 = now_seconds();
  fn();
  const double t1 = now_seconds();
  set_progress_sink(previous);
  std::printf("  one run by stage:");
  if (!clock.marks.empty()) std::printf(" start %.1f ms;", 1e3 * (clock.marks[0].second - t0));
  for (size_t i = 0; i < clock.marks.size(); ++i) {
    const double end = i + 1 < clock.marks.size() ? clock.marks[i + 1].second : t1;
    std::printf(" %s %.1f ms;", clock.marks[i].first.c_str(), 1e3 * (end - clock.marks[i].second));
  }
  std::printf(" total %.1f ms\n", 1e3 * (t1 - t0));
}

// The flower's adaptive render by stage (serial and default threads) with
// the tessellation's statistics: where the time goes.
void flower_stages(const MeshWithEdits& file, int w, int h) {
  std::printf("\n== flower at %dx%d by stage (one run each) ==\n", w, h);
  for (int threads : {1, 0}) {
    RenderOptions o;
    o.width = w, o.height = h;
    o.view = default_view(file.mesh);
    o.refine.threads = threads;
    std::printf("threads %d:\n", threads);
    const double c0 = cpu_seconds();
    print_stages([&] {
      const std::vector<unsigned char> png = render_png(file.mesh, file.edits, o);
      if (png.size() < 8) std::printf("?");
    });
    std::printf("  cpu %.1f ms (render_png)\n", 1e3 * (cpu_seconds() - c0));
  }
  // The tessellation alone, with its statistics.
  RenderOptions o;
  o.width = w, o.height = h;
  o.view = default_view(file.mesh);
  const RenderPlan plan = plan_render(file.mesh, file.edits, o);
  RefineOptions ro = o.refine;
  ro.levels = plan.levels;
  ro.limit = false;
  Refiner r(file.mesh, ro);
  const Level& L = r.level_with_adjacency(plan.levels);
  const std::vector<double> xy = r.evaluate(Channel::Position, Refiner::control_positions(file.mesh), 2, plan.levels);
  const std::vector<double> rgb = r.evaluate(Channel::Color, Refiner::control_colors(file.mesh), 3, plan.levels);
  std::vector<double> v5;
  for (int i = 0; i < L.num_vertices; ++i)
    v5.insert(v5.end(), {xy[2 * i], xy[2 * i + 1], rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]});
  TessellateOptions to = tessellate_options(plan, o);
  to.threads = 1;
  LimitTessellation t;
  const int repeat = std::getenv("SURF2D_BENCH_TESS_REPEAT") ? std::atoi(std::getenv("SURF2D_BENCH_TESS_REPEAT")) : 1;
  const double t0 = now_seconds(), c0 = cpu_seconds();
  for (int k = 0; k < std::max(1, repeat); ++k) t = tessellate_limit(L, v5.data(), 5, to);
  const double t1 = (now_seconds() - t0) / std::max(1, repeat) + t0, c1 = (cpu_seconds() - c0) / std::max(1, repeat) + c0;
  std::printf("tessellate_limit (1 thread): %.1f ms wall, %.1f ms cpu; level %d: %d faces (%d exact, %d refined), "
              "deepest %d, max rate %d, %lld local faces, %lld approximated; out %d vertices, %d faces\n",
              1e3 * (t1 - t0), 1e3 * (c1 - c0), plan.levels, L.num_faces(), t.exact_faces, t.refined_faces, t.deepest,
              t.max_rate, t.local_faces, t.approximated, t.num_vertices(), t.num_faces());
  if (std::getenv("SURF2D_BENCH_BINDS")) {  // which tolerance sets the rates
    auto count = [&](const char* what, TessellateOptions t2) {
      const std::vector<GridRate> rates = tessellation_rates(L, v5.data(), 5, t2);
      int hist[16] = {};
      for (const GridRate& k : rates) ++hist[std::min(k.max(), 15)];
      std::printf("  %-28s %8lld vertices; rates", what, tessellation_vertices(L, rates));
      for (int k = 0; k < 16; ++k)
        if (hist[k]) std::printf(" %d: %d;", k, hist[k]);
      std::printf("\n");
    };
    count("all", to);
    TessellateOptions t2 = to;
    t2.value_tolerance = 1e9;
    count("positions only", t2);
    t2.boundary_tolerance = 1e9;
    count("interior positions only", t2);
    t2 = to;
    t2.position_tolerance = t2.boundary_tolerance = 1e9;
    count("colour only", t2);
    t2.value_tolerance *= 4;
    count("colour only, 4x tolerance", t2);
    t2 = to;
    t2.value_tolerance *= 4;
    count("all, colour 4x", t2);
    t2.value_tolerance = to.value_tolerance * 2;
    count("all, colour 2x", t2);
  }
  if (std::getenv("SURF2D_BENCH_SPACING"))
    for (double ms : {0.5, 1.0, 2.0, 3.0, 4.0, 8.0}) {
      TessellateOptions t2 = to;
      t2.min_spacing = ms;
      const std::vector<GridRate> rates = tessellation_rates(L, v5.data(), 5, t2);
      std::printf("  min_spacing %.1f px: %lld vertices\n", ms, tessellation_vertices(L, rates));
    }
}

// The 16x16-patch mesh (a jittered Catmull-Clark control grid, sRGB colours)
// stretched to 16 x 9 units, and its render options at 1920x1080.
Mesh patch_grid() {
  Mesh m = test::smooth_grid(16, 16.0, 7);
  m.space = ColorSpace::SRGB;
  for (Vec2& p : m.positions) p.y *= 9.0 / 16.0;
  return m;
}
RenderOptions patch_grid_options() {
  RenderOptions o;
  o.refine.scheme = Scheme::CatmullClark;
  o.view = View{0, 0, 16, 9};
  o.width = 1920, o.height = 1080;
  return o;
}

void patches_vs_cairo() {
  const int w = 1920, h = 1080;
  std::printf("\n== 16x16-patch mesh (catmull-clark control grid) at %dx%d: ours vs Cairo mesh pattern ==\n", w, h);
  const Mesh m = patch_grid();
  const RenderOptions o = patch_grid_options();
  Image ours;
  const Measurement mo = measure([&] { return timed([&] { ours = render(m, o); }); }, Budget{3, 11, 1.0});
  // render_into(): the caller's image is kept between renders (a viewer, a
  // batch), as Cairo's surface below is made before its timed paint; render()
  // maps and clears a fresh 33 MB float image on every call.
  Image reused;
  const Measurement mi =
      measure([&] { return timed([&] { render_into(m, Edits{}, o, reused); }); }, Budget{3, 11, 1.0});
  if (!(reused.pixels == ours.pixels)) {
    std::fprintf(stderr, "surf2d_bench_render: render_into() and render() differ\n");
    std::exit(1);
  }
  // The same limit surface as Bezier patches of level 1 (16 x 16 x 4 patches).
  RefineOptions ro;
  ro.scheme = Scheme::CatmullClark;
  ro.levels = 1;
  Refiner r(m, ro);
  const Level& L = r.level_with_adjacency(1);
  std::vector<double> xy = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, 1);
  std::vector<double> rgb = r.evaluate(Channel::Color, Refiner::control_colors(m), 3, 1);
  std::vector<double> v5;
  for (int i = 0; i < L.num_vertices; ++i)
    v5.insert(v5.end(), {xy[2 * i], xy[2 * i + 1], rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]});
  const BezierPatches p = build_patches(L, ro.corner_rule, v5.data(), 5, 5);
  std::vector<std::array<double, 3>> corners;
  static constexpr int kr[4] = {0, 0, 3, 3}, kc[4] = {0, 3, 3, 0};
  for (int f = 0; f < p.num_faces(); ++f)
    for (int k = 0; k < 4; ++k) {
      const double* x = p.point(f, kr[k], kc[k]);
      corners.push_back({x[2], x[3], x[4]});
    }
  std::vector<double> tc, cc;
  for (int k = 0; k < 5; ++k) {
    double cpu = 0;
    tc.push_back(cairo_paint(p, corners, w, h, w / 16.0, &cpu));
    cc.push_back(cpu);
  }
  const double cairo_s = median_of(tc), cairo_cpu = median_of(cc);
  const double px = static_cast<double>(w) * h;
  std::printf("ours  render() adaptive (tessellate + rasterise): %8.1f ms median, %6.2f ns/px (%d runs)\n",
              1e3 * mo.median_s, 1e9 * mo.median_s / px, mo.runs);
  std::printf("ours  render_into() (the same, image reused):     %8.1f ms median, %6.2f ns/px (%d runs; cpu %.1f ms)\n",
              1e3 * mi.median_s, 1e9 * mi.median_s / px, mi.runs, 1e3 * mi.median_cpu_s);
  print_stages([&] { ours = render(m, o); });
  std::printf("Cairo mesh pattern, %d patches, cairo_paint():  %8.1f ms median, %6.2f ns/px (5 runs)\n",
              p.num_faces(), 1e3 * cairo_s, 1e9 * cairo_s / px);
  std::printf("Cairo / ours: %.2fx per pixel (wall); by CPU time (all threads): ours %.1f ms, Cairo %.1f ms, %.2fx\n",
              cairo_s / mi.median_s, 1e3 * mi.median_cpu_s, 1e3 * cairo_cpu, cairo_cpu / mi.median_cpu_s);
  std::printf("Cairo / ours with render() (a fresh image each call): %.2fx wall, %.2fx CPU\n", cairo_s / mo.median_s,
              cairo_cpu / mo.median_cpu_s);
  g_targets.push_back({"16x16 patches 1920x1080: ours ns/px (render_into(), default threads)",
                       fmt("%.2f ns/px", 1e9 * mi.median_s / px), "<= 5 ns/px", 1e9 * mi.median_s / px <= 5});
  g_targets.push_back({"16x16 patches 1920x1080: Cairo mesh pattern / ours, same run",
                       fmt("%.2fx", cairo_s / mi.median_s), ">= 5x", cairo_s / mi.median_s >= 5});
  g_targets.push_back({"16x16 patches 1920x1080: Cairo / ours by CPU time (load-independent)",
                       fmt("%.2fx", cairo_cpu / mi.median_cpu_s), "(info)", std::nullopt});
  g_targets.push_back({"16x16 patches 1920x1080: ours ns/px with render() (fresh image)",
                       fmt("%.2f ns/px", 1e9 * mo.median_s / px), "(info)", std::nullopt});
  g_targets.push_back({"16x16 patches 1920x1080: Cairo / ours with render() (fresh image)",
                       fmt("%.2fx", cairo_s / mo.median_s), "(info)", std::nullopt});
  {  // the picture against uniform refinement to the automatic level (untimed)
    RenderOptions u = o;
    u.adaptive = false;
    const double db = psnr(ours, render(m, u));
    g_targets.push_back({"16x16 patches 1920x1080: adaptive vs uniform (" + std::to_string(plan_render(m, u).levels) +
                             " levels), PSNR",
                         fmt("%.1f dB", db), ">= 50 dB", db >= 50});
  }
}

// libpng with zlib's default level and libpng's adaptive filters (the encoder
// surf2d used before libdeflate).
std::vector<unsigned char> libpng_default(const Image& img) {
  std::vector<unsigned char> raw(img.pixels.size()), out;
  for (size_t i = 0; i < raw.size(); ++i) raw[i] = to_u8(img.pixels[i]);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return {};
  }
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep d, png_size_t n) {
        auto* o = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(p));
        o->insert(o->end(), d, d + n);
      },
      nullptr);
  png_set_IHDR(png, info, img.width, img.height, 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int r = 0; r < img.height; ++r) png_write_row(png, raw.data() + static_cast<size_t>(r) * img.width * 4);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return out;
}

void encoders(const Image& img) {
  std::printf("\n== PNG encoding of the %dx%d picture (8 bit RGBA) ==\n", img.width, img.height);
  std::printf("%-44s %10s %10s %10s\n", "encoder", "median ms", "cpu ms", "size MB");
  double libpng_s = 0;
  {
    std::vector<unsigned char> bytes;
    const Measurement m = measure([&] { return timed([&] { bytes = libpng_default(img); }); }, Budget{1, 3, 1.0});
    libpng_s = m.median_s;
    std::printf("%-44s %10.1f %10.1f %10.2f\n", "libpng, zlib level 6, adaptive filters (before)", 1e3 * m.median_s,
                1e3 * m.median_cpu_s, bytes.size() / 1e6);
  }
  for (int level : {1, 6, 9}) {
    std::vector<unsigned char> bytes;
    const Measurement m = measure([&] { return timed([&] { bytes = encode_png(img, 8, level); }); }, Budget{1, 3, 1.0});
    std::printf("%-44s %10.1f %10.1f %10.2f\n", ("surf2d encode_png, libdeflate " + std::to_string(level) + ", Up").c_str(),
                1e3 * m.median_s, 1e3 * m.median_cpu_s, bytes.size() / 1e6);
    if (level == kDefaultPngCompression) {
      g_targets.push_back({"PNG 4096x4096: libpng default / ours (level 1)", fmt("%.1fx", libpng_s / m.median_s),
                           "(info)", std::nullopt});
      const Image back = decode_png(bytes.data(), bytes.size());
      bool same = back.pixels.size() == img.pixels.size();
      for (size_t i = 0; same && i < img.pixels.size(); ++i) same = to_u8(back.pixels[i]) == to_u8(img.pixels[i]);
      g_targets.push_back({"PNG level 1 decodes to the rendered 8-bit pixels", same ? "yes" : "no", "yes", same});
    }
  }
}

}  // namespace

int bench_main(int argc, char** argv) {
  std::string examples = "examples", only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--examples" && i + 1 < argc) {
      examples = argv[++i];
    } else if (a == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else if (a == "--quick") {
      g_budget = Budget{1, 1, 0.0};
    } else {
      std::printf(
          "usage: surf2d_bench_render [--examples DIR] [--quick] [--only flower1080|flower4k|patches|png|stages|loop1080|loop4k|looppatches]\n");
      return a == "--help" ? 0 : 2;
    }
  }
  std::printf("surf2d_bench_render: load average at start: %s\n", load_average().c_str());
  const MeshWithEdits flower = read_mesh_with_edits(examples + "/flower.gmesh.json");
  auto run = [&](const char* section) { return only.empty() || only == section; };
  if (run("flower1080")) end_to_end(flower, "flower", 1920, 1080);
  if (run("flower4k")) end_to_end(flower, "flower", 4096, 4096);
  if (only == "stages") {
    flower_stages(flower, 1920, 1080);
    flower_stages(flower, 4096, 4096);
  }
  if (only == "loop1080" || only == "loop4k") {  // (for a profiler: render_png serially, repeatedly)
    RenderOptions o;
    o.width = 1920, o.height = only == "loop4k" ? 4096 : 1080;
    if (only == "loop4k") o.width = 4096;
    o.view = default_view(flower.mesh);
    o.refine.threads = 1;
    const double c0 = cpu_seconds();
    const int n = only == "loop4k" ? 3 : 10;
    for (int k = 0; k < n; ++k) render_png(flower.mesh, flower.edits, o);
    std::printf("%s: %.1f ms cpu per render_png (1 thread)\n", only.c_str(), 1e3 * (cpu_seconds() - c0) / n);
  }
  if (only == "looppatches") {  // (for a profiler: the 16x16 patches' render() serially, repeatedly)
    Mesh m = patch_grid();
    RenderOptions o = patch_grid_options();
    o.refine.threads = std::getenv("SURF2D_BENCH_THREADS") ? std::atoi(std::getenv("SURF2D_BENCH_THREADS")) : 1;
    // SURF2D_BENCH_INTO=1: render_into() one reused image (the target's call) instead of render()
    const bool into = std::getenv("SURF2D_BENCH_INTO") != nullptr;
    Image reused;
    const double c0 = cpu_seconds(), t0 = now_seconds();
    const int n = 20;
    for (int k = 0; k < n; ++k) {
      if (into)
        render_into(m, Edits{}, o, reused);
      else
        render(m, o);
    }
    std::printf("%s: %.1f ms cpu, %.1f ms wall per %s (%d threads)\n", only.c_str(), 1e3 * (cpu_seconds() - c0) / n,
                1e3 * (now_seconds() - t0) / n, into ? "render_into" : "render", o.refine.threads);
    // The tessellation's rates (what the rasteriser gets).
    const RenderPlan plan = plan_render(m, o);
    RefineOptions ro = o.refine;
    ro.levels = plan.levels;
    ro.limit = false;
    Refiner r(m, ro);
    const Level& L = r.level_with_adjacency(plan.levels);
    const std::vector<double> xy = r.evaluate(Channel::Position, Refiner::control_positions(m), 2, plan.levels);
    const std::vector<double> rgb = r.evaluate(Channel::Color, Refiner::control_colors(m), 3, plan.levels);
    std::vector<double> v5;
    for (int i = 0; i < L.num_vertices; ++i)
      v5.insert(v5.end(), {xy[2 * i], xy[2 * i + 1], rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]});
    const TessellateOptions to = tessellate_options(plan, o);
    const std::vector<GridRate> rates = tessellation_rates(L, v5.data(), 5, to);
    int hist[16] = {};
    for (const GridRate& k : rates) ++hist[std::min(k.max(), 15)];
    std::printf("rates (the larger of u, v) of %d faces:", L.num_faces());
    for (int k = 0; k < 16; ++k)
      if (hist[k]) std::printf(" %d: %d;", k, hist[k]);
    const LimitTessellation t = tessellate_limit(L, v5.data(), 5, to);
    std::printf(" out %d vertices, %d faces; %d exact, %d refined level faces, %lld local faces, deepest %d\n",
                t.num_vertices(), t.num_faces(), t.exact_faces, t.refined_faces, t.local_faces, t.deepest);
    if (std::getenv("SURF2D_BENCH_RATES_UV")) {  // the (u, v) rates of the level's faces
      std::map<std::pair<int, int>, int> uv;
      for (const GridRate& k : rates) ++uv[{k.u, k.v}];
      for (const auto& [key, count] : uv) std::printf("  rate u %d v %d: %d faces\n", key.first, key.second, count);
    }
  }
  if (run("patches")) patches_vs_cairo();
  if (run("png")) {
    RenderOptions o;
    o.width = o.height = 4096;
    encoders(render(flower.mesh, flower.edits, o));
  }
  std::printf("\n== Targets (issue 14; wall-clock medians) ==\n");
  std::printf("%-72s %13s  %-10s %s\n", "target", "measured", "goal", "result");
  for (const Target& t : g_targets)
    std::printf("%-72s %13s  %-10s %s\n", t.what.c_str(), t.measured.c_str(), t.goal.c_str(),
                !t.pass ? "-" : *t.pass ? "PASS" : "MISS");
  std::printf("\nload average at end: %s\n", load_average().c_str());
  return 0;
}

}  // namespace surf2d::bench

int main(int argc, char** argv) {
  try {
    return surf2d::bench::bench_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "surf2d_bench_render: error: %s\n", e.what());
    return 1;
  }
}
