#pragma once
// What the viewer's document modes share (the shading mode,
// shading_viewer.cpp, and the Cornsweet mode, cornsweet_viewer.cpp): reading
// a mode's --script, the frame loop, the start and end of a frame (events,
// framebuffer size, the pending window screenshot, the swap), one script
// step through a mode's table of actions, the actions and checks both modes
// take the same way, and Shell, the window, renderer, camera and script
// state each mode's viewer is built on.
#include <algorithm>
#include <chrono>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "viewer/app.h"
#include "viewer/camera.h"
#include "viewer/gl_renderer.h"
#include "viewer/script.h"
#include "viewer/window.h"

namespace surf2d::viewer::mode {

using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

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

/// A row of a mode's table of --script actions: the action's name, the
/// fields it takes and its handler on viewer V.
template <class V>
struct ActionRow {
  using Handler = void (*)(V&, const ActionCall&);
  const char* name;
  std::vector<std::string> fields;
  Handler run;
};

/// The specs (name, fields) of a mode's table of rows {name, fields, run}
/// (one table per viewer type V, made once).
template <class V>
const std::vector<ScriptActionSpec>& specs_of(const std::vector<ActionRow<V>>& rows) {
  static const std::vector<ScriptActionSpec> specs = [&] {
    std::vector<ScriptActionSpec> s;
    for (const auto& row : rows) s.push_back({row.name, row.fields});
    return s;
  }();
  return specs;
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

/// "view": the action's "rect" [x0, y0, x1, y1].
View view_rect(const ActionCall& a);
/// "zoom": the camera zoomed by "factor" about "at" (pixels; default the
/// middle of the view).
void zoom(Camera& camera, const ActionCall& a);
/// "wait": the action's "frames" (at least 0).
int wait_frames(const ActionCall& a);
/// " [LABEL]" for a "stats" action with a "label", else "".
std::string stats_label(const ActionCall& a);
/// "quit": sets *quit; with unsaved `what` ("changes", "strokes") and no
/// "discard": true, says so and sets *exit_code 1.
void quit(const ActionCall& a, bool unsaved, const std::string& what, int* exit_code, bool* quit);

/// A mode's panel: an auto-resized window `title` at the top left, `width`
/// pixels wide, its items `item_width` wide; end_panel() closes it.
void begin_panel(const char* title, float width, float item_width);
void end_panel();
/// The last error, in red, if there is one.
void error_text(const std::string& error);

/// The checks of an "expect" action: the first failure is kept. Checks
/// "error_contains" and "no_error" against the last error at once.
class Expectation {
 public:
  Expectation(const ActionCall& a, const std::string& last_error);
  void fail(const std::string& failure) {
    if (failure_.empty()) failure_ = failure;
  }
  /// Prints the failure, if any, and then sets *exit_code 1 and *quit.
  void finish(int* exit_code, bool* quit) const;

 private:
  std::string where_, failure_;
};

/// What a document mode's viewer holds besides its document: the window, the
/// renderer (the overlay), the camera, the last error, the script, the
/// mouse's previous state; and the steps every mode takes the same way.
class Shell {
 public:
  explicit Shell(const ViewerOptions& o) : options_(o) {}

 protected:
  /// Reads --script against the mode's `specs`; false after printing the
  /// error (the command exits 2).
  bool read_script(const std::vector<ScriptActionSpec>& specs) {
    script_.scripted = !options_.script.empty();
    return mode::read_script(options_.script, specs, &script_.actions);
  }
  /// Opens the window titled `title`, the renderer and then the mode's own GL
  /// objects (`open_layers`); sizes the camera to the framebuffer. Closing
  /// the window while `unsaved()` is refused once with `unsaved_message`
  /// (through `report`); a second close goes through. False after printing
  /// a GL error (the command exits 1).
  bool open_window(const std::string& title, const std::function<void()>& open_layers,
                   const std::function<bool()>& unsaved, const std::string& unsaved_message,
                   const std::function<void(const std::string&)>& report);
  /// The frame loop (loop() above) until quit_ or the window closes; then
  /// `close_layers` (the mode's GL objects), the renderer and the window go.
  int run_loop(const std::function<bool()>& busy, const std::function<void()>& frame,
               const std::function<void()>& close_layers);
  /// One frame: events, the framebuffer size and the camera; the view
  /// fitted (`fit`) on the first frame; the UI frame around `ui` (input,
  /// script step, panel), then `after_ui`; the framebuffer cleared,
  /// `draw_picture`, the overlay; the window screenshot, if one is pending
  /// (errors to `report`), and the swap. Returns the frame's milliseconds.
  double run_frame(const std::function<void()>& fit, const std::function<void()>& ui,
                   const std::function<void()>& after_ui, const std::function<void()>& draw_picture,
                   const std::function<void(const std::string&)>& report);
  /// The mouse state of this frame kept for the next.
  void keep_mouse(Vec2 cursor, bool left, bool other) {
    last_cursor_ = cursor;
    prev_left_ = left;
    prev_other_ = other;
  }

  ViewerOptions options_;
  std::unique_ptr<Window> window_;
  std::unique_ptr<Renderer> renderer_;
  Camera camera_;
  std::string error_;
  bool fitted_ = false, quit_ = false;
  bool prev_left_ = false, prev_other_ = false;
  Vec2 last_cursor_{};
  ScriptState script_;
  int exit_code_ = 0;
  std::string pending_window_shot_;
};

}  // namespace surf2d::viewer::mode
