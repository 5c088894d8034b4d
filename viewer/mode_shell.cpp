#include "viewer/mode_shell.h"

#include <fstream>
#include <iterator>

#include "core/errors.h"
#include "gradmesh/png.h"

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

}  // namespace surf2d::viewer::mode
