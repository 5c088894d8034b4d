#include "viewer/gl_renderer.h"

#include <GL/glew.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <string>

#include "core/errors.h"

namespace surf2d::viewer {
namespace {

// The shaders repeat core/color.cpp's conversions (sRGB transfer with the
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
  o_col = r > 0.55 ? vec4(0.05, 0.05, 0.05, v_col.a) : v_col;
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

void set_view_uniform(unsigned program, const View& view, Vec2 origin) {
  glUniform4f(glGetUniformLocation(program, "u_view"), static_cast<float>(view.x0 - origin.x),
              static_cast<float>(view.y0 - origin.y), static_cast<float>(view.x1 - origin.x),
              static_cast<float>(view.y1 - origin.y));
}

}  // namespace

std::vector<std::uint32_t> triangulate_like_rasterizer(const SurfaceData& s, std::vector<Vec2>* extra_positions,
                                                       std::vector<std::array<double, 3>>* extra_colors,
                                                       std::vector<int>* extra_faces) {
  std::vector<std::uint32_t> idx;
  idx.reserve(s.face_vertices.size() * 3 / 2 + 16);
  const std::uint32_t base = static_cast<std::uint32_t>(s.positions.size());
  const int nf = s.face_offsets.empty() ? 0 : static_cast<int>(s.face_offsets.size()) - 1;
  for (int f = 0; f < nf; ++f) {
    const int b = s.face_offsets[f], n = s.face_offsets[f + 1] - b;
    const int* v = s.face_vertices.data() + b;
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
        c = c + s.positions[v[i]];
        for (int k = 0; k < 3; ++k) col[k] += s.colors[v[i]][k];
      }
      c = (1.0 / n) * c;
      for (int k = 0; k < 3; ++k) col[k] /= n;
      const std::uint32_t ci = base + static_cast<std::uint32_t>(extra_positions->size());
      extra_positions->push_back(c);
      extra_colors->push_back(col);
      if (extra_faces) extra_faces->push_back(f);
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

void Renderer::write_vertex(size_t i, Vec2 p, const std::array<double, 3>& c) {
  float* d = vdata_.data() + i * 5;
  d[0] = static_cast<float>(p.x - origin_.x);
  d[1] = static_cast<float>(p.y - origin_.y);
  for (int k = 0; k < 3; ++k) d[2 + k] = static_cast<float>(c[k]);
}

void Renderer::next_generation() {
  if (++generation_ == 0) {  // wrapped: forget every old mark
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    std::fill(vstamp_.begin(), vstamp_.end(), 0u);
    generation_ = 1;
  }
}

FBox Renderer::triangle_box(int t) const {
  FBox b;
  for (int k = 0; k < 3; ++k) {
    const float* d = vdata_.data() + static_cast<size_t>(indices_[3 * static_cast<size_t>(t) + k]) * 5;
    b.add(d[0], d[1]);
  }
  return b;
}

FBox Renderer::line_box(const Overlay& o, int i) const {
  FBox b;
  for (int k = 0; k < 2; ++k) {
    const Vec2 p = o.line_points[2 * static_cast<size_t>(i) + k];
    b.add(static_cast<float>(p.x - origin_.x), static_cast<float>(p.y - origin_.y));
  }
  return b;
}

FBox Renderer::point_box(const Overlay& o, int i) const {
  FBox b;
  const Vec2 p = o.points[i];
  b.add(static_cast<float>(p.x - origin_.x), static_cast<float>(p.y - origin_.y));
  return b;
}

void Renderer::build_tables() {
  const size_t nv = vdata_.size() / 5;
  const int nt = static_cast<int>(indices_.size() / 3);
  // vertex -> triangles (ascending, as the triangles are visited in order)
  if (vt_offsets_.size() != nv + 1 || static_cast<int>(vt_tris_.size()) != 3 * nt) {
    vt_offsets_.assign(nv + 1, 0);
    for (std::uint32_t v : indices_) ++vt_offsets_[v + 1];
    for (size_t i = 0; i < nv; ++i) vt_offsets_[i + 1] += vt_offsets_[i];
    vt_tris_.assign(indices_.size(), 0);
    std::vector<int> fill(vt_offsets_.begin(), vt_offsets_.end() - 1);
    for (int t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) vt_tris_[fill[indices_[3 * static_cast<size_t>(t) + k]]++] = t;
  }
  stamp_.assign(nt, 0u);
  vstamp_.assign(nv, 0u);
  generation_ = 0;
  // tile grid over the finite vertex positions
  FBox bounds;
  for (size_t i = 0; i < nv; ++i) {
    const float x = vdata_[5 * i], y = vdata_[5 * i + 1];
    if (std::isfinite(x) && std::isfinite(y)) bounds.add(x, y);
  }
  triangle_grid_.reset(bounds, kTiles, nt);
  for (int t = 0; t < nt; ++t) triangle_grid_.add(t, triangle_box(t));
  rebuild_overlay_grids();
}

void Renderer::set_surface(const SurfaceData& s, bool same_topology) {
  space_ = s.space;
  cache_valid_ = false;
  surface_dirty_ = FBox{};
  if (s.origin && (!same_topology || indices_.empty())) {
    origin_ = *s.origin;
  } else if (!same_topology || indices_.empty()) {
    Box2 box;
    for (const Vec2& p : s.positions) box.add(p);
    origin_ = box.empty() ? Vec2{} : Vec2{0.5 * (box.x0 + box.x1), 0.5 * (box.y0 + box.y1)};
  }
  // Centroids of n-gons follow the vertices, so they are recomputed each time.
  std::vector<Vec2> extra_p;
  std::vector<std::array<double, 3>> extra_c;
  std::vector<int> extra_f;
  std::vector<std::uint32_t> idx = triangulate_like_rasterizer(s, &extra_p, &extra_c, &extra_f);
  const bool upload_indices = !same_topology || idx != indices_;
  indices_ = std::move(idx);
  extra_face_ = std::move(extra_f);
  if (upload_indices || face_offsets_.size() != s.face_offsets.size()) {
    face_offsets_.assign(s.face_offsets.begin(), s.face_offsets.end());
    face_vertices_.assign(s.face_vertices.begin(), s.face_vertices.end());
  }
  base_vertices_ = s.positions.size();
  const size_t nv = base_vertices_ + extra_p.size();
  vdata_.resize(nv * 5);
  for (size_t i = 0; i < base_vertices_; ++i) write_vertex(i, s.positions[i], s.colors[i]);
  for (size_t i = 0; i < extra_p.size(); ++i) write_vertex(base_vertices_ + i, extra_p[i], extra_c[i]);
  glBindVertexArray(surface_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, surface_vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vdata_.size() * sizeof(float)), vdata_.data(), GL_DYNAMIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, surface_ibo_);
  if (upload_indices)
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices_.size() * sizeof(std::uint32_t)),
                 indices_.data(), GL_STATIC_DRAW);
  for (unsigned vao : {surface_vao_, sub_vao_}) {
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, surface_vbo_);
    if (vao == sub_vao_) glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, sub_ibo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 5 * sizeof(float), reinterpret_cast<void*>(2 * sizeof(float)));
  }
  glBindVertexArray(0);
  surface_indices_ = static_cast<long long>(indices_.size());
  uploaded_since_draw_ += static_cast<long long>(nv);
  build_tables();
}

