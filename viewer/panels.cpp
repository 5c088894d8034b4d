// The Dear ImGui panels (detail/viewer.h): file (open, save, save as), the
// refinement (levels, scheme, edit level), what is shown, undo / redo,
// screenshots, the selected vertex and its edit (colour, pin or offset),
// statistics and problems; the error popup and the unsaved-changes prompt.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/color.h"
#include "viewer/detail/viewer.h"

namespace surf2d::viewer::detail {

void Viewer::draw_ui() {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::Begin("surf2d", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::PushItemWidth(220);
  // File
  ImGui::InputText("file", path_buffer_, sizeof path_buffer_);
  if (ImGui::Button("Open")) open_file(path_buffer_);
  if (doc_.loaded()) {
    ImGui::SameLine();
    if (ImGui::Button("Save")) save("");
    ImGui::InputText("save as", save_as_buffer_, sizeof save_as_buffer_);
    ImGui::SameLine();
    if (ImGui::Button("Save as")) save(save_as_buffer_);
    ImGui::Text("%s%s", doc_.path().string().c_str(), doc_.dirty() ? " (modified)" : "");
  }
  if (!error_.empty()) ImGui::TextColored(ImVec4(1, 0.35f, 0.35f, 1), "error: %s", error_.c_str());
  if (doc_.loaded()) {
    ImGui::Separator();
    int levels = doc_.levels();
    if (ImGui::SliderInt("levels", &levels, 0, 6)) set_levels(levels);
    const char* schemes[] = {"ternary", "binary", "catmull-clark"};
    int scheme = static_cast<int>(doc_.options().scheme == Scheme::Ternary  ? 0
                                  : doc_.options().scheme == Scheme::Binary ? 1
                                                                            : 2);
    if (ImGui::Combo("scheme", &scheme, schemes, 3))
      set_scheme(scheme == 0 ? Scheme::Ternary : scheme == 1 ? Scheme::Binary : Scheme::CatmullClark);
    int level = edit_level_;
    if (ImGui::SliderInt("edit level", &level, 0, doc_.levels())) set_edit_level(level);
    bool redraw = false;
    redraw |= ImGui::Checkbox("surface", &show_surface_);
    ImGui::SameLine();
    redraw |= ImGui::Checkbox("wireframe", &show_wire_);
    ImGui::SameLine();
    redraw |= ImGui::Checkbox("folds", &show_folds_);
    redraw |= ImGui::Checkbox("weight handles (level 0)", &show_weights_);
    if (redraw) changed();
    if (ImGui::Button("Fit view (F)")) fit_view();
    ImGui::SameLine();
    if (ImGui::Button("Undo") && doc_.can_undo()) {
      doc_.undo();
      changed();
    }
    ImGui::SameLine();
    if (ImGui::Button("Redo") && doc_.can_redo()) {
      doc_.redo();
      changed();
    }
    ImGui::InputText("png", shot_buffer_, sizeof shot_buffer_);
    ImGui::SameLine();
    if (ImGui::Button("Screenshot")) screenshot(shot_buffer_, std::nullopt, std::nullopt, "window", false);

    ImGui::Separator();
    const EditEvaluator& e = doc_.eval();
    if (selected_ >= 0 && selected_ < e.topology(edit_level_).num_vertices) {
      const Vec2 p = e.positions(edit_level_)[selected_];
      const auto s = working_to_srgb(e.colors(edit_level_)[selected_], doc_.control().space);
      ImGui::Text("level %d vertex %d at (%.4g, %.4g)", edit_level_, selected_, p.x, p.y);
      ImGui::Text("colour %s", to_hex_color({static_cast<float>(std::clamp(s[0], 0.0, 1.0)),
                                             static_cast<float>(std::clamp(s[1], 0.0, 1.0)),
                                             static_cast<float>(std::clamp(s[2], 0.0, 1.0))})
                                   .c_str());
      const VertexEdit ed = doc_.edits().get(edit_level_, selected_);
      ImGui::Text("edit: move (%.4g, %.4g), colour %s", ed.move.x, ed.move.y, to_string(ed.color_mode).c_str());
      int mode = color_mode_ == ColorEditMode::Pin ? 1 : 0;
      ImGui::RadioButton("offset", &mode, 0);
      ImGui::SameLine();
      ImGui::RadioButton("pin (interpolate)", &mode, 1);
      color_mode_ = mode ? ColorEditMode::Pin : ColorEditMode::Offset;
      ImGui::ColorEdit3("colour", picker_);
      try {
        if (ImGui::Button("Apply colour")) {
          doc_.set_color(edit_level_, selected_, {picker_[0], picker_[1], picker_[2]}, color_mode_);
          changed();
        }
        ImGui::SameLine();
        if (ImGui::Button("Clear colour")) {
          doc_.clear_color(edit_level_, selected_);
          changed();
        }
        ImGui::SameLine();
        if (ImGui::Button("Reset move")) {
          VertexEdit v = doc_.edits().get(edit_level_, selected_);
          v.move = {};
          doc_.set_edit(edit_level_, selected_, v, "reset move");
          changed();
        }
        // Corner sharpness (OpenSubdiv's vertex sharpness) belongs to the
        // control mesh: set on level 0.
        if (edit_level_ == 0) {
          const double cs = doc_.control().vertex_sharpness(selected_);
          if (cs == 0)
            ImGui::Text("corner: none (smooth)");
          else if (std::isinf(cs))
            ImGui::Text("corner: sharp (inf)");
          else
            ImGui::Text("corner: semi-sharp %.3g", cs);
          ImGui::SetNextItemWidth(100);
          ImGui::InputFloat("##corner sharpness", &corner_sharpness_, 0.5f, 1.0f, "%.2f");
          corner_sharpness_ = std::clamp(corner_sharpness_, 0.0f, 10.0f);  // >= 10 is infinite (subdivide/sharpness.h)
          ImGui::SameLine();
          ImGui::Checkbox("inf", &corner_infinite_);
          ImGui::SameLine();
          if (ImGui::Button("Set corner")) {
            doc_.set_corner(selected_, corner_infinite_ ? kInfiniteSharpness : corner_sharpness_);
            changed();
          }
          ImGui::SameLine();
          if (ImGui::Button("Smooth") && cs != 0) {
            doc_.set_corner(selected_, 0);
            changed();
          }
        } else {
          ImGui::TextDisabled("corners: select a vertex on edit level 0");
        }
      } catch (const std::exception& ex) {
        report_error(ex.what());
      }
    } else {
      ImGui::TextDisabled("click a vertex of the edit level to select it; drag to move it");
    }
    ImGui::Separator();
    ImGui::SetNextItemWidth(100);
    ImGui::InputFloat("##corner angle", &corner_angle_, 5.0f, 15.0f, "%.0f deg");
    corner_angle_ = std::clamp(corner_angle_, 0.0f, 360.0f);
    ImGui::SameLine();
    if (ImGui::Button("Mark outline corners")) {
      try {
        doc_.mark_boundary_corners(corner_angle_);
        changed();
      } catch (const std::exception& ex) {
        report_error(ex.what());
      }
    }
    ImGui::SameLine();
    ImGui::TextDisabled("(valence 2, or angle below; %zu corners)", doc_.control().corners.size());
    ImGui::Separator();
    const Level& fine = e.topology(e.levels());
    ImGui::Text("control: %d vertices, %d faces; level %d: %d faces", doc_.control().num_vertices(),
                doc_.control().num_faces(), e.levels(), fine.num_faces());
    ImGui::Text("edits: %d, undo %zu", doc_.edits().size(), doc_.history().size());
    if (show_folds_ && !folds_.folds().empty())
      ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%zu folded faces (red)", folds_.folds().size());
    for (const auto& p : e.problems()) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "%s", p.c_str());
    for (const auto& w : warnings_) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "%s", w.c_str());
    const UpdateStats& st = e.last_update();
    ImGui::Text("frame %.2f ms (avg %.2f), update %.2f ms, upload %.2f ms", frame_ms_, frame_avg_ms_, st.milliseconds,
                upload_ms_);
    const RedrawStats& rd = renderer_->last_redraw();
    if (rd.kind == RedrawStats::Kind::Partial)
      ImGui::Text("redraw %dx%d px, %lld triangles", rd.width, rd.height, rd.triangles);
  }
  ImGui::PopItemWidth();
  ImGui::End();

  if (error_popup_) {
    ImGui::OpenPopup("Error");
    error_popup_ = false;
  }
  if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted(error_.c_str());
    if (ImGui::Button("OK")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  if (close_prompt_) {
    ImGui::OpenPopup("Unsaved changes");
    close_prompt_ = false;
  }
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s has unsaved changes.", doc_.path().empty() ? "The mesh" : doc_.path().string().c_str());
    if (ImGui::Button("Save and quit")) answer_close("save");
    ImGui::SameLine();
    if (ImGui::Button("Discard")) answer_close("discard");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) answer_close("cancel");
    if (!close_prompt_open_) ImGui::CloseCurrentPopup();  // answered (here or by a script)
    ImGui::EndPopup();
  }
}

}  // namespace surf2d::viewer::detail
