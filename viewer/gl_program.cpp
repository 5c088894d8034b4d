#include "viewer/gl_program.h"

#include <GL/glew.h>

#include <cstdio>
#include <string>
#include <vector>

#include "viewer/gl_error.h"

namespace surf2d::viewer {
namespace {

using GetStatus = void (*)(GLuint, GLenum, GLint*);
using GetLog = void (*)(GLuint, GLsizei, GLsizei*, GLchar*);
using Delete = void (*)(GLuint);

/// When `status` of shader or program `id` is false: deletes it and throws
/// GlError("viewer: the WHAT: LOG").
void check_status(GLuint id, GLenum status, GetStatus get_status, GetLog get_log, Delete destroy,
                  const std::string& what) {
  GLint ok = 0;
  get_status(id, status, &ok);
  if (ok) return;
  char log[4096];
  get_log(id, sizeof log, nullptr, log);
  destroy(id);
  throw GlError("viewer: the " + what + ": " + log);
}

unsigned compile(const std::string& name, GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  check_status(s, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, glDeleteShader,
               name + (type == GL_VERTEX_SHADER ? " vertex" : " fragment") + " shader does not compile");
  return s;
}

}  // namespace

unsigned link_program(const std::string& name, const char* vertex_source, const char* fragment_source) {
  const GLuint v = compile(name, GL_VERTEX_SHADER, vertex_source);
  GLuint f = 0;
  try {
    f = compile(name, GL_FRAGMENT_SHADER, fragment_source);
  } catch (...) {
    glDeleteShader(v);
    throw;
  }
  const GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  check_status(p, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, glDeleteProgram,
               name + " program does not link");
  return p;
}

void set_view_uniform(unsigned program, const View& view, Vec2 origin) {
  glUniform4f(glGetUniformLocation(program, "u_view"), static_cast<float>(view.x0 - origin.x),
              static_cast<float>(view.y0 - origin.y), static_cast<float>(view.x1 - origin.x),
              static_cast<float>(view.y1 - origin.y));
}

void check_gl(const char* what) {
  GLenum first = GL_NO_ERROR;
  for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError())
    if (first == GL_NO_ERROR) first = e;
  if (first == GL_NO_ERROR) return;
  const char* name = first == GL_OUT_OF_MEMORY                   ? "GL_OUT_OF_MEMORY"
                     : first == GL_INVALID_ENUM                  ? "GL_INVALID_ENUM"
                     : first == GL_INVALID_VALUE                 ? "GL_INVALID_VALUE"
                     : first == GL_INVALID_OPERATION             ? "GL_INVALID_OPERATION"
                     : first == GL_INVALID_FRAMEBUFFER_OPERATION ? "GL_INVALID_FRAMEBUFFER_OPERATION"
                                                                 : "error";
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(first));
  throw GlError(std::string("viewer: OpenGL failed while ") + what + ": " + name + " (" + code + ")");
}

Image read_rgba8(int width, int height, bool opaque) {
  std::vector<unsigned char> px(static_cast<size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  Image image(width, height);
  for (int row = 0; row < height; ++row)
    for (int col = 0; col < width; ++col) {
      const unsigned char* p = px.data() + (static_cast<size_t>(height - 1 - row) * width + col) * 4;
      float* d = image.pixel(col, row);
      for (int k = 0; k < 3; ++k) d[k] = p[k] / 255.0f;
      d[3] = opaque ? 1.0f : p[3] / 255.0f;
    }
  return image;
}

void discard_gl_errors() {
  while (glGetError() != GL_NO_ERROR) {
  }
}

void check_framebuffer(const std::string& what) {
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status == GL_FRAMEBUFFER_COMPLETE) return;
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(status));
  throw GlError("viewer: cannot create " + what + " (framebuffer status " + code + ")");
}

}  // namespace surf2d::viewer
