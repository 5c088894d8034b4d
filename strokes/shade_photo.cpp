#include "strokes/shade_photo.h"

#include <algorithm>
#include <cmath>

#include "cornsweet/apply.h"
#include "cornsweet/color.h"
#include "core/parallel.h"
#include "shading/curve_geometry.h"
#include "shading/raster.h"

namespace surf2d::strokes {

namespace {

namespace cs = cornsweet;

// The (curve, side) pairs of a luminance surface's columns (meshed-curve
// indices; a slope mesh lies on both sides, a junction mesh also on its
// partners' sides), sorted and unique.
std::vector<std::pair<int, int>> sides_of(const shading::Surface& surface) {
  const offset::ControlMesh& cm = surface.control();
  std::vector<std::pair<int, int>> p;
  auto add = [&](int curve, int side) {
    if (curve >= 0 && (side == 0 || side == 1)) p.push_back({curve, side});
  };
  if (cm.side == 2) add(cm.curve, 0), add(cm.curve, 1);
  else add(cm.curve, cm.side);
  for (const offset::Column& c : cm.column_list) {
    add(c.source.curve, c.source.side);
    if (c.source.junction) add(c.source.partner_curve, c.source.partner_side);
  }
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  return p;
}

// Chapter 7's finish (cornsweet/apply.h) of one layer's S, in place.
cs::ApplyStats correct_layer(const shading::Scene& scene, int l, std::vector<float>& S) {
  const int W = scene.width(), H = scene.height(), threads = scene.options().threads;
  const std::size_t n = std::size_t(W) * H;
  const shading::Layer& layer = scene.drawing().layers[l];
  std::vector<int> mesh_index;
  const offset::Drawing meshed = layer.meshed(&mesh_index);
  const std::vector<shading::Surface>& surfaces = scene.surfaces(l);
  cs::SurfaceSides pairs(surfaces.size());
  bool any = false;
  for (std::size_t s = 0; s < surfaces.size(); ++s)
    if (!surfaces[s].rgb()) pairs[s] = sides_of(surfaces[s]), any = any || !pairs[s].empty();
  if (!any) return {};
  // the side map of the curves as the surfaces draw them
  std::vector<cs::SideLine> lines(meshed.curves.size());
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const offset::Curve& c = meshed.curves[k].curve;
    lines[k].points = shading::limit_polyline(c, scene.curve_levels(l).at(mesh_index[k]));
    lines[k].closed = c.closed;
  }
  // Only pixels within the finish's reach of a surface can change (outside
  // every surface's window S is 0 and no pixel is painted; a fill takes its
  // values from painted pixels at most 2 r + 2 px away): the finish runs on
  // the surfaces' windows grown by that reach, the side map on that grown
  // once more (the zeroing the fill reads from).
  cs::ApplyOptions ao;
  ao.antialias = false;  // the coverage anti-aliases (shade_photo.h)
  ao.guard = false;      // the range is kept per pixel by the caller
  const int reach = cs::finish_reach(ao);
  cs::PixelRect box;
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    if (pairs[s].empty()) continue;
    const shading::Window w = shading::window_of(surfaces[s].bounds(), scene.view(), W, H);
    if (!w.empty()) box = box.joined(cs::PixelRect{w.c0, w.r0, w.c0 + w.width, w.r0 + w.height});
  }
  if (box.empty()) return {};
  const cs::PixelRect finish = box.grown(reach, W, H), mapped = finish.grown(reach, W, H);
  const cs::SideMap sides = cs::side_map(lines, W, H, threads, &mapped);
  // who paints each pixel (chapter 7's owner, the surface whose triangle
  // holds the centre, for summed coverages): the first surface of the
  // pixel's own curve side when that side's surfaces cover at least half of
  // it, else (unpainted there) the other surface covering most of it, else
  // none
  std::vector<shading::SurfaceRaster> rasters(surfaces.size());
  for_each_index(threads, surfaces.size(), std::size_t{1}, [&](std::size_t s) {
    if (pairs[s].empty()) return;
    const shading::Window w = shading::window_of(surfaces[s].bounds(), scene.view(), W, H);
    if (!w.empty()) rasters[s] = shading::rasterize_window(surfaces[s].value_mesh(), w, scene.view(), W, H, 1);
  });
  cs::DepthImage raw;
  raw.D = cs::Plane(W, H);
  raw.D.v = S;
  raw.owner.assign(n, -1);
  for_each_index(threads, H, 8, [&](int y) {
    std::vector<float> own_cov(std::size_t(W), 0.0f), other_cov(std::size_t(W), 0.0f);
    std::vector<int> own(std::size_t(W), -1), other(std::size_t(W), -1);
    for (std::size_t s = 0; s < surfaces.size(); ++s) {
      const shading::SurfaceRaster& R = rasters[s];
      if (R.window.empty() || y < R.window.r0 || y >= R.window.r0 + R.window.height) continue;
      for (int x = R.window.c0; x < R.window.c0 + R.window.width; ++x) {
        const float cov = R.coverage[std::size_t(y - R.window.r0) * R.window.width + (x - R.window.c0)];
        if (cov <= 0) continue;
        const std::size_t i = std::size_t(y) * W + x;
        const int c = sides.curve[i], side = sides.side[i];
        if (side >= 0 && std::binary_search(pairs[s].begin(), pairs[s].end(), std::pair<int, int>{c, side})) {
          own_cov[x] += cov;
          if (own[x] < 0) own[x] = static_cast<int>(s);
        } else if (cov > other_cov[x]) {
          other_cov[x] = cov, other[x] = static_cast<int>(s);
        }
      }
    }
    for (int x = 0; x < W; ++x) raw.owner[std::size_t(y) * W + x] = own_cov[x] >= 0.5f ? own[x] : other[x];
  });
  cs::DepthImage out;
  out.D = raw.D;  // (outside `finish`: as rendered)
  out.owner.assign(n, -1);
  const cs::ApplyStats st = cs::finish_depth_rect(raw, out, sides, pairs, nullptr, nullptr, ao, finish, nullptr, threads);
  S = std::move(out.D.v);
  return st;
}


