#include "viewer/gl_renderer.h"

#include <GL/glew.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "halfedge/errors.h"

namespace surf2d::viewer {
namespace {

// The shaders repeat halfedge/colour.cpp's conversions (sRGB transfer with the
// 0.04045 / 12.92 threshold, CIELAB with D65 white = XYZ of RGB (1,1,1)).
constexpr const char* kSurfaceVs = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec3 a_col;
uniform vec4 u_view;  // x0, y0, x1, y1 relative to the origin
out vec3 v_col;
void main() {
  vec2 t = (a_pos - u_view.xy) / (u_view.zw - u_view.xy);
  gl_Position = vec4(2.0 * t.x - 1.0, 1.0 - 2.0 * t.y, 0.0, 1.0);
  v_col = a_col;
}
)";

constexpr const char* kSurfaceFs = R"(#version 330 core
in vec3 v_col;
uniform int u_space;      // 0 lab, 1 srgb, 2 linear
uniform mat3 u_xyz_to_rgb;
uniform vec3 u_white;
out vec4 o_col;
float finv(float t) {
  const float d = 6.0 / 29.0;
  return t > d ? t * t * t : 3.0 * d * d * (t - 4.0 / 29.0);
}
float encode(float c) {
  c = clamp(c, 0.0, 1.0);
  return c <= 0.04045 / 12.92 ? c * 12.92 : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}
void main() {
  vec3 s;
  if (u_space == 1) {
    s = v_col;
  } else {
    vec3 lin = v_col;
    if (u_space == 0) {
      float fy = (v_col.x + 16.0) / 116.0;
      float fx = fy + v_col.y / 500.0;
      float fz = fy - v_col.z / 200.0;
      vec3 xyz = u_white * vec3(finv(fx), finv(fy), finv(fz));
      lin = u_xyz_to_rgb * xyz;
    }
    s = vec3(encode(lin.r), encode(lin.g), encode(lin.b));
  }
  o_col = vec4(clamp(s, 0.0, 1.0), 1.0);
}
)";

constexpr const char* kFlatVs = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_col;
uniform vec4 u_view;
out vec4 v_col;
void main() {
  vec2 t = (a_pos - u_view.xy) / (u_view.zw - u_view.xy);
  gl_Position = vec4(2.0 * t.x - 1.0, 1.0 - 2.0 * t.y, 0.0, 1.0);
  v_col = a_col;
}
)";

constexpr const char* kFlatFs = R"(#version 330 core
in vec4 v_col;
out vec4 o_col;
void main() { o_col = v_col; }
)";

constexpr const char* kPointVs = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_col;
layout(location = 2) in float a_size;
uniform vec4 u_view;
out vec4 v_col;
void main() {
  vec2 t = (a_pos - u_view.xy) / (u_view.zw - u_view.xy);
  gl_Position = vec4(2.0 * t.x - 1.0, 1.0 - 2.0 * t.y, 0.0, 1.0);
  gl_PointSize = a_size;
  v_col = a_col;
}
)";

constexpr const char* kPointFs = R"(#version 330 core
in vec4 v_col;
out vec4 o_col;
void main() {
  vec2 d = gl_PointCoord * 2.0 - 1.0;
  float r = dot(d, d);
  if (r > 1.0) discard;
  // a dark outline so markers stay visible on any colour
  o_col = r > 0.55 ? vec4(0.05, 0.05, 0.05, 1.0) : v_col;
}
)";

unsigned compile(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw Error(std::string("viewer: shader compilation failed: ") + log);
  }
  return s;
}

unsigned link(const char* vs, const char* fs) {
  const GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  const GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw Error(std::string("viewer: shader link failed: ") + log);
  }
  return p;
}