void Renderer::update_surface(const SurfaceData& s, std::span<const int> cp, std::span<const int> cc) {
  if (indices_.empty() || s.positions.size() != base_vertices_ || s.colors.size() != base_vertices_ ||
      s.face_offsets.size() != face_offsets_.size() || s.face_vertices.size() != face_vertices_.size()) {
    set_surface(s, false);
    return;
  }
  std::vector<int> changed;
  changed.reserve(cp.size() + cc.size());
  std::set_union(cp.begin(), cp.end(), cc.begin(), cc.end(), std::back_inserter(changed));
  changed.erase(std::remove_if(changed.begin(), changed.end(),
                               [&](int v) { return v < 0 || static_cast<size_t>(v) >= base_vertices_; }),
                changed.end());
  if (changed.empty()) return;
  if (changed.size() * 4 > base_vertices_) {  // most of the mesh: a full upload is as cheap
    set_surface(s, true);
    return;
  }
  space_ = s.space;
  next_generation();
  std::vector<int> tris, extras;
  auto take = [&](int t) {
    if (stamp_[t] == generation_) return;
    stamp_[t] = generation_;
    tris.push_back(t);
  };
  for (int v : changed)
    for (int k = vt_offsets_[v]; k < vt_offsets_[v + 1]; ++k) {
      const int t = vt_tris_[k];
      take(t);
      const std::uint32_t c = indices_[3 * static_cast<size_t>(t)];  // an n-gon's fan starts at its centroid
      if (c >= base_vertices_ && vstamp_[c] != generation_) {
        vstamp_[c] = generation_;
        extras.push_back(static_cast<int>(c));
      }
    }
  std::sort(extras.begin(), extras.end());
  for (int c : extras)
    for (int k = vt_offsets_[c]; k < vt_offsets_[c + 1]; ++k) take(vt_tris_[k]);
  // Before the change: the region the triangles covered and their tiles.
  std::vector<FBox> before(tris.size());
  for (size_t i = 0; i < tris.size(); ++i) {
    before[i] = triangle_box(tris[i]);
    surface_dirty_.add(before[i]);
  }
  for (int v : changed) write_vertex(v, s.positions[v], s.colors[v]);
  for (int c : extras) {
    const int f = extra_face_[c - base_vertices_];
    const int b = face_offsets_[f], n = face_offsets_[f + 1] - b;
    Vec2 p{};
    std::array<double, 3> col{0, 0, 0};
    for (int i = 0; i < n; ++i) {
      const int u = face_vertices_[b + i];
      p = p + s.positions[u];
      for (int k = 0; k < 3; ++k) col[k] += s.colors[u][k];
    }
    p = (1.0 / n) * p;
    for (int k = 0; k < 3; ++k) col[k] /= n;
    write_vertex(c, p, col);
  }
  // Upload runs of changed vertices (short gaps are uploaded with them).
  std::vector<int> ids = changed;
  ids.insert(ids.end(), extras.begin(), extras.end());
  glBindBuffer(GL_ARRAY_BUFFER, surface_vbo_);
  for (size_t i = 0; i < ids.size();) {
    size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] - ids[j] <= 8) ++j;
    const size_t first = ids[i], count = ids[j] - ids[i] + 1;
    glBufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(first * 5 * sizeof(float)),
                    static_cast<GLsizeiptr>(count * 5 * sizeof(float)), vdata_.data() + first * 5);
    uploaded_since_draw_ += static_cast<long long>(count);
    i = j + 1;
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  // After: the region they cover now; re-bin the triangles that moved.
  for (size_t i = 0; i < tris.size(); ++i) {
    const FBox b = triangle_box(tris[i]);
    surface_dirty_.add(b);
    triangle_grid_.move(tris[i], before[i], b);
  }
  if (!std::isfinite(surface_dirty_.x0) || !std::isfinite(surface_dirty_.y0) || !std::isfinite(surface_dirty_.x1) ||
      !std::isfinite(surface_dirty_.y1))
    dirty_invalid_ = true;
}

