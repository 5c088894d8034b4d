// The shading mode's panel (detail/shading_viewer.h): the drawing and the
// last picture update, what is shown, the selected curve's attributes, the
// regions' fills, the layers' blend and opacity, undo / redo and saving.
#include <imgui.h>

#include <cmath>
#include <string>

#include "viewer/detail/shading_viewer.h"

namespace surf2d::viewer::detail {

void ShadingViewer::draw_ui() {
  mode::begin_panel("Shading", 340, 150);
  const shading::ShadingDrawing& d = session_.drawing();
  int curves = 0, regions = 0;
  for (const auto& l : d.layers) {
    curves += static_cast<int>(l.curves.curves.size());
    regions += static_cast<int>(l.regions.size());
  }
  ImGui::TextWrapped("%s", session_.path().c_str());
  ImGui::Text("%zu layer(s), %d curve(s), %d region(s)%s", d.layers.size(), curves, regions,
              session_.dirty() ? " (modified)" : "");
  if (last_valid_) {
    const shading::FrameStats& st = session_.scene().stats();
    ImGui::Text("picture %.1f ms: %s%d of %d surfaces", render_ms_, last_.remeshed ? "meshed, " : "",
                last_.surfaces_updated, last_.surfaces_total);
    ImGui::Text("  mesh %.1f, surf %.1f, sums %.1f, flat %.1f, comp %.1f", st.mesh_ms, st.surface_ms, st.raster_ms,
                st.flat_ms, st.composite_ms);
    ImGui::Text("  %lld px uploaded (%.1f ms); frame %.1f ms", uploaded_px_, upload_ms_, frame_ms_);
  }
  if (ImGui::Checkbox("curves", &show_.curves)) overlay_dirty_ = true;
  ImGui::SameLine();
  if (ImGui::Checkbox("points", &show_.points)) overlay_dirty_ = true;
  if (ImGui::Checkbox("control meshes (M)", &show_.meshes)) overlay_dirty_ = true;
  ImGui::SameLine();
  if (ImGui::Checkbox("P3 fall-off (P)", &show_.falloff)) overlay_dirty_ = true;
  ImGui::Separator();
  const ShadingSelection sel = session_.selection();
  if (!sel.any()) {
    ImGui::TextWrapped("Click a curve or a control point to edit it; drag a point to move it. Drag elsewhere to pan, "
                       "scroll to zoom, F fits.");
  } else {
    ImGui::TextWrapped("%s", session_.describe(sel).c_str());
    int side = sel.side + 1;  // 0 both, 1 left, 2 right
    bool side_changed = ImGui::RadioButton("both", &side, 0);
    ImGui::SameLine();
    side_changed |= ImGui::RadioButton("left", &side, 1);
    ImGui::SameLine();
    side_changed |= ImGui::RadioButton("right", &side, 2);
    bool whole = sel.point < 0;
    const bool whole_changed = sel.point >= 0 && ImGui::Checkbox("whole curve", &whole);
    if (side_changed || whole_changed) {
      ShadingSelection s = sel;
      s.side = side - 1;
      if (whole) s.point = -1;
      session_.select(s);
      overlay_dirty_ = true;
    }
    const offset::SideAttributes a = session_.selected_attributes();
    const bool rgb = session_.drawing().layers[sel.layer].curves.curves[sel.curve].composition[std::max(0, sel.side)] ==
                     offset::Composition::Rgb;
    float extent = static_cast<float>(std::isinf(a.extent) ? 0 : a.extent);
    float height = static_cast<float>(a.height);
    float a2 = static_cast<float>(a.alpha2), b2 = static_cast<float>(a.beta2), a3 = static_cast<float>(a.alpha3),
          b3 = static_cast<float>(a.beta3);
    const float emax = std::max(100.0f, 2 * extent);
    AttributeChange c;
    auto slider = [&](const char* label, float* v, float lo, float hi, std::optional<double>& field) {
      if (ImGui::SliderFloat(label, v, lo, hi)) {
        field = *v;
        change(c, !ImGui::IsItemActivated());
        c = {};
      }
    };
    slider("extent", &extent, 0, emax, c.extent);
    if (rgb)
      slider("height S", &height, -1, 1, c.height);
    else
      slider("height", &height, -100, 100, c.height);
    slider("alpha2 (P2 height)", &a2, 0, 1, c.alpha2);
    slider("beta2 (P2 outward)", &b2, 0, 1, c.beta2);
    slider("alpha3 (P3 height)", &a3, 0, 1, c.alpha3);
    slider("beta3 (P3 outward)", &b3, 0, 1, c.beta3);
    float col[3] = {a.color[0], a.color[1], a.color[2]};
    if (ImGui::ColorEdit3(rgb ? "colour C" : "colour C (rgb sides only)", col)) {
      c.color = Color3{col[0], col[1], col[2]};
      change(c, !ImGui::IsItemActivated());
      c = {};
    }
    if (sel.point >= 0) {
      if (ImGui::Button("Insert point after (Ins)")) act([&] { session_.insert_point(sel.point); });
      ImGui::SameLine();
      if (ImGui::Button("Delete point (Del)")) act([&] { session_.delete_point(sel.point); });
    }
    if (ImGui::Button("Delete curve")) act([&] { session_.delete_curve(); });
  }
  if (ImGui::Button("New curve")) add_curve_in_view(sel.any() ? sel.layer : static_cast<int>(d.layers.size()) - 1);
  if (regions > 0 && ImGui::CollapsingHeader("Regions")) {
    for (int l = 0; l < static_cast<int>(d.layers.size()); ++l)
      for (int r = 0; r < static_cast<int>(d.layers[l].regions.size()); ++r) {
        const shading::Region& reg = d.layers[l].regions[r];
        ImGui::PushID(l * 100000 + r);
        float fill[3] = {reg.fill[0], reg.fill[1], reg.fill[2]};
        float opacity = static_cast<float>(reg.opacity);
        const std::string name = (d.layers.size() > 1 ? d.layers[l].label(l) + "." : std::string()) + reg.label(r);
        ImGui::TextUnformatted(name.c_str());
        if (ImGui::ColorEdit3("fill", fill)) {
          const bool merge = !ImGui::IsItemActivated();
          act([&] { session_.set_region_fill(l, r, Color3{fill[0], fill[1], fill[2]}, reg.opacity, merge); });
        }
        if (ImGui::SliderFloat("opacity", &opacity, 0, 1)) {
          const bool merge = !ImGui::IsItemActivated();
          act([&] { session_.set_region_fill(l, r, reg.fill, opacity, merge); });
        }
        ImGui::PopID();
      }
  }
  if (ImGui::CollapsingHeader("Layers")) {
    for (int l = 0; l < static_cast<int>(d.layers.size()); ++l) {
      const shading::Layer& layer = d.layers[l];
      ImGui::PushID(200000 + l);
      ImGui::TextUnformatted(layer.label(l).c_str());
      int blend = static_cast<int>(layer.blend);
      float opacity = static_cast<float>(layer.opacity);
      if (ImGui::Combo("blend", &blend, "normal\0multiply\0screen\0"))
        act([&] { session_.set_layer_style(l, static_cast<shading::Blend>(blend), layer.opacity); });
      if (ImGui::SliderFloat("opacity", &opacity, 0, 1)) {
        const bool merge = !ImGui::IsItemActivated();
        act([&] { session_.set_layer_style(l, layer.blend, opacity, merge); });
      }
      ImGui::PopID();
    }
  }
  ImGui::Separator();
  if (ImGui::Button("Undo") && session_.undo()) edited();
  ImGui::SameLine();
  if (ImGui::Button("Redo") && session_.redo()) edited();
  ImGui::SameLine();
  if (ImGui::Button("Save")) save(save_buffer_);
  ImGui::InputText("save as", save_buffer_, sizeof save_buffer_);
  if (session_.over() && last_valid_) {  // the photo with the shading (as `surf2d shade --over` writes it)
    if (ImGui::Button("Save result")) save_result(result_buffer_);
    ImGui::InputText("result", result_buffer_, sizeof result_buffer_);
    const strokes::SideStats& sides = session_.over_result().sides;
    ImGui::Text("sides: %lld px zeroed, %lld filled", sides.wrong_side, sides.filled);
  }
  if (!session_.warnings().empty() && ImGui::CollapsingHeader("Warnings"))
    for (const auto& w : session_.warnings()) ImGui::TextWrapped("%s", w.c_str());
  mode::error_text(error_);
  mode::end_panel();
}


}  // namespace surf2d::viewer::detail
