// The viewer's shading mode (shading_viewer.h, detail/shading_viewer.h):
// opening the drawing and the window, the frame (the shaded picture as a
// texture, 1:1 with the framebuffer, only its recomposed rectangle uploaded
// after an edit, under the overlay), the picture update, mouse and keys. The
// panel is shading_panel.cpp, the --script actions shading_script.cpp.
#include "viewer/shading_viewer.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "core/file_kind.h"
#include "core/json_read.h"
#include "viewer/detail/shading_viewer.h"

namespace surf2d::viewer {

bool is_shading_drawing(const std::string& path) {
  std::string lower = path;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  auto ends = [&](const std::string& s) { return lower.size() >= s.size() && lower.compare(lower.size() - s.size(), s.size(), s) == 0; };
  if (ends(".svg")) {
    // An SVG with mesh gradients opens as a gradient mesh (document.cpp).
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return detect_file_kind(text) != FileKind::SvgMeshGradient;
  }
  if (!ends(".json") || ends(".gmesh.json")) return false;
  // A mesh JSON has "vertices"; a drawing has "curves" or "layers" (or is a
  // list of curves). Only the top level is looked at; a file that does not
  // parse goes to the mesh reader, whose message names it.
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    const nlohmann::json j = parse_json_text(text, path);
    if (j.is_array()) return true;
    return j.is_object() && !j.contains("vertices") && (j.contains("curves") || j.contains("layers"));
  } catch (const std::exception&) {
    return false;
  }
}

