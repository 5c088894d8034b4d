#pragma once
// The interactive viewer (`surf2d-view FILE`, `surf2d view FILE`): a GLFW
// window with OpenGL 3.3 core and Dear ImGui panels. See docs/edits.md for the
// controls and the --script format.
#include <cmath>
#include <string>

#include "subdivide/refine.h"

namespace surf2d::viewer {

struct ViewerOptions {
  std::string file;          ///< opened at start (empty: none)
  std::string script;        ///< JSON list of actions run one per frame (script.h)
  int width = 1280, height = 800;  ///< initial window size
  RefineOptions refine;      ///< levels, scheme, ... (limit = true as `surf2d render` does)
  int edit_level = -1;       ///< initial edit/wireframe level (-1: 1, or 0 without refinement)
  /// Shading drawings (viewer/shading_viewer.h): Catmull-Clark steps of the
  /// surfaces; < 0: the chapter's 2 (adaptive, as `surf2d shade`).
  int shading_levels = -1;
  /// The Cornsweet mode (viewer/cornsweet_viewer.h): `file` is a photograph.
  bool cornsweet = false;
  std::string strokes;        ///< --strokes: a stroke set opened with the photo
  double lambda = 1, sigma = HUGE_VAL, weight = 0.8;  ///< the sliders' start values
  std::string channel = "luminance";
  /// Shading drawings: a photograph the drawing is shown over (§8.1.2).
  std::string over;
};

/// Runs the viewer until the window is closed or the script quits. Returns
/// the exit code: 0, 1 when a script expectation failed or the window could
/// not be created, 2 for a malformed script.
int run_viewer(const ViewerOptions& options);

}  // namespace surf2d::viewer
