#include "shading/scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <optional>
#include <string>

#include <tbb/parallel_invoke.h>

#include "core/parallel.h"
#include "offset/drawing_json.h"
#include "shading/compose.h"
#include "shading/curve_geometry.h"
#include "shading/detail/scene_layer.h"

namespace surf2d::shading {
namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

double cpu_now_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

Window full_window(int w, int h) { return {0, 0, w, h}; }

Window intersect(const Window& a, const Window& b) {
  const int c0 = std::max(a.c0, b.c0), r0 = std::max(a.r0, b.r0);
  const int c1 = std::min(a.c0 + a.width, b.c0 + b.width), r1 = std::min(a.r0 + a.height, b.r0 + b.height);
  if (c0 >= c1 || r0 >= r1) return {};
  return {c0, r0, c1 - c0, r1 - r0};
}

}  // namespace


Scene::Scene(ShadingDrawing drawing, const SceneOptions& options) : drawing_(std::move(drawing)), options_(options) {
  if (options_.levels < 0 || options_.levels > 6)
    throw ArgumentError("shading: levels must be in 0..6, got " + std::to_string(options_.levels));
  if (options_.solution != 1 && options_.solution != 2)
    throw ArgumentError("shading: solution must be 1 or 2, got " + std::to_string(options_.solution));
  validate(drawing_);  // (once: the frames mesh it without checking it again)
  for (size_t l = 0; l < drawing_.layers.size(); ++l) layers_.push_back(std::make_unique<LayerState>());
}

Scene::~Scene() = default;

Warnings Scene::warnings() const {
  Warnings out;
  for (size_t l = 0; l < layers_.size(); ++l)
    for (const auto& w : layers_[l]->warnings)
      out.push_back((drawing_.layers.size() > 1 ? drawing_.layers[l].label(static_cast<int>(l)) + ": " : "") + w);
  return out;
}

void Scene::set_view(const View& view, int width, int height) {
  validate_view(view);
  validate_size(width, height);
  view_ = view;
  width_ = width;
  height_ = height;
  image_ = Image(width, height);
  for (auto& L : layers_) {
    L->flat_dirty = true;
    L->outline_dirty = true;  // the outline levels of pure outlines follow the pixel size
    const size_t n = static_cast<size_t>(width) * height;
    L->s_lum.assign(n, 0.0f);
    L->s_rgb.assign(n, 0.0f);
    L->s_col.assign(n * 3, 0.0f);
    L->rgb_zero = true;
    std::fill(L->surface_dirty.begin(), L->surface_dirty.end(), 1);
    for (auto& r : L->rasters) r = SurfaceRaster{};
    L->dirty = full_window(width, height);
  }
}

void Scene::invalidate() {
  for (auto& L : layers_) L->mesh_dirty = true;
}

const std::vector<offset::ControlMesh>& Scene::meshes(int l) const { return layers_.at(l)->result.meshes; }
const offset::OffsetResult& Scene::offset_result(int l) const { return layers_.at(l)->result; }
const std::vector<Surface>& Scene::surfaces(int l) const { return layers_.at(l)->surfaces; }
const FlatImage& Scene::flat(int l) const { return layers_.at(l)->flat; }
const std::vector<float>& Scene::depth(int l) const { return layers_.at(l)->s_lum; }
const std::vector<float>& Scene::rgb_depth(int l) const { return layers_.at(l)->s_rgb; }
const std::vector<RegionOutline>& Scene::outlines(int l) const { return layers_.at(l)->outlines; }
const std::vector<int>& Scene::curve_levels(int l) const { return layers_.at(l)->levels; }

