#pragma once
// The viewer's Cornsweet mode (`surf2d view photo.jpg --cornsweet`, chapter
// 8): the photograph with the stroke-driven Cornsweet result; paint edge,
// barrier and texture strokes with the mouse (brush width, eraser), move the
// lambda, sigma and w sliders, toggle before/after, the strokes, the curves
// and the control meshes, save the strokes (SVG) and the result (atomic
// writes). The logic is viewer/cornsweet_session.h; this file is the window,
// the panel, the input and the --script actions (docs/strokes.md, "The
// viewer").
#include <string>
#include <vector>

#include "viewer/app.h"
#include "viewer/script.h"

namespace surf2d::viewer {

/// Runs the Cornsweet mode until the window closes or the script quits; the
/// exit codes of run_viewer() (1 also for a photo or stroke file that cannot
/// be read, before any window opens).
int run_cornsweet_viewer(const ViewerOptions& options);

/// The Cornsweet mode's --script actions (names and fields).
const std::vector<ScriptActionSpec>& cornsweet_script_action_specs();

}  // namespace surf2d::viewer
