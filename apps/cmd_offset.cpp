// surf2d-modules: offset
// surf2d offset DRAWING.json --solution 1|2 [--threshold T] [--max-angle DEG]
//   [--raster|--exact] [--no-fix-folds] -o MESHES.{obj,ply,gmesh.json} [--svg DEBUG.svg]
// Control meshes from curves (dissertation chapter 4; docs/drawing.md).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <iostream>
#include <sstream>

#include "apps/command.h"
#include "apps/common.h"
#include "apps/validators.h"
#include "apps/diagnostics.h"
#include "apps/memory_guard.h"
#include "core/json_read.h"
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
  bool raster = false, exact = false, fix_folds = false, no_fix_folds = false, no_merge = false, strict = false;
  double pixel = 0;
};

/// Most pixels --raster may use (the dense distance field takes ~16 bytes a
/// pixel plus labels: 2^26 pixels is about 1 GiB). Beyond it the run is
/// refused with the estimate before anything is allocated.
constexpr double kMaxRasterPixels = 67108864.0;
/// --raster needs at least this many pixels along the domain diagonal.
constexpr double kMinRasterPixelsAcross = 16.0;

std::string num(double d) {
  std::ostringstream os;
  os << d;
  return os.str();
}

/// The domain offset::make_control_meshes() works in (the given one, else the
/// control points' and barriers' box grown as in offset/columns.cpp).
Box2 working_domain(const offset::Drawing& d) {
  if (!d.domain.empty()) return d.domain;
  Box2 box;
  double max_extent = 0;
  for (const auto& dc : d.curves) {
    for (Vec2 p : dc.curve.points) box.add(p);
    for (int s = 0; s < 2; ++s)
      for (const auto& a : dc.attributes[s])
        if (std::isfinite(a.extent)) max_extent = std::max(max_extent, a.extent);
  }
  for (const auto& line : d.barriers)
    for (Vec2 p : line) box.add(p);
  for (const auto& [a, b] : d.mask_segments) {
    box.add(a);
    box.add(b);
  }
  const double diag = std::hypot(box.x1 - box.x0, box.y1 - box.y0);
  const double grow = std::max({diag * 0.25, max_extent * 1.05, 1.0});
  return {box.x0 - grow, box.y0 - grow, box.x1 + grow, box.y1 + grow};
}

/// Refuses a raster that would be absurdly large or too coarse to resolve
/// anything (usage: the pixel size is an option), with the estimate.
void check_raster_size(const offset::Drawing& d, double pixel, const std::string& file) {
  const Box2 dom = working_domain(d);
  const double w = dom.x1 - dom.x0, h = dom.y1 - dom.y0, diag = std::hypot(w, h);
  if (!std::isfinite(diag) || !(diag > 0)) return;  // read_drawing's checks (and offset's) report these
  const double p = pixel > 0 ? pixel : diag / 1024.0;
  const double cols = std::ceil(w / p) + 1, rows = std::ceil(h / p) + 1, pixels = cols * rows;
  const std::string dom_text = "[" + num(dom.x0) + ", " + num(dom.y0) + ", " + num(dom.x1) + ", " + num(dom.y1) + "]";
  if (pixels > kMaxRasterPixels) {
    const double min_pixel = std::sqrt(w * h / kMaxRasterPixels) * 1.01;
    throw ArgumentError("--raster --pixel " + num(p) + ": " + file + "'s domain " + dom_text + " would need a " +
                        num(cols) + " x " + num(rows) + " raster (" + num(pixels) + " pixels, about " +
                        num(std::round(pixels * 16 / (1024.0 * 1024.0))) + " MiB); at most " +
                        num(kMaxRasterPixels) + " pixels: use --pixel " + num(min_pixel) +
                        " or larger, or --exact");
  }
  if (p > diag / kMinRasterPixelsAcross)
    throw ArgumentError("--raster --pixel " + num(p) + ": coarser than " + file + "'s domain " + dom_text +
                        " can use (diagonal " + num(diag) + "); use --pixel " + num(diag / kMinRasterPixelsAcross) +
                        " or smaller");
}

