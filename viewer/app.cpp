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
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/color.h"
#include "gradmesh/png.h"
#include "gradmesh/view.h"
#include "viewer/camera.h"
#include "viewer/document.h"
#include "viewer/fold_tracker.h"
#include "viewer/gl_renderer.h"
#include "viewer/script.h"

namespace surf2d::viewer {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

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
  void set_scheme(Scheme scheme);
  void answer_close(const std::string& answer);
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
  FoldTracker folds_;
  bool folds_valid_ = false;
  // the overlay as uploaded (build_overlay())
  struct OverlayKey {
    int level = -1;
    bool wire = false, handles = false, folds = false, markers = false;
    int vertices = 0, edges = 0;
    bool operator==(const OverlayKey&) const = default;
  };
  Overlay overlay_;
  OverlayKey overlay_key_;
  bool overlay_valid_ = false;
  std::vector<Vec2> overlay_positions_;  ///< edit level data the overlay shows
  std::vector<std::array<double, 3>> overlay_colors_;
  std::vector<int> overlay_edited_;                        ///< edited vertices of the edit level shown
  std::map<std::pair<int, int>, double> overlay_weights_;  ///< weights the handles show
  int overlay_handle_lines_ = 0, overlay_handle_points_ = 0, overlay_selection_points_ = -1;
  bool prev_left_ = false, prev_other_ = false;
  bool key_down_[512] = {};
  char path_buffer_[1024] = {};
  char save_as_buffer_[1024] = {};
  char shot_buffer_[1024] = "screenshot.png";
  std::string pending_ui_shot_;     ///< window capture (with the panels) at the end of this frame
  std::string pending_cache_shot_;  ///< capture of the cached picture after this frame's redraw

