// The viewer's shading mode (shading_viewer.h): the window, the shaded
// picture as a texture (the CPU picture of shading::Scene, 1:1 with the
// framebuffer, only its recomposed rectangle uploaded after an edit), the
// overlay (viewer/gl_renderer.h), the panel, mouse and keys, and the
// --script actions.
#include "viewer/shading_viewer.h"

#include <GL/glew.h>
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/errors.h"
#include "core/file_kind.h"
#include "core/json_read.h"
#include "gradmesh/png.h"
#include "viewer/camera.h"
#include "viewer/gl_error.h"
#include "viewer/gl_program.h"
#include "viewer/gl_renderer.h"
#include "viewer/mode_shell.h"
#include "viewer/shaders_glsl.h"
#include "viewer/shading_session.h"
#include "viewer/window.h"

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

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

constexpr double kPickRadius = 9.0;  // pixels

/// The shaded picture as a texture drawn 1:1 over the framebuffer.
class PictureLayer {
 public:
  PictureLayer() {
    program_ = link_program("picture", shaders::picture_vert, shaders::picture_frag);
    glGenVertexArrays(1, &vao_);
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    check_gl("creating the picture texture");
  }
  ~PictureLayer() {
    glDeleteTextures(1, &texture_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteProgram(program_);
  }
  PictureLayer(const PictureLayer&) = delete;
  PictureLayer& operator=(const PictureLayer&) = delete;

  /// Uploads the rectangle `w` of `image` (all of it when the size changed).
  /// Returns the pixels uploaded.
  long long upload(const Image& image, shading::Window w) {
    glBindTexture(GL_TEXTURE_2D, texture_);
    if (image.width != width_ || image.height != height_) {
      width_ = image.width;
      height_ = image.height;
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width_, height_, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
      w = {0, 0, width_, height_};
    }
    const int c0 = std::max(0, w.c0), r0 = std::max(0, w.r0);
    const int c1 = std::min(width_, w.c0 + w.width), r1 = std::min(height_, w.r0 + w.height);
    if (c0 >= c1 || r0 >= r1) return 0;
    rows_.resize(static_cast<size_t>(c1 - c0) * (r1 - r0) * 4);
    size_t k = 0;
    for (int r = r0; r < r1; ++r)
      for (int c = c0; c < c1; ++c) {
        const float* p = &image.pixels[(static_cast<size_t>(r) * image.width + c) * 4];
        for (int ch = 0; ch < 4; ++ch)
          rows_[k++] = static_cast<std::uint8_t>(std::clamp(p[ch], 0.0f, 1.0f) * 255.0f + 0.5f);  // round half up
      }
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexSubImage2D(GL_TEXTURE_2D, 0, c0, r0, c1 - c0, r1 - r0, GL_RGBA, GL_UNSIGNED_BYTE, rows_.data());
    check_gl("uploading the picture");
    return static_cast<long long>(c1 - c0) * (r1 - r0);
  }
  void draw(int fb_height) const {
    if (width_ == 0) return;
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glUseProgram(program_);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glUniform1i(glGetUniformLocation(program_, "u_picture"), 0);
    glUniform1i(glGetUniformLocation(program_, "u_height"), fb_height);
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }

 private:
  unsigned program_ = 0, vao_ = 0, texture_ = 0;
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> rows_;
};

int parse_side(const std::string& s, const std::string& where) {
  if (s == "left") return 0;
  if (s == "right") return 1;
  if (s == "both") return -1;
  throw ArgumentError(where + ": side must be \"left\", \"right\" or \"both\"");
}

class ShadingViewer {
 public:
  explicit ShadingViewer(const ViewerOptions& o) : options_(o) {}
  int run();

  // the script table (below) reaches in
  struct Actions;

 private:
  void frame();
  void update_picture();
  void handle_input();
  void draw_ui();
  void open(const std::string& path);
  void save(const std::string& path);
  void report_error(const std::string& m) {
    error_ = m;
    error_popup_ = true;
    std::cerr << "surf2d-view: error: " << m << "\n";
  }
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
  void run_script_step();

