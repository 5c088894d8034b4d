// Mouse and keyboard (detail/viewer.h): picking vertices and weight handles,
// drags (pan, move a vertex, pull a weight handle), zoom, and the shortcuts
// (Ctrl+Z / Ctrl+Y / Ctrl+Shift+Z undo and redo, Ctrl+S save, F fit).
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "viewer/detail/viewer.h"

namespace surf2d::viewer::detail {

int Viewer::pick_vertex(Vec2 s) const {
  if (!doc_.loaded()) return -1;
  const auto& P = doc_.eval().positions(edit_level_);
  int best = -1;
  double best_d = kPickRadius * kPickRadius;
  for (int v = 0; v < static_cast<int>(P.size()); ++v) {
    const Vec2 d = camera_.to_screen(P[v]) - s;
    const double dd = dot(d, d);
    if (dd <= best_d) {
      best_d = dd;
      best = v;
    }
  }
  return best;
}

std::optional<std::pair<int, int>> Viewer::pick_weight_handle(Vec2 s) const {
  if (!doc_.loaded() || edit_level_ != 0 || !show_weights_) return std::nullopt;
  const Mesh& m = doc_.control();
  const auto& P = doc_.eval().positions(0);
  const Level& L = doc_.eval().topology(0);
  std::optional<std::pair<int, int>> best;
  double best_d = kPickRadius * kPickRadius;
  for (int ed = 0; ed < L.num_edges(); ++ed)
    for (int side = 0; side < 2; ++side) {
      const int a = L.edge_verts[2 * ed + side], b = L.edge_verts[2 * ed + 1 - side];
      const Vec2 h = P[a] + (m.weight(a, b) / 2) * (P[b] - P[a]);
      const Vec2 d = camera_.to_screen(h) - s;
      if (dot(d, d) <= best_d) {
        best_d = dot(d, d);
        best = std::pair{a, b};
      }
    }
  return best;
}

void Viewer::handle_input() {
  ImGuiIO& io = ImGui::GetIO();
  const Vec2 cursor = window_->cursor(camera_.width, camera_.height);
  const bool left = window_->left_button();
  const bool other = window_->other_button();
  const double scroll = window_->take_scroll();
  if (drag_ == Drag::None) {
    if (!io.WantCaptureMouse && doc_.loaded()) {
      if (scroll != 0) camera_.zoom_about(cursor, std::pow(1.15, scroll));
      if (left && !prev_left_) {
        drag_start_screen_ = cursor;
        if (auto h = pick_weight_handle(cursor)) {
          drag_ = Drag::Weight;
          drag_edge_ = *h;
          doc_.begin_drag();
        } else if (int v = pick_vertex(cursor); v >= 0) {
          selected_ = v;
          drag_ = Drag::Vertex;
          doc_.begin_drag();
          changed();
        } else {
          drag_ = Drag::Pan;
        }
      } else if (other && !prev_other_) {
        drag_ = Drag::Pan;
      }
    }
  } else {
    try {
      if (drag_ == Drag::Pan) {
        camera_.pan(cursor - last_cursor_);
      } else if (drag_ == Drag::Vertex && !(cursor == last_cursor_)) {
        doc_.drag_move(edit_level_, selected_, camera_.to_mesh(cursor) - camera_.to_mesh(drag_start_screen_));
        changed();
      } else if (drag_ == Drag::Weight && !(cursor == last_cursor_)) {
        const auto& P = doc_.eval().positions(0);
        const Vec2 a = P[drag_edge_.first], b = P[drag_edge_.second];
        const Vec2 m = camera_.to_mesh(cursor);
        const double len2 = dot(b - a, b - a);
        const double t = len2 > 0 ? dot(m - a, b - a) / len2 : 0;
        doc_.drag_weight(drag_edge_.first, drag_edge_.second, 2 * t);
        changed();
      }
    } catch (const std::exception& ex) {
      report_error(ex.what());
    }
    if (!left && !other) {
      if (drag_ == Drag::Vertex) doc_.end_drag("drag");
      if (drag_ == Drag::Weight)
        doc_.end_drag("weight " + std::to_string(drag_edge_.first) + "->" + std::to_string(drag_edge_.second));
      if (drag_ == Drag::Vertex || drag_ == Drag::Weight) changed();
      drag_ = Drag::None;
    }
  }
  last_cursor_ = cursor;
  prev_left_ = left;
  prev_other_ = other;

  // Keyboard shortcuts (edge-triggered).
  const bool ctrl = window_->ctrl_down(), shift = window_->shift_down();
  const bool z = window_->key_pressed(GLFW_KEY_Z), y = window_->key_pressed(GLFW_KEY_Y),
             s = window_->key_pressed(GLFW_KEY_S), f = window_->key_pressed(GLFW_KEY_F);
  if (io.WantCaptureKeyboard || !doc_.loaded() || drag_ != Drag::None) return;
  try {
    if (ctrl && z && !shift) {
      doc_.undo();
      changed();
    }
    if (ctrl && (y || (z && shift))) {
      doc_.redo();
      changed();
    }
    if (ctrl && s) save("");
    if (!ctrl && f) fit_view();
  } catch (const std::exception& ex) {
    report_error(ex.what());
  }
}

}  // namespace surf2d::viewer::detail
