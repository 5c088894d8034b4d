// Scene::compose(): the layers' colours composed row by row into the picture
// (dissertation §5.3.2: CIELAB L + S, the rgb blend, the blend modes).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/parallel.h"
#include "shading/compose.h"
#include "shading/detail/scene_layer.h"
#include "shading/scene.h"

namespace surf2d::shading {
namespace {

/// Luminance changes smaller than this (CIELAB L units) are skipped: they move
/// no sRGB sample by more than a quarter of a 16-bit step.
constexpr float kNegligibleLuminance = 1e-3f;

}  // namespace

void Scene::compose(const Window& w) {
  if (w.empty()) return;
  const int nl = static_cast<int>(layers_.size());
  // Row by row, layer by layer: the layer's colours of the row (flat I, then
  // CIELAB L + S of the shaded pixels in one batch, then the rgb blend), then
  // the row's backdrop composed in layer order. Per pixel the same operations
  // as one pixel at a time (add_luminance_lab_n() is add_luminance_lab() bit
  // for bit), so any split of the rows gives the same bits.
  for_range(options_.threads, w.height, 8, [&](int b0, int b1) {
    const size_t n = static_cast<size_t>(w.width);
    std::vector<float> col(n * 3), alpha(n), lab(n * 3), s(n), out(n * 3);
    std::vector<int> shaded(n);
    // srgb_to_lab() of the colours met in these rows, direct-mapped by their
    // bits (a region's colour recurs row after row; a pure function: the
    // same values whether or not a colour is found here).
    struct LabEntry {
      std::array<float, 3> in{-1, -1, -1}, lab{};
    };
    std::vector<LabEntry> cache(256);
    auto lab_cache = [&](const std::array<float, 3>& in) {
      std::uint32_t h[3];
      std::memcpy(h, in.data(), sizeof h);
      LabEntry& e = cache[((h[0] * 0x9e3779b1u) ^ (h[1] * 0x85ebca77u) ^ (h[2] * 0xc2b2ae3du)) >> 24];
      if (e.in != in) e.in = in, e.lab = srgb_to_lab(in);
      return e.lab;
    };
    for (int r = w.r0 + b0; r < w.r0 + b1; ++r) {
      const size_t i0 = static_cast<size_t>(r) * width_ + w.c0;
      // The backdrop is the picture's row itself; the first layer that
      // shows writes all of it (its pixels over nothing: the layer alone
      // where opaque, composite() onto 0 elsewhere, 0 where not covered).
      float* const row_out = image_.pixel(w.c0, r);
      bool first = true;
      for (int l = 0; l < nl; ++l) {
        const LayerState& L = *layers_[l];
        const Layer& layer = drawing_.layers[l];
        const float opacity = static_cast<float>(layer.opacity);
        const float* fa = L.flat.alpha.data() + i0;
        const float* lum = L.s_lum.data() + i0;
        bool any = false;
        for (size_t c = 0; c < n; ++c) any |= (alpha[c] = fa[c] * opacity) > 0;
        if (!any) continue;
        std::copy(L.flat.rgb.begin() + i0 * 3, L.flat.rgb.begin() + (i0 + n) * 3, col.begin());
        // CIELAB of I where S changes it, memoised along the row (flat
        // images are runs of few colours). |S| below kNegligibleLuminance
        // changes no 16-bit sample.
        int count = 0;
        std::array<float, 3> memo_in{-1, -1, -1}, memo_out{};
        for (size_t c = 0; c < n; ++c) {
          if (!(alpha[c] > 0) || !(std::fabs(lum[c]) >= kNegligibleLuminance)) continue;
          const std::array<float, 3> in{col[c * 3], col[c * 3 + 1], col[c * 3 + 2]};
          if (in != memo_in) {
            memo_in = in;
            memo_out = lab_cache(in);
          }
          shaded[count] = static_cast<int>(c);
          std::copy(memo_out.begin(), memo_out.end(), lab.begin() + 3 * count);
          s[count++] = lum[c];
        }
        add_luminance_lab_n(lab.data(), s.data(), out.data(), count);
        for (int k = 0; k < count; ++k)
          std::copy(out.begin() + 3 * k, out.begin() + 3 * k + 3, col.begin() + 3 * shaded[k]);
        // (all zero while the layer has no rgb surface: Scene::accumulate())
        const float* srgb_s = L.rgb_zero ? nullptr : L.s_rgb.data() + i0;
        const float* srgb_c = L.s_col.data() + i0 * 3;
        for (size_t c = 0; c < n; ++c) {
          const float a = alpha[c];
          float* d = row_out + 4 * c;
          if (!(a > 0)) {
            if (first) d[0] = d[1] = d[2] = d[3] = 0;
            continue;
          }
          float* cc = col.data() + 3 * c;
          if (srgb_s && srgb_s[c] != 0) {
            const auto x = blend_rgb({cc[0], cc[1], cc[2]}, srgb_s[c], {srgb_c[3 * c], srgb_c[3 * c + 1], srgb_c[3 * c + 2]});
            cc[0] = x[0], cc[1] = x[1], cc[2] = x[2];
          }
          if (a >= 1 && (first || d[3] <= 0 || layer.blend == Blend::Normal)) {
            d[0] = cc[0], d[1] = cc[1], d[2] = cc[2], d[3] = 1;  // opaque over: the layer alone
          } else {
            if (first) d[0] = d[1] = d[2] = d[3] = 0;
            composite(d, {cc[0], cc[1], cc[2]}, a, layer.blend);
          }
        }
        first = false;
      }
      if (first) std::fill(row_out, row_out + 4 * n, 0.0f);  // no layer shows in this row
    }
  });
}

}  // namespace surf2d::shading
