#pragma once
// The viewer's shading mode (`surf2d view DRAWING.{json,svg}`): the shaded
// picture of a shading drawing (chapter 5) with the curves, control points
// and (toggles) the control meshes and the P_{i,3} fall-off curves overlaid;
// select a curve or a control point, change its extent, height, shape
// (alpha, beta) and colour in the panel, drag control points; undo/redo and
// atomic saves. The logic is viewer/shading_session.h; this file is the
// window, the panel, the input and the --script actions (docs/shading.md,
// "The viewer").
#include <string>
#include <vector>

#include "viewer/app.h"
#include "viewer/script.h"

namespace surf2d::viewer {

/// True when `path` names a shading drawing rather than a mesh: *.svg, or a
/// *.json (not *.gmesh.json) whose top level has "curves" or "layers".
bool is_shading_drawing(const std::string& path);

/// Runs the shading mode until the window closes or the script quits; the
/// exit codes of run_viewer().
int run_shading_viewer(const ViewerOptions& options);

/// The shading mode's --script actions (names and fields).
const std::vector<ScriptActionSpec>& shading_script_action_specs();

}  // namespace surf2d::viewer