  // drag state
  enum class Drag { None, Pan, Vertex, Weight } drag_ = Drag::None;
  Vec2 drag_start_screen_{}, last_cursor_{};
  std::pair<int, int> drag_edge_{-1, -1};
  double scroll_ = 0;
  bool close_prompt_ = false, quit_ = false;
  bool close_prompt_open_ = false;  ///< the unsaved-changes prompt waits for an answer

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
    v->close_prompt_open_ = true;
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
  // No multisampling in the window: the picture is drawn into a single-sampled
  // cache and blitted, and GL 3.3 forbids blits into a multisampled framebuffer.
  glfwWindowHint(GLFW_SAMPLES, 0);
  window_ = glfwCreateWindow(options_.width, options_.height, "surf2d view", nullptr, nullptr);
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

void Viewer::set_scheme(Scheme scheme) {
  RefineOptions o = doc_.options();
  if (o.scheme == scheme) return;
  o.scheme = scheme;
  try {
    doc_.set_options(o);  // edits numbered for another scheme become problems()
  } catch (const std::exception& e) {
    return report_error(e.what());
  }
  for (const auto& line : doc_.problems()) std::cerr << "surf2d-view: warning: " << line << "\n";
  selected_ = -1;
  changed();
  topology_dirty_ = true;
}

void Viewer::answer_close(const std::string& answer) {
  if (!close_prompt_open_) throw ArgumentError("no close prompt is open (nothing asked to close the window)");
  if (answer == "save") {
    save("");
    if (doc_.dirty()) return;  // the error is shown; the prompt stays open
    quit_ = true;
  } else if (answer == "discard") {
    quit_ = true;
  } else if (answer != "cancel") {
    throw ArgumentError("answer must be \"save\", \"discard\" or \"cancel\", got \"" + answer + "\"");
  }
  close_prompt_open_ = false;
  close_prompt_ = false;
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

// The overlay's layout: lines = [wireframe edges of the edit level][weight
// handles]; points = [vertex markers][weight handles][2 selection markers,
// invisible without a selection]; triangles = fold highlights. After a
// geometry change only the primitives around the edit level's changed
// vertices are rebuilt (found by comparing with the values last shown).
void Viewer::build_overlay() {
  const EditEvaluator& e = doc_.eval();
  const ColorSpace space = doc_.control().space;
  const Level& L = e.topology(edit_level_);
  const auto& P = e.positions(edit_level_);
  const auto& C = e.colors(edit_level_);
  const bool markers = show_wire_ && L.num_vertices <= kMaxMarkers;
  const bool handles = show_weights_ && edit_level_ == 0;
  const OverlayKey key{edit_level_, show_wire_, handles, show_folds_, markers, L.num_vertices, L.num_edges()};
  std::vector<int> edited;
  for (auto it = doc_.edits().vertices.lower_bound({edit_level_, 0});
       it != doc_.edits().vertices.end() && it->first.first == edit_level_; ++it)
    if (it->first.second < L.num_vertices) edited.push_back(it->first.second);  // skipped edits may lie beyond
  const Rgba line{0.08f, 0.08f, 0.08f, 0.75f};
  Overlay& o = overlay_;
  auto marker = [&](int v) {
    o.points[v] = P[v];
    o.point_colors[v] = srgb_rgba(C[v], space);
    o.point_sizes[v] = std::binary_search(edited.begin(), edited.end(), v) ? 10.0f : 7.0f;
  };
  // The first step's edge points: P = a + (d_ab / 2)(b - a) (§6.3.1).
  auto set_handle = [&](int ed, std::vector<int>* lines, std::vector<int>* points) {
    const Mesh& m = doc_.control();
    const auto& P0 = e.positions(0);
    const auto& C0 = e.colors(0);
    const Level& L0 = e.topology(0);
    for (int side = 0; side < 2; ++side) {
      const int a = L0.edge_verts[2 * ed + side], b = L0.edge_verts[2 * ed + 1 - side];
      const Vec2 h = P0[a] + (m.weight(a, b) / 2) * (P0[b] - P0[a]);
      const int li = overlay_handle_lines_ + 2 * ed + side, pi = overlay_handle_points_ + 2 * ed + side;
      o.line_points[2 * li] = P0[a];
      o.line_points[2 * li + 1] = h;
      o.points[pi] = h;
      o.point_colors[pi] = srgb_rgba(C0[a], space);
      if (lines) lines->push_back(li);
      if (points) points->push_back(pi);
    }
  };
  auto set_handles = [&](std::vector<int>* lines, std::vector<int>* points) {
    for (int ed = 0; ed < e.topology(0).num_edges(); ++ed) set_handle(ed, lines, points);
    overlay_weights_ = doc_.control().weights;
  };
  auto set_selection = [&] {
    const int s = overlay_selection_points_;
    if (s < 0) return;
    const bool on = selected_ >= 0 && selected_ < L.num_vertices;
    o.points[s] = on ? P[selected_] : Vec2{};
    o.point_colors[s] = on ? Rgba{1, 1, 1, 1} : Rgba{0, 0, 0, 0};
    o.point_sizes[s] = on ? 18.0f : 1.0f;
    o.points[s + 1] = on ? P[selected_] : Vec2{};
    o.point_colors[s + 1] = on ? srgb_rgba(C[selected_], space) : Rgba{0, 0, 0, 0};
    o.point_sizes[s + 1] = on ? 12.0f : 1.0f;
  };
  auto set_folds = [&] {
    o.triangle_points.clear();
    o.triangle_colors.clear();
    if (!show_folds_ || !folds_valid_) return;
    const Rgba red{1.0f, 0.1f, 0.1f, 0.55f};
    const Level& F = e.topology(e.levels());
    const auto& R = e.result_positions();
    for (int f : folds_.folds()) {
      if (f < 0 || f >= F.num_faces()) continue;
      const int b = F.face_offsets[f], n = F.face_offsets[f + 1] - b;
      for (int i = 1; i + 1 < n; ++i)
        for (int c : {0, i, i + 1}) {
          o.triangle_points.push_back(R[F.face_verts[b + c]]);
          o.triangle_colors.push_back(red);
        }
    }
  };

  if (overlay_valid_ && key == overlay_key_ && overlay_positions_.size() == P.size()) {
    std::vector<int> changed;  // the edit level's vertices shown by the wireframe and markers
    for (size_t v = 0; (show_wire_ || handles) && v < P.size(); ++v)
      if (!(P[v] == overlay_positions_[v]) || C[v] != overlay_colors_[v]) {
        changed.push_back(static_cast<int>(v));
        overlay_positions_[v] = P[v];
        overlay_colors_[v] = C[v];
      }
    if (changed.size() * 4 <= P.size()) {
      std::vector<int> lines, points;
      if (show_wire_)
        for (int v : changed)
          for (int ed : L.edges_of(v)) {
            o.line_points[2 * ed] = P[L.edge_verts[2 * ed]];
            o.line_points[2 * ed + 1] = P[L.edge_verts[2 * ed + 1]];
            lines.push_back(ed);
          }
      if (markers) {
        std::vector<int> m = changed;
        m.insert(m.end(), edited.begin(), edited.end());
        m.insert(m.end(), overlay_edited_.begin(), overlay_edited_.end());
        for (int v : m) {
          marker(v);
          points.push_back(v);
        }
      }
      if (handles && doc_.control().weights != overlay_weights_) {
        set_handles(&lines, &points);
      } else if (handles) {  // edit level 0: the handles on the edges of changed vertices
        for (int v : changed)
          for (int ed : L.edges_of(v)) set_handle(ed, &lines, &points);
      }
      set_selection();
      if (overlay_selection_points_ >= 0)
        points.insert(points.end(), {overlay_selection_points_, overlay_selection_points_ + 1});
      set_folds();
      overlay_edited_ = std::move(edited);
      renderer_->update_overlay(o, lines, points);
      return;
    }
  }
  // Full build.
  o = Overlay{};
  overlay_key_ = key;
  overlay_positions_ = P;
  overlay_colors_ = C;
  overlay_edited_ = edited;
  overlay_handle_lines_ = show_wire_ ? L.num_edges() : 0;
  const int handle_count = handles ? 2 * e.topology(0).num_edges() : 0;
  overlay_handle_points_ = markers ? L.num_vertices : 0;
  overlay_selection_points_ = show_wire_ ? overlay_handle_points_ + handle_count : -1;
  const size_t nl = static_cast<size_t>(overlay_handle_lines_ + handle_count);
  const size_t np = static_cast<size_t>(overlay_handle_points_ + handle_count + (show_wire_ ? 2 : 0));
  o.line_points.resize(2 * nl);
  o.line_colors.assign(2 * nl, line);
  o.points.resize(np);
  o.point_colors.resize(np);
  o.point_sizes.assign(np, 8.0f);
  if (show_wire_)
    for (int ed = 0; ed < L.num_edges(); ++ed) {
      o.line_points[2 * ed] = P[L.edge_verts[2 * ed]];
      o.line_points[2 * ed + 1] = P[L.edge_verts[2 * ed + 1]];
    }
  for (size_t i = 2 * static_cast<size_t>(overlay_handle_lines_); i < o.line_colors.size(); ++i)
    o.line_colors[i] = {1, 1, 1, 0.9f};
  if (markers)
    for (int v = 0; v < L.num_vertices; ++v) marker(v);
  if (handles) set_handles(nullptr, nullptr);
  set_selection();
  set_folds();
  overlay_valid_ = true;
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
      if (drag_ == Drag::Weight)
        doc_.end_drag("weight " + std::to_string(drag_edge_.first) + "->" + std::to_string(drag_edge_.second));
      if (drag_ == Drag::Vertex || drag_ == Drag::Weight) changed();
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
  const bool shift =
      glfwGetKey(window_, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(window_, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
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
      else if (j.value("cache", false))
        pending_cache_shot_ = need("path").get<std::string>();
      else
        screenshot(need("path").get<std::string>(), w, h, j.value("view", std::string("window")),
                   j.value("overlays", false));
    } else if (a.name == "stats") {
      // Of the previous frame (the one that applied the previous action).
      const UpdateStats st = doc_.loaded() ? doc_.eval().last_update() : UpdateStats{};
      const RedrawStats& rd = renderer_->last_redraw();
      auto status_kb = [](const char* key) {
        std::ifstream in("/proc/self/status");
        std::string line;
        while (std::getline(in, line))
          if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + std::strlen(key));
        return 0L;
      };
      std::cerr << "surf2d-view: stats"
                << (j.contains("label") ? " [" + j["label"].get<std::string>() + "]" : std::string()) << ": frame "
                << frame_ms_ << " ms (avg " << frame_avg_ms_ << "), update " << st.milliseconds
                << " ms (positions from level " << st.position_from << ", colours from level " << st.color_from
                << "), upload " << upload_ms_ << " ms, redraw "
                << (rd.kind == RedrawStats::Kind::Full      ? "full"
                    : rd.kind == RedrawStats::Kind::Partial ? "partial"
                                                            : "none")
                << " " << rd.width << "x" << rd.height << " px, " << rd.triangles << " of "
                << renderer_->surface_triangles() / 3 << " triangles drawn, " << rd.uploaded_vertices
                << " vertices uploaded; memory: rss " << status_kb("VmRSS:") / 1024 << " MB, peak "
                << status_kb("VmHWM:") / 1024 << " MB, renderer tables " << renderer_->cpu_bytes() / (1024 * 1024)
                << " MB\n";
    } else if (a.name == "set_scheme") {
      need_doc();
      const auto sc = parse_scheme(need("scheme").get<std::string>());
      if (!sc) throw ArgumentError(where + ": scheme must be \"ternary\", \"binary\" or \"catmull-clark\"");
      set_scheme(*sc);
    } else if (a.name == "request_close") {
      glfwSetWindowShouldClose(window_, GLFW_TRUE);  // as the window manager's close button does
    } else if (a.name == "answer_close") {
      answer_close(need("answer").get<std::string>());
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
      if (j.contains("problems") &&
          (!doc_.loaded() || static_cast<int>(doc_.problems().size()) != j["problems"].get<int>()))
        failure = "expected " + std::to_string(j["problems"].get<int>()) + " problems";
      if (j.contains("redraw")) {  // what the previous frame's redraw was: "full", "partial" or "none"
        const RedrawStats::Kind k = renderer_->last_redraw().kind;
        const std::string have = k == RedrawStats::Kind::Full      ? "full"
                                 : k == RedrawStats::Kind::Partial ? "partial"
                                                                   : "none";
        if (have != j["redraw"].get<std::string>())
          failure = "expected a " + j["redraw"].get<std::string>() + " redraw in the previous frame, it was " + have;
      }
      if (j.contains("close_prompt") && close_prompt_open_ != j["close_prompt"].get<bool>())
        failure = std::string("expected the close prompt ") + (close_prompt_open_ ? "closed" : "open");
      if (j.contains("scheme") &&
          (!doc_.loaded() || to_string(doc_.options().scheme) != j["scheme"].get<std::string>()))
        failure = "expected scheme " + j["scheme"].get<std::string>();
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
        close_prompt_open_ = true;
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