double lstar_of(double Y) {  // Y in [0, 1]
  return Y > 216.0 / 24389.0 ? 116 * std::cbrt(Y) - 16 : Y * 24389.0 / 27.0;
}
double y_of(double L) {
  const double f = (L + 16) / 116;
  return f > 6.0 / 29.0 ? f * f * f : L * 27.0 / 24389.0;
}

}  // namespace

void neutral_ground(shading::ShadingDrawing& drawing) {
  const Color3 mid{0.4663f, 0.4663f, 0.4663f};
  for (auto& layer : drawing.layers) {
    layer.background = mid;
    for (auto& region : layer.regions) region.fill = mid, region.opacity = 1;
  }
}

std::vector<std::vector<float>> side_corrected_heights(const shading::Scene& scene, bool correct, SideStats* stats) {
  const View& v = scene.view();
  if (v.x0 != 0 || v.y0 != 0 || v.x1 != scene.width() || v.y1 != scene.height())
    throw ArgumentError("side_corrected_heights: the scene's view must be [0, width] x [0, height]");
  std::vector<std::vector<float>> out(scene.num_layers());
  for (int l = 0; l < scene.num_layers(); ++l) {
    out[l] = scene.depth(l);
    if (!correct) continue;
    const cs::ApplyStats st = correct_layer(scene, l, out[l]);
    if (stats) stats->wrong_side += st.wrong_side, stats->filled += st.filled;
  }
  return out;
}

Warnings prepare_over(shading::ShadingDrawing& drawing) {
  Warnings w;
  bool rgb = false;
  for (const auto& layer : drawing.layers)
    for (const auto& c : layer.curves.curves)
      rgb = rgb || c.composition[0] == offset::Composition::Rgb || c.composition[1] == offset::Composition::Rgb;
  if (rgb)
    w.push_back(drawing.source + ": surfaces composed in rgb are not applied over a photo (only the "
                                 "luminance ones); use \"composition\": \"luminance\"");
  // The photo is the picture: the regions and backgrounds become a mid grey
  // (L* 50), so that the scene's clipping avoidance, which works against
  // them, lets heights of either sign through (up to 50); the photo's own
  // range is kept below, per pixel.
  neutral_ground(drawing);
  return w;
}

ShadeOverResult apply_over(const photo::Photo& photo, const shading::Scene& scene, bool correct_sides) {
  if (scene.width() != photo.width || scene.height() != photo.height)
    throw ArgumentError("apply_over: the scene is " + std::to_string(scene.width()) + " x " +
                        std::to_string(scene.height()) + " pixels, the photo " + std::to_string(photo.width) + " x " +
                        std::to_string(photo.height));
  ShadeOverResult res;
  const std::vector<std::vector<float>> S = side_corrected_heights(scene, correct_sides, &res.sides);
  const cornsweet::LinearImage lin = cornsweet::linearize(photo);
  res.image = photo;
  const int C = photo.channels, colors = photo.color_channels();
  for (std::size_t i = 0; i < photo.pixel_count(); ++i) {
    double s = 0;
    for (const auto& layer : S) s += layer[i];
    if (s == 0) continue;
    const double Y = lin.Y.v[i] / 100.0;
    double L = lstar_of(Y) + s;
    bool limited = L < 0 || L > 100;
    L = std::clamp(L, 0.0, 100.0);
    const double Yn = y_of(L);
    float* out = res.image.samples.data() + i * C;
    const float* rgbl = lin.rgb.data() + 3 * i;
    if (Y > 1e-7) {
      double k = Yn / Y;
      const double top = std::max({rgbl[0], rgbl[1], rgbl[2]});
      if (top > 0 && k * top > 1) k = 1 / top, limited = true;
      for (int c = 0; c < colors; ++c) out[c] = cornsweet::srgb_encode(static_cast<float>(k * rgbl[colors == 1 ? 0 : c]));
    } else {
      for (int c = 0; c < colors; ++c) out[c] = cornsweet::srgb_encode(static_cast<float>(Yn));
    }
    res.limited += limited;
  }
  return res;
}

ShadeOverResult shade_over(const photo::Photo& photo, shading::ShadingDrawing drawing,
                           const shading::SceneOptions& options, bool correct_sides) {
  const int W = photo.width, H = photo.height;
  Warnings warnings = prepare_over(drawing);
  shading::Scene scene(std::move(drawing), options);
  scene.set_view(View{0, 0, double(W), double(H)}, W, H);
  scene.render();
  for (const auto& w : scene.warnings()) warnings.push_back(w);
  ShadeOverResult res = apply_over(photo, scene, correct_sides);
  res.warnings = std::move(warnings);
  return res;
}

}  // namespace surf2d::strokes
