#include "viewer/app.h"

#include <GL/glew.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gradmesh/folds.h"
#include "gradmesh/png.h"
#include "gradmesh/view.h"
#include "halfedge/colour.h"
#include "viewer/camera.h"
#include "viewer/document.h"
#include "viewer/gl_renderer.h"
#include "viewer/script.h"

namespace surf2d::viewer {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

Rgba srgb_rgba(const std::array<double, 3>& working, ColorSpace space, float alpha = 1.0f) {
  const auto s = working_to_srgb(working, space);
  return {static_cast<float>(std::clamp(s[0], 0.0, 1.0)), static_cast<float>(std::clamp(s[1], 0.0, 1.0)),
          static_cast<float>(std::clamp(s[2], 0.0, 1.0)), alpha};
}

/// Pick radius in pixels.
constexpr double kPickRadius = 9.0;
/// Levels whose vertex count exceeds this are drawn without vertex markers.
constexpr int kMaxMarkers = 200000;

class Viewer {
 public:
  explicit Viewer(const ViewerOptions& options) : options_(options) {}
  int run();

 private:
  // setup
  bool init_window();
  void shutdown();
  // per frame
  void frame();
  void handle_input();
  void draw_ui();
  void rebuild_if_needed();
  void build_overlay();
  // actions
  void open_file(const std::string& path);
  void save(const std::string& path);
  void screenshot(const std::string& path, std::optional<int> width, std::optional<int> height,
                  const std::string& view_mode, bool overlays);
  void fit_view();
  void set_levels(int levels);
  void set_edit_level(int level);
  void report_error(const std::string& message);
  void changed() { geometry_dirty_ = true; }
  // script
  void run_script_step();
  void run_action(const ScriptAction& a);
  // picking
  int pick_vertex(Vec2 screen) const;
  std::optional<std::pair<int, int>> pick_weight_handle(Vec2 screen) const;
  Vec2 cursor_screen() const;

  ViewerOptions options_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<Renderer> renderer_;
  Document doc_;
  Camera camera_;
  bool geometry_dirty_ = true, camera_fitted_ = false, topology_dirty_ = true;

  int edit_level_ = 1;
  int selected_ = -1;
  bool show_surface_ = true, show_wire_ = true, show_folds_ = true, show_weights_ = true;
  ColorEditMode color_mode_ = ColorEditMode::Offset;
  float picker_[3] = {1, 0.5f, 0};
  std::string error_;
  bool error_popup_ = false;
  Warnings warnings_;
  std::vector<int> folds_;
  RefinedMesh result_;
  bool prev_left_ = false, prev_other_ = false;
  bool key_down_[512] = {};
  char path_buffer_[1024] = {};
  char save_as_buffer_[1024] = {};
  char shot_buffer_[1024] = "screenshot.png";
  std::string pending_ui_shot_;  ///< window capture (with the panels) at the end of this frame

  // drag state
  enum class Drag { None, Pan, Vertex, Weight } drag_ = Drag::None;
  Vec2 drag_start_screen_{}, last_cursor_{};
  std::pair<int, int> drag_edge_{-1, -1};
  double scroll_ = 0;
  bool close_prompt_ = false, quit_ = false;

  // timing
  double frame_ms_ = 0, frame_avg_ms_ = 0, eval_ms_ = 0, upload_ms_ = 0;

  // script
  std::vector<ScriptAction> script_;
  size_t script_next_ = 0;
  int wait_frames_ = 0;
  int exit_code_ = 0;
  bool scripted_ = false;