namespace detail {

int ShadingViewer::run() {
  if (!read_script(shading_script_action_specs())) return 2;
  // Open before the window: a bad drawing is an error of the command (exit 1).
  try {
    shading::SceneOptions so;
    if (options_.shading_levels >= 0) so.levels = options_.shading_levels;
    so.threads = options_.refine.threads;  // --threads (core/parallel.h)
    if (options_.over.empty()) session_.open(options_.file, so);
    else session_.open_over(options_.file, options_.over, so);
    for (const auto& w : session_.warnings()) std::cerr << "surf2d-view: warning: " << options_.file << ": " << w << "\n";
    std::snprintf(save_buffer_, sizeof save_buffer_, "%s", session_.default_save_path().c_str());
    if (session_.over())
      std::snprintf(result_buffer_, sizeof result_buffer_, "%s",
                    (std::filesystem::path(options_.over).stem().string() + ".shaded.png").c_str());
  } catch (const std::exception& e) {
    std::cerr << "surf2d-view: error: " << e.what() << "\n";
    return 1;
  }
  if (!open_window(
          "surf2d view: " + options_.file,
          [this] {
            picture_ = std::make_unique<PictureLayer>();
            if (session_.over()) photo_ = std::make_unique<PhotoLayer>();
          },
          [this] { return session_.dirty(); }, "unsaved changes: save (Ctrl+S) or close again to discard them",
          [this](const std::string& m) { report_error(m); }))
    return 1;
  return run_loop([this] { return drag_ != Drag::None || picture_dirty_ || overlay_dirty_; }, [this] { frame(); },
                  [this] {
                    picture_.reset();
                    photo_.reset();
                  });
}

void ShadingViewer::report_error(const std::string& m) {
  error_ = m;
  std::cerr << "surf2d-view: error: " << m << "\n";
}

void ShadingViewer::frame() {
  frame_ms_ = run_frame(
      [this] { fit(); },
      [this] {
        handle_input();
        run_script_step();
        draw_ui();
      },
      [this] { update_picture(); },
      [this] {
        if (photo_) photo_->draw(camera_.view);
        else picture_->draw(camera_.height);
      },
      [this](const std::string& m) { report_error(m); });
}

void ShadingViewer::update_picture() {
  const View& v = camera_.view;
  const bool view_changed = shown_w_ != camera_.width || shown_h_ != camera_.height || !(v.x0 == shown_view_.x0) ||
                            !(v.y0 == shown_view_.y0) || !(v.x1 == shown_view_.x1) || !(v.y1 == shown_view_.y1);
  // over a photograph the picture is the photo's pixels: the camera only moves the texture
  if ((view_changed && !photo_) || picture_dirty_) {
    try {
      const auto t0 = mode::Clock::now();
      session_.set_view(camera_.view, camera_.width, camera_.height);
      const Image& image = session_.render();
      render_ms_ = mode::ms_since(t0);
      last_ = session_.last_update();
      last_valid_ = true;
      const auto t1 = mode::Clock::now();
      if (photo_) {
        photo_->upload(session_.over_result().image, nullptr);
        uploaded_px_ = static_cast<long long>(session_.over_result().image.pixel_count());
      } else {
        uploaded_px_ =
            picture_->upload(image, view_changed ? shading::Window{0, 0, image.width, image.height} : last_.recomposed);
      }
      upload_ms_ = mode::ms_since(t1);
    } catch (const std::exception& e) {
      report_error(e.what());  // the session took the edit back
      overlay_dirty_ = true;
      picture_dirty_ = true;  // render the restored drawing next frame
      shown_view_ = camera_.view;
      shown_w_ = camera_.width;
      shown_h_ = camera_.height;
      return;
    }
    shown_view_ = camera_.view;
    shown_w_ = camera_.width;
    shown_h_ = camera_.height;
    picture_dirty_ = false;
    overlay_dirty_ = true;
  }
  if (overlay_dirty_) {
    renderer_->set_overlay(session_.overlay(show_, camera_.units_per_pixel()));
    overlay_dirty_ = false;
  }
}

void ShadingViewer::handle_input() {
  ImGuiIO& io = ImGui::GetIO();
  const Vec2 cursor = window_->cursor(camera_.width, camera_.height);
  const bool left = window_->left_button(), other = window_->other_button();
  const double scroll = window_->take_scroll();
  if (drag_ == Drag::None) {
    if (!io.WantCaptureMouse) {
      if (scroll != 0) camera_.zoom_about(cursor, std::pow(1.15, scroll));
      if (left && !prev_left_) {
        const ShadingSelection s = session_.pick(camera_.to_mesh(cursor), kPickRadius * camera_.units_per_pixel());
        if (s.any()) {
          ShadingSelection keep = s;
          if (session_.selection().layer == s.layer && session_.selection().curve == s.curve)
            keep.side = session_.selection().side;  // clicking along the curve keeps the chosen side
          session_.select(keep);
          overlay_dirty_ = true;
          drag_ = s.point >= 0 ? Drag::Point : Drag::None;
        } else {
          session_.select({});
          overlay_dirty_ = true;
          drag_ = Drag::Pan;
        }
      } else if (other && !prev_other_) {
        drag_ = Drag::Pan;
      }
    }
  } else {
    try {
      if (drag_ == Drag::Pan && !(cursor == last_cursor_)) {
        camera_.pan(Vec2{cursor.x - last_cursor_.x, cursor.y - last_cursor_.y});
      } else if (drag_ == Drag::Point && !(cursor == last_cursor_)) {
        session_.preview_move(session_.selection().point, camera_.to_mesh(cursor));
        overlay_dirty_ = true;
      }
      if (!left && !other) {
        if (drag_ == Drag::Point && session_.moving()) {
          session_.end_move();  // meshes the layer again
          edited();
        }
        drag_ = Drag::None;
      }
    } catch (const std::exception& e) {
      drag_ = Drag::None;
      if (session_.moving()) session_.end_move();
      overlay_dirty_ = true;
      report_error(e.what());
    }
  }
  keep_mouse(cursor, left, other);

  const bool ctrl = window_->ctrl_down(), shift = window_->shift_down();
  const bool z = window_->key_pressed(GLFW_KEY_Z), y = window_->key_pressed(GLFW_KEY_Y),
             s = window_->key_pressed(GLFW_KEY_S), f = window_->key_pressed(GLFW_KEY_F),
             m = window_->key_pressed(GLFW_KEY_M), p = window_->key_pressed(GLFW_KEY_P),
             esc = window_->key_pressed(GLFW_KEY_ESCAPE), del = window_->key_pressed(GLFW_KEY_DELETE),
             ins = window_->key_pressed(GLFW_KEY_INSERT);
  if (io.WantCaptureKeyboard || drag_ != Drag::None) return;
  try {
    if (ctrl && z && !shift && session_.undo()) edited();
    if (ctrl && (y || (z && shift)) && session_.redo()) edited();
    if (ctrl && s) save("");
    if (!ctrl && f) fit();
    if (!ctrl && m) {
      show_.meshes = !show_.meshes;
      overlay_dirty_ = true;
    }
    if (!ctrl && p) {
      show_.falloff = !show_.falloff;
      overlay_dirty_ = true;
    }
    if (esc) {
      session_.select({});
      overlay_dirty_ = true;
    }
    // Delete: the selected control point, else the selected curve; Insert: a
    // point after the selected one
    if (del && session_.selection().any()) {
      if (session_.selection().point >= 0) act([&] { session_.delete_point(session_.selection().point); });
      else act([&] { session_.delete_curve(); });
    }
    if (ins && session_.selection().point >= 0) act([&] { session_.insert_point(session_.selection().point); });
  } catch (const std::exception& e) {
    report_error(e.what());
  }
}

void ShadingViewer::save(const std::string& path) {
  try {
    session_.save(path);
    std::cerr << "surf2d-view: saved " << (path.empty() ? session_.default_save_path() : path) << "\n";
  } catch (const std::exception& e) {
    report_error(e.what());
  }
}

void ShadingViewer::save_result(const std::string& path) {
  try {
    session_.save_result(path);
    std::cerr << "surf2d-view: saved the result to " << path << "\n";
  } catch (const std::exception& e) {
    report_error(e.what());
  }
}

}  // namespace detail

int run_shading_viewer(const ViewerOptions& options) {
  detail::ShadingViewer v(options);
  return v.run();
}

}  // namespace surf2d::viewer
