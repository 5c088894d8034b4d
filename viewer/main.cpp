// surf2d-view [FILE] [--script S]: the interactive viewer and editor of
// multi-resolution gradient meshes (also started as `surf2d view FILE`).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <iostream>

#include "apps/exit_codes.h"
#include "apps/validators.h"
#include "core/errors.h"
#include "core/heap.h"
#include "core/parallel.h"
#include "viewer/app.h"
#include "viewer/shading_viewer.h"

int main(int argc, char** argv) {
  using namespace surf2d;
  // An edit or a stroke update allocates its level buffers and per-pixel
  // planes again: keep what it freed for the next one (core/heap.h).
  keep_freed_memory(kKeepFreedMemoryInteractive);
  viewer::ViewerOptions options;
  std::string scheme = "ternary";
  CLI::App app{"surf2d-view: view gradient meshes and paint multi-resolution edits; shade drawings with shading "
               "curves (edit extent, height, shape and colour, move control points); paint Cornsweet strokes over a "
               "photograph (--cornsweet)",
               "surf2d-view"};
  app.set_version_flag("--version", "surf2d-view 0.1.0");
  app.add_option("file", options.file,
                 "mesh to open (*.gmesh.json, *.obj, *.ply, *.off; the Lieng 2017 OFF and FASH OBJ dialects, an *.svg "
                 "with one mesh gradient: saved as NAME.gmesh.json), or a shading drawing (*.svg, or a drawing "
                 "*.json: docs/shading.md)");
  app.add_option("--script", options.script,
                 "JSON list of actions to run, one per frame (docs/edits.md; shading drawings: docs/shading.md; --cornsweet: "
                 "docs/strokes.md)");
  auto* levels = app.add_option("--levels,-l", options.refine.levels,
                                "refinement levels (shading drawings: Catmull-Clark steps of the surfaces, default 2)")
                     ->check(app::integer_range(0, 8))
                     ->capture_default_str();
  app.add_option("--scheme", scheme, "ternary, binary or catmull-clark")
      ->check(app::one_of({"ternary", "binary", "catmull-clark"}))
      ->capture_default_str();
  app.add_option("--edit-level", options.edit_level, "level shown as wireframe and edited (default 1)")
      ->check(app::integer_range(0, 8));
  app.add_flag("--interpolate-positions", options.refine.interpolate_positions,
               "limit projection: the surface passes through the control points");
  app.add_option("--threads,-j", options.refine.threads, "worker threads (0: all cores, 1: serial)")
      ->check(app::integer_range(0, 1024));
  std::string sigma = "inf";
  app.add_flag("--cornsweet", options.cornsweet,
               "open FILE as a photograph in the Cornsweet mode (chapter 8): paint edge, barrier and texture strokes, "
               "move the lambda / sigma / w sliders, save the strokes (SVG) and the result (docs/strokes.md)");
  app.add_option("--strokes", options.strokes,
                 "--cornsweet: a stroke set to start from (SVG or a colour-coded picture of the photo's size)");
  app.add_option("--lambda", options.lambda, "--cornsweet: the strength lambda to start with")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  app.add_option("--sigma", sigma, "--cornsweet: the extent sigma in pixels, or inf")->capture_default_str();
  app.add_option("--weight", options.weight, "--cornsweet: the NURBS weight w")
      ->check(CLI::Range(1e-6, 1e6))
      ->capture_default_str();
  app.add_option("--channel", options.channel, "--cornsweet: luminance, grey, rgb, chroma or saturation")
      ->check(app::one_of({"luminance", "grey", "rgb", "chroma", "saturation"}))
      ->capture_default_str();
  app.add_option("--over", options.over,
                 "shading drawings: show the drawing over this photograph (.png, .jpg, .tif) as `surf2d shade "
                 "DRAWING --over PHOTO` applies it (section 8.1.2; the drawing in the photo's pixels)");
  app.add_option("--width", options.width, "window width")->check(app::integer_range(64, 8192))->capture_default_str();
  app.add_option("--height", options.height, "window height")->check(app::integer_range(64, 8192))->capture_default_str();
  // Exit codes as for `surf2d` (apps/command.h): 0 success, 1 bad input or a
  // failure, 2 bad usage; every message starts with "surf2d-view: error: ".
  if (const int code = app::parse_command_line(app, argc, argv,
                                               [](const CLI::ParseError& e) {
                                                 std::cerr << "surf2d-view: error: " << e.what()
                                                           << "\nRun 'surf2d-view --help' for usage.\n";
                                               });
      code >= 0)
    return code;
  options.refine.scheme = *parse_scheme(scheme);
  if (sigma == "inf" || sigma == "infinity") {
    options.sigma = HUGE_VAL;
  } else {
    char* end = nullptr;
    options.sigma = std::strtod(sigma.c_str(), &end);
    if (sigma.empty() || end != sigma.c_str() + sigma.size() || !(options.sigma > 0) || !std::isfinite(options.sigma)) {
      std::cerr << "surf2d-view: error: --sigma " << sigma << ": give a number of pixels > 0, or inf\n";
      return 2;
    }
  }
  if (!options.cornsweet && (!options.strokes.empty())) {
    std::cerr << "surf2d-view: error: --strokes is for the Cornsweet mode: add --cornsweet\n";
    return 2;
  }
  if (!options.over.empty() && (options.cornsweet || options.file.empty() || !viewer::is_shading_drawing(options.file))) {
    std::cerr << "surf2d-view: error: --over " << options.over
              << ": shows a shading drawing (*.json, *.svg) over a photograph; give the drawing as FILE"
              << (options.cornsweet ? " and drop --cornsweet" : "") << "\n";
    return 2;
  }
  if (levels->count() > 0) options.shading_levels = options.refine.levels;
  app::ExitReporting reporting;
  reporting.error = [](const std::string& message) { std::cerr << "surf2d-view: error: " << message << '\n'; };
  reporting.usage = [] { return std::string("Run 'surf2d-view --help' for usage."); };
  reporting.command = [&] {
    std::string command = "surf2d-view";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    return command;
  };
  reporting.memory_hint = [] { return std::string("try a smaller file, fewer --levels or a smaller window"); };
  return app::run_with_exit_codes(reporting,
                                  [&] { return with_threads(options.refine.threads, [&] { return viewer::run_viewer(options); }); });
}