  friend void scroll_callback(GLFWwindow*, double, double);
  friend void close_callback(GLFWwindow*);
};

void scroll_callback(GLFWwindow* w, double, double dy) {
  auto* v = static_cast<Viewer*>(glfwGetWindowUserPointer(w));
  if (v) v->scroll_ += dy;
}

void close_callback(GLFWwindow* w) {
  auto* v = static_cast<Viewer*>(glfwGetWindowUserPointer(w));
  if (v && v->doc_.loaded() && v->doc_.dirty() && !v->quit_) {
    glfwSetWindowShouldClose(w, GLFW_FALSE);
    v->close_prompt_ = true;
  }
}

void glfw_error(int code, const char* text) { std::fprintf(stderr, "surf2d-view: GLFW error %d: %s\n", code, text); }

bool Viewer::init_window() {
  glfwSetErrorCallback(glfw_error);
  if (!glfwInit()) {
    std::cerr << "surf2d-view: error: cannot initialise GLFW (no display? run under xvfb-run -a)\n";
    return false;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, 4);
  window_ = glfwCreateWindow(options_.width, options_.height, "surf2d view", nullptr, nullptr);
  if (!window_) {
    glfwWindowHint(GLFW_SAMPLES, 0);
    window_ = glfwCreateWindow(options_.width, options_.height, "surf2d view", nullptr, nullptr);
  }
  if (!window_) {
    std::cerr << "surf2d-view: error: cannot create an OpenGL 3.3 core window\n";
    glfwTerminate();
    return false;
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(scripted_ ? 0 : 1);
  glewExperimental = GL_TRUE;
  const GLenum glew = glewInit();
  if (glew != GLEW_OK) {
    std::cerr << "surf2d-view: error: GLEW: " << reinterpret_cast<const char*>(glewGetErrorString(glew)) << "\n";
    return false;
  }
  while (glGetError() != GL_NO_ERROR) {
  }  // GLEW may leave GL_INVALID_ENUM behind in core profiles
  glfwSetWindowUserPointer(window_, this);
  glfwSetScrollCallback(window_, scroll_callback);
  glfwSetWindowCloseCallback(window_, close_callback);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);  // chains to the callbacks above
  ImGui_ImplOpenGL3_Init("#version 330 core");
  renderer_ = std::make_unique<Renderer>();
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  camera_.resize(fw, fh);
  return true;
}

void Viewer::shutdown() {
  renderer_.reset();
  if (window_) {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window_);
  }
  glfwTerminate();
}

void Viewer::report_error(const std::string& message) {
  error_ = message;
  error_popup_ = true;
  std::cerr << "surf2d-view: error: " << message << "\n";
}

void Viewer::open_file(const std::string& path) {
  Warnings w;
  try {
    doc_.open(path, &w);
  } catch (const std::exception& e) {
    report_error(e.what());  // the previous document stays open
    return;
  }
  warnings_ = w;
  for (const auto& line : w) std::cerr << "surf2d-view: warning: " << path << ": " << line << "\n";
  for (const auto& line : doc_.problems()) std::cerr << "surf2d-view: warning: " << path << ": " << line << "\n";
  std::snprintf(path_buffer_, sizeof path_buffer_, "%s", path.c_str());
  std::snprintf(save_as_buffer_, sizeof save_as_buffer_, "%s", path.c_str());
  selected_ = -1;
  edit_level_ = std::min(edit_level_, doc_.levels());
  error_.clear();
  changed();
  topology_dirty_ = true;
  camera_fitted_ = false;
  glfwSetWindowTitle(window_, ("surf2d view: " + path).c_str());
}

void Viewer::save(const std::string& path) {
  if (!doc_.loaded()) return report_error("nothing to save: no mesh is open");
  try {
    if (path.empty())
      doc_.save();
    else
      doc_.save_as(path);
    std::snprintf(save_as_buffer_, sizeof save_as_buffer_, "%s", doc_.path().string().c_str());
    glfwSetWindowTitle(window_, ("surf2d view: " + doc_.path().string()).c_str());
  } catch (const std::exception& e) {
    report_error(e.what());
  }
}

void Viewer::fit_view() {
  if (!doc_.loaded()) return;
  try {
    camera_.fit(default_view(doc_.control()));
    camera_fitted_ = true;
  } catch (const std::exception& e) {
    report_error(e.what());
  }
}

void Viewer::set_levels(int levels) {
  RefineOptions o = doc_.options();
  o.levels = std::clamp(levels, 0, 8);
  try {
    doc_.set_options(o);
  } catch (const std::exception& e) {
    return report_error(e.what());
  }
  edit_level_ = std::min(edit_level_, o.levels);
  changed();
  topology_dirty_ = true;
}

void Viewer::set_edit_level(int level) {
  const int l = std::clamp(level, 0, doc_.loaded() ? doc_.levels() : 8);
  if (l != edit_level_) selected_ = -1;
  edit_level_ = l;
  changed();
}

