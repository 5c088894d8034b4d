// surf2d_bench_interchange: vector export of a 10k-face gradient mesh at
// CIEDE2000 <= 1 (issue #13's target: under 1 s and under 20 MB), against
// Cairo's own mesh pattern (cairo_pattern_create_mesh on its PDF and PS
// surfaces, Cairo 1.16: ShadingType 7 / shfill) fed the same patches, in the
// same run. Prints times, sizes, ratios and PASS / MISS lines.
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "bench/harness.h"
#include "tests/meshes/meshes.h"
#include "gradmesh/view.h"
#include "interchange/cairo_export.h"
#include "interchange/svg_export.h"
#include "interchange/vector_export.h"
#include "interchange/vector_surface.h"

using namespace surf2d;
using surf2d::bench::now_seconds;

namespace {

double median_time(const std::function<void()>& f, int min_runs = 3, double budget = 3.0) {
  std::vector<double> t;
  double total = 0;
  f();  // warm-up
  while (static_cast<int>(t.size()) < min_runs || (total < budget && t.size() < 15)) {
    const double t0 = now_seconds();
    f();
    t.push_back(now_seconds() - t0);
    total += t.back();
  }
  return bench::median_of(t);
}

void run(const char* name, const Mesh& mesh) {
  std::printf("%s: %d faces, %d vertices (%s)\n", name, mesh.num_faces(), mesh.num_vertices(),
              test::face_size_summary(mesh).c_str());
  VectorExportOptions vo;
  VectorSurface s;
  const double t_build = median_time([&] { s = build_vector_surface(mesh, Edits{}, RefineOptions{}, vo); });
  const VectorPage page = make_page(default_view(mesh));
  std::printf("  %s\n", s.report.summary().c_str());
  std::string pdf, ps, cpdf, cps;
  const double t_pdf = median_time([&] { pdf = format_pdf(s, page); });
  const double t_ps = median_time([&] { ps = format_ps(s, page, false); });
  const double t_cpdf = median_time([&] { cpdf = format_with_cairo(s, page, CairoFormat::Pdf); }, 3, 2.0);
  const double t_cps = median_time([&] { cps = format_with_cairo(s, page, CairoFormat::Ps); }, 3, 2.0);
  std::string svg;
  const double t_svg = median_time([&] { svg = format_svg(s, page); });
  const double mb = 1.0 / (1024 * 1024);
  std::printf("  surf2d patches (refine, patch, split, check):   %8.1f ms\n", t_build * 1e3);
  std::printf("  surf2d PDF writer:                              %8.1f ms  %7.2f MiB  %6.1f bytes/patch\n", t_pdf * 1e3,
              pdf.size() * mb, double(pdf.size()) / s.patches.size());
  std::printf("  Cairo mesh pattern, PDF surface (same patches): %8.1f ms  %7.2f MiB  %6.1f bytes/patch\n",
              t_cpdf * 1e3, cpdf.size() * mb, double(cpdf.size()) / s.patches.size());
  std::printf("  surf2d PS writer:                               %8.1f ms  %7.2f MiB\n", t_ps * 1e3, ps.size() * mb);
  std::printf("  Cairo mesh pattern, PS surface (same patches):  %8.1f ms  %7.2f MiB\n", t_cps * 1e3, cps.size() * mb);
  std::printf("  surf2d SVG writer (mesh gradients; Cairo has none): %4.1f ms  %7.2f MiB  %6.1f bytes/patch\n",
              t_svg * 1e3, svg.size() * mb, double(svg.size()) / s.patches.size());
  const double total = t_build + t_pdf, size = pdf.size() * mb;
  std::printf("  ratios Cairo/surf2d (writer only): PDF time %.2f size %.2f; PS time %.2f size %.2f\n", t_cpdf / t_pdf,
              double(cpdf.size()) / pdf.size(), t_cps / t_ps, double(cps.size()) / ps.size());
  std::printf("  target (issue #13) 10k-face PDF export at dE2000 <= %.3g: %.3f s (< 1 s) %s, %.2f MiB (< 20 MB) %s,"
              " bound met %s\n",
              s.report.tolerance, total, total < 1.0 ? "PASS" : "MISS", size, size * 1.048576 < 20.0 ? "PASS" : "MISS",
              s.report.met ? "PASS" : "MISS");
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const int n = quick ? 30 : 100;
  run("jittered grid", test::jittered_grid(n, n, 1000, 1000, 7));
  run("irregular mesh", test::irregular_mesh(n, 1000, 11));
  return 0;
}
