// The renderer (gl_renderer.h): its GL objects, the cached picture and its
// partial redraws, drawing the layers, offscreen pictures. The surface's
// upload and local updates are in renderer_surface.cpp, the overlay's in
// renderer_overlay.cpp, the programs in gl_program.cpp and shaders/*.glsl.
#include "viewer/gl_renderer.h"

#include <GL/glew.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "viewer/gl_error.h"
#include "viewer/gl_program.h"
#include "viewer/shaders_glsl.h"  // generated from viewer/shaders/*.glsl (viewer/CMakeLists.txt)

namespace surf2d::viewer {
namespace {

// XYZ -> linear sRGB: the exact inverse of core/color.cpp's matrix, in double.
void xyz_to_rgb(float out_column_major[9], float white[3]) {
  const double a[3][3] = {
      {0.4124564, 0.3575761, 0.1804375}, {0.2126729, 0.7151522, 0.0721750}, {0.0193339, 0.1191920, 0.9503041}};
  const double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
  const double c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
  const double c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
  const double det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
  double r[3][3];
  r[0][0] = c00 / det;
  r[1][0] = c01 / det;
  r[2][0] = c02 / det;
  r[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det;
  r[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det;
  r[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det;
  r[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det;
  r[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det;
  r[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det;
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) out_column_major[col * 3 + row] = static_cast<float>(r[row][col]);
  for (int i = 0; i < 3; ++i) white[i] = static_cast<float>(a[i][0] + a[i][1] + a[i][2]);
}

}  // namespace

Renderer::Renderer() {
  surface_program_ = link_program("surface", shaders::surface_vert, shaders::surface_frag);
  flat_program_ = link_program("flat", shaders::flat_vert, shaders::flat_frag);
  point_program_ = link_program("point", shaders::point_vert, shaders::point_frag);
  float m[9], white[3];
  xyz_to_rgb(m, white);
  glUseProgram(surface_program_);
  glUniformMatrix3fv(glGetUniformLocation(surface_program_, "u_xyz_to_rgb"), 1, GL_FALSE, m);
  glUniform3fv(glGetUniformLocation(surface_program_, "u_white"), 1, white);
  glUseProgram(0);
  unsigned* vaos[] = {&surface_vao_, &sub_vao_,       &lines_vao_,     &tris_vao_,
                      &points_vao_,  &lines_sub_vao_, &points_sub_vao_};
  for (unsigned* v : vaos) glGenVertexArrays(1, v);
  unsigned* bufs[] = {&surface_vbo_, &surface_ibo_, &sub_ibo_,       &lines_vbo_,
                      &tris_vbo_,    &points_vbo_,  &lines_sub_ibo_, &points_sub_ibo_};
  for (unsigned* b : bufs) glGenBuffers(1, b);
}

Renderer::~Renderer() {
  unsigned vaos[] = {surface_vao_, sub_vao_, lines_vao_, tris_vao_, points_vao_, lines_sub_vao_, points_sub_vao_};
  glDeleteVertexArrays(7, vaos);
  unsigned bufs[] = {surface_vbo_, surface_ibo_, sub_ibo_,       lines_vbo_,
                     tris_vbo_,    points_vbo_,  lines_sub_ibo_, points_sub_ibo_};
  glDeleteBuffers(8, bufs);
  glDeleteProgram(surface_program_);
  glDeleteProgram(flat_program_);
  glDeleteProgram(point_program_);
  if (cache_fbo_) {
    glDeleteFramebuffers(1, &cache_fbo_);
    glDeleteRenderbuffers(1, &cache_rb_);
  }
}

void Renderer::draw_cached(const View& view, int width, int height, const DrawFlags& flags) {
  discard_gl_errors();
  const bool same_flags = flags.surface == cache_flags_.surface && flags.overlay == cache_flags_.overlay &&
                          flags.background == cache_flags_.background;
  if (!cache_fbo_ || width != cache_w_ || height != cache_h_) {
    if (!cache_fbo_) {
      glGenFramebuffers(1, &cache_fbo_);
      glGenRenderbuffers(1, &cache_rb_);
    }
    glBindRenderbuffer(GL_RENDERBUFFER, cache_rb_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, cache_fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, cache_rb_);
    cache_w_ = width;
    cache_h_ = height;
    cache_valid_ = false;
    check_framebuffer("the " + std::to_string(width) + "x" + std::to_string(height) + " picture cache");
  }
  redraw_ = RedrawStats{};
  redraw_.uploaded_vertices = uploaded_since_draw_;
  uploaded_since_draw_ = 0;
  bool full = !cache_valid_ || !(view == cache_view_) || !same_flags || dirty_invalid_;
  int rx0 = 0, ry0 = 0, rx1 = 0, ry1 = 0;  // pixels, top-left origin, exclusive ends
  const bool pending = !surface_dirty_.empty() || !overlay_dirty_.empty();
  if (!full && pending) {
    const double sx = width / (view.x1 - view.x0), sy = height / (view.y1 - view.y0);
    bool any = false, bad = false;
    auto add = [&](const FBox& b, float pad) {
      if (b.empty()) return;
      const double ax = (b.x0 + origin_.x - view.x0) * sx, bx = (b.x1 + origin_.x - view.x0) * sx;
      const double ay = (b.y0 + origin_.y - view.y0) * sy, by = (b.y1 + origin_.y - view.y0) * sy;
      if (!std::isfinite(ax) || !std::isfinite(bx) || !std::isfinite(ay) || !std::isfinite(by)) {
        bad = true;
        return;
      }
      auto clampi = [](double v, int hi) { return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(hi))); };
      const int x0 = clampi(std::floor(std::min(ax, bx)) - pad, width),
                x1 = clampi(std::ceil(std::max(ax, bx)) + pad, width);
      const int y0 = clampi(std::floor(std::min(ay, by)) - pad, height),
                y1 = clampi(std::ceil(std::max(ay, by)) + pad, height);
      if (x1 <= x0 || y1 <= y0) return;
      if (!any) {
        rx0 = x0, ry0 = y0, rx1 = x1, ry1 = y1;
      } else {
        rx0 = std::min(rx0, x0), ry0 = std::min(ry0, y0), rx1 = std::max(rx1, x1), ry1 = std::max(ry1, y1);
      }
      any = true;
    };
    add(surface_dirty_, 2.0f);
    add(overlay_dirty_, overlay_pad_px_ + 1.0f);
    if (bad || (any && 2.0 * (rx1 - rx0) * (ry1 - ry0) > static_cast<double>(width) * height)) full = true;
    if (!full && any) {
      // The rectangle in mesh coordinates (relative to origin_), one pixel wider.
      const double ux = 1 / sx, uy = 1 / sy;
      FBox q;
      q.add(static_cast<float>(view.x0 - origin_.x + (rx0 - 1) * ux),
            static_cast<float>(view.y0 - origin_.y + (ry0 - 1) * uy));
      q.add(static_cast<float>(view.x0 - origin_.x + (rx1 + 1) * ux),
            static_cast<float>(view.y0 - origin_.y + (ry1 + 1) * uy));
      auto stream = [](unsigned vao, unsigned ibo, const std::vector<std::uint32_t>& idx) {
        glBindVertexArray(vao);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * sizeof(std::uint32_t)),
                     idx.empty() ? nullptr : idx.data(), GL_STREAM_DRAW);
        glBindVertexArray(0);
      };
      std::vector<std::uint32_t> sub;
      if (flags.surface && surface_indices_ > 0) {
        const std::vector<int> tris = triangle_grid_.query(q, [&](int t) { return triangle_box(t); });
        sub.reserve(tris.size() * 3);
        for (int t : tris)
          for (int k = 0; k < 3; ++k) sub.push_back(indices_[3 * static_cast<size_t>(t) + k]);
      }
      stream(sub_vao_, sub_ibo_, sub);
      sub_indices_ = static_cast<long long>(sub.size());
      sub_line_indices_ = sub_point_indices_ = 0;
      if (flags.overlay) {
        std::vector<std::uint32_t> lidx, pidx;
        for (int i : line_grid_.query(q, [&](int i) { return line_box(overlay_, i); }))
          lidx.insert(lidx.end(), {2u * static_cast<std::uint32_t>(i), 2u * static_cast<std::uint32_t>(i) + 1u});
        // points reach max_point_size_ / 2 pixels beyond their centre
        FBox qp = q;
        const float rx = static_cast<float>((max_point_size_ / 2 + 1) * ux),
                    ry = static_cast<float>((max_point_size_ / 2 + 1) * uy);
        qp.x0 -= std::fabs(rx), qp.x1 += std::fabs(rx), qp.y0 -= std::fabs(ry), qp.y1 += std::fabs(ry);
        for (int i : point_grid_.query(qp, [&](int i) { return point_box(overlay_, i); }))
          pidx.push_back(static_cast<std::uint32_t>(i));
        stream(lines_sub_vao_, lines_sub_ibo_, lidx);
        stream(points_sub_vao_, points_sub_ibo_, pidx);
        sub_line_indices_ = static_cast<long long>(lidx.size());
        sub_point_indices_ = static_cast<long long>(pidx.size());
      }
      glBindFramebuffer(GL_FRAMEBUFFER, cache_fbo_);
      glEnable(GL_SCISSOR_TEST);
      glScissor(rx0, height - ry1, rx1 - rx0, ry1 - ry0);  // GL rows count from the bottom
      draw_layers(view, width, height, flags, /*subset=*/true);
      glDisable(GL_SCISSOR_TEST);
      redraw_.kind = RedrawStats::Kind::Partial;
      redraw_.x = rx0, redraw_.y = ry0, redraw_.width = rx1 - rx0, redraw_.height = ry1 - ry0;
      redraw_.triangles = sub_indices_ / 3;
    }
  }
  if (full) {
    glBindFramebuffer(GL_FRAMEBUFFER, cache_fbo_);
    draw(view, width, height, flags);
    cache_valid_ = true;
    cache_view_ = view;
    cache_flags_ = flags;
    redraw_.kind = RedrawStats::Kind::Full;
    redraw_.width = width, redraw_.height = height;
    redraw_.triangles = flags.surface ? surface_indices_ / 3 : 0;
  }
  surface_dirty_ = FBox{};
  overlay_dirty_ = FBox{};
  overlay_pad_px_ = 0;
  dirty_invalid_ = false;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, cache_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
}

Image Renderer::read_cache() const {
  if (!cache_fbo_ || !cache_valid_) throw Error("viewer: nothing drawn yet");
  GLint previous = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previous);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, cache_fbo_);
  Image image = read_rgba8(cache_w_, cache_h_, /*opaque=*/false);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(previous));
  return image;
}