std::optional<std::vector<int>> Renderer::changed_vertices(const SurfaceData& s) const {
  std::vector<int> out;
  if (indices_.empty() || s.positions.size() != base_vertices_ || s.colors.size() != base_vertices_ ||
      s.face_offsets.size() != face_offsets_.size() || s.face_vertices.size() != face_vertices_.size())
    return std::nullopt;
  for (size_t i = 0; i < base_vertices_; ++i) {
    const float* d = vdata_.data() + i * 5;
    const Vec2 p = s.positions[i];
    const auto& c = s.colors[i];
    const float now[5] = {static_cast<float>(p.x - origin_.x), static_cast<float>(p.y - origin_.y),
                          static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
    if (std::memcmp(now, d, sizeof now) != 0) out.push_back(static_cast<int>(i));
  }
  return out;
}

namespace {

// Interleaved float data of vertices [first, first + count) of an overlay layer.
std::vector<float> layer_data(const std::vector<Vec2>& p, const std::vector<Rgba>& c, const std::vector<float>* sizes,
                              Vec2 origin, size_t first, size_t count) {
  const int stride = sizes ? 7 : 6;
  std::vector<float> data(count * stride);
  for (size_t n = 0; n < count; ++n) {
    const size_t i = first + n;
    float* d = data.data() + n * stride;
    d[0] = static_cast<float>(p[i].x - origin.x);
    d[1] = static_cast<float>(p[i].y - origin.y);
    const Rgba col = i < c.size() ? c[i] : Rgba{1, 1, 1, 1};
    for (int k = 0; k < 4; ++k) d[2 + k] = col[k];
    if (sizes) d[6] = i < sizes->size() ? (*sizes)[i] : 6.0f;
  }
  return data;
}

struct LayerRef {
  const std::vector<Vec2>& p;
  const std::vector<Rgba>& c;
  const std::vector<float>* s;
  Rgba color(size_t i) const { return i < c.size() ? c[i] : Rgba{1, 1, 1, 1}; }
  float size(size_t i) const { return s && i < s->size() ? (*s)[i] : 6.0f; }
  bool same_vertex(size_t i, const LayerRef& o, size_t j) const {
    return p[i].x == o.p[j].x && p[i].y == o.p[j].y && color(i) == o.color(j) && (!s || size(i) == o.size(j));
  }
  // lexicographic order of primitives (per vertices each) for the set difference
  bool less(size_t a, const LayerRef& o, size_t b, int per) const {
    for (int k = 0; k < per; ++k) {
      const size_t i = a * per + k, j = b * per + k;
      if (p[i].x != o.p[j].x) return p[i].x < o.p[j].x;
      if (p[i].y != o.p[j].y) return p[i].y < o.p[j].y;
      if (color(i) != o.color(j)) return color(i) < o.color(j);
      if (s && size(i) != o.size(j)) return size(i) < o.size(j);
    }
    return false;
  }
};

}  // namespace

void Renderer::upload_overlay_layers(const Overlay& o, bool lines, bool triangles, bool points) {
  auto upload = [&](unsigned vao, unsigned sub_vao, unsigned vbo, unsigned sub_ibo, const std::vector<Vec2>& p,
                    const std::vector<Rgba>& c, const std::vector<float>* sizes) {
    const int stride = sizes ? 7 : 6;
    const std::vector<float> data = layer_data(p, c, sizes, origin_, 0, p.size());
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_DYNAMIC_DRAW);
    for (unsigned v : {vao, sub_vao}) {
      if (!v) continue;
      glBindVertexArray(v);
      glBindBuffer(GL_ARRAY_BUFFER, vbo);
      if (v == sub_vao) glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, sub_ibo);
      glEnableVertexAttribArray(0);
      glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride * sizeof(float), nullptr);
      glEnableVertexAttribArray(1);
      glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, stride * sizeof(float),
                            reinterpret_cast<void*>(2 * sizeof(float)));
      if (sizes) {
        glEnableVertexAttribArray(2);
        glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride * sizeof(float),
                              reinterpret_cast<void*>(6 * sizeof(float)));
      }
    }
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
  };
  if (lines) upload(lines_vao_, lines_sub_vao_, lines_vbo_, lines_sub_ibo_, o.line_points, o.line_colors, nullptr);
  if (triangles) upload(tris_vao_, 0, tris_vbo_, 0, o.triangle_points, o.triangle_colors, nullptr);
  if (points)
    upload(points_vao_, points_sub_vao_, points_vbo_, points_sub_ibo_, o.points, o.point_colors, &o.point_sizes);
}

