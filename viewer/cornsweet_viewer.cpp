// The viewer's Cornsweet mode (cornsweet_viewer.h): the window, the photo as
// a texture drawn through the camera (uploaded after each update), the
// overlay (curves, control meshes, the brush), the panel, mouse and keys, and
// the --script actions.
#include "viewer/cornsweet_viewer.h"

#include <GL/glew.h>
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.h"
#include "gradmesh/png.h"
#include "viewer/camera.h"
#include "viewer/cornsweet_session.h"
#include "viewer/gl_error.h"
#include "viewer/gl_program.h"
#include "viewer/gl_renderer.h"
#include "viewer/mode_shell.h"
#include "viewer/shaders_glsl.h"
#include "viewer/window.h"

namespace surf2d::viewer {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

constexpr Rgba kCurveColor{1.0f, 0.85f, 0.1f, 1.0f};
constexpr Rgba kMeshColor{0.1f, 0.9f, 1.0f, 0.55f};
constexpr Rgba kBrushColor{1, 1, 1, 0.9f};
constexpr Rgba kEraserColor{1.0f, 0.4f, 0.3f, 0.9f};
// stroke tints by BrushRole + 1 (straight alpha)
constexpr float kTint[5][4] = {{0, 0, 0, 0}, {0, 1, 0, 0.35f}, {1, 0, 0, 0.35f}, {1, 1, 1, 0.35f}, {0, 0.3f, 1, 0.35f}};

/// The photo (before or after, with the strokes tinted) as one texture drawn
/// through the camera's view.
class PhotoLayer {
 public:
  PhotoLayer() {
    program_ = link_program("photo", shaders::photo_vert, shaders::photo_frag);
    glGenVertexArrays(1, &vao_);
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    check_gl("creating the photo texture");
  }
  ~PhotoLayer() {
    glDeleteTextures(1, &texture_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteProgram(program_);
  }
  PhotoLayer(const PhotoLayer&) = delete;
  PhotoLayer& operator=(const PhotoLayer&) = delete;

  /// Uploads `p` (any channel count; 8-bit display) with the strokes tinted.
  void upload(const photo::Photo& p, const std::vector<std::uint8_t>* roles) {
    rgba_.resize(p.pixel_count() * 4);
    const int ch = p.channels, cc = p.color_channels();
    for (std::size_t i = 0; i < p.pixel_count(); ++i) {
      const float* s = p.samples.data() + i * ch;
      float c[3] = {s[0], cc == 3 ? s[1] : s[0], cc == 3 ? s[2] : s[0]};
      if (roles && (*roles)[i]) {
        const float* t = kTint[(*roles)[i]];
        for (int k = 0; k < 3; ++k) c[k] = c[k] * (1 - t[3]) + t[k] * t[3];
      }
      for (int k = 0; k < 3; ++k)
        rgba_[i * 4 + k] = static_cast<std::uint8_t>(std::clamp(c[k], 0.0f, 1.0f) * 255.0f + 0.5f);
      rgba_[i * 4 + 3] = 255;
    }
    glBindTexture(GL_TEXTURE_2D, texture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (p.width != width_ || p.height != height_) {
      width_ = p.width;
      height_ = p.height;
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width_, height_, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data());
    } else {
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data());
    }
    check_gl("uploading the photo");
  }
  void draw(const View& v) const {
    if (width_ == 0) return;
    glDisable(GL_BLEND);
    glUseProgram(program_);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glUniform1i(glGetUniformLocation(program_, "u_photo"), 0);
    glUniform4f(glGetUniformLocation(program_, "u_view"), static_cast<float>(v.x0), static_cast<float>(v.y0),
                static_cast<float>(v.x1), static_cast<float>(v.y1));
    glUniform2f(glGetUniformLocation(program_, "u_size"), static_cast<float>(width_), static_cast<float>(height_));
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, 6);
  }

 private:
  unsigned program_ = 0, vao_ = 0, texture_ = 0;
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> rgba_;
};

struct Show {
  bool before = false, strokes = true, curves = true, meshes = false;
};

class CornsweetViewer {
 public:
  explicit CornsweetViewer(const ViewerOptions& o) : options_(o) {}
  int run();
  struct Actions;