void Scene::mesh_layer(int l) {
  LayerState& L = *layers_[l];
  const Layer& layer = drawing_.layers[l];
  L.result = offset::OffsetResult{};
  L.surfaces.clear();
  L.surface_mesh.clear();
  L.warnings.clear();
  L.meshed = layer.meshed(&L.mesh_index);
  const auto& curves = L.meshed.curves;
  // The surfaces' topologies are independent: built in parallel, kept (and
  // their warnings given) in mesh order. They are first built from the
  // meshes as first assembled, while the fold check runs on them
  // (OffsetOptions::on_assembled), then again for the meshes its shrinking
  // rounds assembled again: a surface is a function of its mesh.
  std::vector<std::optional<Surface>> built;
  std::vector<std::string> failed;
  auto make = [&](const offset::ControlMesh& cm, size_t m) {
    built[m].reset();
    failed[m].clear();
    if (cm.mesh.num_faces() == 0) return;
    const int side = cm.side == 1 ? 1 : 0;
    const bool rgb = curves.at(cm.curve).composition[side] == offset::Composition::Rgb;
    try {
      built[m].emplace(cm, L.meshed, options_.levels, rgb);
    } catch (const Error& e) {
      failed[m] = cm.name + ": not rendered (" + e.what() + ")";
    }
  };
  bool early = false;
  if (!L.meshed.curves.empty()) {
    offset::OffsetOptions o;
    o.solution = options_.solution == 1 ? offset::Solution::Rays : offset::Solution::Particles;
    o.raster = options_.raster_meshing;
    o.fix_folds = options_.solution == 2 && options_.fix_folds;
    o.threads = options_.threads;
    o.debug_medial_axis = options_.medial_axis;
    o.validated = true;  // (the constructor and every edit of the curves validate the drawing)
    o.on_assembled = [&](const std::vector<offset::ControlMesh>& meshes) {
      built = std::vector<std::optional<Surface>>(meshes.size());
      failed.assign(meshes.size(), std::string{});
      for_each_index(options_.threads, meshes.size(), size_t{1}, [&](size_t m) { make(meshes[m], m); });
      early = true;
    };
    L.result = offset::make_control_meshes(L.meshed, o);
    L.warnings = L.result.warnings;
  }
  const size_t nm = L.result.meshes.size();
  early = early && built.size() == nm && L.result.reassembled.size() == nm;
  if (!early) {
    built = std::vector<std::optional<Surface>>(nm);
    failed.assign(nm, std::string{});
  }
  for_each_index(options_.threads, nm, size_t{1}, [&](size_t m) {
    if (!early || L.result.reassembled[m]) make(L.result.meshes[m], m);
  });
  for (size_t m = 0; m < nm; ++m) {
    const offset::ControlMesh& cm = L.result.meshes[m];
    if (cm.mesh.num_faces() == 0) continue;
    if (cm.side == 2 && curves.at(cm.curve).composition[0] != curves.at(cm.curve).composition[1])
      L.warnings.push_back(cm.name + ": a slope curve is one surface; it uses the left side's composition");
    if (built[m]) {
      L.surfaces.push_back(std::move(*built[m]));
      L.surface_mesh.push_back(static_cast<int>(m));
    } else {
      L.warnings.push_back(failed[m]);
    }
  }
  L.surface_dirty.assign(L.surfaces.size(), 1);
  L.surface_reduced.assign(L.surfaces.size(), 0);
  L.rasters.assign(L.surfaces.size(), SurfaceRaster{});
  L.mesh_dirty = false;
  L.outline_dirty = true;
  L.dirty = full_window(width_, height_);
}

std::vector<int> Scene::curve_levels_alone(int l) const {
  const Layer& layer = drawing_.layers[l];
  const auto& curves = layer.curves.curves;
  const double pixel = std::max((view_.x1 - view_.x0) / width_, (view_.y1 - view_.y0) / height_);
  // Pure outlines are refined until their chords stay within 0.1 pixel.
  std::vector<int> levels(curves.size(), options_.levels);
  for (size_t c = 0; c < curves.size(); ++c) {
    const bool meshed = !(c < layer.roles.size() && layer.roles[c] == CurveRole::Outline);  // as Layer::meshed()
    const bool edge = meshed && curves[c].kind == offset::CurveKind::Boundary &&
                      (curves[c].enabled[0] || curves[c].enabled[1]);
    if (!edge) levels[c] = levels_for_tolerance(curves[c].curve, 0.1 * pixel, options_.levels, 8);
    else if (options_.adaptive_levels)
      levels[c] = levels_for_tolerance(curves[c].curve, options_.chord_pixels * pixel, options_.levels,
                                       options_.max_levels);
  }
  return levels;
}

