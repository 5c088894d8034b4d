// The viewer's Cornsweet mode (cornsweet_viewer.h, detail/cornsweet_viewer.h):
// opening the photo, its strokes and the window, the frame (the photo as a
// texture drawn through the camera, uploaded after each update, under the
// overlay), the update, the overlay (curves, control meshes, the brush),
// mouse and keys. The panel is cornsweet_panel.cpp, the --script actions
// cornsweet_script.cpp.
#include "viewer/cornsweet_viewer.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.h"
#include "viewer/detail/cornsweet_viewer.h"

namespace surf2d::viewer {
namespace detail {
namespace {

constexpr Rgba kCurveColor{1.0f, 0.85f, 0.1f, 1.0f};
constexpr Rgba kMeshColor{0.1f, 0.9f, 1.0f, 0.55f};
constexpr Rgba kBrushColor{1, 1, 1, 0.9f};
constexpr Rgba kEraserColor{1.0f, 0.4f, 0.3f, 0.9f};

}  // namespace

int CornsweetViewer::run() {
  if (!read_script(cornsweet_script_action_specs())) return 2;
  // Open before the window: a bad photo or stroke file is an error of the command (exit 1).
  try {
    if (options_.file.empty()) throw ArgumentError("--cornsweet needs a photograph: surf2d view PHOTO.jpg --cornsweet");
    CornsweetSettings s;
    s.lambda = options_.lambda;
    s.sigma = options_.sigma;
    s.weight = options_.weight;
    s.threads = options_.refine.threads;
    const auto ch = strokes::parse_channel(options_.channel);
    if (!ch) throw ArgumentError("--channel " + options_.channel + ": use luminance, grey, rgb, chroma or saturation");
    s.channel = *ch;
    session_.open(options_.file, options_.strokes, s);
    // saved in the current directory (the photo's folder may not be writable),
    // never over the opened stroke file: the viewer writes opened strokes as
    // pixel runs, which would replace the paths an illustrator drew
    const std::string stem = std::filesystem::path(options_.file).stem().string();
    const std::string strokes_default =
        options_.strokes.empty() ? stem + ".strokes.svg"
                                 : std::filesystem::path(options_.strokes).stem().string() + ".edited.svg";
    std::snprintf(strokes_path_, sizeof strokes_path_, "%s", strokes_default.c_str());
    std::snprintf(result_path_, sizeof result_path_, "%s", (stem + ".cornsweet.png").c_str());
    std::snprintf(curves_path_, sizeof curves_path_, "%s", (stem + ".curves.json").c_str());
  } catch (const std::exception& e) {
    std::cerr << "surf2d-view: error: " << e.what() << "\n";
    return 1;
  }
  if (!open_window(
          "surf2d view --cornsweet: " + options_.file, [this] { photo_ = std::make_unique<PhotoLayer>(); },
          [this] { return session_.strokes_dirty(); },
          "unsaved strokes: save them (Ctrl+S) or close again to discard them",
          [this](const std::string& m) { report_error(m); }))
    return 1;
  return run_loop([this] { return drag_ != Drag::None || result_dirty_ || picture_dirty_ || overlay_dirty_; },
                  [this] { frame(); }, [this] { photo_.reset(); });
}

void CornsweetViewer::frame() {
  frame_ms_ = run_frame(
      [this] { fit(); },
      [this] {
        handle_input();
        run_script_step();
        update_result();
        draw_ui();
      },
      [this] {
        if (overlay_dirty_) {
          renderer_->set_overlay(overlay());
          overlay_dirty_ = false;
        }
      },
      [this] { photo_->draw(camera_.view); }, [this](const std::string& m) { report_error(m); });
}

/// Reruns the pipeline after a change (what changed only) and uploads the picture.
void CornsweetViewer::update_result() {
  if (result_dirty_) {
    result_dirty_ = false;
    const auto t0 = mode::Clock::now();
    try {
      session_.update();
      failed_ = false;
    } catch (const std::exception& e) {
      failed_ = true;
      report_error(e.what());
    }
    update_ms_ = mode::ms_since(t0);
    picture_dirty_ = overlay_dirty_ = true;
  }
  if (picture_dirty_ && photo_) {
    const auto t0 = mode::Clock::now();
    const bool after = !show_.before && !failed_ && session_.has_result();
    const std::vector<std::uint8_t> roles = show_.strokes ? session_.stroke_roles() : std::vector<std::uint8_t>{};
    photo_->upload(after ? session_.result().r.output : session_.photo(), show_.strokes ? &roles : nullptr);
    upload_ms_ = mode::ms_since(t0);
    picture_dirty_ = false;
  }
}

Overlay CornsweetViewer::overlay() const {
  Overlay o;
  auto line = [&](Vec2 a, Vec2 b, const Rgba& c) { o.add_line(a, b, c); };
  if (session_.has_result() && !failed_) {
    const cornsweet::Result& r = session_.result().r;
    if (show_.meshes)
      for (const offset::MeshLayout& m : r.meshes.layouts) {
        for (std::size_t i = 0; i < m.columns.size(); ++i) {
          const offset::MeshColumn& c = m.columns[i];
          line(c.base, c.outer, kMeshColor);
          const bool last = i + 1 == m.columns.size();
          if (last && !m.closed) continue;
          const offset::MeshColumn& d = m.columns[last ? 0 : i + 1];
          line(c.outer, d.outer, kMeshColor);
        }
      }
    if (show_.curves)
      for (const cornsweet::Chain& c : r.network.chains) o.add_polyline(c.points, c.closed, kCurveColor);
  }
  // the brush outline at the cursor, and the stroke being painted
  const double r = 0.5 * brush_;
  const int n = 48;
  for (int k = 0; k < n; ++k) {
    const double a0 = 2 * M_PI * k / n, a1 = 2 * M_PI * (k + 1) / n;
    line({cursor_photo_.x + r * std::cos(a0), cursor_photo_.y + r * std::sin(a0)},
         {cursor_photo_.x + r * std::cos(a1), cursor_photo_.y + r * std::sin(a1)}, eraser_ ? kEraserColor : kBrushColor);
  }
  for (std::size_t i = 0; i + 1 < painting_.points.size(); ++i)
    line(painting_.points[i], painting_.points[i + 1], kBrushColor);
  return o;
}

void CornsweetViewer::handle_input() {
  ImGuiIO& io = ImGui::GetIO();
  const Vec2 cursor = window_->cursor(camera_.width, camera_.height);
  const bool left = window_->left_button(), other = window_->other_button();
  const double scroll = window_->take_scroll();
  const Vec2 at = camera_.to_mesh(cursor);
  if (!(at == cursor_photo_)) {
    cursor_photo_ = at;
    overlay_dirty_ = true;
  }
  if (drag_ == Drag::None) {
    if (!io.WantCaptureMouse) {
      if (scroll != 0) camera_.zoom_about(cursor, std::pow(1.15, scroll));
      if (left && !prev_left_) {
        if (eraser_) {
          drag_ = Drag::Erase;
        } else {
          drag_ = Drag::Paint;
          painting_ = {role_, brush_, {at}};
        }
      } else if (other && !prev_other_) {
        drag_ = Drag::Pan;
      }
    }
  }
  if (drag_ == Drag::Pan && !(cursor == last_cursor_)) camera_.pan(Vec2{cursor.x - last_cursor_.x, cursor.y - last_cursor_.y});
  if (drag_ == Drag::Paint) {
    const Vec2 d = at - painting_.points.back();
    if (std::hypot(d.x, d.y) >= std::max(1.0, 0.1 * brush_)) painting_.points.push_back(at), overlay_dirty_ = true;
  }
  // the eraser's strokes go at once (tint); the result is redone on release
  if (drag_ == Drag::Erase && session_.erase(at, 0.5 * brush_) > 0) picture_dirty_ = overlay_dirty_ = erased_ = true;
  if (drag_ != Drag::None && !left && !other) {
    if (erased_) changed(), erased_ = false;
    if (drag_ == Drag::Paint) {
      try {
        session_.add_stroke(painting_);
        changed();
      } catch (const std::exception& e) {
        report_error(e.what());
      }
      painting_ = {};
      overlay_dirty_ = true;
    }
    drag_ = Drag::None;
  }
  keep_mouse(cursor, left, other);

  if (io.WantCaptureKeyboard || drag_ != Drag::None) return;
  const bool ctrl = window_->ctrl_down(), shift = window_->shift_down();
  const bool z = window_->key_pressed(GLFW_KEY_Z), y = window_->key_pressed(GLFW_KEY_Y),
             s = window_->key_pressed(GLFW_KEY_S), f = window_->key_pressed(GLFW_KEY_F),
             m = window_->key_pressed(GLFW_KEY_M), b = window_->key_pressed(GLFW_KEY_B),
             e = window_->key_pressed(GLFW_KEY_E), lb = window_->key_pressed(GLFW_KEY_LEFT_BRACKET),
             rb = window_->key_pressed(GLFW_KEY_RIGHT_BRACKET);
  if (ctrl && z && !shift && session_.undo()) changed();
  if (ctrl && (y || (z && shift)) && session_.redo()) changed();
  if (ctrl && s) {
    save_strokes(strokes_path_);
    save_result(result_path_);
  }
  if (!ctrl && f) fit();
  if (!ctrl && m) show_.meshes = !show_.meshes, overlay_dirty_ = true;
  if (!ctrl && b) show_.before = !show_.before, picture_dirty_ = true;
  if (!ctrl && e) eraser_ = !eraser_, overlay_dirty_ = true;
  if (lb) brush_ = std::max(1.0f, brush_ / 1.25f), overlay_dirty_ = true;
  if (rb) brush_ = std::min(400.0f, brush_ * 1.25f), overlay_dirty_ = true;
  for (int k = 0; k < 4; ++k)
    if (window_->key_pressed(GLFW_KEY_1 + k)) role_ = static_cast<BrushRole>(k), eraser_ = false;
}


}  // namespace detail

int run_cornsweet_viewer(const ViewerOptions& options) {
  detail::CornsweetViewer v(options);
  return v.run();
}

}  // namespace surf2d::viewer
