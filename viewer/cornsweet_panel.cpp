// The Cornsweet mode's panel (detail/cornsweet_viewer.h): the photo, the
// strokes and the last update, the brush, the settings (lambda, sigma, w,
// channel), what is shown, undo / redo, the stroke, result and shading-curve
// files.
#include <imgui.h>

#include <cmath>
#include <string>

#include "viewer/detail/cornsweet_viewer.h"

namespace surf2d::viewer::detail {

void CornsweetViewer::draw_ui() {
  mode::begin_panel("Cornsweet", 360, 170);
  ImGui::TextWrapped("%s (%d x %d)", session_.photo_path().c_str(), session_.width(), session_.height());
  ImGui::TextWrapped("%d stroke(s): %d edge, %d barrier, %d texture%s", session_.stroke_count(),
              session_.count(strokes::Role::Edge), session_.count(strokes::Role::Barrier), session_.count(strokes::Role::Texture),
              session_.strokes_dirty() ? " (unsaved)" : "");
  if (session_.has_result()) {
    const strokes::PipelineUpdate& u = session_.last_update();
    ImGui::TextWrapped("update %.1f ms: %d snapped, %d kept%s%s%s", update_ms_, u.strokes_snapped, u.strokes_kept,
                u.chains ? ", chains" : "", u.texture ? ", T" : "", u.meshes ? ", meshes" : "");
    ImGui::TextWrapped("surf %.1f, D %.1f, finish %.1f, out %.1f; upload %.1f ms", u.surfaces_ms, u.render_ms, u.finish_ms,
                u.output_ms, upload_ms_);
    if (u.changed && u.local)
      ImGui::TextWrapped("local: D on %.2f MP, finish on %.2f MP", u.render_pixels / 1e6, u.finish_pixels / 1e6);
    else if (u.changed)
      ImGui::TextWrapped("whole photo: %.2f MP", u.render_pixels / 1e6);
    ImGui::Text("%zu curve(s), %zu surface(s)", session_.result().r.curves.curves.size(),
                session_.result().r.surfaces.size());
  }
  ImGui::Separator();
  int role = static_cast<int>(role_);
  bool role_changed = ImGui::RadioButton("edge (1)", &role, 0);
  ImGui::SameLine();
  role_changed |= ImGui::RadioButton("barrier (2)", &role, 1);
  role_changed |= ImGui::RadioButton("texture + (3)", &role, 2);
  ImGui::SameLine();
  role_changed |= ImGui::RadioButton("texture - (4)", &role, 3);
  if (role_changed) role_ = static_cast<BrushRole>(role), eraser_ = false;
  if (ImGui::Checkbox("eraser (E)", &eraser_)) overlay_dirty_ = true;
  if (ImGui::SliderFloat("brush width ([ ])", &brush_, 1, 200, "%.0f px")) overlay_dirty_ = true;
  ImGui::Separator();
  CornsweetSettings s = session_.settings();
  float lambda = static_cast<float>(s.lambda), weight = static_cast<float>(s.weight);
  bool inf = std::isinf(s.sigma);
  float sigma = inf ? 100.0f : static_cast<float>(s.sigma);
  bool edit = false;
  edit |= ImGui::SliderFloat("lambda (strength)", &lambda, 0, 8, "%.2f");
  edit |= ImGui::Checkbox("sigma: as far as the shapes allow", &inf);
  if (!inf) edit |= ImGui::SliderFloat("sigma (extent)", &sigma, 2, 400, "%.0f px");
  edit |= ImGui::SliderFloat("w (NURBS weight)", &weight, 0.2f, 2.0f, "%.2f");
  static const char* kChannels[] = {"luminance", "grey", "rgb", "chroma", "saturation"};
  int channel = 0;
  for (int k = 0; k < 5; ++k)
    if (strokes::channel_name(s.channel) == std::string(kChannels[k])) channel = k;
  const bool channel_changed = ImGui::Combo("channel", &channel, kChannels, 5);
  if (edit || channel_changed) {
    s.lambda = lambda;
    s.weight = weight;
    s.sigma = inf ? HUGE_VAL : sigma;
    if (channel_changed) s.channel = *strokes::parse_channel(kChannels[channel]);
    set(s);
  }
  ImGui::Separator();
  if (ImGui::Checkbox("before (B)", &show_.before)) picture_dirty_ = true;
  ImGui::SameLine();
  if (ImGui::Checkbox("strokes", &show_.strokes)) picture_dirty_ = true;
  if (ImGui::Checkbox("curves", &show_.curves)) overlay_dirty_ = true;
  ImGui::SameLine();
  if (ImGui::Checkbox("control meshes (M)", &show_.meshes)) overlay_dirty_ = true;
  ImGui::Separator();
  if (ImGui::Button("Undo") && session_.undo()) changed();
  ImGui::SameLine();
  if (ImGui::Button("Redo") && session_.redo()) changed();
  ImGui::InputText("strokes file", strokes_path_, sizeof strokes_path_);
  if (ImGui::Button("Save strokes")) save_strokes(strokes_path_);
  ImGui::SameLine();
  if (ImGui::Button("Open strokes")) load_strokes(strokes_path_);
  ImGui::InputText("result file", result_path_, sizeof result_path_);
  if (ImGui::Button("Save result")) save_result(result_path_);
  ImGui::InputText("shading curves", curves_path_, sizeof curves_path_);
  if (ImGui::Button("Export the edges as shading curves")) export_curves(curves_path_, {});
  if (session_.has_result() && !session_.result().r.warnings.empty() && ImGui::CollapsingHeader("Warnings"))
    for (const auto& w : session_.result().r.warnings) ImGui::TextWrapped("%s", w.c_str());
  mode::error_text(error_);
  ImGui::TextWrapped("Paint with the left button; right or middle drag pans, scroll zooms, F fits, Ctrl+S saves "
                     "both files.");
  mode::end_panel();
}


}  // namespace surf2d::viewer::detail