size_t Renderer::cpu_bytes() const {
  return vdata_.size() * sizeof(float) + indices_.size() * sizeof(std::uint32_t) +
         (vt_offsets_.size() + vt_tris_.size() + face_offsets_.size() + face_vertices_.size() + extra_face_.size()) *
             sizeof(int) +
         (stamp_.size() + vstamp_.size()) * sizeof(std::uint32_t) + triangle_grid_.bytes() + line_grid_.bytes() +
         point_grid_.bytes() +
         (overlay_.line_points.size() + overlay_.triangle_points.size() + overlay_.points.size()) *
             (sizeof(Vec2) + sizeof(Rgba));
}

void Renderer::draw(const View& view, int width, int height, const DrawFlags& flags) {
  glDisable(GL_SCISSOR_TEST);
  draw_layers(view, width, height, flags, /*subset=*/false);
}

void Renderer::draw_layers(const View& view, int width, int height, const DrawFlags& flags, bool subset) {
  glViewport(0, 0, width, height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  if (flags.clear) {
    glClearColor(flags.background[0], flags.background[1], flags.background[2], flags.background[3]);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  const long long count = subset ? sub_indices_ : surface_indices_;
  if (flags.surface && count > 0) {
    glDisable(GL_BLEND);
    glUseProgram(surface_program_);
    set_view_uniform(surface_program_, view, origin_);
    glUniform1i(glGetUniformLocation(surface_program_, "u_space"), space_ == ColorSpace::Lab    ? 0
                                                                   : space_ == ColorSpace::SRGB ? 1
                                                                                                : 2);
    glBindVertexArray(subset ? sub_vao_ : surface_vao_);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(count), GL_UNSIGNED_INT, nullptr);
  }
  if (flags.overlay) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glUseProgram(flat_program_);
    set_view_uniform(flat_program_, view, origin_);
    if (tri_vertices_ > 0) {
      glBindVertexArray(tris_vao_);
      glDrawArrays(GL_TRIANGLES, 0, tri_vertices_);
    }
    if (subset && sub_line_indices_ > 0) {
      glBindVertexArray(lines_sub_vao_);
      glDrawElements(GL_LINES, static_cast<GLsizei>(sub_line_indices_), GL_UNSIGNED_INT, nullptr);
    } else if (!subset && line_vertices_ > 0) {
      glBindVertexArray(lines_vao_);
      glDrawArrays(GL_LINES, 0, line_vertices_);
    }
    if (subset ? sub_point_indices_ > 0 : point_count_ > 0) {
      glEnable(GL_PROGRAM_POINT_SIZE);
      glUseProgram(point_program_);
      set_view_uniform(point_program_, view, origin_);
      if (subset) {
        glBindVertexArray(points_sub_vao_);
        glDrawElements(GL_POINTS, static_cast<GLsizei>(sub_point_indices_), GL_UNSIGNED_INT, nullptr);
      } else {
        glBindVertexArray(points_vao_);
        glDrawArrays(GL_POINTS, 0, point_count_);
      }
    }
    glDisable(GL_BLEND);
  }
  glBindVertexArray(0);
  glUseProgram(0);
}