  ViewerOptions options_;
  std::unique_ptr<Window> window_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<PictureLayer> picture_;
  ShadingSession session_;
  Camera camera_;
  ShadingOverlayFlags show_;
  bool picture_dirty_ = true, overlay_dirty_ = true, fitted_ = false, quit_ = false;
  View shown_view_{};
  int shown_w_ = 0, shown_h_ = 0;
  std::string error_;
  bool error_popup_ = false;
  // input
  enum class Drag { None, Pan, Point } drag_ = Drag::None;
  bool prev_left_ = false, prev_other_ = false;
  Vec2 last_cursor_{};
  // panel
  char save_buffer_[1024] = {};
  // timing (ms) and what the last picture update did
  double frame_ms_ = 0, render_ms_ = 0, upload_ms_ = 0;
  long long uploaded_px_ = 0;
  ShadingUpdate last_{};
  bool last_valid_ = false;
  // script
  mode::ScriptState script_;
  int exit_code_ = 0;
  std::string pending_window_shot_;
};

int ShadingViewer::run() {
  if (!mode::read_script(options_.script, shading_script_action_specs(), &script_.actions)) return 2;
  script_.scripted = !options_.script.empty();
  // Open before the window: a bad drawing is an error of the command (exit 1).
  try {
    shading::SceneOptions so;
    if (options_.shading_levels >= 0) so.levels = options_.shading_levels;
    so.threads = options_.refine.threads;  // --threads (core/parallel.h)
    session_.open(options_.file, so);
    for (const auto& w : session_.warnings()) std::cerr << "surf2d-view: warning: " << options_.file << ": " << w << "\n";
    std::snprintf(save_buffer_, sizeof save_buffer_, "%s", session_.default_save_path().c_str());
  } catch (const std::exception& e) {
    std::cerr << "surf2d-view: error: " << e.what() << "\n";
    return 1;
  }
  try {
    window_ = std::make_unique<Window>(options_.width, options_.height, "surf2d view: " + options_.file, !script_.scripted);
    renderer_ = std::make_unique<Renderer>();
    picture_ = std::make_unique<PictureLayer>();
  } catch (const GlError& e) {
    std::cerr << "surf2d-view: error: " << e.what() << "\n";
    return 1;
  }
  window_->on_close = [this] {
    if (session_.dirty() && !quit_) {
      report_error("unsaved changes: save (Ctrl+S) or close again to discard them");
      quit_ = true;  // a second close goes through
      return false;
    }
    return true;
  };
  {
    int fw = 0, fh = 0;
    window_->framebuffer_size(&fw, &fh);
    camera_.resize(fw, fh);
  }
  const int code = mode::loop(
      *window_, script_.scripted, [this] { return quit_; },
      [this] { return drag_ != Drag::None || picture_dirty_ || overlay_dirty_; }, [this] { frame(); },
      [this] { return exit_code_; });
  picture_.reset();
  renderer_.reset();
  window_.reset();
  return code;
}

void ShadingViewer::frame() {
  const auto t0 = Clock::now();
  int fw = 0, fh = 0;
  mode::begin_frame(*window_, camera_, script_.scripted, &fw, &fh);
  if (!fitted_) {
    fit();
    fitted_ = true;
  }
  window_->ui_new_frame();
  handle_input();
  run_script_step();
  draw_ui();
  window_->ui_finish_frame();
  update_picture();

  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, std::max(1, fw), std::max(1, fh));
  glClearColor(0.18f, 0.18f, 0.2f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  picture_->draw(camera_.height);
  DrawFlags flags;
  flags.surface = false;
  flags.clear = false;
  renderer_->draw(camera_.view, camera_.width, camera_.height, flags);
  mode::end_frame(*window_, &pending_window_shot_, fw, fh, [this](const std::string& m) { report_error(m); });
  frame_ms_ = ms_since(t0);
}

void ShadingViewer::update_picture() {
  const View& v = camera_.view;
  const bool view_changed = shown_w_ != camera_.width || shown_h_ != camera_.height || !(v.x0 == shown_view_.x0) ||
                            !(v.y0 == shown_view_.y0) || !(v.x1 == shown_view_.x1) || !(v.y1 == shown_view_.y1);
  if (view_changed || picture_dirty_) {
    try {
      const auto t0 = Clock::now();
      session_.set_view(camera_.view, camera_.width, camera_.height);
      const Image& image = session_.render();
      render_ms_ = ms_since(t0);
      last_ = session_.last_update();
      last_valid_ = true;
      const auto t1 = Clock::now();
      uploaded_px_ = picture_->upload(image, view_changed ? shading::Window{0, 0, image.width, image.height} : last_.recomposed);
      upload_ms_ = ms_since(t1);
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
  last_cursor_ = cursor;
  prev_left_ = left;
  prev_other_ = other;

  const bool ctrl = window_->key_down(GLFW_KEY_LEFT_CONTROL) || window_->key_down(GLFW_KEY_RIGHT_CONTROL);
  const bool shift = window_->key_down(GLFW_KEY_LEFT_SHIFT) || window_->key_down(GLFW_KEY_RIGHT_SHIFT);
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

void ShadingViewer::draw_ui() {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSizeConstraints(ImVec2(340, 0), ImVec2(340, 10000));
  ImGui::Begin("Shading", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::PushItemWidth(150);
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
  if (!session_.warnings().empty() && ImGui::CollapsingHeader("Warnings"))
    for (const auto& w : session_.warnings()) ImGui::TextWrapped("%s", w.c_str());
  if (!error_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.45f, 0.4f, 1));
    ImGui::TextWrapped("%s", error_.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::PopItemWidth();
  ImGui::End();
}

// --- the --script actions ---------------------------------------------------

struct ShadingViewer::Actions {
  using Handler = void (*)(ShadingViewer&, const ActionCall&);
  struct Row {
    const char* name;
    std::vector<std::string> fields;
    Handler run;
  };
  static const std::vector<Row>& table();

  static void select(ShadingViewer& v, const ActionCall& a) {
    ShadingSelection s;
    s.layer = a.j.value("layer", 0);
    s.curve = a.need("curve").get<int>();
    s.point = a.j.value("point", -1);
    s.side = parse_side(a.j.value("side", std::string("both")), a.where);
    v.session_.select(s);
    v.overlay_dirty_ = true;
  }
  static void click(ShadingViewer& v, const ActionCall& a) {
    // as a click at drawing point "at" does
    const Vec2 p = a.vec2("at");
    v.session_.select(v.session_.pick(p, kPickRadius * v.camera_.units_per_pixel()));
    v.overlay_dirty_ = true;
  }
  static void set(ShadingViewer& v, const ActionCall& a) {
    AttributeChange c;
    auto num = [&](const char* k, std::optional<double>& f) {
      if (!a.j.contains(k)) return;
      if (a.j[k].is_string() && (a.j[k] == "inf" || a.j[k] == "infinity"))
        f = std::numeric_limits<double>::infinity();
      else
        f = a.j[k].get<double>();
    };
    num("extent", c.extent);
    num("height", c.height);
    num("alpha2", c.alpha2);
    num("beta2", c.beta2);
    num("alpha3", c.alpha3);
    num("beta3", c.beta3);
    num("weight", c.weight);
    if (a.j.contains("color")) {
      const auto col = parse_hex_color(a.j["color"].get<std::string>());
      if (!col) throw ArgumentError(a.where + ": malformed colour (use \"#rrggbb\")");
      c.color = *col;
    }
    v.session_.change_attributes(c, a.j.value("merge", false));
    v.edited();
  }
  static void move(ShadingViewer& v, const ActionCall& a) {
    if (!v.session_.selection().any()) throw ArgumentError(a.where + ": no curve is selected (use \"select\")");
    const int point = a.j.value("point", v.session_.selection().point);
    if (point < 0) throw ArgumentError(a.where + ": give \"point\" or select a control point");
    const auto& pts = v.session_.drawing().layers[v.session_.selection().layer].curves.curves[v.session_.selection().curve].curve.points;
    if (point >= static_cast<int>(pts.size())) throw ArgumentError(a.where + ": no point " + std::to_string(point));
    Vec2 to = a.j.contains("to") ? a.vec2("to") : Vec2{pts[point].x + a.vec2("delta").x, pts[point].y + a.vec2("delta").y};
    v.session_.move_point(point, to);
    v.edited();
  }
  static void insert_point(ShadingViewer& v, const ActionCall& a) {
    const int after = a.j.value("after", v.session_.selection().point);
    if (after < 0) throw ArgumentError(a.where + ": give \"after\" or select a control point");
    v.session_.insert_point(after);
    v.edited();
  }
  static void delete_point(ShadingViewer& v, const ActionCall& a) {
    const int point = a.j.value("point", v.session_.selection().point);
    if (point < 0) throw ArgumentError(a.where + ": give \"point\" or select a control point");
    v.session_.delete_point(point);
    v.edited();
  }
  static void add_curve(ShadingViewer& v, const ActionCall& a) {
    const auto& pts = a.need("points");
    if (!pts.is_array()) throw ArgumentError(a.where + ": \"points\" must be [[x, y], ...]");
    std::vector<Vec2> points;
    for (const auto& p : pts) {
      if (!p.is_array() || p.size() != 2) throw ArgumentError(a.where + ": each point must be [x, y]");
      points.push_back({p[0].get<double>(), p[1].get<double>()});
    }
    v.session_.add_curve(a.j.value("layer", 0), points, a.j.value("closed", false));
    v.edited();
  }
  static void delete_curve(ShadingViewer& v, const ActionCall& a) {
    if (a.j.contains("curve")) v.session_.select({a.j.value("layer", 0), a.need("curve").get<int>(), -1, -1});
    v.session_.delete_curve();
    v.edited();
  }
  static void region(ShadingViewer& v, const ActionCall& a) {
    const int l = a.j.value("layer", 0), r = a.need("region").get<int>();
    const auto& layers = v.session_.drawing().layers;
    if (l < 0 || l >= static_cast<int>(layers.size()) || r < 0 || r >= static_cast<int>(layers[l].regions.size()))
      throw ArgumentError(a.where + ": no region " + std::to_string(r) + " in layer " + std::to_string(l));
    const shading::Region& reg = layers[l].regions[r];
    Color3 fill = reg.fill;
    if (a.j.contains("fill")) {
      const auto col = parse_hex_color(a.j["fill"].get<std::string>());
      if (!col) throw ArgumentError(a.where + ": malformed colour (use \"#rrggbb\")");
      fill = *col;
    }
    v.session_.set_region_fill(l, r, fill, a.j.value("opacity", reg.opacity), a.j.value("merge", false));
    v.edited();
  }
  static void layer(ShadingViewer& v, const ActionCall& a) {
    const int l = a.j.value("layer", 0);
    const auto& layers = v.session_.drawing().layers;
    if (l < 0 || l >= static_cast<int>(layers.size()))
      throw ArgumentError(a.where + ": no layer " + std::to_string(l) + " (the drawing has " +
                          std::to_string(layers.size()) + ")");
    shading::Blend blend = layers[l].blend;
    if (a.j.contains("blend")) {
      const std::string b = a.j["blend"].get<std::string>();
      if (b == "normal") blend = shading::Blend::Normal;
      else if (b == "multiply") blend = shading::Blend::Multiply;
      else if (b == "screen") blend = shading::Blend::Screen;
      else throw ArgumentError(a.where + ": blend '" + b + "': use normal, multiply or screen");
    }
    v.session_.set_layer_style(l, blend, a.j.value("opacity", layers[l].opacity), a.j.value("merge", false));
    v.edited();
  }
  static void undo(ShadingViewer& v, const ActionCall&) {
    if (v.session_.undo()) v.edited();
  }
  static void redo(ShadingViewer& v, const ActionCall&) {
    if (v.session_.redo()) v.edited();
  }
  static void save(ShadingViewer& v, const ActionCall& a) { v.save(a.j.value("path", std::string())); }
  static void screenshot(ShadingViewer& v, const ActionCall& a) {
    const std::string path = a.need("path").get<std::string>();
    if (a.j.value("window", false)) {
      v.pending_window_shot_ = path;  // the window as shown (overlay and panel), at the end of this frame
      return;
    }
    // The picture itself, as `surf2d shade` would write it for this view and size.
    v.session_.set_view(v.camera_.view, v.camera_.width, v.camera_.height);
    write_png(v.session_.render(), path, a.j.value("bits", 8));
    char view[200];
    std::snprintf(view, sizeof view, "%.17g,%.17g,%.17g,%.17g", v.camera_.view.x0, v.camera_.view.y0,
                  v.camera_.view.x1, v.camera_.view.y1);
    std::cerr << "surf2d-view: picture " << path << " (" << v.camera_.width << "x" << v.camera_.height << ") view "
              << view << "\n";
  }
  static void show(ShadingViewer& v, const ActionCall& a) {
    v.show_.curves = a.j.value("curves", v.show_.curves);
    v.show_.points = a.j.value("points", v.show_.points);
    v.show_.meshes = a.j.value("meshes", v.show_.meshes);
    v.show_.falloff = a.j.value("falloff", v.show_.falloff);
    v.overlay_dirty_ = true;
  }
  static void view(ShadingViewer& v, const ActionCall& a) {
    const auto& r = a.need("rect");
    if (!r.is_array() || r.size() != 4) throw ArgumentError(a.where + ": \"rect\" must be [x0, y0, x1, y1]");
    v.camera_.fit(View{r[0].get<double>(), r[1].get<double>(), r[2].get<double>(), r[3].get<double>()});
  }
  static void fit(ShadingViewer& v, const ActionCall&) { v.fit(); }
  static void zoom(ShadingViewer& v, const ActionCall& a) {
    Vec2 at{v.camera_.width / 2.0, v.camera_.height / 2.0};
    if (a.j.contains("at")) at = a.vec2("at");
    v.camera_.zoom_about(at, a.need("factor").get<double>());
  }
  static void pan(ShadingViewer& v, const ActionCall& a) { v.camera_.pan(a.vec2("delta")); }
  static void wait(ShadingViewer& v, const ActionCall& a) { v.script_.wait_frames = std::max(0, a.need("frames").get<int>()); }
  static void stats(ShadingViewer& v, const ActionCall& a) {
    // Of the previous frame's picture update (the one after the previous action).
    const shading::FrameStats& st = v.session_.scene().stats();
    std::cerr << "surf2d-view: stats" << (a.j.contains("label") ? " [" + a.j["label"].get<std::string>() + "]" : "")
              << ": picture " << v.render_ms_ << " ms (" << (v.last_.remeshed ? "meshed, " : "") << "mesh "
              << st.mesh_ms << ", surfaces " << st.surface_ms << ", sums " << st.raster_ms << ", flat " << st.flat_ms
              << ", composition " << st.composite_ms << "; cpu " << st.total_cpu_ms << "), " << v.last_.surfaces_updated
              << " of " << v.last_.surfaces_total << " surfaces, " << v.last_.recomposed.width << "x"
              << v.last_.recomposed.height << " px recomposed, " << v.uploaded_px_ << " px uploaded in " << v.upload_ms_
              << " ms, frame " << v.frame_ms_ << " ms\n";
  }
  static void expect(ShadingViewer& v, const ActionCall& a) {
    const auto& j = a.j;
    std::string failure;
    auto fail = [&](const std::string& f) {
      if (failure.empty()) failure = f;
    };
    if (j.contains("error_contains")) {
      const std::string want = j["error_contains"].get<std::string>();
      if (v.error_.find(want) == std::string::npos)
        fail("expected an error containing \"" + want + "\", the last error is \"" + v.error_ + "\"");
    }
    if (j.value("no_error", false) && !v.error_.empty()) fail("expected no error, got \"" + v.error_ + "\"");
    if (j.contains("dirty") && v.session_.dirty() != j["dirty"].get<bool>())
      fail(std::string("expected dirty = ") + (j["dirty"].get<bool>() ? "true" : "false"));
    if (j.contains("remeshed") && v.last_.remeshed != j["remeshed"].get<bool>())
      fail(std::string("expected the previous picture update ") + (j["remeshed"].get<bool>() ? "to" : "not to") +
           " mesh again");
    if (j.contains("max_surfaces_updated") && v.last_.surfaces_updated > j["max_surfaces_updated"].get<int>())
      fail("expected at most " + std::to_string(j["max_surfaces_updated"].get<int>()) + " surfaces updated, " +
           std::to_string(v.last_.surfaces_updated) + " were");
    if (j.contains("max_recomposed_fraction")) {
      const double f = static_cast<double>(v.last_.recomposed.width) * v.last_.recomposed.height /
                       (static_cast<double>(v.camera_.width) * v.camera_.height);
      if (f > j["max_recomposed_fraction"].get<double>())
        fail("expected at most " + std::to_string(j["max_recomposed_fraction"].get<double>()) +
             " of the picture recomposed, " + std::to_string(f) + " was");
    }
    if (j.contains("selected")) {
      const auto& s = j["selected"];
      const ShadingSelection& have = v.session_.selection();
      const int want_point = s.size() > 2 ? s[2].get<int>() : -1;
      if (!(s.is_array() && s.size() >= 2 && have.layer == s[0].get<int>() && have.curve == s[1].get<int>() &&
            have.point == want_point))
        fail("expected selected " + s.dump() + ", have " + v.session_.describe(have));
    }
    if (j.contains("height")) {
      const double h = v.session_.selected_attributes().height;
      if (std::abs(h - j["height"].get<double>()) > 1e-9)
        fail("expected the selection's height " + std::to_string(j["height"].get<double>()) + ", it is " +
             std::to_string(h));
    }
    if (!failure.empty()) {
      std::cerr << "surf2d-view: " << a.where << ": " << failure << "\n";
      v.exit_code_ = 1;
      v.quit_ = true;
    }
  }
  static void quit(ShadingViewer& v, const ActionCall& a) {
    if (v.session_.dirty() && !a.j.value("discard", false)) {
      std::cerr << "surf2d-view: " << a.where << ": unsaved changes; save first or pass \"discard\": true\n";
      v.exit_code_ = 1;
    }
    v.quit_ = true;
  }
};

const std::vector<ShadingViewer::Actions::Row>& ShadingViewer::Actions::table() {
  static const std::vector<Row> rows = {
      {"select", {"layer", "curve", "point", "side"}, &select},
      {"click", {"at"}, &click},
      {"set", {"extent", "height", "alpha2", "beta2", "alpha3", "beta3", "weight", "color", "merge"}, &set},
      {"move", {"point", "to", "delta"}, &move},
      {"insert_point", {"after"}, &insert_point},
      {"delete_point", {"point"}, &delete_point},
      {"add_curve", {"layer", "points", "closed"}, &add_curve},
      {"delete_curve", {"layer", "curve"}, &delete_curve},
      {"region", {"layer", "region", "fill", "opacity", "merge"}, &region},
      {"layer", {"layer", "blend", "opacity", "merge"}, &layer},
      {"undo", {}, &undo},
      {"redo", {}, &redo},
      {"save", {"path"}, &save},
      {"screenshot", {"path", "window", "bits"}, &screenshot},
      {"show", {"curves", "points", "meshes", "falloff"}, &show},
      {"view", {"rect"}, &view},
      {"fit", {}, &fit},
      {"zoom", {"factor", "at"}, &zoom},
      {"pan", {"delta"}, &pan},
      {"wait", {"frames"}, &wait},
      {"stats", {"label"}, &stats},
      {"expect",
       {"error_contains", "no_error", "dirty", "remeshed", "max_surfaces_updated", "max_recomposed_fraction",
        "selected", "height"},
       &expect},
      {"quit", {"discard"}, &quit},
  };
  return rows;
}

void ShadingViewer::run_script_step() {
  mode::script_step(*this, Actions::table(), script_, &exit_code_, &quit_,
                    [this](const std::string& m) { report_error(m); });  // shown in the window; the script goes on
}

}  // namespace

const std::vector<ScriptActionSpec>& shading_script_action_specs() {
  static const std::vector<ScriptActionSpec> specs = mode::specs_of(ShadingViewer::Actions::table());
  return specs;
}

int run_shading_viewer(const ViewerOptions& options) {
  ShadingViewer v(options);
  return v.run();
}

}  // namespace surf2d::viewer