void Scene::speculate_flat(int l) {
  LayerState& L = *layers_[l];
  const Layer& layer = drawing_.layers[l];
  L.speculated_levels = curve_levels_alone(l);
  L.outlines = region_outlines(layer, L.speculated_levels);
  L.region_index = RegionIndex(L.outlines);
  render_flat(layer.background, L.outlines, view_, width_, height_, options_.threads, &L.flat);
}

void Scene::update_outlines(int l) {
  LayerState& L = *layers_[l];
  const Layer& layer = drawing_.layers[l];
  L.levels = curve_levels_alone(l);
  // A surface takes the largest level of its curves, and every curve the
  // largest level of its surfaces (merged meshes tie curves together), so the
  // two sides of a boundary curve and the regions along it share one polyline.
  std::vector<int> surface_level(L.surfaces.size(), options_.levels);
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t s = 0; s < L.surfaces.size(); ++s) {
      int lv = options_.levels;
      for (int mc : L.surfaces[s].curves()) lv = std::max(lv, L.levels[L.mesh_index[mc]]);
      surface_level[s] = lv;
      for (int mc : L.surfaces[s].curves()) {
        int& cl = L.levels[L.mesh_index[mc]];
        if (cl < lv) {
          cl = lv;
          changed = true;
        }
      }
    }
  }
  for (size_t s = 0; s < L.surfaces.size(); ++s)
    if (L.surfaces[s].levels() != surface_level[s]) {
      L.surfaces[s].set_levels(surface_level[s], L.meshed);
      L.surface_dirty[s] = 1;
    }
  L.outline_dirty = false;
  if (!L.speculated_levels.empty() && L.speculated_levels == L.levels) {
    // speculate_flat() made these outlines and this flat image already (the
    // same levels: the same bits); what rendering the flat image implies:
    L.speculated_levels.clear();
    ++stats_.flats_overlapped;
    L.flat_dirty = false;
    L.dirty = full_window(width_, height_);
    std::fill(L.surface_dirty.begin(), L.surface_dirty.end(), 1);
    return;
  }
  L.speculated_levels.clear();
  L.outlines = region_outlines(layer, L.levels);
  L.region_index = RegionIndex(L.outlines);
  L.flat_dirty = true;
}

std::pair<double, double> Scene::height_bounds(int l, const offset::Column& c, bool rgb) const {
  if (rgb) return {0.0, 1.0};
  const LayerState& L = *layers_[l];
  const Layer& layer = drawing_.layers[l];
  double lo = -1e300, hi = 1e300;
  // The surface's edge runs through the limit point of Q_i, not Q_i itself.
  const Vec2 base = c.source.curve >= 0 ? limit_point(L.meshed.curves[c.source.curve].curve, c.source.point) : c.base;
  const Vec2 d = c.outer - base;
  if (norm(c.outer - c.base) == 0) return {lo, hi};
  for (double t : {0.02, 0.35, 0.65, 0.98}) {
    const auto col = L.region_index.color_at(layer.background, L.outlines, base + t * d);
    if (!col) continue;
    const double lum = luminance_of(*col);
    lo = std::max(lo, -lum);
    hi = std::min(hi, 100 - lum);
  }
  return {lo, hi};
}

void Scene::update_surface(int l, int s) {
  LayerState& L = *layers_[l];
  Surface& S = L.surfaces[s];
  std::vector<offset::Column> cols = S.control().column_list;
  const int n = static_cast<int>(cols.size());
  std::vector<double> h(n), lo(n), hi(n);
  for (int i = 0; i < n; ++i) {
    cols[i].a = resolve_attributes(L.meshed, cols[i].source, &h[i]);
    std::tie(lo[i], hi[i]) = height_bounds(l, cols[i], S.rgb());
  }
  // The surface near column i also depends on its neighbours in the strip.
  std::vector<double> lo2 = lo, hi2 = hi;
  for (const auto& st : S.control().strips)
    for (int k = 0; k < st.count; ++k) {
      const int i = st.first + k;
      for (int dk : {-1, 1}) {
        int j = k + dk;
        if (j < 0 || j >= st.count) {
          if (!st.closed) continue;
          j = (j + st.count) % st.count;
        }
        lo2[i] = std::max(lo2[i], lo[st.first + j]);
        hi2[i] = std::min(hi2[i], hi[st.first + j]);
      }
    }
  int reduced = 0;
  for (int i = 0; i < n; ++i) {
    double z = h[i];
    if (hi2[i] >= lo2[i]) {
      if (z > hi2[i]) z = std::max(0.0, hi2[i]);
      if (z < lo2[i]) z = std::min(0.0, lo2[i]);
    } else {
      z = 0;
    }
    if (z != h[i]) ++reduced;
    cols[i].height = z;
  }
  L.surface_reduced[s] = reduced;
  S.set_columns(cols, L.meshed);
  const Window old = L.rasters[s].window;
  const Window nw = window_of(S.bounds(), view_, width_, height_);
  L.rasters[s] = rasterize_window(S.value_mesh(), nw, view_, width_, height_, /*threads=*/1);
  (void)old;
}

