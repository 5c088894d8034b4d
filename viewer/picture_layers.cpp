#include "viewer/picture_layers.h"

#include <GL/glew.h>

#include <algorithm>

#include "viewer/gl_error.h"
#include "viewer/gl_program.h"
#include "viewer/shaders_glsl.h"

namespace surf2d::viewer {

TextureLayer::TextureLayer(const char* name, const char* vertex, const char* fragment, int min_filter,
                           const char* what) {
  program_ = link_program(name, vertex, fragment);
  glGenVertexArrays(1, &vao_);
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, min_filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  check_gl(what);
}

TextureLayer::~TextureLayer() {
  glDeleteTextures(1, &texture_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteProgram(program_);
}

void TextureLayer::use(const char* sampler) const {
  glUseProgram(program_);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glUniform1i(glGetUniformLocation(program_, sampler), 0);
}

void TextureLayer::draw_vertices(int vertices) const {
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, vertices);
}

// --- the shading mode's picture ----------------------------------------------

PictureLayer::PictureLayer()
    : TextureLayer("picture", shaders::picture_vert, shaders::picture_frag, GL_NEAREST, "creating the picture texture") {}

long long PictureLayer::upload(const Image& image, shading::Window w) {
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

void PictureLayer::draw(int fb_height) const {
  if (width_ == 0) return;
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  use("u_picture");
  glUniform1i(glGetUniformLocation(program_, "u_height"), fb_height);
  draw_vertices(3);
}

// --- the Cornsweet mode's photo ----------------------------------------------

namespace {
// stroke tints by BrushRole + 1 (straight alpha)
constexpr float kTint[5][4] = {{0, 0, 0, 0}, {0, 1, 0, 0.35f}, {1, 0, 0, 0.35f}, {1, 1, 1, 0.35f}, {0, 0.3f, 1, 0.35f}};
}  // namespace

PhotoLayer::PhotoLayer()
    : TextureLayer("photo", shaders::photo_vert, shaders::photo_frag, GL_LINEAR, "creating the photo texture") {}

void PhotoLayer::upload(const photo::Photo& p, const std::vector<std::uint8_t>* roles) {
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

void PhotoLayer::draw(const View& v) const {
  if (width_ == 0) return;
  glDisable(GL_BLEND);
  use("u_photo");
  glUniform4f(glGetUniformLocation(program_, "u_view"), static_cast<float>(v.x0), static_cast<float>(v.y0),
              static_cast<float>(v.x1), static_cast<float>(v.y1));
  glUniform2f(glGetUniformLocation(program_, "u_size"), static_cast<float>(width_), static_cast<float>(height_));
  draw_vertices(6);
}

}  // namespace surf2d::viewer
