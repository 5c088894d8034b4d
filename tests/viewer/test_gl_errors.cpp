// GL failures are GlError with a message that says what failed (run under
// xvfb-run with Mesa: tests/viewer/CMakeLists.txt). A real context from the
// viewer's Window, then shaders that do not compile or link, an incomplete
// framebuffer, a GL error, and a window without a display.
#include <gtest/gtest.h>

#include <GL/glew.h>

#include <cstdlib>
#include <string>

#include "gradmesh/view.h"
#include "viewer/gl_error.h"
#include "viewer/gl_program.h"
#include "viewer/gl_renderer.h"
#include "viewer/window.h"

using namespace surf2d;
using namespace surf2d::viewer;

namespace {

constexpr const char* kVs = "#version 330 core\nlayout(location = 0) in vec2 a_pos;\nvoid main() { gl_Position = vec4(a_pos, 0.0, 1.0); }\n";
constexpr const char* kFs = "#version 330 core\nout vec4 o_col;\nvoid main() { o_col = vec4(1.0); }\n";

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

template <class Fn>
std::string gl_error_of(const Fn& fn) {
  try {
    fn();
  } catch (const GlError& e) {
    return e.what();
  }
  return "no GlError";
}

}  // namespace

TEST(GlErrors, ProgramsFramebuffersAndErrorsAreGlErrors) {
  Window window(64, 64, "gl errors", false);
  // A good program links; the renderer's own programs too.
  const unsigned ok = link_program("test", kVs, kFs);
  EXPECT_NE(ok, 0u);
  glDeleteProgram(ok);
  EXPECT_NO_THROW({ Renderer r; });

  std::string e = gl_error_of([] { link_program("broken", kVs, "#version 330 core\nvoid main() { o_col = 1; }\n"); });
  EXPECT_TRUE(has(e, "the broken fragment shader does not compile")) << e;
  e = gl_error_of([] { link_program("bad vertex", "#version 330 core\nvoid main() { gl_Position = x; }\n", kFs); });
  EXPECT_TRUE(has(e, "the bad vertex vertex shader does not compile")) << e;
  // Each stage compiles, the program does not link (main missing in the vertex stage).
  e = gl_error_of([] { link_program("unlinked", "#version 330 core\nvoid f() {}\n", kFs); });
  EXPECT_TRUE(has(e, "the unlinked program does not link")) << e;

  // A framebuffer without attachments is incomplete.
  GLuint fbo = 0;
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  e = gl_error_of([] { check_framebuffer("the test cache"); });
  EXPECT_TRUE(has(e, "cannot create the test cache (framebuffer status 0x")) << e;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &fbo);
  EXPECT_NO_THROW(check_framebuffer("the default framebuffer"));

  // A GL error since the last check is reported with its name; the next check is clean.
  EXPECT_NO_THROW(check_gl("nothing"));
  glBindBuffer(GL_ARRAY_BUFFER, 987654);  // not a name from glGenBuffers: GL_INVALID_OPERATION in core profiles
  e = gl_error_of([] { check_gl("binding a made-up buffer"); });
  EXPECT_TRUE(has(e, "OpenGL failed while binding a made-up buffer: GL_INVALID_OPERATION (0x0502)")) << e;
  EXPECT_NO_THROW(check_gl("nothing"));
  glBindBuffer(GL_ARRAY_BUFFER, 987654);
  discard_gl_errors();
  EXPECT_NO_THROW(check_gl("nothing after discarding"));

  // An offscreen picture wider than GL's renderbuffers (but within the
  // image size limits): its framebuffer cannot be made.
  Renderer r;
  GLint max_rb = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
  ASSERT_GT(max_rb, 0);
  if (max_rb < kMaxImageSide) {
    e = gl_error_of([&] { r.render_image(View{0, 0, 1, 1}, max_rb + 1, 1, DrawFlags{}); });
    EXPECT_TRUE(has(e, "cannot create a " + std::to_string(max_rb + 1) + "x1 offscreen framebuffer")) << e;
  }
  discard_gl_errors();
  const Image small = r.render_image(View{0, 0, 1, 1}, 8, 8, DrawFlags{});
  EXPECT_EQ(small.width, 8);
}

TEST(GlErrors, NoDisplayIsAGlError) {
  const char* display = std::getenv("DISPLAY");
  const std::string saved = display ? display : "";
  unsetenv("DISPLAY");
  const std::string e = gl_error_of([] { Window w(64, 64, "no display", false); });
  if (!saved.empty()) setenv("DISPLAY", saved.c_str(), 1);
  EXPECT_TRUE(has(e, "cannot initialise GLFW (no display? run under xvfb-run -a)")) << e;
}
