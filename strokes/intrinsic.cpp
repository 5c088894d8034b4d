#include "strokes/intrinsic.h"

#include <algorithm>
#include <cmath>

#include "core/color.h"
#include "shading/scene.h"
#include "strokes/shade_photo.h"

namespace surf2d::strokes {

namespace {

double lstar_of(double Y) {  // Y in [0, 1]
  const double e = 216.0 / 24389.0, k = 24389.0 / 27.0;
  return Y > e ? 116 * std::cbrt(Y) - 16 : k * Y;
}
double y_of(double L) {
  const double f = (L + 16) / 116;
  return f > 6.0 / 29.0 ? f * f * f : L * 27.0 / 24389.0;
}

}  // namespace

IntrinsicResult recompose(const photo::Photo& R, const photo::Photo& S, shading::ShadingDrawing drawing,
                          IntrinsicMode mode, bool linear, bool correct_sides) {
  if (R.width != S.width || R.height != S.height)
    throw InputError(S.source + ": the shading image is " + std::to_string(S.width) + " x " + std::to_string(S.height) +
                     ", the reflectance " + R.source + " " + std::to_string(R.width) + " x " + std::to_string(R.height) +
                     "; give the two images of one decomposition");
  const int W = R.width, H = R.height;
  IntrinsicResult res;
  // add uses the heights only: the drawing's own colours must not limit them
  // (a drawing without regions is white, which left no room to brighten)
  if (mode == IntrinsicMode::Add) neutral_ground(drawing);
  shading::Scene scene(std::move(drawing));
  scene.set_view(View{0, 0, double(W), double(H)}, W, H);
  const Image& picture = scene.render();
  res.warnings = scene.warnings();
  std::vector<std::vector<float>> heights;  // add: S of every layer, sides corrected (shade_photo.h)
  if (mode == IntrinsicMode::Add) heights = side_corrected_heights(scene, correct_sides, &res.sides);
  auto decode = [&](float v) { return linear ? double(v) : srgb_to_linear(v); };
  auto encode = [&](double v) { return static_cast<float>(linear ? v : linear_to_srgb(std::clamp(v, 0.0, 1.0))); };
  const int colors = R.color_channels();
  res.image = R;
  res.shading = photo::make_photo(W, H, colors, R.bit_depth);
  res.shading.source = "shading";
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::size_t i = std::size_t(y) * W + x;
      double s[3];
      const float* sp = S.pixel(x, y);
      const bool s_grey = S.color_channels() == 1;
      for (int c = 0; c < 3; ++c) s[c] = decode(sp[s_grey ? 0 : c]);
      double t[3];
      if (mode == IntrinsicMode::Replace) {
        const float* p = picture.pixel(x, y);
        for (int c = 0; c < 3; ++c) t[c] = srgb_to_linear(std::clamp(p[c], 0.0f, 1.0f)) * p[3] + (1 - p[3]) * s[c];
      } else {
        double add = 0;
        for (const auto& layer : heights) add += layer[i];
        const double Y = 0.2126729 * s[0] + 0.7151522 * s[1] + 0.0721750 * s[2];
        double L = lstar_of(Y) + add;
        if (L < 0 || L > 100) ++res.lightness_cut, L = std::clamp(L, 0.0, 100.0);
        const double Yn = y_of(L);
        for (int c = 0; c < 3; ++c) t[c] = add == 0 ? s[c] : (Y > 1e-9 ? s[c] * Yn / Y : Yn);
      }
      float* out = res.image.pixel(x, y);
      float* so = res.shading.pixel(x, y);
      if (colors == 1) {
        const double tg = 0.2126729 * t[0] + 0.7151522 * t[1] + 0.0721750 * t[2];
        out[0] = encode(decode(R.pixel(x, y)[0]) * tg);
        so[0] = encode(tg);
      } else {
        for (int c = 0; c < 3; ++c) {
          out[c] = encode(decode(R.pixel(x, y)[c]) * t[c]);
          so[c] = encode(t[c]);
        }
      }
    }
  return res;
}

}  // namespace surf2d::strokes