void Scene::accumulate(int l, const Window& w) {
  LayerState& L = *layers_[l];
  if (w.empty()) return;
  // The rgb sums (4 floats a pixel) stay all zero while no surface of the
  // layer is rgb: then they are not cleared again.
  bool rgb = false;
  for (const Surface& S : L.surfaces) rgb |= S.rgb();
  const bool clear_rgb = rgb || !L.rgb_zero;
  if (rgb) L.rgb_zero = false;
  else if (w == full_window(width_, height_)) L.rgb_zero = true;  // (cleared below, and nothing added)
  // Bands of rows in parallel; every pixel sums its surfaces in surface
  // order, as one serial pass does.
  for_range(options_.threads, w.height, 16, [&](int b0, int b1) {
    const Window band{w.c0, w.r0 + b0, w.width, b1 - b0};
    for (int r = band.r0; r < band.r0 + band.height; ++r) {
      const size_t row = static_cast<size_t>(r) * width_;
      std::fill(L.s_lum.begin() + row + w.c0, L.s_lum.begin() + row + w.c0 + w.width, 0.0f);
      if (!clear_rgb) continue;
      std::fill(L.s_rgb.begin() + row + w.c0, L.s_rgb.begin() + row + w.c0 + w.width, 0.0f);
      std::fill(L.s_col.begin() + (row + w.c0) * 3, L.s_col.begin() + (row + w.c0 + w.width) * 3, 0.0f);
    }
    for (size_t s = 0; s < L.surfaces.size(); ++s) {
      const SurfaceRaster& R = L.rasters[s];
      const Window x = intersect(R.window, band);
      if (x.empty()) continue;
      const bool rgb = L.surfaces[s].rgb();
      const int ch = R.channels;
      for (int r = x.r0; r < x.r0 + x.height; ++r)
        for (int c = x.c0; c < x.c0 + x.width; ++c) {
          const size_t src = static_cast<size_t>(r - R.window.r0) * R.window.width + (c - R.window.c0);
          const float cov = R.coverage[src];
          if (cov <= 0) continue;
          const float* v = &R.values[src * ch];
          const size_t dst = static_cast<size_t>(r) * width_ + c;
          if (!rgb) {
            L.s_lum[dst] += cov * v[0];
          } else {
            L.s_rgb[dst] += cov * v[0];
            for (int k = 0; k < 3; ++k) L.s_col[dst * 3 + k] += cov * v[0] * v[1 + k];
          }
        }
    }
  });
}

Image Scene::flat_picture() const {
  Image out(width_, height_);
  const int nl = static_cast<int>(layers_.size());
  for (int r = 0; r < height_; ++r)
    for (int c = 0; c < width_; ++c) {
      const size_t i = static_cast<size_t>(r) * width_ + c;
      float* dst = out.pixel(c, r);
      for (int l = 0; l < nl; ++l) {
        const LayerState& L = *layers_[l];
        if (L.flat.alpha.empty()) continue;
        const float a = L.flat.alpha[i] * static_cast<float>(drawing_.layers[l].opacity);
        composite(dst, {L.flat.rgb[i * 3], L.flat.rgb[i * 3 + 1], L.flat.rgb[i * 3 + 2]}, a, drawing_.layers[l].blend);
      }
    }
  return out;
}