void Viewer::screenshot(const std::string& path, std::optional<int> width, std::optional<int> height,
                        const std::string& view_mode, bool overlays) {
  try {
    rebuild_if_needed();
    View view = camera_.view;
    int w = camera_.width, h = camera_.height;
    if (view_mode == "fit") {
      if (!doc_.loaded()) throw ArgumentError("screenshot: no mesh is open");
      view = default_view(doc_.control());
      const ImageSize s = resolve_size(view, width, height);
      w = s.width;
      h = s.height;
    } else if (width || height) {
      // the current view, resized: keep its centre and scale
      const ImageSize s = resolve_size(view, width, height);
      w = s.width;
      h = s.height;
    }
    DrawFlags flags;
    flags.overlay = overlays;
    flags.surface = show_surface_ || !overlays;
    const Image image = renderer_->render_image(view, w, h, flags);
    write_png(image, path);
    std::cerr << "surf2d-view: screenshot " << path << " (" << w << "x" << h << ")\n";
  } catch (const std::exception& e) {
    report_error(e.what());
  }
}

void Viewer::rebuild_if_needed() {
  if (!geometry_dirty_ || !doc_.loaded()) return;
  const auto t0 = Clock::now();
  // While dragging, show the finest level's control points (no limit pass);
  // the limit surface follows when the drag ends.
  const bool preview = drag_ == Drag::Vertex || drag_ == Drag::Weight;
  result_ = preview ? doc_.eval().level_mesh(doc_.levels()) : doc_.eval().result();
  folds_ = show_folds_ ? detect_folds(result_) : std::vector<int>{};
  renderer_->set_surface(result_, !topology_dirty_);
  topology_dirty_ = false;
  build_overlay();
  upload_ms_ = ms_since(t0);
  geometry_dirty_ = false;
}

void Viewer::build_overlay() {
  Overlay o;
  const EditEvaluator& e = doc_.eval();
  const ColorSpace space = doc_.control().space;
  if (show_folds_) {
    const Rgba red{1.0f, 0.1f, 0.1f, 0.55f};
    for (int f : folds_) {
      if (f < 0 || f >= result_.num_faces()) continue;
      const int b = result_.face_offsets[f], n = result_.face_offsets[f + 1] - b;
      for (int i = 1; i + 1 < n; ++i)
        for (int c : {0, i, i + 1}) {
          o.triangle_points.push_back(result_.positions[result_.face_vertices[b + c]]);
          o.triangle_colors.push_back(red);
        }
    }
  }
  if (show_wire_) {
    const Level& L = e.topology(edit_level_);
    const auto& P = e.positions(edit_level_);
    const auto& C = e.colors(edit_level_);
    const Rgba line{0.08f, 0.08f, 0.08f, 0.75f};
    for (int ed = 0; ed < L.num_edges(); ++ed) {
      o.line_points.push_back(P[L.edge_verts[2 * ed]]);
      o.line_points.push_back(P[L.edge_verts[2 * ed + 1]]);
      o.line_colors.push_back(line);
      o.line_colors.push_back(line);
    }
    if (L.num_vertices <= kMaxMarkers) {
      for (int v = 0; v < L.num_vertices; ++v) {
        const bool edited = doc_.edits().find(edit_level_, v) != nullptr;
        o.points.push_back(P[v]);
        o.point_colors.push_back(srgb_rgba(C[v], space));
        o.point_sizes.push_back(edited ? 10.0f : 7.0f);
      }
    }
    if (selected_ >= 0 && selected_ < L.num_vertices) {
      o.points.push_back(P[selected_]);
      o.point_colors.push_back({1, 1, 1, 1});
      o.point_sizes.push_back(18.0f);
      o.points.push_back(P[selected_]);
      o.point_colors.push_back(srgb_rgba(C[selected_], space));
      o.point_sizes.push_back(12.0f);
    }
  }
  if (show_weights_ && edit_level_ == 0) {
    // The first step's edge points: P = a + (d_ab / 2)(b - a) (§6.3.1).
    const Mesh& m = doc_.control();
    const auto& P = e.positions(0);
    const auto& C = e.colors(0);
    const Level& L = e.topology(0);
    for (int ed = 0; ed < L.num_edges(); ++ed) {
      for (int side = 0; side < 2; ++side) {
        const int a = L.edge_verts[2 * ed + side], b = L.edge_verts[2 * ed + 1 - side];
        const Vec2 h = P[a] + (m.weight(a, b) / 2) * (P[b] - P[a]);
        o.line_points.push_back(P[a]);
        o.line_points.push_back(h);
        o.line_colors.push_back({1, 1, 1, 0.9f});
        o.line_colors.push_back({1, 1, 1, 0.9f});
        o.points.push_back(h);
        o.point_colors.push_back(srgb_rgba(C[a], space));
        o.point_sizes.push_back(8.0f);
      }
    }
  }
  renderer_->set_overlay(o);
}

