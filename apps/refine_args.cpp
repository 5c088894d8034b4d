// The refinement options shared by render, refine and check.
#include <CLI/CLI.hpp>

#include "apps/common.h"
#include "apps/validators.h"
#include "core/errors.h"

namespace surf2d::app {

void add_refine_options(CLI::App& sub, RefineArgs& args, bool with_limit) {
  CLI::Option* levels = sub.add_option("--levels,-l", args.levels,
                                       args.levels >= 0 ? "refinement steps (level 1 is the scheme's initial step)"
                                                        : "refinement steps (default: enough for ~2-pixel refined edges, 3 to 8)");
  levels->check(integer_range(0, kMaxLevels));
  if (args.levels >= 0) levels->capture_default_str();
  sub.add_option("--scheme", args.scheme, "initial subdivision step: ternary (dissertation §6.3.1), binary (§6.3.2) or catmull-clark")
      ->check(one_of({"ternary", "binary", "catmull-clark"}))
      ->capture_default_str();
  sub.add_option("--space", args.space, "working colour space for interpolation (overrides the mesh's): lab, srgb or linear")
      ->check(one_of({"lab", "srgb", "linear"}));
  sub.add_flag("--interpolate-positions", args.interpolate_positions,
               "limit projection: the surface passes through the control points (§6.3.3)");
  if (with_limit)
    sub.add_flag("--limit", args.limit, "push the finest level's positions and colours to the limit surface");
}

RefineOptions refine_options(const RefineArgs& args, Mesh& mesh) {
  RefineOptions options;
  options.levels = args.levels >= 0 ? args.levels : 3;
  auto scheme = parse_scheme(args.scheme);
  if (!scheme) throw ArgumentError("--scheme: unknown scheme '" + args.scheme + "' (ternary, binary, catmull-clark)");
  options.scheme = *scheme;
  if (!args.space.empty()) {
    auto space = parse_color_space(args.space);
    if (!space) throw ArgumentError("--space: unknown colour space '" + args.space + "' (lab, srgb, linear)");
    mesh.space = *space;
  }
  options.interpolate_positions = args.interpolate_positions;
  options.limit = args.limit;
  options.serial = args.threads == 1;
  return options;
}

}  // namespace surf2d::app