void Renderer::rebuild_overlay_grids() {
  FBox bounds;  // the surface's grid bounds, else the overlay's
  for (size_t i = 0; i < base_vertices_; ++i) {
    const float x = vdata_[5 * i], y = vdata_[5 * i + 1];
    if (std::isfinite(x) && std::isfinite(y)) bounds.add(x, y);
  }
  if (bounds.empty())
    for (const Vec2& p : overlay_.line_points)
      bounds.add(static_cast<float>(p.x - origin_.x), static_cast<float>(p.y - origin_.y));
  const int nl = static_cast<int>(overlay_.line_points.size() / 2), np = static_cast<int>(overlay_.points.size());
  line_grid_.reset(bounds, kTiles, nl);
  for (int i = 0; i < nl; ++i) line_grid_.add(i, line_box(overlay_, i));
  point_grid_.reset(bounds, kTiles, np);
  max_point_size_ = 0;
  for (int i = 0; i < np; ++i) {
    point_grid_.add(i, point_box(overlay_, i));
    max_point_size_ =
        std::max(max_point_size_, i < static_cast<int>(overlay_.point_sizes.size()) ? overlay_.point_sizes[i] : 6.0f);
  }
}

void Renderer::mark_triangle_layer(const Overlay& before, const Overlay& after) {
  // The triangles in one layer and not the other (sorted comparison; the
  // layer is small: fold highlights).
  const size_t n_old = before.triangle_points.size() / 3, n_new = after.triangle_points.size() / 3;
  if (n_old + n_new > 400000) {
    cache_valid_ = false;
    return;
  }
  const LayerRef old{before.triangle_points, before.triangle_colors, nullptr};
  const LayerRef now{after.triangle_points, after.triangle_colors, nullptr};
  std::vector<size_t> a(n_old), b(n_new);
  for (size_t i = 0; i < n_old; ++i) a[i] = i;
  for (size_t i = 0; i < n_new; ++i) b[i] = i;
  std::sort(a.begin(), a.end(), [&](size_t x, size_t y) { return old.less(x, old, y, 3); });
  std::sort(b.begin(), b.end(), [&](size_t x, size_t y) { return now.less(x, now, y, 3); });
  auto mark = [&](const LayerRef& L, size_t prim) {
    for (int k = 0; k < 3; ++k) {
      const Vec2 p = L.p[prim * 3 + k];
      overlay_dirty_.add(static_cast<float>(p.x - origin_.x), static_cast<float>(p.y - origin_.y));
    }
    overlay_pad_px_ = std::max(overlay_pad_px_, 2.0f);
  };
  size_t i = 0, j = 0;
  while (i < n_old || j < n_new) {
    if (j == n_new || (i < n_old && old.less(a[i], now, b[j], 3)))
      mark(old, a[i++]);
    else if (i == n_old || now.less(b[j], old, a[i], 3))
      mark(now, b[j++]);
    else
      ++i, ++j;
  }
}

