#include "viewer/window.h"

#include <GL/glew.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "viewer/gl_error.h"
#include "viewer/gl_program.h"

namespace surf2d::viewer {
namespace {

void glfw_error(int code, const char* text) { std::fprintf(stderr, "surf2d-view: GLFW error %d: %s\n", code, text); }

}  // namespace

Window::Window(int width, int height, const std::string& title, bool vsync) {
  glfwSetErrorCallback(glfw_error);
  if (!glfwInit()) throw GlError("cannot initialise GLFW (no display? run under xvfb-run -a)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  // No multisampling in the window: the picture is drawn into a single-sampled
  // cache and blitted, and GL 3.3 forbids blits into a multisampled framebuffer.
  glfwWindowHint(GLFW_SAMPLES, 0);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw GlError("cannot create an OpenGL 3.3 core window");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(vsync ? 1 : 0);
  glewExperimental = GL_TRUE;
  const GLenum glew = glewInit();
  if (glew != GLEW_OK) {
    const std::string message = "GLEW: " + std::string(reinterpret_cast<const char*>(glewGetErrorString(glew)));
    glfwDestroyWindow(window_);
    glfwTerminate();
    throw GlError(message);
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
  imgui_ = true;
}

Window::~Window() {
  if (imgui_) {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void Window::scroll_callback(GLFWwindow* w, double, double dy) {
  auto* self = static_cast<Window*>(glfwGetWindowUserPointer(w));
  if (self) self->scroll_ += dy;
}

void Window::close_callback(GLFWwindow* w) {
  auto* self = static_cast<Window*>(glfwGetWindowUserPointer(w));
  if (self && self->on_close && !self->on_close()) glfwSetWindowShouldClose(w, GLFW_FALSE);
}

void Window::set_title(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }
bool Window::should_close() const { return glfwWindowShouldClose(window_); }
void Window::request_close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void Window::cancel_close() { glfwSetWindowShouldClose(window_, GLFW_FALSE); }
void Window::poll_events() { glfwPollEvents(); }
void Window::wait_events(double timeout_seconds) { glfwWaitEventsTimeout(timeout_seconds); }
void Window::swap_buffers() { glfwSwapBuffers(window_); }
void Window::framebuffer_size(int* width, int* height) const { glfwGetFramebufferSize(window_, width, height); }

Vec2 Window::cursor(int fb_width, int fb_height) const {
  double x = 0, y = 0;
  glfwGetCursorPos(window_, &x, &y);
  int ww = 1, wh = 1;
  glfwGetWindowSize(window_, &ww, &wh);
  return {x * fb_width / std::max(1, ww), y * fb_height / std::max(1, wh)};
}

bool Window::left_button() const { return glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS; }

bool Window::other_button() const {
  return glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
         glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
}

bool Window::key_down(int glfw_key) const { return glfwGetKey(window_, glfw_key) == GLFW_PRESS; }
bool Window::ctrl_down() const { return key_down(GLFW_KEY_LEFT_CONTROL) || key_down(GLFW_KEY_RIGHT_CONTROL); }
bool Window::shift_down() const { return key_down(GLFW_KEY_LEFT_SHIFT) || key_down(GLFW_KEY_RIGHT_SHIFT); }

bool Window::key_pressed(int glfw_key) {
  const bool down = key_down(glfw_key);
  const bool was = key_state_[glfw_key & 511];
  key_state_[glfw_key & 511] = down;
  return down && !was;
}

double Window::take_scroll() {
  const double s = scroll_;
  scroll_ = 0;
  return s;
}

void Window::ui_new_frame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void Window::ui_finish_frame() { ImGui::Render(); }

void Window::ui_render() { ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData()); }

Image Window::read_back_buffer(int width, int height) const {
  glReadBuffer(GL_BACK);
  return read_rgba8(std::max(1, width), std::max(1, height), /*opaque=*/true);
}

}  // namespace surf2d::viewer
