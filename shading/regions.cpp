#include "shading/regions.h"

#include <algorithm>
#include <array>
#include <cairo.h>
#include <cmath>
#include <cstring>
#include <memory>

#include "core/geometry.h"
#include "core/parallel.h"
#include "shading/curve_geometry.h"

namespace surf2d::shading {

std::vector<Vec2> loop_polyline(const offset::Drawing& curves, const Loop& loop, const std::vector<int>& curve_levels) {
  std::vector<Vec2> out;
  for (const CurveRef& c : loop) {
    std::vector<Vec2> p = limit_polyline(curves.curves[c.curve].curve, curve_levels[c.curve]);
    if (c.reversed) std::reverse(p.begin(), p.end());
    if (!out.empty() && !p.empty() && out.back() == p.front()) out.pop_back();
    out.insert(out.end(), p.begin(), p.end());
  }
  if (out.size() > 1 && out.front() == out.back()) out.pop_back();
  return out;
}

std::vector<Vec2> loop_polyline(const offset::Drawing& curves, const Loop& loop, int levels) {
  return loop_polyline(curves, loop, std::vector<int>(curves.curves.size(), levels));
}

namespace {

int slab_of(const RegionOutline::EdgeSlabs& s, double y) {
  const double t = (y - s.y0) * s.inv_height;  // (monotone in y)
  const int last = static_cast<int>(s.start.size()) - 2;
  return t <= 0 ? 0 : t >= last ? last : static_cast<int>(t);
}

}  // namespace

void RegionOutline::index_edges() {
  slabs.assign(loops.size(), {});
  for (size_t k = 0; k < loops.size(); ++k) {
    const std::vector<Vec2>& l = loops[k];
    EdgeSlabs& s = slabs[k];
    const int n = static_cast<int>(l.size());
    double y0 = box.y0, y1 = box.y1;
    const int count = std::max(1, n / 8);
    s.y0 = y0;
    s.inv_height = y1 > y0 ? count / (y1 - y0) : 0;
    s.start.assign(count + 1, 0);
    auto range = [&](int i) {
      const double a = l[i].y, b = l[i == 0 ? n - 1 : i - 1].y;
      return std::pair{slab_of(s, std::min(a, b)), slab_of(s, std::max(a, b))};
    };
    for (int i = 0; i < n; ++i) {
      const auto [lo, hi] = range(i);
      for (int j = lo; j <= hi; ++j) ++s.start[j + 1];
    }
    for (int j = 0; j < count; ++j) s.start[j + 1] += s.start[j];
    s.edges.resize(s.start[count]);
    std::vector<int> cursor(s.start.begin(), s.start.end() - 1);
    for (int i = 0; i < n; ++i) {
      const auto [lo, hi] = range(i);
      for (int j = lo; j <= hi; ++j) s.edges[cursor[j]++] = i;
    }
  }
}

bool RegionOutline::contains(Vec2 p) const {
  if (box.empty() || p.x < box.x0 || p.x > box.x1 || p.y < box.y0 || p.y > box.y1) return false;
  bool in = false;
  if (slabs.size() != loops.size()) {
    for (const auto& l : loops)
      if (point_in_polygon(p, l)) in = !in;  // even-odd over all loops
    return in;
  }
  for (size_t k = 0; k < loops.size(); ++k) {
    // point_in_polygon()'s crossings (core/geometry.cpp), over the edges of
    // p's slab only: an edge whose y range misses p.y never flips.
    const std::vector<Vec2>& l = loops[k];
    const EdgeSlabs& s = slabs[k];
    const int n = static_cast<int>(l.size()), slab = slab_of(s, p.y);
    for (int e = s.start[slab]; e < s.start[slab + 1]; ++e) {
      const int i = s.edges[e];
      const Vec2 a = l[i], b = l[i == 0 ? n - 1 : i - 1];
      if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
  }
  return in;
}

std::vector<RegionOutline> region_outlines(const Layer& layer, const std::vector<int>& curve_levels) {
  std::vector<RegionOutline> out;
  for (const Region& g : layer.regions) {
    RegionOutline o;
    o.fill = g.fill;
    o.opacity = g.opacity;
    o.loops.push_back(loop_polyline(layer.curves, g.boundary, curve_levels));
    for (const Loop& h : g.holes) o.loops.push_back(loop_polyline(layer.curves, h, curve_levels));
    for (const auto& l : o.loops)
      for (Vec2 p : l) o.box.add(p);
    o.index_edges();
    out.push_back(std::move(o));
  }
  return out;
}

namespace {

void over(float* rgb, float& alpha, const Color3& c, float a) {
  if (a >= 1) {  // opaque: the colour alone (what the formula gives)
    rgb[0] = c[0], rgb[1] = c[1], rgb[2] = c[2];
    alpha = 1;
    return;
  }
  // Straight-alpha "over": out_a = a + alpha (1 - a).
  const float oa = a + alpha * (1 - a);
  if (oa <= 0) return;
  for (int k = 0; k < 3; ++k) rgb[k] = (c[k] * a + rgb[k] * alpha * (1 - a)) / oa;
  alpha = oa;
}

}  // namespace

FlatImage render_flat(const std::optional<Color3>& background, const std::vector<RegionOutline>& regions,
                      const View& view, int width, int height, int threads) {
  FlatImage img;
  render_flat(background, regions, view, width, height, threads, &img);
  return img;
}

void render_flat(const std::optional<Color3>& background, const std::vector<RegionOutline>& regions, const View& view,
                 int width, int height, int threads, FlatImage* out) {
  FlatImage& img = *out;
  img.width = width;
  img.height = height;
  const size_t n = static_cast<size_t>(width) * height;
  // (resize keeps the buffers of the previous frame: no fresh pages to fault in)
  img.rgb.resize(n * 3);
  img.alpha.resize(n);
  const std::array<float, 3> base = background ? std::array<float, 3>{(*background)[0], (*background)[1], (*background)[2]}
                                               : std::array<float, 3>{0.0f, 0.0f, 0.0f};
  const float base_alpha = background ? 1.0f : 0.0f;
  for_range(threads, n, size_t{16384}, [&](size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; ++i) {
      for (int k = 0; k < 3; ++k) img.rgb[i * 3 + k] = base[k];
      img.alpha[i] = base_alpha;
    }
  });
  const double sx = width / (view.x1 - view.x0), sy = height / (view.y1 - view.y0);
  // Coverage masks of the regions, in parallel (Cairo per region, each its own
  // surface), then composited in paint order.
  struct Mask {
    int c0 = 0, r0 = 0, w = 0, h = 0;
    std::vector<unsigned char> a;
  };
  std::vector<Mask> masks(regions.size());
  auto render_mask = [&](size_t k) {
    const RegionOutline& g = regions[k];
    if (g.box.empty() || g.opacity <= 0) return;
    const int c0 = std::max(0, static_cast<int>(std::floor((g.box.x0 - view.x0) * sx)));
    const int c1 = std::min(width, static_cast<int>(std::ceil((g.box.x1 - view.x0) * sx)) + 1);
    const int r0 = std::max(0, static_cast<int>(std::floor((g.box.y0 - view.y0) * sy)));
    const int r1 = std::min(height, static_cast<int>(std::ceil((g.box.y1 - view.y0) * sy)) + 1);
    if (c0 >= c1 || r0 >= r1) return;
    const int w = c1 - c0, h = r1 - r0;
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_A8, w, h);
    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(s, cairo_surface_destroy);
    cairo_t* cr = cairo_create(s);
    std::unique_ptr<cairo_t, decltype(&cairo_destroy)> ctx(cr, cairo_destroy);
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_GOOD);
    for (const auto& loop : g.loops) {
      if (loop.size() < 3) continue;
      for (size_t i = 0; i < loop.size(); ++i) {
        const double x = (loop[i].x - view.x0) * sx - c0, y = (loop[i].y - view.y0) * sy - r0;
        if (i == 0) cairo_move_to(cr, x, y);
        else cairo_line_to(cr, x, y);
      }
      cairo_close_path(cr);
    }
    cairo_set_source_rgba(cr, 0, 0, 0, 1);
    cairo_fill(cr);
    cairo_surface_flush(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    Mask& m = masks[k];
    m.c0 = c0, m.r0 = r0, m.w = w, m.h = h;
    m.a.resize(static_cast<size_t>(w) * h);
    for (int r = 0; r < h; ++r) std::memcpy(m.a.data() + static_cast<size_t>(r) * w, data + static_cast<size_t>(r) * stride, w);
  };
  for_each_index(threads, regions.size(), size_t{1}, render_mask);
  for (size_t k = 0; k < regions.size(); ++k) {
    const Mask& m = masks[k];
    if (m.a.empty()) continue;
    const RegionOutline& g = regions[k];
    for_each_index(threads, m.h, 1, [&](int r) {
      for (int c = 0; c < m.w; ++c) {
        const unsigned char v = m.a[static_cast<size_t>(r) * m.w + c];
        if (v == 0) continue;
        const size_t i = static_cast<size_t>(m.r0 + r) * width + (m.c0 + c);
        over(&img.rgb[i * 3], img.alpha[i], g.fill, static_cast<float>(v / 255.0 * g.opacity));
      }
    });
  }
}

