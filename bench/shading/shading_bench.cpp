// surf2d_bench_shading: shading-curve frames against the diffusion-curve
// baseline (issue #12). Per scene, in one run: our full frame (meshes +
// surfaces + raster + composition), our attribute-edit frame (one control
// point's height and shape: no meshing, local re-evaluation), and the
// multigrid diffusion solve of the same drawing's curves with their two side
// colours at the same size; then locality: the pixels one edit changes in
// ours and in the diffusion solution. PASS/MISS lines for the targets.
//
//   surf2d_bench_shading [--threads N] [--repeat N] [--verify-only] [--scene NAME] [FILE.json|FILE.svg ...]
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "diffusion.h"
#include "scenes.h"
#include "shading/curve_geometry.h"
#include "shading/scene.h"
#include "shading/svg_import.h"

using namespace surf2d;

namespace {

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

/// Multigrid against the direct solve on small random problems.
bool verify_diffusion() {
  bool ok = true;
  for (auto [w, h] : {std::pair{64, 48}, std::pair{97, 61}, std::pair{33, 120}}) {
    bench::DiffusionProblem p;
    p.width = w;
    p.height = h;
    p.value.assign(static_cast<size_t>(w) * h * 3, 0.0f);
    p.fixed.assign(static_cast<size_t>(w) * h, 0);
    unsigned s = 12345u + w;
    auto rnd = [&] { return (s = s * 1103515245u + 12345u) / 4294967296.0; };
    // Constraint curves: a few random segments rasterised, and scattered points.
    for (int seg = 0; seg < 6; ++seg) {
      double x = rnd() * w, y = rnd() * h;
      const double dx = rnd() * 2 - 1, dy = rnd() * 2 - 1;
      const float col[3] = {static_cast<float>(rnd()), static_cast<float>(rnd()), static_cast<float>(rnd())};
      for (int k = 0; k < 60; ++k, x += dx, y += dy) {
        const int c = static_cast<int>(x), r = static_cast<int>(y);
        if (c < 0 || c >= w || r < 0 || r >= h) break;
        const size_t i = static_cast<size_t>(r) * w + c;
        p.fixed[i] = 1;
        for (int q = 0; q < 3; ++q) p.value[i * 3 + q] = col[q];
      }
    }
    const auto mg = bench::solve_multigrid(p, 1e-7, 200, 1);
    const auto direct = bench::solve_direct(p);
    double worst = 0;
    for (size_t i = 0; i < mg.color.size(); ++i) worst = std::max(worst, std::fabs(double(mg.color[i]) - direct.color[i]));
    const bool pass = worst < 1e-4;
    std::printf("verify multigrid vs direct (Eigen SimplicialLDLT), %dx%d: max |diff| %.2e after %d V-cycles  %s\n", w, h,
                worst, mg.cycles, pass ? "PASS" : "FAIL");
    ok = ok && pass;
  }
  return ok;
}

/// The diffusion-curve constraints of a scene: along every curve (as drawn),
/// the pixels 0.7 px to each side get the picture's colour 1.5 px to that side.
bench::DiffusionProblem constraints(const shading::Scene& scene, const Image& picture) {
  bench::DiffusionProblem p;
  const int W = scene.width(), H = scene.height();
  p.width = W;
  p.height = H;
  p.value.assign(static_cast<size_t>(W) * H * 3, 0.0f);
  p.fixed.assign(static_cast<size_t>(W) * H, 0);
  const View& v = scene.view();
  const double sx = W / (v.x1 - v.x0), sy = H / (v.y1 - v.y0);
  for (int l = 0; l < scene.num_layers(); ++l)
    for (const auto& c : scene.drawing().layers[l].curves.curves) {
      std::vector<Vec2> poly = shading::limit_polyline(c.curve, 4);
      if (c.curve.closed) poly.push_back(poly.front());
      for (auto& q : poly) q = {(q.x - v.x0) * sx, (q.y - v.y0) * sy};
      for (size_t i = 0; i + 1 < poly.size(); ++i) {
        const Vec2 a = poly[i], b = poly[i + 1], d = b - a;
        const double len = norm(d);
        if (len == 0) continue;
        const Vec2 n{-d.y / len, d.x / len};
        for (double t = 0; t <= len; t += 0.5) {
          const Vec2 q = a + (t / len) * d;
          for (double side : {1.0, -1.0}) {
            const Vec2 at = q + (0.7 * side) * n, from = q + (1.5 * side) * n;
            const int c0 = static_cast<int>(at.x), r0 = static_cast<int>(at.y);
            const int c1 = std::clamp(static_cast<int>(from.x), 0, W - 1), r1 = std::clamp(static_cast<int>(from.y), 0, H - 1);
            if (c0 < 0 || c0 >= W || r0 < 0 || r0 >= H) continue;
            const size_t i0 = static_cast<size_t>(r0) * W + c0;
            const auto px = picture.at(c1, r1);
            p.fixed[i0] = 1;
            for (int k = 0; k < 3; ++k) p.value[i0 * 3 + k] = px[k];
          }
        }
      }
    }
  return p;
}

long changed_pixels(const std::vector<float>& a, const std::vector<float>& b, int channels, double threshold) {
  long n = 0;
  for (size_t i = 0; i < a.size(); i += channels) {
    bool ch = false;
    for (int k = 0; k < 3; ++k) ch = ch || std::fabs(a[i + k] - b[i + k]) > threshold;
    n += ch;
  }
  return n;
}

struct Case {
  std::string name;
  shading::ShadingDrawing drawing;
  int width = 0, height = 0;
  bool table51 = false;
};

bool g_ours_only = false;
bool g_surface_stats = false;
shading::SceneOptions g_options;

/// --surface-stats: what the surfaces stage works on (after a render()):
/// per surface its level, refined faces and pixel window.
void print_surface_stats(const shading::Scene& scene) {
  std::vector<double> faces, window;
  int by_level[8] = {};
  for (int l = 0; l < scene.num_layers(); ++l)
    for (const auto& S : scene.surfaces(l)) {
      const shading::ValueMesh m = S.value_mesh();
      faces.push_back(static_cast<double>(m.face_offsets.size()) - 1);
      const shading::Window w = shading::window_of(S.bounds(), scene.view(), scene.width(), scene.height());
      window.push_back(static_cast<double>(w.width) * w.height);
      ++by_level[std::clamp(S.levels(), 0, 7)];
    }
  auto line = [](const char* what, std::vector<double> v) {
    double sum = 0;
    for (double x : v) sum += x;
    std::sort(v.begin(), v.end());
    std::printf("  %-16s sum %10.0f  min %8.0f  median %8.0f  max %8.0f\n", what, sum, v.empty() ? 0 : v.front(),
                median(v), v.empty() ? 0 : v.back());
  };
  std::printf("surfaces: %zu; by level:", faces.size());
  for (int k = 0; k < 8; ++k)
    if (by_level[k]) std::printf(" %d: %d", k, by_level[k]);
  std::printf("\n");
  line("refined faces", faces);
  line("window pixels", window);
}

void run_case(Case& cs, int repeat, int threads) {
  const Box2 b = shading::default_view_box(cs.drawing);
  const View view{b.x0, b.y0, b.x1, b.y1};
  const int W = cs.width, H = cs.height;
  shading::Scene scene(cs.drawing, g_options);
  scene.set_view(view, W, H);
  int cps = 0;
  for (const auto& l : cs.drawing.layers)
    for (size_t c = 0; c < l.curves.curves.size(); ++c)
      if (l.roles[c] == shading::CurveRole::Curve) cps += static_cast<int>(l.curves.curves[c].curve.points.size());
  scene.render();  // warm-up (first-touch of buffers, TBB threads)
  if (g_surface_stats) print_surface_stats(scene);
  std::vector<double> full, full_cpu, mesh, flat, surf, sums, comp, mesh_c, flat_c, surf_c, sums_c, comp_c;
  for (int r = 0; r < repeat; ++r) {
    scene.invalidate();
    const double t0 = now_ms(), c0 = cpu_ms();
    scene.render();
    full.push_back(now_ms() - t0);
    full_cpu.push_back(cpu_ms() - c0);
    const auto& s = scene.stats();
    mesh.push_back(s.mesh_ms), flat.push_back(s.flat_ms), surf.push_back(s.surface_ms), sums.push_back(s.raster_ms),
        comp.push_back(s.composite_ms);
    mesh_c.push_back(s.mesh_cpu_ms), flat_c.push_back(s.flat_cpu_ms), surf_c.push_back(s.surface_cpu_ms),
        sums_c.push_back(s.raster_cpu_ms), comp_c.push_back(s.composite_cpu_ms);
  }
  const int surfaces = scene.stats().surfaces_total;
  const Image before = scene.render();
  // The edited control point: the first shading curve's middle point, left side.
  int layer = 0, curve = -1;
  for (int l = 0; l < scene.num_layers() && curve < 0; ++l)
    for (size_t c = 0; c < cs.drawing.layers[l].curves.curves.size(); ++c)
      if (cs.drawing.layers[l].roles[c] == shading::CurveRole::Curve && cs.drawing.layers[l].curves.curves[c].enabled[0]) {
        layer = l, curve = static_cast<int>(c);
        break;
      }
  std::vector<double> edit;
  long ours_changed = 0, ours_far = 0;
  double far_dist = 0;
  if (curve >= 0) {
    const auto& dc = scene.drawing().layers[layer].curves.curves[curve];
    const int point = static_cast<int>(dc.curve.points.size()) / 2;
    const offset::SideAttributes a0 = dc.attributes[0][point];
    for (int r = 0; r < repeat; ++r) {
      offset::SideAttributes a = a0;
      a.height = a0.height + (r % 2 ? -8 : 8);
      a.beta2 = std::min(1.0, a0.beta2 + (r % 2 ? 0.05 : 0.1));
      const double t0 = now_ms();
      scene.set_attributes(layer, curve, 0, point, a);
      scene.render();
      edit.push_back(now_ms() - t0);
    }
    scene.set_attributes(layer, curve, 0, point, a0);
    scene.render();
    offset::SideAttributes a = a0;
    a.height = a0.height + 8;
    a.beta2 = std::min(1.0, a0.beta2 + 0.1);
    scene.set_attributes(layer, curve, 0, point, a);
    const Image after = scene.render();
    ours_changed = changed_pixels(before.pixels, after.pixels, 4, 1.0 / 255);
    // Farthest changed pixel from the curve (as drawn), against its extent.
    const std::vector<Vec2> poly = shading::limit_polyline(dc.curve, 5);
    for (int r = 0; r < H; ++r)
      for (int c = 0; c < W; ++c) {
        const auto x = before.at(c, r), y = after.at(c, r);
        if (x == y) continue;
        const Vec2 p = pixel_center(view, W, H, c, r);
        double best = INFINITY;
        for (size_t i = 0; i + 1 < poly.size() + (dc.curve.closed ? 1 : 0); ++i) {
          const Vec2 q0 = poly[i], q1 = poly[(i + 1) % poly.size()], d = q1 - q0;
          const double t = std::clamp(dot(p - q0, d) / std::max(dot(d, d), 1e-300), 0.0, 1.0);
          best = std::min(best, norm(p - (q0 + t * d)));
        }
        far_dist = std::max(far_dist, best);
        ++ours_far;
      }
    scene.set_attributes(layer, curve, 0, point, a0);
    scene.render();
  }
  if (g_ours_only) {
    std::printf("%s: full %.2f ms (meshes %.2f, flat %.2f, surfaces %.2f, sums %.2f, composition %.2f), edit %.2f ms\n"
                "  cpu: full %.2f ms (meshes %.2f, flat %.2f, surfaces %.2f, sums %.2f, composition %.2f)\n",
                cs.name.c_str(), median(full), median(mesh), median(flat), median(surf), median(sums), median(comp),
                median(edit), median(full_cpu), median(mesh_c), median(flat_c), median(surf_c), median(sums_c), median(comp_c));
    return;
  }
  // Diffusion: the same curves, their side colours from our picture.
  const bench::DiffusionProblem dp = constraints(scene, before);
  std::vector<double> diff, diff_cpu;
  bench::DiffusionResult sol;
  for (int r = 0; r < std::max(3, repeat / 3); ++r) {
    const double t0 = now_ms(), c0 = cpu_ms();
    sol = bench::solve_multigrid(dp, 1e-4, 60, threads);
    diff.push_back(now_ms() - t0);
    diff_cpu.push_back(cpu_ms() - c0);
  }
  long diff_changed = 0, diff_changed_fine = 0, ours_changed_fine = 0;
  if (curve >= 0) {
    // The edit as a diffusion-curve edit: the edited curve's side colours change.
    const auto& dc = scene.drawing().layers[layer].curves.curves[curve];
    const int point = static_cast<int>(dc.curve.points.size()) / 2;
    offset::SideAttributes a = dc.attributes[0][point];
    const offset::SideAttributes a0 = a;
    a.height += 8;
    a.beta2 = std::min(1.0, a.beta2 + 0.1);
    scene.set_attributes(layer, curve, 0, point, a);
    const Image after = scene.render();
    const bench::DiffusionProblem dq = constraints(scene, after);
    const auto sol2 = bench::solve_multigrid(dq, 1e-4, 60, threads);
    diff_changed = changed_pixels(sol.color, sol2.color, 3, 1.0 / 255);
    diff_changed_fine = changed_pixels(sol.color, sol2.color, 3, 1e-4);
    ours_changed_fine = changed_pixels(before.pixels, after.pixels, 4, 1e-4);
    scene.set_attributes(layer, curve, 0, point, a0);
  }
  const double f = median(full), e = median(edit), d = median(diff);
  std::printf("\n== %s: %d control points, %d surfaces, %dx%d, %d thread(s) ==\n", cs.name.c_str(), cps, surfaces, W, H,
              threads);
  std::printf("  ours, full frame        %8.2f ms  (meshes %.2f, flat %.2f, surfaces %.2f, sums %.2f, composition %.2f)\n", f,
              median(mesh), median(flat), median(surf), median(sums), median(comp));
  std::printf("            cpu (all threads) %.2f ms  (meshes %.2f, flat %.2f, surfaces %.2f, sums %.2f, composition %.2f)\n",
              median(full_cpu), median(mesh_c), median(flat_c), median(surf_c), median(sums_c), median(comp_c));
  std::printf("  ours, attribute edit    %8.2f ms\n", e);
  std::printf("  diffusion (multigrid)   %8.2f ms  (cpu %.2f ms; %d V-cycles to 1e-4, residual %.1e)\n", d, median(diff_cpu),
              sol.cycles, sol.residual);
  std::printf("  ratio diffusion / full  %8.1fx, diffusion / edit %.1fx\n", d / f, d / e);
  std::printf("  locality (by more than 1/255): one point's height and shape changed %ld pixels (%.1f %% of the image; farthest %.1f px from the curve)\n",
              ours_changed, 100.0 * ours_changed / (double(W) * H), far_dist);
  std::printf("            the same edit as diffusion constraints changed %ld pixels (%.1f %%)\n", diff_changed,
              100.0 * diff_changed / (double(W) * H));
  std::printf("            by more than 1e-4: ours %ld pixels (%.2f %%), diffusion %ld (%.1f %%)\n", ours_changed_fine,
              100.0 * ours_changed_fine / (double(W) * H), diff_changed_fine, 100.0 * diff_changed_fine / (double(W) * H));
  if (cs.table51) {
    std::printf("target  full frame <= 30 ms (2 threads)                 %8.2f ms  %s\n", f, f <= 30 ? "PASS" : "MISS");
    // Load on the machine inflates the wall time, not the CPU time: 30 ms on
    // two threads needs at most 60 ms of CPU (all threads), whatever the load
    // (necessary, not sufficient: the serial parts count once).
    const double fc = median(full_cpu);
    std::printf("target  full frame cpu <= 60 ms (2 x 30, all threads)    %8.2f ms  %s\n", fc, fc <= 60 ? "PASS" : "MISS");
    std::printf("target  attribute-edit frame <= 16 ms                    %8.2f ms  %s\n", e, e <= 16 ? "PASS" : "MISS");
    std::printf("target  full frame >= 10x faster than diffusion          %8.1fx     %s\n", d / f, d / f >= 10 ? "PASS" : "MISS");
    std::printf("target  edit frame >= 10x faster than diffusion          %8.1fx     %s\n", d / e, d / e >= 10 ? "PASS" : "MISS");
  }
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 2, repeat = 9;
  bool verify_only = false;
  std::vector<std::string> files;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--verify-only") verify_only = true;
    else if (a == "--ours-only") g_ours_only = true;
    else if (a == "--surface-stats") g_surface_stats = true;
    else if (a == "--write-scene" && i + 1 < argc) {  // the table5.1 drawing as JSON (for surf2d shade)
      std::FILE* f = std::fopen(argv[++i], "w");
      const std::string json = bench::make_scene_json(bench::SceneSpec{});
      if (!f || std::fwrite(json.data(), 1, json.size(), f) != json.size() || std::fclose(f) != 0) {
        std::fprintf(stderr, "surf2d_bench_shading: cannot write %s\n", argv[i]);
        return 1;
      }
      return 0;
    }
    else if (a == "--raster") g_options.raster_meshing = true;
    else if (a == "--no-fix-folds") g_options.fix_folds = false;
    else if (a == "--levels" && i + 1 < argc) g_options.levels = std::atoi(argv[++i]);
    else if (a == "--fixed-levels") g_options.adaptive_levels = false;
    else if (a == "--scene" && i + 1 < argc) only = argv[++i];
    else if (a == "--help" || a == "-h") {
      std::printf("usage: surf2d_bench_shading [--threads N] [--repeat N] [--verify-only] [--ours-only] [--surface-stats]\n"
                  "                            [--write-scene FILE.json]\n"
                  "                            [--levels N] [--fixed-levels] [--raster] [--no-fix-folds] [--scene table5.1] [FILE...]\n");
      return 0;
    } else files.push_back(a);
  }
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const bool ok = g_ours_only || verify_diffusion();
  if (verify_only) return ok ? 0 : 1;
  std::vector<Case> cases;
  if (only.empty() || only == "table5.1") {
    bench::SceneSpec spec;
    spec.name = "table5.1 (synthetic Sonic-sized scene: 84 blobs of 10 control points)";
    cases.push_back({spec.name, bench::make_scene(spec), spec.width, spec.height, true});
  }
  for (const auto& f : files) {
    Case c;
    c.name = f;
    if (f.size() > 4 && f.substr(f.size() - 4) == ".svg") {
      Warnings w;
      c.drawing = shading::read_svg_drawing(f, {}, w);
    } else {
      c.drawing = shading::read_drawing(f);
    }
    const Box2 b = shading::default_view_box(c.drawing);
    c.width = static_cast<int>(std::lround(b.x1 - b.x0));
    c.height = static_cast<int>(std::lround(b.y1 - b.y0));
    cases.push_back(std::move(c));
  }
  for (Case& c : cases) run_case(c, repeat, threads);
  return ok ? 0 : 1;
}