// XYZ -> linear sRGB: the exact inverse of colour.cpp's matrix, in double.
void xyz_to_rgb(float out_column_major[9], float white[3]) {
  const double a[3][3] = {{0.4124564, 0.3575761, 0.1804375},
                          {0.2126729, 0.7151522, 0.0721750},
                          {0.0193339, 0.1191920, 0.9503041}};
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

void set_view_uniform(unsigned program, const View& view, Vec2 origin) {
  glUniform4f(glGetUniformLocation(program, "u_view"), static_cast<float>(view.x0 - origin.x),
              static_cast<float>(view.y0 - origin.y), static_cast<float>(view.x1 - origin.x),
              static_cast<float>(view.y1 - origin.y));
}

// Interleaved (x, y, r, g, b, a[, size]) buffers for the overlays.
void upload_flat(unsigned vao, unsigned vbo, const std::vector<Vec2>& p, const std::vector<Rgba>& c,
                 const std::vector<float>* sizes, Vec2 origin) {
  const int stride = sizes ? 7 : 6;
  std::vector<float> data(p.size() * stride);
  for (size_t i = 0; i < p.size(); ++i) {
    float* d = data.data() + i * stride;
    d[0] = static_cast<float>(p[i].x - origin.x);
    d[1] = static_cast<float>(p[i].y - origin.y);
    const Rgba col = i < c.size() ? c[i] : Rgba{1, 1, 1, 1};
    for (int k = 0; k < 4; ++k) d[2 + k] = col[k];
    if (sizes) d[6] = i < sizes->size() ? (*sizes)[i] : 6.0f;
  }
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_DYNAMIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, stride * sizeof(float), reinterpret_cast<void*>(2 * sizeof(float)));
  if (sizes) {
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride * sizeof(float),
                          reinterpret_cast<void*>(6 * sizeof(float)));
  }
  glBindVertexArray(0);
}

}  // namespace

std::vector<std::uint32_t> triangulate_like_rasterizer(const RefinedMesh& mesh, std::vector<Vec2>* extra_positions,
                                                       std::vector<std::array<double, 3>>* extra_colors) {
  std::vector<std::uint32_t> idx;
  idx.reserve(static_cast<size_t>(mesh.face_vertices.size()) * 3 / 2 + 16);
  const std::uint32_t base = static_cast<std::uint32_t>(mesh.num_vertices());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int b = mesh.face_offsets[f], n = mesh.face_offsets[f + 1] - b;
    const int* v = mesh.face_vertices.data() + b;
    if (n == 3) {
      idx.insert(idx.end(), {static_cast<std::uint32_t>(v[0]), static_cast<std::uint32_t>(v[1]),
                             static_cast<std::uint32_t>(v[2])});
    } else if (n == 4) {
      idx.insert(idx.end(), {static_cast<std::uint32_t>(v[0]), static_cast<std::uint32_t>(v[1]),
                             static_cast<std::uint32_t>(v[2]), static_cast<std::uint32_t>(v[0]),
                             static_cast<std::uint32_t>(v[2]), static_cast<std::uint32_t>(v[3])});
    } else if (n >= 5) {
      Vec2 c{};
      std::array<double, 3> col{0, 0, 0};
      for (int i = 0; i < n; ++i) {
        c = c + mesh.positions[v[i]];
        for (int k = 0; k < 3; ++k) col[k] += mesh.colors[v[i]][k];
      }
      c = (1.0 / n) * c;
      for (int k = 0; k < 3; ++k) col[k] /= n;
      const std::uint32_t ci = base + static_cast<std::uint32_t>(extra_positions->size());
      extra_positions->push_back(c);
      extra_colors->push_back(col);
      for (int i = 0; i < n; ++i)
        idx.insert(idx.end(), {ci, static_cast<std::uint32_t>(v[i]), static_cast<std::uint32_t>(v[(i + 1) % n])});
    }
  }
  return idx;
}

Renderer::Renderer() {
  surface_program_ = link(kSurfaceVs, kSurfaceFs);
  flat_program_ = link(kFlatVs, kFlatFs);
  point_program_ = link(kPointVs, kPointFs);
  float m[9], white[3];
  xyz_to_rgb(m, white);
  glUseProgram(surface_program_);
  glUniformMatrix3fv(glGetUniformLocation(surface_program_, "u_xyz_to_rgb"), 1, GL_FALSE, m);
  glUniform3fv(glGetUniformLocation(surface_program_, "u_white"), 1, white);
  glUseProgram(0);
  unsigned* vaos[] = {&surface_vao_, &lines_vao_, &tris_vao_, &points_vao_};
  for (unsigned* v : vaos) glGenVertexArrays(1, v);
  unsigned* bufs[] = {&surface_vbo_, &surface_ibo_, &lines_vbo_, &tris_vbo_, &points_vbo_};
  for (unsigned* b : bufs) glGenBuffers(1, b);
}

Renderer::~Renderer() {
  unsigned vaos[] = {surface_vao_, lines_vao_, tris_vao_, points_vao_};
  glDeleteVertexArrays(4, vaos);
  unsigned bufs[] = {surface_vbo_, surface_ibo_, lines_vbo_, tris_vbo_, points_vbo_};
  glDeleteBuffers(5, bufs);
  glDeleteProgram(surface_program_);
  glDeleteProgram(flat_program_);
  glDeleteProgram(point_program_);
  if (cache_fbo_) {
    glDeleteFramebuffers(1, &cache_fbo_);
    glDeleteRenderbuffers(1, &cache_rb_);
  }
}