const Image& Scene::render() {
  if (width_ <= 0) throw ArgumentError("shading: set_view() before render()");
  check_threads(options_.threads, "SceneOptions::threads");
  with_threads(options_.threads, [&] { render_frame(); });
  return image_;
}

void Scene::render_frame() {
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = cpu_now_ms();
  stats_ = FrameStats{};
  const int nl = static_cast<int>(layers_.size());
  auto t = std::chrono::steady_clock::now();
  double c = cpu_now_ms();
  for (int l = 0; l < nl; ++l)
    if (layers_[l]->mesh_dirty) {
      if (capped_threads(options_.threads) != 1 && tbb::this_task_arena::max_concurrency() > 1) {
        // The serial parts of meshing (the Voronoi diagram) leave a thread
        // idle: meanwhile the outlines and the flat image are made with the
        // curves' own levels, kept if the meshes tie no curves to other
        // levels (update_outlines() checks; else they are made again).
        tbb::parallel_invoke([&] { mesh_layer(l); }, [&] { speculate_flat(l); });
      } else {
        mesh_layer(l);
      }
      ++stats_.layers_meshed;
    }
  stats_.mesh_ms = ms_since(t);
  stats_.mesh_cpu_ms = cpu_now_ms() - c;
  t = std::chrono::steady_clock::now();
  c = cpu_now_ms();
  for (int l = 0; l < nl; ++l) {
    LayerState& L = *layers_[l];
    if (L.outline_dirty) update_outlines(l);
    if (L.flat_dirty) {
      render_flat(drawing_.layers[l].background, L.outlines, view_, width_, height_, options_.threads, &L.flat);
      L.flat_dirty = false;
      L.dirty = full_window(width_, height_);
      // the clip bounds follow the flat colours
      std::fill(L.surface_dirty.begin(), L.surface_dirty.end(), 1);
    }
  }
  stats_.flat_ms = ms_since(t);
  stats_.flat_cpu_ms = cpu_now_ms() - c;
  t = std::chrono::steady_clock::now();
  c = cpu_now_ms();
  std::vector<std::pair<int, int>> work;
  for (int l = 0; l < nl; ++l)
    for (size_t s = 0; s < layers_[l]->surfaces.size(); ++s)
      if (layers_[l]->surface_dirty[s]) work.push_back({l, static_cast<int>(s)});
  std::vector<Window> before(work.size());
  for (size_t k = 0; k < work.size(); ++k) before[k] = layers_[work[k].first]->rasters[work[k].second].window;
  // one surface a task (each rasterises its own window serially)
  for_each_index(options_.threads, work.size(), size_t{1},
                 [&](size_t k) { update_surface(work[k].first, work[k].second); });
  for (size_t k = 0; k < work.size(); ++k) {
    LayerState& L = *layers_[work[k].first];
    L.dirty = join(L.dirty, join(before[k], L.rasters[work[k].second].window));
    L.surface_dirty[work[k].second] = 0;
  }
  stats_.surfaces_updated = static_cast<int>(work.size());
  stats_.surface_ms = ms_since(t);
  stats_.surface_cpu_ms = cpu_now_ms() - c;
  t = std::chrono::steady_clock::now();
  c = cpu_now_ms();
  Window all;
  for (int l = 0; l < nl; ++l) {
    LayerState& L = *layers_[l];
    accumulate(l, L.dirty);
    all = join(all, L.dirty);
    L.dirty = Window{};
    stats_.surfaces_total += static_cast<int>(L.surfaces.size());
    for (int r : L.surface_reduced) stats_.heights_reduced += r;
  }
  stats_.raster_ms = ms_since(t);
  stats_.raster_cpu_ms = cpu_now_ms() - c;
  t = std::chrono::steady_clock::now();
  c = cpu_now_ms();
  compose(all);
  stats_.recomposed = all;
  stats_.composite_ms = ms_since(t);
  stats_.composite_cpu_ms = cpu_now_ms() - c;
  stats_.total_ms = ms_since(t0);
  stats_.total_cpu_ms = cpu_now_ms() - c0;
}

