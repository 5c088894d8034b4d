#pragma once
// Internal: the viewer's Cornsweet mode (viewer/cornsweet_viewer.h), by layer:
//   cornsweet_viewer.cpp  opening, the frame, the update, the overlay, mouse and keys
//   cornsweet_panel.cpp   the Dear ImGui panel
//   cornsweet_script.cpp  the table of --script actions
// on the shell both document modes share (viewer/mode_shell.h), the photo as
// a texture (viewer/picture_layers.h) and the logic in
// viewer/cornsweet_session.h. Not installed (detail/).
#include <iostream>
#include <memory>
#include <string>

#include "viewer/cornsweet_session.h"
#include "viewer/mode_shell.h"
#include "viewer/picture_layers.h"

namespace surf2d::viewer::detail {

class CornsweetViewer : public mode::Shell {
 public:
  explicit CornsweetViewer(const ViewerOptions& o) : Shell(o) {}
  int run();
  struct Actions;  // cornsweet_script.cpp

 private:
  struct Show {
    bool before = false, strokes = true, curves = true, meshes = false;
  };

  void frame();
  void update_result();
  void handle_input();
  void draw_ui();  // cornsweet_panel.cpp
  Overlay overlay() const;
  void report_error(const std::string& m) {
    error_ = m;
    std::cerr << "surf2d-view: error: " << m << "\n";
  }
  void changed() { result_dirty_ = picture_dirty_ = overlay_dirty_ = true; }
  void fit() {
    camera_.fit(View{0, 0, double(session_.width()), double(session_.height())});
    overlay_dirty_ = true;
  }
  /// Runs `step` (a session call); an error is shown in the panel.
  template <class F>
  void attempt(F&& step) {
    try {
      step();
    } catch (const std::exception& e) {
      report_error(e.what());
    }
  }
  void save_strokes(const std::string& path) {
    attempt([&] {
      session_.save_strokes(path);
      std::cerr << "surf2d-view: saved the strokes to " << path << "\n";
    });
  }
  void save_result(const std::string& path) {
    attempt([&] {
      update_result();
      session_.save_result(path);
      std::cerr << "surf2d-view: saved the result to " << path << "\n";
    });
  }
  void export_curves(const std::string& path, const strokes::ShadingCurveOptions& o) {
    attempt([&] {
      update_result();
      session_.export_shading_curves(path, o);
      std::cerr << "surf2d-view: wrote the shading curves to " << path << "\n";
    });
  }
  void load_strokes(const std::string& path) {
    attempt([&] {
      session_.load_strokes(path);
      changed();
    });
  }
  void set(const CornsweetSettings& s) {
    attempt([&] {
      session_.set_settings(s);
      changed();
    });
  }
  void run_script_step();  // cornsweet_script.cpp

  std::unique_ptr<PhotoLayer> photo_;
  CornsweetSession session_;
  Show show_;
  bool result_dirty_ = true, picture_dirty_ = true, overlay_dirty_ = true;
  bool failed_ = false;  // the last update threw: the picture shows the photo
  // the brush
  BrushRole role_ = BrushRole::Edge;
  float brush_ = 16;
  bool eraser_ = false, erased_ = false;
  enum class Drag { None, Pan, Paint, Erase } drag_ = Drag::None;
  PaintedStroke painting_;
  Vec2 cursor_photo_{};
  // panel
  char strokes_path_[1024] = {}, result_path_[1024] = {}, curves_path_[1024] = {};
  // timing
  double update_ms_ = 0, upload_ms_ = 0, frame_ms_ = 0;
};

}  // namespace surf2d::viewer::detail
