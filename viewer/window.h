#pragma once
// The viewer's window: a GLFW window with an OpenGL 3.3 core context (GLEW
// initialised) and Dear ImGui's GLFW / OpenGL 3 backends, and the input read
// from it (cursor, buttons, edge-triggered keys, scroll, the close button).
// Knows nothing of meshes or documents. One Window at a time (GLFW is global).
#include <functional>
#include <string>

#include "core/types.h"
#include "gradmesh/image.h"

struct GLFWwindow;

namespace surf2d::viewer {

class Window {
 public:
  /// Opens the window (width x height, no multisampling: the viewer draws
  /// into a single-sampled cache and blits it). vsync false: frames are not
  /// paced (scripts). Throws GlError when there is no display, no OpenGL
  /// 3.3 core context or GLEW fails.
  Window(int width, int height, const std::string& title, bool vsync);
  /// Shuts ImGui down, closes the window and terminates GLFW. Anything that
  /// holds GL objects must be destroyed before.
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  /// Asked when the user (or the window manager) closes the window; returning
  /// false keeps it open. Unset: it closes.
  std::function<bool()> on_close;

  void set_title(const std::string& title);
  bool should_close() const;
  /// As the window manager's close button does (on_close is not asked).
  void request_close();
  void cancel_close();

  void poll_events();
  void wait_events(double timeout_seconds);
  void swap_buffers();

  void framebuffer_size(int* width, int* height) const;
  /// The cursor in framebuffer pixels (top-left origin), scaled from window
  /// coordinates to a framebuffer of fb_width x fb_height.
  Vec2 cursor(int fb_width, int fb_height) const;
  bool left_button() const;
  /// The right or the middle button.
  bool other_button() const;
  bool key_down(int glfw_key) const;
  /// Control or Shift held (either side).
  bool ctrl_down() const;
  bool shift_down() const;
  /// Down now and not at the previous call for the same key.
  bool key_pressed(int glfw_key);
  /// Scroll (wheel steps) since the previous call.
  double take_scroll();

  /// An ImGui frame: ui_new_frame() before the panels are built,
  /// ui_finish_frame() after (builds the draw data), ui_render() draws it
  /// into the bound framebuffer.
  void ui_new_frame();
  void ui_finish_frame();
  void ui_render();

  /// The back buffer as an opaque Image (rows from the top), e.g. with the panels.
  Image read_back_buffer(int width, int height) const;

 private:
  static void scroll_callback(GLFWwindow* w, double dx, double dy);
  static void close_callback(GLFWwindow* w);

  GLFWwindow* window_ = nullptr;
  bool imgui_ = false;
  double scroll_ = 0;
  bool key_state_[512] = {};
};

}  // namespace surf2d::viewer
