#include "viewer/mode_shell.h"

#include <GL/glew.h>
#include <imgui.h>

#include <fstream>
#include <iterator>

#include "core/errors.h"
#include "gradmesh/png.h"
#include "viewer/gl_error.h"

namespace surf2d::viewer::mode {

bool read_script(const std::string& path, const std::vector<ScriptActionSpec>& specs,
                 std::vector<ScriptAction>* script) {
  if (path.empty()) return true;
  try {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path + ": cannot open the script");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    *script = parse_script(text, path, specs);
  } catch (const std::exception& e) {
    std::cerr << "surf2d-view: error: " << e.what() << "\n";
    return false;
  }
  return true;
}

int loop(Window& window, bool scripted, const std::function<bool()>& done, const std::function<bool()>& busy,
         const std::function<void()>& frame, const std::function<int()>& exit_code) {
  try {
    while (!done() && !window.should_close()) {
      if (!scripted) {
        if (busy())
          window.poll_events();
        else
          window.wait_events(0.05);
      }
      frame();
    }
    return exit_code();
  } catch (const std::exception& e) {
    std::cerr << "surf2d-view: error: " << e.what() << "\n";
    return 1;
  }
}

void begin_frame(Window& window, Camera& camera, bool scripted, int* fw, int* fh) {
  if (scripted) window.poll_events();
  window.framebuffer_size(fw, fh);
  if (*fw > 0 && *fh > 0 && (*fw != camera.width || *fh != camera.height)) camera.resize(*fw, *fh);
}

void end_frame(Window& window, std::string* pending_shot, int fw, int fh,
               const std::function<void(const std::string&)>& report) {
  window.ui_render();
  if (!pending_shot->empty()) {
    try {
      write_png(window.read_back_buffer(std::max(1, fw), std::max(1, fh)), *pending_shot);
      std::cerr << "surf2d-view: window screenshot " << *pending_shot << "\n";
    } catch (const std::exception& e) {
      report(e.what());
    }
    pending_shot->clear();
  }
  window.swap_buffers();
}

View view_rect(const ActionCall& a) {
  const auto& r = a.need("rect");
  if (!r.is_array() || r.size() != 4) throw ArgumentError(a.where + ": \"rect\" must be [x0, y0, x1, y1]");
  return View{r[0].get<double>(), r[1].get<double>(), r[2].get<double>(), r[3].get<double>()};
}

void zoom(Camera& camera, const ActionCall& a) {
  Vec2 at{camera.width / 2.0, camera.height / 2.0};
  if (a.j.contains("at")) at = a.vec2("at");
  camera.zoom_about(at, a.need("factor").get<double>());
}

void begin_panel(const char* title, float width, float item_width) {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSizeConstraints(ImVec2(width, 0), ImVec2(width, 10000));
  ImGui::Begin(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::PushItemWidth(item_width);
}

void end_panel() {
  ImGui::PopItemWidth();
  ImGui::End();
}

void error_text(const std::string& error) {
  if (error.empty()) return;
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.45f, 0.4f, 1));
  ImGui::TextWrapped("%s", error.c_str());
  ImGui::PopStyleColor();
}

int wait_frames(const ActionCall& a) { return std::max(0, a.need("frames").get<int>()); }

std::string stats_label(const ActionCall& a) {
  return a.j.contains("label") ? " [" + a.j["label"].get<std::string>() + "]" : "";
}

void quit(const ActionCall& a, bool unsaved, const std::string& what, int* exit_code, bool* quit) {
  if (unsaved && !a.j.value("discard", false)) {
    std::cerr << "surf2d-view: " << a.where << ": unsaved " << what << "; save first or pass \"discard\": true\n";
    *exit_code = 1;
  }
  *quit = true;
}

Expectation::Expectation(const ActionCall& a, const std::string& last_error) : where_(a.where) {
  const auto& j = a.j;
  if (j.contains("error_contains")) {
    const std::string want = j["error_contains"].get<std::string>();
    if (last_error.find(want) == std::string::npos)
      fail("expected an error containing \"" + want + "\", the last error is \"" + last_error + "\"");
  }
  if (j.value("no_error", false) && !last_error.empty()) fail("expected no error, got \"" + last_error + "\"");
}

void Expectation::finish(int* exit_code, bool* quit) const {
  if (failure_.empty()) return;
  std::cerr << "surf2d-view: " << where_ << ": " << failure_ << "\n";
  *exit_code = 1;
  *quit = true;
}

bool Shell::open_window(const std::string& title, const std::function<void()>& open_layers,
                        const std::function<bool()>& unsaved, const std::string& unsaved_message,
                        const std::function<void(const std::string&)>& report) {
  try {
    window_ = std::make_unique<Window>(options_.width, options_.height, title, !script_.scripted);
    renderer_ = std::make_unique<Renderer>();
    open_layers();
  } catch (const GlError& e) {
    std::cerr << "surf2d-view: error: " << e.what() << "\n";
    return false;
  }
  window_->on_close = [this, unsaved, unsaved_message, report] {
    if (unsaved() && !quit_) {
      report(unsaved_message);
      quit_ = true;  // a second close goes through
      return false;
    }
    return true;
  };
  int fw = 0, fh = 0;
  window_->framebuffer_size(&fw, &fh);
  camera_.resize(fw, fh);
  return true;
}

int Shell::run_loop(const std::function<bool()>& busy, const std::function<void()>& frame,
                    const std::function<void()>& close_layers) {
  const int code = loop(
      *window_, script_.scripted, [this] { return quit_; }, busy, frame, [this] { return exit_code_; });
  close_layers();
  renderer_.reset();
  window_.reset();
  return code;
}

double Shell::run_frame(const std::function<void()>& fit, const std::function<void()>& ui,
                         const std::function<void()>& after_ui, const std::function<void()>& draw_picture,
                         const std::function<void(const std::string&)>& report) {
  const auto t0 = Clock::now();
  int fw = 0, fh = 0;
  begin_frame(*window_, camera_, script_.scripted, &fw, &fh);
  if (!fitted_) {
    fit();
    fitted_ = true;
  }
  window_->ui_new_frame();
  ui();
  window_->ui_finish_frame();
  after_ui();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, std::max(1, fw), std::max(1, fh));
  glClearColor(0.18f, 0.18f, 0.2f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  draw_picture();
  DrawFlags flags;
  flags.surface = false;
  flags.clear = false;
  renderer_->draw(camera_.view, camera_.width, camera_.height, flags);
  end_frame(*window_, &pending_window_shot_, fw, fh, report);
  return ms_since(t0);
}

}  // namespace surf2d::viewer::mode
