#include "strokes/shade_photo.h"

#include <algorithm>
#include <cmath>

#include "cornsweet/color.h"

namespace surf2d::strokes {

namespace {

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

ShadeOverResult shade_over(const photo::Photo& photo, shading::ShadingDrawing drawing,
                           const shading::SceneOptions& options) {
  const int W = photo.width, H = photo.height;
  ShadeOverResult res;
  bool rgb = false;
  for (const auto& layer : drawing.layers)
    for (const auto& c : layer.curves.curves)
      rgb = rgb || c.composition[0] == offset::Composition::Rgb || c.composition[1] == offset::Composition::Rgb;
  if (rgb)
    res.warnings.push_back(drawing.source + ": surfaces composed in rgb are not applied over a photo (only the "
                                            "luminance ones); use \"composition\": \"luminance\"");
  // The photo is the picture: the regions and backgrounds become a mid grey
  // (L* 50), so that the scene's clipping avoidance, which works against
  // them, lets heights of either sign through (up to 50); the photo's own
  // range is kept below, per pixel.
  neutral_ground(drawing);
  shading::Scene scene(std::move(drawing), options);
  scene.set_view(View{0, 0, double(W), double(H)}, W, H);
  scene.render();
  for (const auto& w : scene.warnings()) res.warnings.push_back(w);
  const cornsweet::LinearImage lin = cornsweet::linearize(photo);
  res.image = photo;
  const int C = photo.channels, colors = photo.color_channels();
  for (std::size_t i = 0; i < photo.pixel_count(); ++i) {
    double s = 0;
    for (int l = 0; l < scene.num_layers(); ++l) s += scene.depth(l)[i];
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

}  // namespace surf2d::strokes
