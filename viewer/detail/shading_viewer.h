#pragma once
// Internal: the viewer's shading mode (viewer/shading_viewer.h), by layer:
//   shading_viewer.cpp  opening, the frame, the picture update, mouse and keys
//   shading_panel.cpp   the Dear ImGui panel
//   shading_script.cpp  the table of --script actions
// on the shell both document modes share (viewer/mode_shell.h), the picture
// as a texture (viewer/picture_layers.h) and the logic in
// viewer/shading_session.h. Not installed (detail/).
#include <memory>
#include <string>
#include <vector>

#include "viewer/mode_shell.h"
#include "viewer/picture_layers.h"
#include "viewer/shading_session.h"

namespace surf2d::viewer::detail {

class ShadingViewer : public mode::Shell {
 public:
  explicit ShadingViewer(const ViewerOptions& o) : Shell(o) {}
  int run();

  // the script table (shading_script.cpp) reaches in
  struct Actions;

  static constexpr double kPickRadius = 9.0;  // pixels

 private:
  void frame();
  void update_picture();
  void handle_input();
  void draw_ui();  // shading_panel.cpp
  void save(const std::string& path);
  void save_result(const std::string& path);
  void report_error(const std::string& m);
  void edited() {
    picture_dirty_ = true;
    overlay_dirty_ = true;
  }
  void fit() {
    if (session_.loaded()) camera_.fit(session_.default_view());
    picture_dirty_ = overlay_dirty_ = true;
  }
  void change(const AttributeChange& c, bool merge) {
    act([&] { session_.change_attributes(c, merge); });
  }
  /// Runs an edit of the session; a refusal is shown in the panel.
  template <class F>
  void act(F&& edit) {
    try {
      edit();
      edited();
    } catch (const std::exception& e) {
      report_error(e.what());
    }
  }
  /// A new open curve of 4 points across the middle of the view, in `layer`.
  void add_curve_in_view(int layer) {
    const View& v = camera_.view;
    const double y = 0.5 * (v.y0 + v.y1), w = v.x1 - v.x0;
    std::vector<Vec2> pts;
    for (int k = 0; k < 4; ++k) pts.push_back({v.x0 + w * (0.3 + 0.4 * k / 3.0), y});
    act([&] { session_.add_curve(layer, pts, false); });
  }
  void run_script_step();  // shading_script.cpp

  std::unique_ptr<PictureLayer> picture_;
  std::unique_ptr<PhotoLayer> photo_;  ///< over a photograph: the result through the camera
  ShadingSession session_;
  ShadingOverlayFlags show_;
  bool picture_dirty_ = true, overlay_dirty_ = true;
  View shown_view_{};
  int shown_w_ = 0, shown_h_ = 0;
  // input
  enum class Drag { None, Pan, Point } drag_ = Drag::None;
  // panel
  char save_buffer_[1024] = {};
  char result_buffer_[1024] = {};
  // timing (ms) and what the last picture update did
  double frame_ms_ = 0, render_ms_ = 0, upload_ms_ = 0;
  long long uploaded_px_ = 0;
  ShadingUpdate last_{};
  bool last_valid_ = false;
};

}  // namespace surf2d::viewer::detail
