// surf2d-view [FILE] [--script S]: the interactive viewer and editor of
// multi-resolution gradient meshes (also started as `surf2d view FILE`).
#include <CLI/CLI.hpp>

#include <iostream>

#include "core/errors.h"
#include "viewer/app.h"

int main(int argc, char** argv) {
  using namespace surf2d;
  viewer::ViewerOptions options;
  std::string scheme = "ternary";
  CLI::App app{"surf2d-view: view gradient meshes and paint multi-resolution edits", "surf2d-view"};
  app.add_option("file", options.file, "mesh to open (*.gmesh.json, *.obj, *.ply, *.off)");
  app.add_option("--script", options.script, "JSON list of actions to run, one per frame (see docs/edits.md)");
  app.add_option("--levels,-l", options.refine.levels, "refinement levels")->check(CLI::Range(0, 8))->capture_default_str();
  app.add_option("--scheme", scheme, "ternary, binary or catmull-clark")
      ->check(CLI::IsMember({"ternary", "binary", "catmull-clark"}))
      ->capture_default_str();
  app.add_option("--edit-level", options.edit_level, "level shown as wireframe and edited (default 1)")
      ->check(CLI::Range(0, 8));
  app.add_flag("--interpolate-positions", options.refine.interpolate_positions,
               "limit projection: the surface passes through the control points");
  app.add_option("--width", options.width, "window width")->check(CLI::Range(64, 8192))->capture_default_str();
  app.add_option("--height", options.height, "window height")->check(CLI::Range(64, 8192))->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  options.refine.scheme = *parse_scheme(scheme);
  try {
    return viewer::run_viewer(options);
  } catch (const std::exception& e) {
    std::cerr << "surf2d-view: error: " << e.what() << "\n";
    return 1;
  }
}
