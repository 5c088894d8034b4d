// The renderer's overlay (gl_renderer.h): lines, flat triangles and round
// points uploaded as layers, the tile grids that find them for partial
// redraws, and local updates that mark only what changed.
#include "viewer/gl_renderer.h"

#include <GL/glew.h>

#include <algorithm>
#include <span>
#include <vector>

#include "viewer/gl_program.h"

namespace surf2d::viewer {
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
  discard_gl_errors();
  if (lines) upload(lines_vao_, lines_sub_vao_, lines_vbo_, lines_sub_ibo_, o.line_points, o.line_colors, nullptr);
  if (triangles) upload(tris_vao_, 0, tris_vbo_, 0, o.triangle_points, o.triangle_colors, nullptr);
  if (points)
    upload(points_vao_, points_sub_vao_, points_vbo_, points_sub_ibo_, o.points, o.point_colors, &o.point_sizes);
  check_gl("uploading the overlay");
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
  discard_gl_errors();
  apply(lines, 2, false, lines_vbo_);
  apply(points, 1, true, points_vbo_);
  if (o.triangle_points != overlay_.triangle_points || o.triangle_colors != overlay_.triangle_colors) {
    mark_triangle_layer(overlay_, o);
    overlay_.triangle_points = o.triangle_points;
    overlay_.triangle_colors = o.triangle_colors;
    upload_overlay_layers(overlay_, false, true, false);
    tri_vertices_ = static_cast<int>(overlay_.triangle_points.size());
  }
  check_gl("updating the overlay");
  if (!overlay_dirty_.finite() && !overlay_dirty_.empty()) dirty_invalid_ = true;
}

}  // namespace surf2d::viewer