CLI::Validator finite_number(double min, bool inclusive, double max = HUGE_VAL) {
  return CLI::Validator(
      [min, inclusive, max](std::string& text) -> std::string {
        const std::optional<double> parsed = parse_finite(text);
        if (!parsed) return "'" + text + "' is not a finite number";
        const double v = *parsed;
        if (inclusive ? v < min : v <= min)
          return "'" + text + "' must be " + (inclusive ? ">= " : "> ") + num(min);
        if (v > max) return "'" + text + "' must be <= " + num(max);
        return {};
      },
      inclusive ? "NUMBER >= " + num(min) : "NUMBER > " + num(min));
}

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
          ->check(integer_range(1, 2));
      sub.add_option("--threshold", a->threshold, "Solution 1, step 3: max difference T of neighbouring extents")
          ->check(finite_number(0, true));
      sub.add_option("--max-angle", a->max_angle, "high-curvature threshold in degrees (>= 180: off)")
          ->check(finite_number(1, true, 360));
      auto* raster = sub.add_flag("--raster", a->raster, "use the discrete distance transform (Appendix A.1 / A.2.1)");
      auto* exact = sub.add_flag("--exact", a->exact, "use the exact Voronoi diagram (default; Appendix A.2.2)");
      raster->excludes(exact);
      sub.add_option("--pixel", a->pixel, "--raster: pixel size (default: domain diagonal / 1024)")
          ->check(finite_number(0, false));
      auto* fix = sub.add_flag("--fix-folds", a->fix_folds,
                               "Solution 2: shrink the extents where the meshes fold or overlap (the default)");
      auto* no_fix = sub.add_flag("--no-fix-folds", a->no_fix_folds,
                                  "Solution 2: keep the extents even where the meshes fold or overlap (for diagnosis; "
                                  "the output may violate Conditions 1 and 2)");
      fix->excludes(no_fix);
      sub.add_flag("--no-merge", a->no_merge, "keep the meshes of curves meeting at junctions apart");
      sub.add_flag("--strict", a->strict, "exit 1 if the final meshes violate Condition 1 or 2");
      sub.add_option("-o,--output", a->output, "output meshes: *.obj (one o group per mesh), *.ply or *.gmesh.json")
          ->required();
      sub.add_option("--svg", a->svg, "debug SVG: curves, normals, medial axis, rays and meshes");
      return [a] {
        if (!has_suffix(a->output, ".obj") && !has_suffix(a->output, ".ply") && !has_suffix(a->output, ".json"))
          throw ArgumentError("-o " + a->output + ": use *.obj, *.ply or *.gmesh.json");
        if (a->threshold >= 0 && a->solution != 1) warn("--threshold applies to --solution 1 only; ignored");
        check_output_path(a->output, "-o");
        if (!a->svg.empty()) check_output_path(a->svg, "--svg");
        if (!a->svg.empty() && same_file(a->svg, a->output))
          throw ArgumentError("--svg " + a->svg + ": the same file as -o; the SVG would overwrite the meshes");
        if (same_file(a->input, a->output) || (!a->svg.empty() && same_file(a->input, a->svg)))
          throw ArgumentError("-o " + a->output + ": would overwrite the drawing " + a->input +
                              "; write the meshes to another file");
        std::error_code ec;
        const std::string text = read_input_file(a->input, "a drawing (*.json)");
        if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw ParseError(a->input, 0, "empty file");
        {
          MemoryEstimate e;
          e.add("the program", baseline_bytes()).add("the file's text", static_cast<double>(text.size()));
          e.add("its JSON parse", json_dom_bytes(text));
          guard_memory(e, "reading " + a->input);
        }
        const offset::Drawing drawing = [&] {
          try {
            return offset::parse_drawing(text, a->input);
          } catch (const InputError&) {
            throw_if_other_kind(text, a->input, FileKind::Drawing, "a drawing");  // a mesh, offset's own output, an image
            throw;
          }
        }();
        if (a->raster) check_raster_size(drawing, a->pixel, a->input);
        else if (a->pixel > 0) warn("--pixel applies to --raster only; ignored");
        {
          // The construction: per sampled curve segment the Voronoi diagram,
          // columns and meshes; --raster: the distance field and its labels.
          double segments = 0;
          for (const auto& dc : drawing.curves) segments += 8.0 * static_cast<double>(dc.curve.points.size());
          for (const auto& line : drawing.barriers) segments += static_cast<double>(line.size());
          segments += static_cast<double>(drawing.mask_segments.size());
          MemoryEstimate e;
          e.add("the program", baseline_bytes()).add("the construction", 8192.0 * segments);
          if (a->raster) {
            const Box2 dom = working_domain(drawing);
            const double w = dom.x1 - dom.x0, h = dom.y1 - dom.y0;
            const double p = a->pixel > 0 ? a->pixel : std::hypot(w, h) / 1024.0;
            if (p > 0 && std::isfinite(w / p)) e.add("the distance field", 24.0 * (w / p + 2) * (h / p + 2));
          }
          guard_memory(e, "constructing");
        }
        offset::OffsetOptions o;
        o.solution = a->solution == 1 ? offset::Solution::Rays : offset::Solution::Particles;  // (1 or 2: checked above)
        o.raster = a->raster;
        o.pixel = a->pixel;
        o.threshold = a->solution == 1 ? a->threshold : -1;
        o.max_angle = a->max_angle;
        o.fix_folds = !a->no_fix_folds;
        o.merge_junctions = !a->no_merge;
        const offset::OffsetResult r = offset::make_control_meshes(drawing, o);
        warn_all(r.warnings, a->input);
        // The debug SVG shows what went wrong, so it is written either way;
        // --strict never replaces the meshes file with meshes it rejects.
        if (!a->svg.empty()) offset::write_debug_svg(drawing, r, a->svg);
        if (a->strict && !r.check.ok()) {
          std::string first = r.check.describe();
          first = first.substr(0, first.find('\n'));
          error(a->input + ": the control meshes violate Condition 1 or 2 (" + std::to_string(r.check.problems.size()) +
                " problem(s), the first: " + first + "); --strict: " + a->output + " was not written" +
                (std::filesystem::exists(a->output, ec) ? " (its previous version is kept)" : ""));
          return 1;
        }
        offset::write_control_meshes(r.meshes, a->output);
        int faces = 0;
        for (const auto& m : r.meshes) faces += m.mesh.num_faces();
        // (the summary of the result: stdout, like check's report and refine's summary)
        std::cout << "surf2d offset: " << r.meshes.size() << " control mesh(es), " << faces << " faces -> "
                  << a->output << (r.check.ok() ? " (Conditions 1 and 2 hold)" : " (Conditions 1/2 VIOLATED)")
                  << "\n";
        return 0;
      };
    },
    "use --exact, or a larger --pixel with --raster", /*progress=*/true}};

}  // namespace
}  // namespace surf2d::app