Vec2 Viewer::cursor_screen() const {
  double x = 0, y = 0;
  glfwGetCursorPos(window_, &x, &y);
  int ww = 1, wh = 1;
  glfwGetWindowSize(window_, &ww, &wh);
  return {x * camera_.width / std::max(1, ww), y * camera_.height / std::max(1, wh)};
}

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
  const Vec2 cursor = cursor_screen();
  const bool left = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  const bool other = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
                     glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
  if (drag_ == Drag::None) {
    if (!io.WantCaptureMouse && doc_.loaded()) {
      if (scroll_ != 0) camera_.zoom_about(cursor, std::pow(1.15, scroll_));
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
      if (drag_ == Drag::Weight) doc_.end_drag("weight " + std::to_string(drag_edge_.first) + "->" +
                                               std::to_string(drag_edge_.second));
      if (drag_ == Drag::Vertex || drag_ == Drag::Weight) changed();  // the limit surface again
      drag_ = Drag::None;
    }
  }
  scroll_ = 0;
  last_cursor_ = cursor;
  prev_left_ = left;
  prev_other_ = other;

  // Keyboard shortcuts (edge-triggered).
  auto pressed = [&](int key) {
    const bool down = glfwGetKey(window_, key) == GLFW_PRESS;
    const bool was = key_down_[key & 511];
    key_down_[key & 511] = down;
    return down && !was;
  };
  const bool ctrl = glfwGetKey(window_, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS ||
                    glfwGetKey(window_, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
  const bool shift = glfwGetKey(window_, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                     glfwGetKey(window_, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
  const bool z = pressed(GLFW_KEY_Z), y = pressed(GLFW_KEY_Y), s = pressed(GLFW_KEY_S), f = pressed(GLFW_KEY_F);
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
      } catch (const std::exception& ex) {
        report_error(ex.what());
      }
    } else {
      ImGui::TextDisabled("click a vertex of the edit level to select it; drag to move it");
    }
    ImGui::Separator();
    const Level& fine = e.topology(e.levels());
    ImGui::Text("control: %d vertices, %d faces; level %d: %d faces", doc_.control().num_vertices(),
                doc_.control().num_faces(), e.levels(), fine.num_faces());
    ImGui::Text("edits: %d, undo %zu", doc_.edits().size(), doc_.history().size());
    if (!folds_.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%zu folded faces (red)", folds_.size());
    for (const auto& p : e.problems()) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "%s", p.c_str());
    for (const auto& w : warnings_) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "%s", w.c_str());
    const UpdateStats& st = e.last_update();
    ImGui::Text("frame %.2f ms (avg %.2f), update %.2f ms, upload %.2f ms", frame_ms_, frame_avg_ms_,
                st.milliseconds, upload_ms_);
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
    if (ImGui::Button("Save and quit")) {
      save("");
      if (!doc_.dirty()) quit_ = true;
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard")) {
      quit_ = true;
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
}

void Viewer::run_action(const ScriptAction& a) {
  const auto& j = a.args;
  const std::string where = "script action " + std::to_string(a.index) + " (" + a.name + ")";
  auto need = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key)) throw ArgumentError(where + ": missing \"" + key + "\"");
    return j[key];
  };
  auto vec2 = [&](const char* key) {
    const auto& v = need(key);
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
      throw ArgumentError(where + ": \"" + key + "\" must be [x, y]");
    return Vec2{v[0].get<double>(), v[1].get<double>()};
  };
  auto need_doc = [&] {
    if (!doc_.loaded()) throw ArgumentError(where + ": no mesh is open");
  };
  auto need_selection = [&] {
    need_doc();
    if (selected_ < 0) throw ArgumentError(where + ": no vertex is selected (use \"select\")");
  };
  try {
    if (a.name == "open") {
      open_file(need("path").get<std::string>());
    } else if (a.name == "set_levels") {
      need_doc();
      set_levels(need("levels").get<int>());
    } else if (a.name == "set_level") {
      need_doc();
      const int l = need("level").get<int>();
      if (l < 0 || l > doc_.levels())
        throw ArgumentError(where + ": level " + std::to_string(l) + " outside 0.." + std::to_string(doc_.levels()));
      set_edit_level(l);
    } else if (a.name == "select") {
      need_doc();
      if (j.contains("level")) set_edit_level(j["level"].get<int>());
      const int v = need("vertex").get<int>();
      const int n = doc_.eval().topology(edit_level_).num_vertices;
      if (v < 0 || v >= n)
        throw ArgumentError(where + ": level " + std::to_string(edit_level_) + " has no vertex " + std::to_string(v) +
                            " (it has " + std::to_string(n) + ")");
      selected_ = v;
      changed();
    } else if (a.name == "move") {
      need_selection();
      doc_.move_vertex(edit_level_, selected_, vec2("delta"));
      changed();
    } else if (a.name == "set_color") {
      need_selection();
      const auto c = parse_hex_color(need("color").get<std::string>());
      if (!c) throw ArgumentError(where + ": malformed colour (use \"#rrggbb\")");
      const std::string mode = j.value("mode", "offset");
      if (mode != "offset" && mode != "pin") throw ArgumentError(where + ": mode must be \"offset\" or \"pin\"");
      doc_.set_color(edit_level_, selected_, *c, mode == "pin" ? ColorEditMode::Pin : ColorEditMode::Offset);
      changed();
    } else if (a.name == "clear_color") {
      need_selection();
      doc_.clear_color(edit_level_, selected_);
      changed();
    } else if (a.name == "set_weight") {
      need_doc();
      doc_.set_weight(need("from").get<int>(), need("to").get<int>(), need("d").get<double>());
      changed();
    } else if (a.name == "undo") {
      need_doc();
      doc_.undo();
      changed();
    } else if (a.name == "redo") {
      need_doc();
      doc_.redo();
      changed();
    } else if (a.name == "save") {
      save(j.value("path", std::string()));
    } else if (a.name == "screenshot") {
      std::optional<int> w, h;
      if (j.contains("width")) w = j["width"].get<int>();
      if (j.contains("height")) h = j["height"].get<int>();
      if (j.value("ui", false))
        pending_ui_shot_ = need("path").get<std::string>();
      else
        screenshot(need("path").get<std::string>(), w, h, j.value("view", std::string("window")),
                   j.value("overlays", false));
    } else if (a.name == "stats") {
      const UpdateStats st = doc_.loaded() ? doc_.eval().last_update() : UpdateStats{};
      std::cerr << "surf2d-view: stats: frame " << frame_ms_ << " ms (avg " << frame_avg_ms_ << "), update "
                << st.milliseconds << " ms (positions from level " << st.position_from << ", colours from level "
                << st.color_from << "), upload " << upload_ms_ << " ms, "
                << renderer_->surface_triangles() / 3 << " triangles\n";
    } else if (a.name == "show") {
      show_surface_ = j.value("surface", show_surface_);
      show_wire_ = j.value("wireframe", show_wire_);
      show_folds_ = j.value("folds", show_folds_);
      show_weights_ = j.value("weights", show_weights_);
      changed();
    } else if (a.name == "fit") {
      fit_view();
    } else if (a.name == "zoom") {
      Vec2 at{camera_.width / 2.0, camera_.height / 2.0};
      if (j.contains("at")) at = vec2("at");
      camera_.zoom_about(at, need("factor").get<double>());
    } else if (a.name == "pan") {
      camera_.pan(vec2("delta"));
    } else if (a.name == "wait") {
      wait_frames_ = std::max(0, need("frames").get<int>());
    } else if (a.name == "expect") {
      std::string failure;
      if (j.contains("error_contains")) {
        const std::string want = j["error_contains"].get<std::string>();
        if (error_.find(want) == std::string::npos)
          failure = "expected an error containing \"" + want + "\", the last error is \"" + error_ + "\"";
      }
      if (j.value("no_error", false) && !error_.empty()) failure = "expected no error, got \"" + error_ + "\"";
      if (j.contains("dirty") && (!doc_.loaded() || doc_.dirty() != j["dirty"].get<bool>()))
        failure = std::string("expected dirty = ") + (j["dirty"].get<bool>() ? "true" : "false");
      if (j.contains("edits") && (!doc_.loaded() || doc_.edits().size() != j["edits"].get<int>()))
        failure = "expected " + std::to_string(j["edits"].get<int>()) + " edits, have " +
                  std::to_string(doc_.loaded() ? doc_.edits().size() : 0);
      if (j.contains("selected") && selected_ != j["selected"].get<int>())
        failure = "expected vertex " + std::to_string(j["selected"].get<int>()) + " selected, have " +
                  std::to_string(selected_);
      if (j.contains("level") && edit_level_ != j["level"].get<int>())
        failure = "expected edit level " + std::to_string(j["level"].get<int>());
      if (j.contains("levels") && (!doc_.loaded() || doc_.levels() != j["levels"].get<int>()))
        failure = "expected " + std::to_string(j["levels"].get<int>()) + " levels";
      if (j.contains("problems") && (!doc_.loaded() || static_cast<int>(doc_.problems().size()) != j["problems"].get<int>()))
        failure = "expected " + std::to_string(j["problems"].get<int>()) + " problems";
      if (!failure.empty()) {
        std::cerr << "surf2d-view: " << where << ": " << failure << "\n";
        exit_code_ = 1;
        quit_ = true;
      }
    } else if (a.name == "quit") {
      if (doc_.loaded() && doc_.dirty() && !j.value("discard", false)) {
        std::cerr << "surf2d-view: " << where << ": unsaved changes; save first or pass \"discard\": true\n";
        exit_code_ = 1;
      }
      quit_ = true;
    }
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "surf2d-view: " << where << ": wrong field type: " << e.what() << "\n";
    exit_code_ = 2;
    quit_ = true;
  } catch (const std::exception& e) {
    report_error(e.what());  // shown in the window; the script goes on
  }
}