std::optional<Color3> flat_color_at(const std::optional<Color3>& background, const std::vector<RegionOutline>& regions,
                                    Vec2 p) {
  float rgb[3] = {0, 0, 0};
  float alpha = 0;
  if (background) {
    for (int k = 0; k < 3; ++k) rgb[k] = (*background)[k];
    alpha = 1;
  }
  for (const RegionOutline& g : regions)
    if (g.opacity > 0 && g.contains(p)) over(rgb, alpha, g.fill, static_cast<float>(g.opacity));
  if (alpha <= 0) return std::nullopt;
  return Color3{rgb[0], rgb[1], rgb[2]};
}

RegionIndex::RegionIndex(const std::vector<RegionOutline>& regions) {
  for (const auto& g : regions)
    if (!g.box.empty()) box_.add({g.box.x0, g.box.y0}), box_.add({g.box.x1, g.box.y1});
  if (box_.empty()) return;
  const double w = box_.x1 - box_.x0, h = box_.y1 - box_.y0;
  const int n = std::max<int>(1, static_cast<int>(std::sqrt(static_cast<double>(regions.size()))) * 2);
  cell_ = std::max({w, h, 1e-300}) / n;
  nx_ = static_cast<int>(w / cell_) + 1;
  ny_ = static_cast<int>(h / cell_) + 1;
  cells_.assign(static_cast<size_t>(nx_) * ny_, {});
  for (int k = 0; k < static_cast<int>(regions.size()); ++k) {
    const Box2& b = regions[k].box;
    if (b.empty() || regions[k].opacity <= 0) continue;
    const int x0 = std::clamp(static_cast<int>((b.x0 - box_.x0) / cell_), 0, nx_ - 1);
    const int x1 = std::clamp(static_cast<int>((b.x1 - box_.x0) / cell_), 0, nx_ - 1);
    const int y0 = std::clamp(static_cast<int>((b.y0 - box_.y0) / cell_), 0, ny_ - 1);
    const int y1 = std::clamp(static_cast<int>((b.y1 - box_.y0) / cell_), 0, ny_ - 1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) cells_[static_cast<size_t>(y) * nx_ + x].push_back(k);
  }
}

