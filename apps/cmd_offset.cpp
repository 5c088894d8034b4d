// surf2d-modules: offset
// surf2d offset DRAWING.json --solution 1|2 [--threshold T] [--max-angle DEG]
//   [--raster|--exact] [--fix-folds] -o MESHES.{obj,ply,gmesh.json} [--svg DEBUG.svg]
// Control meshes from curves (dissertation chapter 4; docs/drawing.md).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

#include "apps/command.h"
#include "apps/diagnostics.h"
#include "offset/drawing.h"
#include "offset/offset.h"
#include "offset/svg.h"

namespace surf2d::app {
namespace {

struct OffsetArgs {
  std::string input, output, svg;
  int solution = 2;
  double threshold = -1;
  double max_angle = 90;
  bool raster = false, exact = false, fix_folds = false, no_merge = false, strict = false;
  double pixel = 0;
};

bool has_suffix(const std::string& s, const std::string& t) {
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

CommandRegistration reg{{
    "offset",
    "Control meshes (x, y, height) from the curves of a drawing (Solutions 1 and 2 of chapter 4)",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<OffsetArgs>();
      sub.add_option("drawing", a->input, "drawing (JSON, see docs/drawing.md)")->required();
      sub.add_option("--solution", a->solution, "1: Voronoi of curve pieces with rays; 2: particles on the distance surface")
          ->check(CLI::IsMember({1, 2}));
      sub.add_option("--threshold", a->threshold, "Solution 1, step 3: max difference T of neighbouring extents")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--max-angle", a->max_angle, "high-curvature threshold in degrees (>= 180: off)")
          ->check(CLI::Range(1.0, 360.0));
      auto* raster = sub.add_flag("--raster", a->raster, "use the discrete distance transform (Appendix A.1 / A.2.1)");
      auto* exact = sub.add_flag("--exact", a->exact, "use the exact Voronoi diagram (default; Appendix A.2.2)");
      raster->excludes(exact);
      sub.add_option("--pixel", a->pixel, "--raster: pixel size (default: domain diagonal / 1024)")
          ->check(CLI::PositiveNumber);
      sub.add_flag("--fix-folds", a->fix_folds, "Solution 2: shrink the extents where the meshes fold");
      sub.add_flag("--no-merge", a->no_merge, "keep the meshes of curves meeting at junctions apart");
      sub.add_flag("--strict", a->strict, "exit 1 if the final meshes violate Condition 1 or 2");
      sub.add_option("-o,--output", a->output, "output meshes: *.obj (one o group per mesh), *.ply or *.gmesh.json")
          ->required();
      sub.add_option("--svg", a->svg, "debug SVG: curves, normals, medial axis, rays and meshes");
      return [a] {
        if (!has_suffix(a->output, ".obj") && !has_suffix(a->output, ".ply") && !has_suffix(a->output, ".json"))
          throw ArgumentError("-o " + a->output + ": use *.obj, *.ply or *.gmesh.json");
        if (a->threshold >= 0 && a->solution != 1) warn("--threshold applies to --solution 1 only; ignored");
        if (!std::filesystem::exists(a->input)) throw IoError(a->input + ": no such file");
        const offset::Drawing drawing = offset::read_drawing(a->input);
        offset::OffsetOptions o;
        o.solution = a->solution;
        o.raster = a->raster;
        o.pixel = a->pixel;
        o.threshold = a->solution == 1 ? a->threshold : -1;
        o.max_angle = a->max_angle;
        o.fix_folds = a->fix_folds;
        o.merge_junctions = !a->no_merge;
        const offset::OffsetResult r = offset::make_control_meshes(drawing, o);
        warn_all(r.warnings, a->input);
        offset::write_control_meshes(r.meshes, a->output);
        if (!a->svg.empty()) offset::write_debug_svg(drawing, r, a->svg);
        int faces = 0;
        for (const auto& m : r.meshes) faces += m.mesh.num_faces();
        std::cerr << "surf2d offset: " << r.meshes.size() << " control mesh(es), " << faces << " faces -> "
                  << a->output << (r.check.ok() ? " (Conditions 1 and 2 hold)" : " (Conditions 1/2 VIOLATED)")
                  << "\n";
        if (a->strict && !r.check.ok()) return 1;
        return 0;
      };
    }}};

}  // namespace
}  // namespace surf2d::app