void Scene::set_attributes(int l, int c, int s, int p, const offset::SideAttributes& a) {
  if (l < 0 || l >= num_layers()) throw ArgumentError("shading: layer " + std::to_string(l) + " out of range");
  auto& curves = drawing_.layers[l].curves.curves;
  if (c < 0 || c >= static_cast<int>(curves.size())) throw ArgumentError("shading: curve " + std::to_string(c) + " out of range");
  if (s < 0 || s > 1) throw ArgumentError("shading: side must be 0 or 1");
  auto& attrs = curves[c].attributes[s];
  if (p < 0 || p >= static_cast<int>(attrs.size())) throw ArgumentError("shading: point " + std::to_string(p) + " out of range");
  offset::json_io::check_attributes(a, drawing_.layers[l].label(l) + ".curves[" + std::to_string(c) + "].points[" +
                                           std::to_string(p) + "]." + (s == 0 ? "left" : "right"),
                                    drawing_.source);
  const bool extent_changed = !(attrs[p].extent == a.extent);
  attrs[p] = a;
  LayerState& L = *layers_[l];
  const auto it = std::find(L.mesh_index.begin(), L.mesh_index.end(), c);
  if (it == L.mesh_index.end()) return;  // an outline: no surface
  const int mc = static_cast<int>(it - L.mesh_index.begin());
  L.meshed.curves[mc].attributes[s][p] = a;
  if (extent_changed) {
    L.mesh_dirty = true;
    return;
  }
  for (size_t k = 0; k < L.surfaces.size(); ++k)
    for (const auto& col : L.surfaces[k].control().column_list)
      if (col.source.curve == mc || col.source.partner_curve == mc) {
        L.surface_dirty[k] = 1;
        break;
      }
}

void Scene::set_curve(int l, int c, const offset::DrawingCurve& curve) {
  if (l < 0 || l >= num_layers()) throw ArgumentError("shading: layer " + std::to_string(l) + " out of range");
  auto& curves = drawing_.layers[l].curves.curves;
  if (c < 0 || c >= static_cast<int>(curves.size())) throw ArgumentError("shading: curve " + std::to_string(c) + " out of range");
  const offset::DrawingCurve old = curves[c];
  curves[c] = curve;
  try {
    validate(drawing_);
  } catch (...) {
    curves[c] = old;
    throw;
  }
  layers_[l]->mesh_dirty = true;
}

void Scene::set_region_fill(int l, int r, const Color3& fill, double opacity) {
  if (l < 0 || l >= num_layers()) throw ArgumentError("shading: layer " + std::to_string(l) + " out of range");
  auto& regions = drawing_.layers[l].regions;
  if (r < 0 || r >= static_cast<int>(regions.size())) throw ArgumentError("shading: region " + std::to_string(r) + " out of range");
  if (!(opacity >= 0 && opacity <= 1)) throw InputError("shading: region opacity must be in [0, 1]");
  regions[r].fill = fill;
  regions[r].opacity = opacity;
  layers_[l]->outline_dirty = true;
}

void Scene::set_layer_style(int l, Blend blend, double opacity) {
  if (l < 0 || l >= num_layers()) throw ArgumentError("shading: layer " + std::to_string(l) + " out of range");
  if (!(opacity >= 0 && opacity <= 1))
    throw InputError(drawing_.layers[l].label(l) + ": opacity " + std::to_string(opacity) + " is not in [0, 1]");
  Layer& layer = drawing_.layers[l];
  if (layer.blend == blend && layer.opacity == opacity) return;
  layer.blend = blend;
  layer.opacity = opacity;
  layers_[l]->dirty = full_window(width_, height_);  // every pixel composed again
}

void Scene::set_layer(int l, const Layer& replacement) {
  if (l < 0 || l >= num_layers()) throw ArgumentError("shading: layer " + std::to_string(l) + " out of range");
  Layer old = std::move(drawing_.layers[l]);
  drawing_.layers[l] = replacement;
  try {
    validate(drawing_);
  } catch (...) {
    drawing_.layers[l] = std::move(old);
    throw;
  }
  layers_[l]->mesh_dirty = true;
  layers_[l]->flat_dirty = true;
}

}  // namespace surf2d::shading