Image Renderer::render_image(const View& view, int width, int height, const DrawFlags& flags, int samples) {
  validate_view(view);
  validate_size(width, height);
  discard_gl_errors();
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples = std::clamp(samples, 0, static_cast<int>(max_samples));
  GLint previous_fbo = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previous_fbo);

  GLuint ms_fbo = 0, ms_rb = 0, fbo = 0, rb = 0;
  glGenFramebuffers(1, &ms_fbo);
  glGenRenderbuffers(1, &ms_rb);
  glBindRenderbuffer(GL_RENDERBUFFER, ms_rb);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA32F, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, ms_rb);
  glGenFramebuffers(1, &fbo);
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, width, height);
  const bool ms_ok = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
  const bool ok = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  auto cleanup = [&] {
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous_fbo));
    glDeleteFramebuffers(1, &ms_fbo);
    glDeleteFramebuffers(1, &fbo);
    glDeleteRenderbuffers(1, &ms_rb);
    glDeleteRenderbuffers(1, &rb);
  };
  if (!ms_ok || !ok) {
    cleanup();
    throw GlError("viewer: cannot create a " + std::to_string(width) + "x" + std::to_string(height) +
                  " offscreen framebuffer");
  }
  glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo);
  draw(view, width, height, flags);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, ms_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo);
  glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  std::vector<float> rgba(static_cast<size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rgba.data());
  cleanup();
  check_gl("drawing an offscreen picture");

  // Flip (GL's first row is the bottom) and un-premultiply (the resolve
  // averages covered samples with the transparent background).
  Image image(width, height);
  for (int row = 0; row < height; ++row) {
    const float* src = rgba.data() + static_cast<size_t>(height - 1 - row) * width * 4;
    for (int col = 0; col < width; ++col) {
      const float* s = src + col * 4;
      float* d = image.pixel(col, row);
      const float a = std::clamp(s[3], 0.0f, 1.0f);
      const bool opaque_bg = flags.background[3] >= 1.0f;
      for (int k = 0; k < 3; ++k) {
        float v = s[k];
        if (!opaque_bg && a > 0 && a < 1) v = v / a;
        d[k] = a > 0 || opaque_bg ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
      }
      d[3] = opaque_bg ? 1.0f : a;
    }
  }
  return image;
}

}  // namespace surf2d::viewer
