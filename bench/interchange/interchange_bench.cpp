// surf2d_bench_interchange: vector export of a 10k-face gradient mesh at
// CIEDE2000 <= 1 (issue #13's target: under 1 s and under 20 MB), against
// Cairo's own mesh pattern (cairo_pattern_create_mesh on its PDF and PS
// surfaces, Cairo 1.16: ShadingType 7 / shfill) fed the same patches, in the
// same run. Prints times, sizes, ratios and PASS / MISS lines.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "bench/harness.h"
#include "cli_side_by_side.h"
#include "tests/meshes/meshes.h"
#include "gradmesh/view.h"
#include "halfedge/io.h"
#include "interchange/cairo_export.h"
#include "interchange/svg_export.h"
#include "interchange/vector_export.h"
#include "interchange/vector_surface.h"

using namespace surf2d;

namespace {

struct Timing {
  double wall = 0, cpu = 0;  // medians, seconds
};

Timing time_it(const std::function<void()>& f, int min_runs = 3, double budget = 3.0) {
  bench::Budget b;
  b.min_runs = min_runs;
  b.max_runs = 15;
  b.budget_s = budget;
  const bench::Measurement m = bench::measure([&] { return bench::timed(f); }, b);
  return {m.median_s, m.median_cpu_s};
}

void run(const char* name, const Mesh& mesh) {
  std::printf("%s: %d faces, %d vertices (%s); load average %s\n", name, mesh.num_faces(), mesh.num_vertices(),
              test::face_size_summary(mesh).c_str(), bench::load_average().c_str());
  // Per-face patch levels (the default) and one patch level (the previous
  // rule: adaptive_levels = false) at the same tolerance, in the same run.
  VectorExportOptions exact_opt;
  exact_opt.adaptive_levels = false;
  VectorSurface s, se;
  const Timing t_build = time_it([&] { s = build_vector_surface(mesh, Edits{}, RefineOptions{}, VectorExportOptions{}); });
  const Timing t_build_exact = time_it([&] { se = build_vector_surface(mesh, Edits{}, RefineOptions{}, exact_opt); });
  const VectorPage page = make_page(default_view(mesh));
  std::printf("  adaptive levels: %s; %lld strips under T-junctions\n", s.report.summary().c_str(), s.underlay.size());
  std::printf("  one level:       %s\n", se.report.summary().c_str());
  std::string pdf, pdf_exact, ps, cpdf, cps, svg;
  const Timing t_pdf = time_it([&] { pdf = format_pdf(s, page); });
  const Timing t_pdf_exact = time_it([&] { pdf_exact = format_pdf(se, page); });
  const Timing t_ps = time_it([&] { ps = format_ps(s, page, false); });
  const Timing t_cpdf = time_it([&] { cpdf = format_with_cairo(s, page, CairoFormat::Pdf); }, 3, 2.0);
  const Timing t_cps = time_it([&] { cps = format_with_cairo(s, page, CairoFormat::Ps); }, 3, 2.0);
  const Timing t_svg = time_it([&] { svg = format_svg(s, page); });
  const size_t svg_meshes = svg_mesh_grids(s).size() + s.outline.size();
  const double mb = 1.0 / (1024 * 1024);
  const double np = static_cast<double>(s.patches.size());
  std::printf("  (wall s / process CPU s, medians; all cores)\n");
  std::printf("  surf2d patches, adaptive levels (refine, patch, split, check): %7.3f / %7.3f s  %9lld patches\n",
              t_build.wall, t_build.cpu, s.patches.size() + s.underlay.size());
  std::printf("  surf2d patches, one level:                                     %7.3f / %7.3f s  %9lld patches\n",
              t_build_exact.wall, t_build_exact.cpu, se.patches.size());
  std::printf("  surf2d PDF writer:                              %7.3f / %7.3f s  %7.2f MiB  %6.1f bytes/patch\n",
              t_pdf.wall, t_pdf.cpu, pdf.size() * mb, pdf.size() / np);
  std::printf("  surf2d PDF writer, one level:                   %7.3f / %7.3f s  %7.2f MiB\n", t_pdf_exact.wall,
              t_pdf_exact.cpu, pdf_exact.size() * mb);
  std::printf("  Cairo mesh pattern, PDF surface (same patches): %7.3f / %7.3f s  %7.2f MiB  %6.1f bytes/patch\n",
              t_cpdf.wall, t_cpdf.cpu, cpdf.size() * mb, cpdf.size() / np);
  std::printf("  surf2d PS writer:                               %7.3f / %7.3f s  %7.2f MiB\n", t_ps.wall, t_ps.cpu,
              ps.size() * mb);
  std::printf("  Cairo mesh pattern, PS surface (same patches):  %7.3f / %7.3f s  %7.2f MiB\n", t_cps.wall, t_cps.cpu,
              cps.size() * mb);
  std::printf("  surf2d SVG writer (Cairo has none):             %7.3f / %7.3f s  %7.2f MiB  %6.1f bytes/patch, %zu"
              " <meshgradient>s\n",
              t_svg.wall, t_svg.cpu, svg.size() * mb, svg.size() / np, svg_meshes);
  std::printf("  ratios Cairo/surf2d (writer only): PDF time %.2f size %.2f; PS time %.2f size %.2f\n",
              t_cpdf.wall / t_pdf.wall, double(cpdf.size()) / pdf.size(), t_cps.wall / t_ps.wall,
              double(cps.size()) / ps.size());
  std::printf("  adaptive / one level: patches %.3f, PDF size %.3f, build + PDF CPU %.3f\n",
              (np + static_cast<double>(s.underlay.size())) / static_cast<double>(se.patches.size()), double(pdf.size()) / pdf_exact.size(),
              (t_build.cpu + t_pdf.cpu) / (t_build_exact.cpu + t_pdf_exact.cpu));
  const double total = t_build.wall + t_pdf.wall, size = pdf.size() * mb;
  std::printf("  target (issue #13) 10k-face PDF export at dE2000 <= %.3g: %.3f s wall (< 1 s) %s (process CPU %.3f s),"
              " %.2f MiB = %.2f MB (< 20 MB) %s, bound met %s\n",
              s.report.tolerance, total, total < 1.0 ? "PASS" : "MISS", t_build.cpu + t_pdf.cpu, size,
              size * 1.048576, size * 1.048576 < 20.0 ? "PASS" : "MISS", s.report.met ? "PASS" : "MISS");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2 && std::strcmp(argv[1], "--write") == 0) {  // the two 10k-face meshes, for the command line
    write_mesh(test::jittered_grid(100, 100, 1000, 1000, 7), std::string(argv[2]) + "/jittered_grid.gmesh.json");
    write_mesh(test::irregular_mesh(100, 1000, 11), std::string(argv[2]) + "/irregular.gmesh.json");
    return 0;
  }
  if (argc > 2 && std::strcmp(argv[1], "--against") == 0) {
#ifdef SURF2D_EXE
    const int runs = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
    return bench::convert_side_by_side(SURF2D_EXE, argv[2], runs);
#else
    std::fprintf(stderr, "--against needs the surf2d command (not built)\n");
    return 2;
#endif
  }
  if (argc > 1 && std::strcmp(argv[1], "--profile") == 0) {
    // One serial build + PDF of the 10k-face grid (or the irregular mesh with
    // "--profile irregular"), for perf / callgrind.
    const bool irregular = argc > 2 && std::strcmp(argv[2], "irregular") == 0;
    const Mesh mesh = irregular ? test::irregular_mesh(100, 1000, 11) : test::jittered_grid(100, 100, 1000, 1000, 7);
    const int threads = argc > 3 && std::strcmp(argv[3], "parallel") == 0 ? 0 : 1;
    VectorExportOptions vo;
    vo.threads = threads;
    vo.adaptive_levels = !(argc > 3 && std::strcmp(argv[3], "uniform") == 0);
    PdfOptions po;
    po.threads = threads;
    VectorSurface s;
    const bench::Run tb = bench::timed([&] { s = build_vector_surface(mesh, Edits{}, RefineOptions{}, vo); });
    std::string pdf;
    const bench::Run tp = bench::timed([&] { pdf = format_pdf(s, make_page(default_view(mesh)), po); });
    std::printf("%s\nbuild %.3f s CPU %.3f s wall, PDF %.3f s CPU %.3f s wall, %.2f MiB (threads %d, load %s)\n",
                s.report.summary().c_str(), tb.cpu_seconds, tb.seconds, tp.cpu_seconds, tp.seconds,
                pdf.size() / 1048576.0, threads, bench::load_average().c_str());
    if (argc > 3 && std::strcmp(argv[3], "dump") == 0) {
      po.compression = 0;
      const std::string raw = format_pdf(s, make_page(default_view(mesh)), po);
      std::FILE* f = std::fopen("/tmp/vecfast-raw.pdf", "wb");
      std::fwrite(raw.data(), 1, raw.size(), f);
      std::fclose(f);
    }
    if (argc > 3 && std::strcmp(argv[3], "bits8") == 0) {
      po.color_bits = 8;
      const bench::Run t = bench::timed([&] { pdf = format_pdf(s, make_page(default_view(mesh)), po); });
      std::printf("  8-bit colours: PDF %.3f s CPU, %.2f MiB\n", t.cpu_seconds, pdf.size() / 1048576.0);
    }
    if (argc > 3 && std::strcmp(argv[3], "levels") == 0)
      for (int level : {0, 1, 2, 4, 6, 9}) {
        po.compression = level;
        const bench::Run t = bench::timed([&] { pdf = format_pdf(s, make_page(default_view(mesh)), po); });
        std::printf("  compression %d: PDF %.3f s CPU, %.2f MiB\n", level, t.cpu_seconds, pdf.size() / 1048576.0);
      }
    return 0;
  }
  bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const int n = quick ? 30 : 100;
  run("jittered grid", test::jittered_grid(n, n, 1000, 1000, 7));
  run("irregular mesh", test::irregular_mesh(n, 1000, 11));
  return 0;
}
