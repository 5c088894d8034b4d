// The renderer's surface (gl_renderer.h): the triangulation the rasteriser
// uses, the full upload with the vertex -> triangle table and the tile grid,
// and local updates of changed vertices with the region they cover.
#include "viewer/gl_renderer.h"

#include <GL/glew.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <vector>

#include "viewer/gl_program.h"

namespace surf2d::viewer {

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
  discard_gl_errors();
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
  check_gl("uploading the surface");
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
  discard_gl_errors();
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
  check_gl("updating the surface");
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

}  // namespace surf2d::viewer
