#pragma once
// What the viewer's document modes share (the shading mode,
// shading_viewer.cpp, and the Cornsweet mode, cornsweet_viewer.cpp): reading
// a mode's --script, the frame loop, the start and end of a frame (events,
// framebuffer size, the pending window screenshot, the swap), and one script
// step through a mode's table of actions.
#include <algorithm>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "viewer/camera.h"
#include "viewer/script.h"
#include "viewer/window.h"

namespace surf2d::viewer::mode {

/// Reads `path` (empty: no script) against `specs`. Returns false after
/// printing the error (the caller exits 2: a malformed script is bad usage).
bool read_script(const std::string& path, const std::vector<ScriptActionSpec>& specs,
                 std::vector<ScriptAction>* script);

/// Runs `frame` until `done()` or the window closes; between frames, unless
/// scripted, polls events when `busy()` and otherwise waits up to 50 ms.
/// Returns `exit_code()` at the end, 1 after an exception (printed).
int loop(Window& window, bool scripted, const std::function<bool()>& done, const std::function<bool()>& busy,
         const std::function<void()>& frame, const std::function<int()>& exit_code);

/// The start of a frame: events (scripted), the framebuffer size (into *fw,
/// *fh), the camera resized to it.
void begin_frame(Window& window, Camera& camera, bool scripted, int* fw, int* fh);
/// The end: the UI drawn, the pending window screenshot written (and
/// cleared; errors go to `report`), the buffers swapped.
void end_frame(Window& window, std::string* pending_shot, int fw, int fh,
               const std::function<void(const std::string&)>& report);

/// The script's state in a mode.
struct ScriptState {
  std::vector<ScriptAction> actions;
  std::size_t next = 0;
  int wait_frames = 0;
  bool scripted = false;
};

/// The specs (name, fields) of a table of rows {name, fields, run}.
template <class Row>
std::vector<ScriptActionSpec> specs_of(const std::vector<Row>& rows) {
  std::vector<ScriptActionSpec> s;
  for (const auto& row : rows) s.push_back({row.name, row.fields});
  return s;
}

/// Runs the next action of `st` (one a frame; none while waiting) through
/// `rows` on viewer `v`. A wrong field type sets *exit_code 2 and *quit; any
/// other error goes to `report` (shown in the window) and the script goes on.
template <class V, class Row>
void script_step(V& v, const std::vector<Row>& rows, ScriptState& st, int* exit_code, bool* quit,
                 const std::function<void(const std::string&)>& report) {
  if (!st.scripted || *quit) return;
  if (st.wait_frames > 0) {
    --st.wait_frames;
    return;
  }
  if (st.next >= st.actions.size()) return;
  const ScriptAction& s = st.actions[st.next++];
  const ActionCall call{s.args, "script action " + std::to_string(s.index) + " (" + s.name + ")"};
  const auto row = std::find_if(rows.begin(), rows.end(), [&](const Row& r) { return s.name == r.name; });
  try {
    if (row != rows.end()) row->run(v, call);
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "surf2d-view: " << call.where << ": wrong field type: " << e.what() << "\n";
    *exit_code = 2;
    *quit = true;
  } catch (const std::exception& e) {
    report(call.where + ": " + e.what());
  }
}

}  // namespace surf2d::viewer::mode