std::optional<Color3> RegionIndex::color_at(const std::optional<Color3>& background,
                                            const std::vector<RegionOutline>& regions, Vec2 p) const {
  // The hits, top down (usually one or two: no allocation below 16).
  int fixed[16], count = 0;
  std::vector<int> more;
  auto push = [&](int k) {
    if (count < 16) fixed[count] = k;
    else more.push_back(k);
    ++count;
  };
  auto hit = [&](int j) { return j < 16 ? fixed[j] : more[j - 16]; };
  if (!box_.empty() && p.x >= box_.x0 && p.x <= box_.x1 && p.y >= box_.y0 && p.y <= box_.y1) {
    const int x = std::clamp(static_cast<int>((p.x - box_.x0) / cell_), 0, nx_ - 1);
    const int y = std::clamp(static_cast<int>((p.y - box_.y0) / cell_), 0, ny_ - 1);
    const auto& cell = cells_[static_cast<size_t>(y) * nx_ + x];
    // Top down until an opaque region covers p.
    for (auto it = cell.rbegin(); it != cell.rend(); ++it)
      if (regions[*it].contains(p)) {
        push(*it);
        if (regions[*it].opacity >= 1) break;
      }
  }
  float rgb[3] = {0, 0, 0};
  float alpha = 0;
  const bool opaque_hit = count > 0 && regions[hit(count - 1)].opacity >= 1;
  if (background && !opaque_hit) {
    for (int k = 0; k < 3; ++k) rgb[k] = (*background)[k];
    alpha = 1;
  }
  for (int j = count - 1; j >= 0; --j) over(rgb, alpha, regions[hit(j)].fill, static_cast<float>(regions[hit(j)].opacity));
  if (alpha <= 0) return std::nullopt;
  return Color3{rgb[0], rgb[1], rgb[2]};
}

}  // namespace surf2d::shading
