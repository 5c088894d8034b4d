#pragma once
// Internal: the state of one run of the viewer (viewer/app.h) and where each
// part of it lives, in the manner of pmp-library's viewer:
//   window.h / .cpp          the GLFW window, GL context, ImGui backends, raw input
//   gl_renderer.h            the OpenGL drawing (renderer_*.cpp, gl_program.cpp, shaders/)
//   app.cpp                  the frame loop, the upload of evaluation results
//   input.cpp                mouse and keyboard: picking, drags, shortcuts
//   actions.cpp              what the user can do to the document and the view
//                            (open, save, levels, scheme, screenshots, ...)
//   script_actions.cpp       the table of --script actions (name, fields, handler)
//   panels.cpp               the Dear ImGui panels and prompts
//   edit_overlay.cpp         the overlay: wireframe, markers, weight handles, folds
// Not installed (detail/).
#include <array>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "viewer/app.h"
#include "viewer/camera.h"
#include "viewer/document.h"
#include "viewer/fold_tracker.h"
#include "viewer/gl_renderer.h"
#include "viewer/script.h"
#include "viewer/window.h"

namespace surf2d::viewer::detail {

using Clock = std::chrono::steady_clock;

inline double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

/// Pick radius in pixels.
inline constexpr double kPickRadius = 9.0;
/// Levels whose vertex count exceeds this are drawn without vertex markers.
inline constexpr int kMaxMarkers = 200000;

struct ScriptActions;  // script_actions.cpp

class Viewer {
 public:
  explicit Viewer(const ViewerOptions& options) : options_(options) {}
  int run();

 private:
  friend struct ScriptActions;

  // app.cpp: per frame
  void frame();
  void rebuild_if_needed();
  bool allow_close();
  // edit_overlay.cpp
  void build_overlay();
  // input.cpp
  void handle_input();
  int pick_vertex(Vec2 screen) const;
  std::optional<std::pair<int, int>> pick_weight_handle(Vec2 screen) const;
  // panels.cpp
  void draw_ui();
  // actions.cpp
  void open_file(const std::string& path);
  void save(const std::string& path);
  void screenshot(const std::string& path, std::optional<int> width, std::optional<int> height,
                  const std::string& view_mode, bool overlays);
  void fit_view();
  void set_levels(int levels);
  void set_edit_level(int level);
  void set_scheme(Scheme scheme);
  void answer_close(const std::string& answer);
  void report_error(const std::string& message);
  void changed() { geometry_dirty_ = true; }
  // script_actions.cpp
  void run_script_step();
  void run_action(const ScriptAction& a);

  ViewerOptions options_;
  std::unique_ptr<Window> window_;      // (declared before renderer_: destroyed after it)
  std::unique_ptr<Renderer> renderer_;  // needs the window's GL context
  Document doc_;
  Camera camera_;
  bool geometry_dirty_ = true, camera_fitted_ = false, topology_dirty_ = true;

  int edit_level_ = 1;
  int selected_ = -1;
  bool show_surface_ = true, show_wire_ = true, show_folds_ = true, show_weights_ = true;
  ColorEditMode color_mode_ = ColorEditMode::Offset;
  float picker_[3] = {1, 0.5f, 0};
  // The corner controls (level 0): the sharpness to set, and the outline angle.
  float corner_sharpness_ = 1.0f, corner_angle_ = 135.0f;
  bool corner_infinite_ = true;
  std::string error_;
  bool error_popup_ = false;
  Warnings warnings_;
  FoldTracker folds_;
  // Corner colours (face-varying): the surface drawn split along its colour
  // seams, one vertex per colour value (subdivide/fvar.h).
  std::vector<Vec2> fvar_positions_;
  std::vector<std::array<double, 3>> fvar_colors_;
  std::vector<int> fvar_faces_;
  bool folds_valid_ = false;
  // the overlay as uploaded (build_overlay())
  struct OverlayKey {
    int level = -1;
    bool wire = false, handles = false, folds = false, markers = false;
    int vertices = 0, edges = 0;
    std::map<int, double> corners;  ///< the control corners the level-0 markers show (empty elsewhere)
    bool operator==(const OverlayKey&) const = default;
  };
  Overlay overlay_;
  OverlayKey overlay_key_;
  bool overlay_valid_ = false;
  std::vector<Vec2> overlay_positions_;  ///< edit level data the overlay shows
  std::vector<std::array<double, 3>> overlay_colors_;
  std::vector<int> overlay_edited_;                        ///< edited vertices of the edit level shown
  std::map<std::pair<int, int>, double> overlay_weights_;  ///< weights the handles show
  int overlay_handle_lines_ = 0, overlay_handle_points_ = 0, overlay_selection_points_ = -1;
  bool prev_left_ = false, prev_other_ = false;
  char path_buffer_[1024] = {};
  char save_as_buffer_[1024] = {};
  char shot_buffer_[1024] = "screenshot.png";
  std::string pending_ui_shot_;     ///< window capture (with the panels) at the end of this frame
  std::string pending_cache_shot_;  ///< capture of the cached picture after this frame's redraw

  // drag state
  enum class Drag { None, Pan, Vertex, Weight } drag_ = Drag::None;
  Vec2 drag_start_screen_{}, last_cursor_{};
  std::pair<int, int> drag_edge_{-1, -1};
  bool close_prompt_ = false, quit_ = false;
  bool close_prompt_open_ = false;  ///< the unsaved-changes prompt waits for an answer

  // timing
  double frame_ms_ = 0, frame_avg_ms_ = 0, eval_ms_ = 0, upload_ms_ = 0;

  // script
  std::vector<ScriptAction> script_;
  size_t script_next_ = 0;
  int wait_frames_ = 0;
  int exit_code_ = 0;
  bool scripted_ = false;
};

}  // namespace surf2d::viewer::detail