 private:
  void frame();
  void update_result();
  void handle_input();
  void draw_ui();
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
  void save_strokes(const std::string& path) {
    try {
      session_.save_strokes(path);
      std::cerr << "surf2d-view: saved the strokes to " << path << "\n";
    } catch (const std::exception& e) {
      report_error(e.what());
    }
  }
  void save_result(const std::string& path) {
    try {
      update_result();
      session_.save_result(path);
      std::cerr << "surf2d-view: saved the result to " << path << "\n";
    } catch (const std::exception& e) {
      report_error(e.what());
    }
  }
  void export_curves(const std::string& path, const strokes::ShadingCurveOptions& o) {
    try {
      update_result();
      session_.export_shading_curves(path, o);
      std::cerr << "surf2d-view: wrote the shading curves to " << path << "\n";
    } catch (const std::exception& e) {
      report_error(e.what());
    }
  }
  void load_strokes(const std::string& path) {
    try {
      session_.load_strokes(path);
      changed();
    } catch (const std::exception& e) {
      report_error(e.what());
    }
  }
  void set(const CornsweetSettings& s) {
    try {
      session_.set_settings(s);
      changed();
    } catch (const std::exception& e) {
      report_error(e.what());
    }
  }
  void run_script_step();

  ViewerOptions options_;
  std::unique_ptr<Window> window_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<PhotoLayer> photo_;
  CornsweetSession session_;
  Camera camera_;
  Show show_;
  bool result_dirty_ = true, picture_dirty_ = true, overlay_dirty_ = true, fitted_ = false, quit_ = false;
  bool failed_ = false;  // the last update threw: the picture shows the photo
  std::string error_;
  // the brush
  BrushRole role_ = BrushRole::Edge;
  float brush_ = 16;
  bool eraser_ = false, erased_ = false;
  enum class Drag { None, Pan, Paint, Erase } drag_ = Drag::None;
  PaintedStroke painting_;
  bool prev_left_ = false, prev_other_ = false;
  Vec2 last_cursor_{}, cursor_photo_{};
  // panel
  char strokes_path_[1024] = {}, result_path_[1024] = {}, curves_path_[1024] = {};
  // timing
  double update_ms_ = 0, upload_ms_ = 0, frame_ms_ = 0;
  // script
  mode::ScriptState script_;
  int exit_code_ = 0;
  std::string pending_window_shot_;
};