void Renderer::set_overlay(Overlay o) {
  const bool same_origin = overlay_uploaded_ && overlay_origin_ == origin_;
  const bool same_sizes =
      same_origin && o.line_points.size() == overlay_.line_points.size() && o.points.size() == overlay_.points.size() &&
      o.point_sizes.size() == overlay_.point_sizes.size() && o.line_colors.size() == overlay_.line_colors.size() &&
      o.point_colors.size() == overlay_.point_colors.size();
  if (same_sizes) {
    std::vector<int> lines(o.line_points.size() / 2), points(o.points.size());
    for (size_t i = 0; i < lines.size(); ++i) lines[i] = static_cast<int>(i);
    for (size_t i = 0; i < points.size(); ++i) points[i] = static_cast<int>(i);
    update_overlay(o, lines, points);
    return;
  }
  if (same_origin) {
    // Different sizes: what is in one overlay and not the other, when small.
    if (o.line_points.size() + overlay_.line_points.size() + o.points.size() + overlay_.points.size() > 400000) {
      cache_valid_ = false;
    } else {
      auto diff = [&](const LayerRef& old, const LayerRef& now, int per, bool points) {
        const size_t n_old = old.p.size() / per, n_new = now.p.size() / per;
        std::vector<size_t> a(n_old), b(n_new);
        for (size_t i = 0; i < n_old; ++i) a[i] = i;
        for (size_t i = 0; i < n_new; ++i) b[i] = i;
        std::sort(a.begin(), a.end(), [&](size_t x, size_t y) { return old.less(x, old, y, per); });
        std::sort(b.begin(), b.end(), [&](size_t x, size_t y) { return now.less(x, now, y, per); });
        auto mark = [&](const LayerRef& L, size_t prim) {
          for (int k = 0; k < per; ++k) {
            const size_t v = prim * per + k;
            overlay_dirty_.add(static_cast<float>(L.p[v].x - origin_.x), static_cast<float>(L.p[v].y - origin_.y));
            overlay_pad_px_ = std::max(overlay_pad_px_, (points ? L.size(v) / 2 : 1.0f) + 2.0f);
          }
        };
        size_t i = 0, j = 0;
        while (i < n_old || j < n_new) {
          if (j == n_new || (i < n_old && old.less(a[i], now, b[j], per)))
            mark(old, a[i++]);
          else if (i == n_old || now.less(b[j], old, a[i], per))
            mark(now, b[j++]);
          else
            ++i, ++j;
        }
      };
      diff({overlay_.line_points, overlay_.line_colors, nullptr}, {o.line_points, o.line_colors, nullptr}, 2, false);
      diff({overlay_.points, overlay_.point_colors, &overlay_.point_sizes}, {o.points, o.point_colors, &o.point_sizes},
           1, true);
      mark_triangle_layer(overlay_, o);
    }
  } else {
    cache_valid_ = false;
  }
  if (!overlay_dirty_.finite() && !overlay_dirty_.empty()) dirty_invalid_ = true;
  overlay_ = std::move(o);
  upload_overlay_layers(overlay_, true, true, true);
  line_vertices_ = static_cast<int>(overlay_.line_points.size());
  tri_vertices_ = static_cast<int>(overlay_.triangle_points.size());
  point_count_ = static_cast<int>(overlay_.points.size());
  overlay_uploaded_ = true;
  overlay_origin_ = origin_;
  rebuild_overlay_grids();
}