void Viewer::run_script_step() {
  if (!scripted_ || quit_) return;
  if (wait_frames_ > 0) {
    --wait_frames_;
    return;
  }
  if (script_next_ < script_.size()) run_action(script_[script_next_++]);
}

void Viewer::frame() {
  const auto t0 = Clock::now();
  if (scripted_) glfwPollEvents();
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  if (fw > 0 && fh > 0 && (fw != camera_.width || fh != camera_.height)) camera_.resize(fw, fh);

  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  handle_input();
  run_script_step();
  if (doc_.loaded() && !camera_fitted_) fit_view();
  draw_ui();
  ImGui::Render();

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
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  if (!pending_ui_shot_.empty()) {
    try {
      const int w = std::max(1, fw), h = std::max(1, fh);
      std::vector<unsigned char> px(static_cast<size_t>(w) * h * 4);
      glPixelStorei(GL_PACK_ALIGNMENT, 1);
      glReadBuffer(GL_BACK);
      glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
      Image image(w, h);
      for (int row = 0; row < h; ++row)
        for (int col = 0; col < w; ++col) {
          const unsigned char* p = px.data() + (static_cast<size_t>(h - 1 - row) * w + col) * 4;
          float* d = image.pixel(col, row);
          for (int k = 0; k < 3; ++k) d[k] = p[k] / 255.0f;
          d[3] = 1.0f;
        }
      write_png(image, pending_ui_shot_);
      std::cerr << "surf2d-view: window screenshot " << pending_ui_shot_ << " (" << w << "x" << h << ")\n";
    } catch (const std::exception& e) {
      report_error(e.what());
    }
    pending_ui_shot_.clear();
  }
  glfwSwapBuffers(window_);
  frame_ms_ = ms_since(t0);
  frame_avg_ms_ = frame_avg_ms_ == 0 ? frame_ms_ : 0.9 * frame_avg_ms_ + 0.1 * frame_ms_;
}