void Renderer::set_surface(const RefinedMesh& mesh, bool same_topology) {
  space_ = mesh.space;
  cache_valid_ = false;
  if (!same_topology || indices_.empty()) {
    Box2 box;
    for (const Vec2& p : mesh.positions) box.add(p);
    origin_ = box.empty() ? Vec2{} : Vec2{0.5 * (box.x0 + box.x1), 0.5 * (box.y0 + box.y1)};
  }
  // Centroids of n-gons follow the vertices, so they are recomputed each time.
  std::vector<Vec2> extra_p;
  std::vector<std::array<double, 3>> extra_c;
  std::vector<std::uint32_t> idx = triangulate_like_rasterizer(mesh, &extra_p, &extra_c);
  const bool upload_indices = !same_topology || idx != indices_;
  indices_ = std::move(idx);
  const size_t nv = mesh.positions.size() + extra_p.size();
  std::vector<float> data(nv * 5);
  for (size_t i = 0; i < nv; ++i) {
    const bool extra = i >= mesh.positions.size();
    const Vec2 p = extra ? extra_p[i - mesh.positions.size()] : mesh.positions[i];
    const auto& c = extra ? extra_c[i - mesh.positions.size()] : mesh.colors[i];
    float* d = data.data() + i * 5;
    d[0] = static_cast<float>(p.x - origin_.x);
    d[1] = static_cast<float>(p.y - origin_.y);
    for (int k = 0; k < 3; ++k) d[2 + k] = static_cast<float>(c[k]);
  }
  glBindVertexArray(surface_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, surface_vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_DYNAMIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, surface_ibo_);
  if (upload_indices)
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices_.size() * sizeof(std::uint32_t)),
                 indices_.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 5 * sizeof(float), reinterpret_cast<void*>(2 * sizeof(float)));
  glBindVertexArray(0);
  surface_indices_ = static_cast<long long>(indices_.size());
}

void Renderer::draw_cached(const View& view, int width, int height, const DrawFlags& flags) {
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
  }
  if (!cache_valid_ || !(view == cache_view_) || !same_flags) {
    glBindFramebuffer(GL_FRAMEBUFFER, cache_fbo_);
    draw(view, width, height, flags);
    cache_valid_ = true;
    cache_view_ = view;
    cache_flags_ = flags;
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, cache_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
}

void Renderer::set_overlay(const Overlay& o) {
  cache_valid_ = false;
  upload_flat(lines_vao_, lines_vbo_, o.line_points, o.line_colors, nullptr, origin_);
  upload_flat(tris_vao_, tris_vbo_, o.triangle_points, o.triangle_colors, nullptr, origin_);
  upload_flat(points_vao_, points_vbo_, o.points, o.point_colors, &o.point_sizes, origin_);
  line_vertices_ = static_cast<int>(o.line_points.size());
  tri_vertices_ = static_cast<int>(o.triangle_points.size());
  point_count_ = static_cast<int>(o.points.size());
}

void Renderer::draw(const View& view, int width, int height, const DrawFlags& flags) {
  glViewport(0, 0, width, height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(flags.background[0], flags.background[1], flags.background[2], flags.background[3]);
  glClear(GL_COLOR_BUFFER_BIT);
  if (flags.surface && surface_indices_ > 0) {
    glDisable(GL_BLEND);
    glUseProgram(surface_program_);
    set_view_uniform(surface_program_, view, origin_);
    glUniform1i(glGetUniformLocation(surface_program_, "u_space"),
                space_ == ColorSpace::Lab ? 0 : space_ == ColorSpace::SRGB ? 1 : 2);
    glBindVertexArray(surface_vao_);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(surface_indices_), GL_UNSIGNED_INT, nullptr);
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
    if (line_vertices_ > 0) {
      glBindVertexArray(lines_vao_);
      glDrawArrays(GL_LINES, 0, line_vertices_);
    }
    if (point_count_ > 0) {
      glEnable(GL_PROGRAM_POINT_SIZE);
      glUseProgram(point_program_);
      set_view_uniform(point_program_, view, origin_);
      glBindVertexArray(points_vao_);
      glDrawArrays(GL_POINTS, 0, point_count_);
    }
    glDisable(GL_BLEND);
  }
  glBindVertexArray(0);
  glUseProgram(0);
}

Image Renderer::render_image(const View& view, int width, int height, const DrawFlags& flags, int samples) {
  validate_view(view);
  validate_size(width, height);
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
    throw Error("viewer: cannot create a " + std::to_string(width) + "x" + std::to_string(height) +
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