void Renderer::update_overlay(const Overlay& o, std::span<const int> lines, std::span<const int> points) {
  const bool same =
      overlay_uploaded_ && overlay_origin_ == origin_ && o.line_points.size() == overlay_.line_points.size() &&
      o.points.size() == overlay_.points.size() && o.point_sizes.size() == overlay_.point_sizes.size() &&
      o.line_colors.size() == overlay_.line_colors.size() && o.point_colors.size() == overlay_.point_colors.size();
  if (!same) {
    set_overlay(o);
    return;
  }
  const LayerRef old_lines{overlay_.line_points, overlay_.line_colors, nullptr},
      new_lines{o.line_points, o.line_colors, nullptr};
  const LayerRef old_points{overlay_.points, overlay_.point_colors, &overlay_.point_sizes},
      new_points{o.points, o.point_colors, &o.point_sizes};
  auto apply = [&](std::span<const int> ids, int per, bool is_points, unsigned vbo) {
    const LayerRef& old = is_points ? old_points : old_lines;
    const LayerRef& now = is_points ? new_points : new_lines;
    const int n = static_cast<int>(now.p.size() / per);
    std::vector<int> changed;
    for (int i : ids) {
      if (i < 0 || i >= n) continue;
      bool differs = false;
      for (int k = 0; k < per && !differs; ++k) differs = !old.same_vertex(i * per + k, now, i * per + k);
      if (differs) changed.push_back(i);
    }
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    for (int i : changed) {
      const FBox before = is_points ? point_box(overlay_, i) : line_box(overlay_, i);
      for (int k = 0; k < per; ++k) {
        const size_t v = static_cast<size_t>(i) * per + k;
        overlay_pad_px_ = std::max(overlay_pad_px_, (is_points ? std::max(old.size(v), now.size(v)) / 2 : 1.0f) + 2.0f);
        if (is_points) {
          overlay_.points[v] = o.points[v];
          if (v < o.point_colors.size()) overlay_.point_colors[v] = o.point_colors[v];
          if (v < o.point_sizes.size()) overlay_.point_sizes[v] = o.point_sizes[v];
          max_point_size_ = std::max(max_point_size_, now.size(v));
        } else {
          overlay_.line_points[v] = o.line_points[v];
          if (v < o.line_colors.size()) overlay_.line_colors[v] = o.line_colors[v];
        }
      }
      const FBox after = is_points ? point_box(overlay_, i) : line_box(overlay_, i);
      overlay_dirty_.add(before);
      overlay_dirty_.add(after);
      (is_points ? point_grid_ : line_grid_).move(i, before, after);
    }
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    const int stride = is_points ? 7 : 6;
    for (size_t a = 0; a < changed.size();) {
      size_t b = a;
      while (b + 1 < changed.size() && changed[b + 1] - changed[b] <= 4) ++b;
      const size_t first = static_cast<size_t>(changed[a]) * per,
                   count = static_cast<size_t>(changed[b] - changed[a] + 1) * per;
      const std::vector<float> data =
          is_points ? layer_data(overlay_.points, overlay_.point_colors, &overlay_.point_sizes, origin_, first, count)
                    : layer_data(overlay_.line_points, overlay_.line_colors, nullptr, origin_, first, count);
      glBufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(first * stride * sizeof(float)),
                      static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data());
      a = b + 1;
    }
    glBindBuffer(GL_ARRAY_BUFFER, 0);
  };
  apply(lines, 2, false, lines_vbo_);
  apply(points, 1, true, points_vbo_);
  if (o.triangle_points != overlay_.triangle_points || o.triangle_colors != overlay_.triangle_colors) {
    mark_triangle_layer(overlay_, o);
    overlay_.triangle_points = o.triangle_points;
    overlay_.triangle_colors = o.triangle_colors;
    upload_overlay_layers(overlay_, false, true, false);
    tri_vertices_ = static_cast<int>(overlay_.triangle_points.size());
  }
  if (!overlay_dirty_.finite() && !overlay_dirty_.empty()) dirty_invalid_ = true;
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
  std::vector<unsigned char> px(static_cast<size_t>(cache_w_) * cache_h_ * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, cache_w_, cache_h_, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(previous));
  Image image(cache_w_, cache_h_);
  for (int row = 0; row < cache_h_; ++row)
    for (int col = 0; col < cache_w_; ++col) {
      const unsigned char* p = px.data() + (static_cast<size_t>(cache_h_ - 1 - row) * cache_w_ + col) * 4;
      float* d = image.pixel(col, row);
      for (int k = 0; k < 4; ++k) d[k] = p[k] / 255.0f;
    }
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
  glClearColor(flags.background[0], flags.background[1], flags.background[2], flags.background[3]);
  glClear(GL_COLOR_BUFFER_BIT);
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