int Viewer::run() {
  if (!options_.script.empty()) {
    try {
      script_ = read_script(options_.script);
    } catch (const std::exception& e) {
      std::cerr << "surf2d-view: error: " << e.what() << "\n";
      return 2;
    }
    scripted_ = true;
  }
  RefineOptions refine = options_.refine;
  refine.limit = true;  // the picture `surf2d render` draws
  doc_.set_options(refine);
  edit_level_ = options_.edit_level >= 0 ? options_.edit_level : std::min(1, refine.levels);
  if (!init_window()) return 1;
  int code = 0;
  try {
    if (!options_.file.empty()) open_file(options_.file);
    while (!quit_) {
      if (glfwWindowShouldClose(window_)) {
        if (!doc_.loaded() || !doc_.dirty()) break;
        glfwSetWindowShouldClose(window_, GLFW_FALSE);
        close_prompt_ = true;
      }
      if (!scripted_) {
        if (drag_ != Drag::None || geometry_dirty_)
          glfwPollEvents();
        else
          glfwWaitEventsTimeout(0.05);
      }
      frame();
    }
    code = exit_code_;
  } catch (const std::exception& e) {
    std::cerr << "surf2d-view: error: " << e.what() << "\n";
    code = 1;
  }
  shutdown();
  return code;
}

}  // namespace

int run_viewer(const ViewerOptions& options) {
  Viewer v(options);
  return v.run();
}

}  // namespace surf2d::viewer
