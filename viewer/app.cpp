// The viewer's frame loop (detail/viewer.h): window and renderer set-up, one
// frame (input, script step, panels, upload of what the evaluation changed,
// the cached redraw, screenshots), and the loop until the window closes.
#include "viewer/app.h"

#include <GL/glew.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gradmesh/png.h"
#include "gradmesh/view.h"
#include "subdivide/fvar.h"
#include "viewer/detail/viewer.h"
#include "viewer/gl_error.h"
#include "viewer/cornsweet_viewer.h"
#include "viewer/shading_viewer.h"

namespace surf2d::viewer {
namespace detail {

int Viewer::run() {
  if (!options_.script.empty()) {
    try {
      script_ = read_script(options_.script);
    } catch (const std::exception& e) {
      std::cerr << "surf2d-view: error: " << e.what() << "\n";
      return 1;  // a missing or malformed script is bad input (0/1/2 as for surf2d)
    }
    scripted_ = true;
  }
  RefineOptions refine = options_.refine;
  refine.limit = true;  // the picture `surf2d render` draws
  doc_.set_options(refine);
  edit_level_ = options_.edit_level >= 0 ? options_.edit_level : std::min(1, refine.levels);
  try {
    window_ = std::make_unique<Window>(options_.width, options_.height, "surf2d view", /*vsync=*/!scripted_);
    renderer_ = std::make_unique<Renderer>();
  } catch (const GlError& e) {
    std::cerr << "surf2d-view: error: " << e.what() << "\n";
    return 1;
  }
  window_->on_close = [this] { return allow_close(); };
  int fb_w = 0, fb_h = 0;
  window_->framebuffer_size(&fb_w, &fb_h);
  camera_.resize(fb_w, fb_h);
  int code = 0;
  try {
    if (!options_.file.empty()) open_file(options_.file);
    while (!quit_) {
      if (window_->should_close()) {
        if (!doc_.loaded() || !doc_.dirty()) break;
        window_->cancel_close();
        close_prompt_ = true;
        close_prompt_open_ = true;
      }
      if (!scripted_) {
        if (drag_ != Drag::None || geometry_dirty_)
          window_->poll_events();
        else
          window_->wait_events(0.05);
      }
      frame();
    }
    code = exit_code_;
  } catch (const std::exception& e) {
    std::cerr << "surf2d-view: error: " << e.what() << "\n";
    code = 1;
  }
  renderer_.reset();  // its GL objects, while the context lives
  window_.reset();
  return code;
}

/// The close button: with unsaved changes the window stays open and the
/// prompt asks what to do.
bool Viewer::allow_close() {
  if (doc_.loaded() && doc_.dirty() && !quit_) {
    close_prompt_ = true;
    close_prompt_open_ = true;
    return false;
  }
  return true;
}

void Viewer::frame() {
  const auto t0 = Clock::now();
  if (scripted_) window_->poll_events();
  int fw = 0, fh = 0;
  window_->framebuffer_size(&fw, &fh);
  if (fw > 0 && fh > 0 && (fw != camera_.width || fh != camera_.height)) camera_.resize(fw, fh);

  window_->ui_new_frame();
  handle_input();
  run_script_step();
  if (doc_.loaded() && !camera_fitted_) fit_view();
  draw_ui();
  window_->ui_finish_frame();

  rebuild_if_needed();
  DrawFlags flags;
  flags.surface = show_surface_;
  flags.background = {0.18f, 0.18f, 0.2f, 1.0f};
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (doc_.loaded())
    renderer_->draw_cached(camera_.view, camera_.width, camera_.height, flags);
  else {
    glViewport(0, 0, std::max(1, fw), std::max(1, fh));
    glClearColor(0.18f, 0.18f, 0.2f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  if (!pending_cache_shot_.empty()) {
    try {
      if (!doc_.loaded()) throw ArgumentError("screenshot: no mesh is open");
      write_png(renderer_->read_cache(), pending_cache_shot_);
      char view[200];
      std::snprintf(view, sizeof view, "%.17g %.17g %.17g %.17g", camera_.view.x0, camera_.view.y0, camera_.view.x1,
                    camera_.view.y1);
      std::cerr << "surf2d-view: cache screenshot " << pending_cache_shot_ << " (" << camera_.width << "x"
                << camera_.height << ") view " << view << "\n";
    } catch (const std::exception& e) {
      report_error(e.what());
    }
    pending_cache_shot_.clear();
  }
  window_->ui_render();
  if (!pending_ui_shot_.empty()) {
    try {
      const int w = std::max(1, fw), h = std::max(1, fh);
      const Image image = window_->read_back_buffer(w, h);
      write_png(image, pending_ui_shot_);
      std::cerr << "surf2d-view: window screenshot " << pending_ui_shot_ << " (" << w << "x" << h << ")\n";
    } catch (const std::exception& e) {
      report_error(e.what());
    }
    pending_ui_shot_.clear();
  }
  window_->swap_buffers();
  frame_ms_ = ms_since(t0);
  frame_avg_ms_ = frame_avg_ms_ == 0 ? frame_ms_ : 0.9 * frame_avg_ms_ + 0.1 * frame_ms_;
}

void Viewer::rebuild_if_needed() {
  if (!geometry_dirty_ || !doc_.loaded()) return;
  const auto t0 = Clock::now();
  // The finest level's result by reference; only what changed is uploaded
  // (the evaluator's pending change), and only its region redrawn.
  const EditEvaluator& e = doc_.eval();
  const Level& L = e.topology(e.levels());
  Box2 control_box;
  for (const Vec2& p : doc_.control().positions) control_box.add(p);
  const std::optional<Vec2> origin =
      control_box.empty()
          ? std::nullopt
          : std::optional<Vec2>(Vec2{0.5 * (control_box.x0 + control_box.x1), 0.5 * (control_box.y0 + control_box.y1)});
  const SurfaceData s{e.result_positions(), e.result_colors(),    L.face_offsets,
                      L.face_verts,         doc_.control().space, origin};
  const ResultChange& change = e.pending_result_change();
  bool full = change.all || topology_dirty_;
  if (doc_.control().has_corner_colors()) {
    // Colour seams: the colours are the face-varying values of the finest
    // level (refined on the value mesh; colour edits do not apply to them),
    // drawn on a surface split along the seams; always a full upload.
    RefineOptions fo = doc_.options();
    fo.levels = e.levels();
    FVarColors fv = refine_fvar_colors(doc_.control(), fo);
    fvar_positions_.assign(fv.values.size(), Vec2{});
    for (size_t c = 0; c < fv.corners.size() && c < L.face_verts.size(); ++c)
      fvar_positions_[static_cast<size_t>(fv.corners[c])] = s.positions[static_cast<size_t>(L.face_verts[c])];
    fvar_colors_ = std::move(fv.values);
    fvar_faces_ = std::move(fv.corners);
    const SurfaceData split{fvar_positions_, fvar_colors_, L.face_offsets, fvar_faces_, doc_.control().space, origin};
    renderer_->set_surface(split, false);
    full = true;
  } else {
    if (change.all && !topology_dirty_) {
      // The evaluator did not say what changed: find it by comparing with what
      // is uploaded (O(vertices), far cheaper than a full upload and redraw).
      // (Folds compare the float data too: a change below float precision is
      // not re-tested until the next full pass.)
      if (const auto ids = renderer_->changed_vertices(s); ids && ids->size() * 4 <= s.positions.size()) {
        if (!ids->empty()) renderer_->update_surface(s, *ids, *ids);
        full = false;
        if (show_folds_ && folds_valid_ && !ids->empty())
          folds_.update(s.positions, s.face_offsets, s.face_vertices, L.vert_face_offsets, L.vert_faces, *ids);
      }
    }
    if (full)
      renderer_->set_surface(s, !topology_dirty_);
    else if (!change.all && (!change.positions.empty() || !change.colors.empty()))
      renderer_->update_surface(s, change.positions, change.colors);
  }
  if (!show_folds_) {
    folds_valid_ = false;
  } else if (full || !folds_valid_) {
    folds_.reset(s.positions, s.face_offsets, s.face_vertices);
    folds_valid_ = true;
  } else if (!change.all && !change.positions.empty()) {
    folds_.update(s.positions, s.face_offsets, s.face_vertices, L.vert_face_offsets, L.vert_faces, change.positions);
  }
  doc_.clear_result_change();
  if (topology_dirty_) overlay_valid_ = false;
  topology_dirty_ = false;
  build_overlay();
  upload_ms_ = ms_since(t0);
  geometry_dirty_ = false;
}

}  // namespace detail

int run_viewer(const ViewerOptions& options) {
  if (options.cornsweet) return run_cornsweet_viewer(options);
  if (!options.file.empty() && is_shading_drawing(options.file)) return run_shading_viewer(options);
  detail::Viewer v(options);
  return v.run();
}

}  // namespace surf2d::viewer