int CornsweetViewer::run() {
  if (!mode::read_script(options_.script, cornsweet_script_action_specs(), &script_.actions)) return 2;
  script_.scripted = !options_.script.empty();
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
  try {
    window_ = std::make_unique<Window>(options_.width, options_.height, "surf2d view --cornsweet: " + options_.file,
                                       !script_.scripted);
    renderer_ = std::make_unique<Renderer>();
    photo_ = std::make_unique<PhotoLayer>();
  } catch (const GlError& e) {
    std::cerr << "surf2d-view: error: " << e.what() << "\n";
    return 1;
  }
  window_->on_close = [this] {
    if (session_.strokes_dirty() && !quit_) {
      report_error("unsaved strokes: save them (Ctrl+S) or close again to discard them");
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
      [this] { return drag_ != Drag::None || result_dirty_ || picture_dirty_ || overlay_dirty_; },
      [this] { frame(); }, [this] { return exit_code_; });
  photo_.reset();
  renderer_.reset();
  window_.reset();
  return code;
}

void CornsweetViewer::frame() {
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
  update_result();
  draw_ui();
  window_->ui_finish_frame();
  if (overlay_dirty_) {
    renderer_->set_overlay(overlay());
    overlay_dirty_ = false;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, std::max(1, fw), std::max(1, fh));
  glClearColor(0.18f, 0.18f, 0.2f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  photo_->draw(camera_.view);
  DrawFlags flags;
  flags.surface = false;
  flags.clear = false;
  renderer_->draw(camera_.view, camera_.width, camera_.height, flags);
  mode::end_frame(*window_, &pending_window_shot_, fw, fh, [this](const std::string& m) { report_error(m); });
  frame_ms_ = ms_since(t0);
}

/// Reruns the pipeline after a change (what changed only) and uploads the picture.
void CornsweetViewer::update_result() {
  if (result_dirty_) {
    result_dirty_ = false;
    const auto t0 = Clock::now();
    try {
      session_.update();
      failed_ = false;
    } catch (const std::exception& e) {
      failed_ = true;
      report_error(e.what());
    }
    update_ms_ = ms_since(t0);
    picture_dirty_ = overlay_dirty_ = true;
  }
  if (picture_dirty_ && photo_) {
    const auto t0 = Clock::now();
    const bool after = !show_.before && !failed_ && session_.has_result();
    const std::vector<std::uint8_t> roles = show_.strokes ? session_.stroke_roles() : std::vector<std::uint8_t>{};
    photo_->upload(after ? session_.result().r.output : session_.photo(), show_.strokes ? &roles : nullptr);
    upload_ms_ = ms_since(t0);
    picture_dirty_ = false;
  }
}

Overlay CornsweetViewer::overlay() const {
  Overlay o;
  auto line = [&](Vec2 a, Vec2 b, const Rgba& c) {
    o.line_points.push_back(a);
    o.line_points.push_back(b);
    o.line_colors.push_back(c);
    o.line_colors.push_back(c);
  };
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
      for (const cornsweet::Chain& c : r.network.chains) {
        for (std::size_t i = 0; i + 1 < c.points.size(); ++i) line(c.points[i], c.points[i + 1], kCurveColor);
        if (c.closed && c.points.size() > 2) line(c.points.back(), c.points.front(), kCurveColor);
      }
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
  last_cursor_ = cursor;
  prev_left_ = left;
  prev_other_ = other;

  if (io.WantCaptureKeyboard || drag_ != Drag::None) return;
  const bool ctrl = window_->key_down(GLFW_KEY_LEFT_CONTROL) || window_->key_down(GLFW_KEY_RIGHT_CONTROL);
  const bool shift = window_->key_down(GLFW_KEY_LEFT_SHIFT) || window_->key_down(GLFW_KEY_RIGHT_SHIFT);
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

void CornsweetViewer::draw_ui() {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSizeConstraints(ImVec2(360, 0), ImVec2(360, 10000));
  ImGui::Begin("Cornsweet", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::PushItemWidth(170);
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
  if (!error_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.45f, 0.4f, 1));
    ImGui::TextWrapped("%s", error_.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::TextWrapped("Paint with the left button; right or middle drag pans, scroll zooms, F fits, Ctrl+S saves "
                     "both files.");
  ImGui::PopItemWidth();
  ImGui::End();
}

// --- the --script actions ---------------------------------------------------

struct CornsweetViewer::Actions {
  using Handler = void (*)(CornsweetViewer&, const ActionCall&);
  struct Row {
    const char* name;
    std::vector<std::string> fields;
    Handler run;
  };
  static const std::vector<Row>& table();

  static BrushRole role(const ActionCall& a, BrushRole fallback) {
    if (!a.j.contains("role")) return fallback;
    BrushRole r;
    if (!parse_brush_role(a.j["role"].get<std::string>(), &r))
      throw ArgumentError(a.where + ": \"role\" must be \"edge\", \"barrier\", \"raise\" or \"lower\" (texture)");
    return r;
  }
  static void stroke(CornsweetViewer& v, const ActionCall& a) {
    // as painting it with the mouse does (points in photo pixels)
    PaintedStroke s;
    s.role = role(a, v.role_);
    s.width = a.j.value("width", static_cast<double>(v.brush_));
    const auto& pts = a.need("points");
    if (!pts.is_array() || pts.empty()) throw ArgumentError(a.where + ": \"points\" must be a list of [x, y]");
    for (const auto& p : pts) {
      if (!p.is_array() || p.size() != 2) throw ArgumentError(a.where + ": \"points\" must be a list of [x, y]");
      s.points.push_back({p[0].get<double>(), p[1].get<double>()});
    }
    v.session_.add_stroke(std::move(s));
    v.changed();
  }
  static void erase(CornsweetViewer& v, const ActionCall& a) {
    const int n = v.session_.erase(a.vec2("at"), 0.5 * a.j.value("width", static_cast<double>(v.brush_)));
    if (n) v.changed();
    std::cerr << "surf2d-view: erased " << n << " stroke(s)\n";
  }
  static void brush(CornsweetViewer& v, const ActionCall& a) {
    v.role_ = role(a, v.role_);
    v.brush_ = static_cast<float>(a.j.value("width", static_cast<double>(v.brush_)));
    v.eraser_ = a.j.value("eraser", v.eraser_);
    v.overlay_dirty_ = true;
  }
  static void set(CornsweetViewer& v, const ActionCall& a) {
    CornsweetSettings s = v.session_.settings();
    s.lambda = a.j.value("lambda", s.lambda);
    s.weight = a.j.value("weight", s.weight);
    if (a.j.contains("sigma")) {
      const auto& j = a.j["sigma"];
      s.sigma = j.is_string() && (j == "inf" || j == "infinity") ? HUGE_VAL : j.get<double>();
    }
    if (a.j.contains("channel")) {
      const auto ch = strokes::parse_channel(a.j["channel"].get<std::string>());
      if (!ch) throw ArgumentError(a.where + ": \"channel\" must be luminance, grey, rgb, chroma or saturation");
      s.channel = *ch;
    }
    v.session_.set_settings(s);
    v.changed();
  }
  static void undo(CornsweetViewer& v, const ActionCall&) {
    if (v.session_.undo()) v.changed();
  }
  static void redo(CornsweetViewer& v, const ActionCall&) {
    if (v.session_.redo()) v.changed();
  }
  static void save(CornsweetViewer& v, const ActionCall& a) {
    if (a.j.contains("strokes")) v.save_strokes(a.j["strokes"].get<std::string>());
    if (a.j.contains("result")) v.save_result(a.j["result"].get<std::string>());
    if (!a.j.contains("strokes") && !a.j.contains("result"))
      throw ArgumentError(a.where + ": give \"strokes\" (an .svg) and / or \"result\" (a picture)");
  }
  static void export_curves(CornsweetViewer& v, const ActionCall& a) {
    strokes::ShadingCurveOptions o;
    o.height = a.j.value("height", o.height);
    o.extent = a.j.value("extent", o.extent);
    v.export_curves(a.need("path").get<std::string>(), o);
  }
  static void load_strokes(CornsweetViewer& v, const ActionCall& a) { v.load_strokes(a.need("path").get<std::string>()); }
  static void screenshot(CornsweetViewer& v, const ActionCall& a) {
    const std::string path = a.need("path").get<std::string>();
    v.pending_window_shot_ = path;  // the window as shown (overlay and panel), at the end of this frame
  }
  static void show(CornsweetViewer& v, const ActionCall& a) {
    v.show_.before = a.j.value("before", v.show_.before);
    v.show_.strokes = a.j.value("strokes", v.show_.strokes);
    v.show_.curves = a.j.value("curves", v.show_.curves);
    v.show_.meshes = a.j.value("meshes", v.show_.meshes);
    v.picture_dirty_ = v.overlay_dirty_ = true;
  }
  static void view(CornsweetViewer& v, const ActionCall& a) {
    const auto& r = a.need("rect");
    if (!r.is_array() || r.size() != 4) throw ArgumentError(a.where + ": \"rect\" must be [x0, y0, x1, y1]");
    v.camera_.fit(View{r[0].get<double>(), r[1].get<double>(), r[2].get<double>(), r[3].get<double>()});
    v.overlay_dirty_ = true;
  }
  static void fit(CornsweetViewer& v, const ActionCall&) { v.fit(); }
  static void wait(CornsweetViewer& v, const ActionCall& a) { v.script_.wait_frames = std::max(0, a.need("frames").get<int>()); }
  static void stats(CornsweetViewer& v, const ActionCall& a) {
    // of the update after the previous action
    const strokes::PipelineUpdate& u = v.session_.last_update();
    std::cerr << "surf2d-view: stats" << (a.j.contains("label") ? " [" + a.j["label"].get<std::string>() + "]" : "")
              << ": update " << v.update_ms_ << " ms (pipeline " << u.total_ms << ": snap " << u.snap_ms << ", chains "
              << u.chains_ms << ", texture " << u.texture_ms << ", meshes " << u.meshes_ms << ", side map " << u.sides_ms
              << ", surfaces "
              << u.surfaces_ms << ", D " << u.render_ms << ", finish " << u.finish_ms << ", output " << u.output_ms
              << "), " << u.strokes_snapped << " stroke(s) snapped, " << u.strokes_kept << " kept"
              << (u.chains ? ", chains redone" : "") << (u.texture ? ", T redone" : "")
              << (u.meshes ? ", meshes redone" : "") << "; per-pixel stages "
              << (u.local ? "local: D on " + std::to_string(u.render_pixels) + " px, finish and output on " +
                                std::to_string(u.finish_pixels) + " px"
                          : std::string("on the whole photo"))
              << "; upload " << v.upload_ms_ << " ms, frame " << v.frame_ms_ << " ms\n";
  }
  static void expect(CornsweetViewer& v, const ActionCall& a) {
    const auto& j = a.j;
    std::string failure;
    auto fail = [&](const std::string& f) {
      if (failure.empty()) failure = f;
    };
    const strokes::PipelineUpdate& u = v.session_.last_update();
    if (j.contains("error_contains")) {
      const std::string want = j["error_contains"].get<std::string>();
      if (v.error_.find(want) == std::string::npos)
        fail("expected an error containing \"" + want + "\", the last error is \"" + v.error_ + "\"");
    }
    if (j.value("no_error", false) && !v.error_.empty()) fail("expected no error, got \"" + v.error_ + "\"");
    if (j.contains("strokes") && v.session_.stroke_count() != j["strokes"].get<int>())
      fail("expected " + std::to_string(j["strokes"].get<int>()) + " strokes, there are " +
           std::to_string(v.session_.stroke_count()));
    if (j.contains("curves") && (!v.session_.has_result() ||
                                 static_cast<int>(v.session_.result().r.curves.curves.size()) != j["curves"].get<int>()))
      fail("expected " + std::to_string(j["curves"].get<int>()) + " curves, there are " +
           (v.session_.has_result() ? std::to_string(v.session_.result().r.curves.curves.size()) : "none (no result)"));
    if (j.contains("snapped") && u.strokes_snapped != j["snapped"].get<int>())
      fail("expected the last update to snap " + std::to_string(j["snapped"].get<int>()) + " stroke(s), it snapped " +
           std::to_string(u.strokes_snapped));
    if (j.contains("meshes") && u.meshes != j["meshes"].get<bool>())
      fail(std::string("expected the last update ") + (j["meshes"].get<bool>() ? "to" : "not to") +
           " redo the control meshes");
    if (j.contains("dirty") && v.session_.strokes_dirty() != j["dirty"].get<bool>())
      fail(std::string("expected unsaved strokes = ") + (j["dirty"].get<bool>() ? "true" : "false"));
    if (!failure.empty()) {
      std::cerr << "surf2d-view: " << a.where << ": " << failure << "\n";
      v.exit_code_ = 1;
      v.quit_ = true;
    }
  }
  static void quit(CornsweetViewer& v, const ActionCall& a) {
    if (v.session_.strokes_dirty() && !a.j.value("discard", false)) {
      std::cerr << "surf2d-view: " << a.where << ": unsaved strokes; save first or pass \"discard\": true\n";
      v.exit_code_ = 1;
    }
    v.quit_ = true;
  }
};

const std::vector<CornsweetViewer::Actions::Row>& CornsweetViewer::Actions::table() {
  static const std::vector<Row> rows = {
      {"stroke", {"role", "width", "points"}, &stroke},
      {"erase", {"at", "width"}, &erase},
      {"brush", {"role", "width", "eraser"}, &brush},
      {"set", {"lambda", "sigma", "weight", "channel"}, &set},
      {"undo", {}, &undo},
      {"redo", {}, &redo},
      {"save", {"strokes", "result"}, &save},
      {"load_strokes", {"path"}, &load_strokes},
      {"export_curves", {"path", "height", "extent"}, &export_curves},
      {"screenshot", {"path"}, &screenshot},
      {"show", {"before", "strokes", "curves", "meshes"}, &show},
      {"view", {"rect"}, &view},
      {"fit", {}, &fit},
      {"wait", {"frames"}, &wait},
      {"stats", {"label"}, &stats},
      {"expect", {"error_contains", "no_error", "strokes", "curves", "snapped", "meshes", "dirty"}, &expect},
      {"quit", {"discard"}, &quit},
  };
  return rows;
}

void CornsweetViewer::run_script_step() {
  mode::script_step(*this, Actions::table(), script_, &exit_code_, &quit_,
                    [this](const std::string& m) { report_error(m); });  // shown in the window; the script goes on
}

}  // namespace

const std::vector<ScriptActionSpec>& cornsweet_script_action_specs() {
  static const std::vector<ScriptActionSpec> specs = mode::specs_of(CornsweetViewer::Actions::table());
  return specs;
}

int run_cornsweet_viewer(const ViewerOptions& options) {
  CornsweetViewer v(options);
  return v.run();
}

}  // namespace surf2d::viewer
