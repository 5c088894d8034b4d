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
  // as one pixel at a time (add_luminance_terms_n() is add_luminance_lab()
  // bit for bit), so any split of the rows gives the same bits.
  for_range(options_.threads, w.height, 32, [&](int b0, int b1) {
    const size_t n = static_cast<size_t>(w.width);
    std::vector<float> col(n * 3), alpha(n), s(n), out(n * 3);
    std::vector<int> shaded(n), ids(n), zeros(n, 0);
    std::vector<std::uint8_t> litmask(n);
    std::vector<LabTerms> terms;
    // lab_terms(srgb_to_lab()) of the colours met in these rows,
    // direct-mapped by their bits (a region's colour recurs row after row; a
    // pure function: the same values whether or not a colour is found here).
    struct LabEntry {
      std::array<float, 3> in{-1, -1, -1};
      LabTerms terms;
    };
    std::vector<LabEntry> cache(256);
    auto lab_cache = [&](const std::array<float, 3>& in) -> const LabTerms& {
      std::uint32_t h[3];
      std::memcpy(h, in.data(), sizeof h);
      LabEntry& e = cache[((h[0] * 0x9e3779b1u) ^ (h[1] * 0x85ebca77u) ^ (h[2] * 0xc2b2ae3du)) >> 24];
      if (e.in != in) e.in = in, e.terms = lab_terms(srgb_to_lab(in));
      return e.terms;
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
        const float* rgb = L.flat.rgb.data() + i0 * 3;
        int any = 0;  // (an int reduction, no dependence on the vector's size: vectorised)
        float* const al = alpha.data();
        for (size_t c = 0; c < n; ++c) {
          const float a = fa[c] * opacity;
          al[c] = a;
          any |= a > 0;
        }
        if (!any) continue;
        // (all zero while the layer has no rgb surface: Scene::accumulate())
        const float* srgb_s = L.rgb_zero ? nullptr : L.s_rgb.data() + i0;
        // The pixels S changes ("lit": covered, |S| at least
        // kNegligibleLuminance; smaller changes move no 16-bit sample).
        if (first && !srgb_s) {
          // The first layer without rgb surfaces: every pixel is its own
          // colour alone (I, or I with L + S), as the loop below makes it,
          // written once. L + S by runs of one colour (compared by bits:
          // srgb_to_lab() is a pure function of them; flat images are runs
          // of few colours), each run's S in one batch.
          auto put = [&](size_t c, const float* cc) {
            const float a = alpha[c];
            float* d = row_out + 4 * c;
            if (a >= 1) {
              d[0] = cc[0], d[1] = cc[1], d[2] = cc[2], d[3] = 1;
            } else {
              d[0] = d[1] = d[2] = d[3] = 0;
              if (a > 0) composite(d, {cc[0], cc[1], cc[2]}, a, layer.blend);
            }
          };
          // (which pixels are lit, in one vectorised pass)
          std::uint8_t* const lm = litmask.data();
          for (size_t c = 0; c < n; ++c) lm[c] = (al[c] > 0) & (std::fabs(lum[c]) >= kNegligibleLuminance);
          for (size_t c = 0; c < n;) {
            if (!lm[c]) {
              size_t e = c + 1;  // a run of pixels S leaves alone
              while (e < n && !lm[e]) ++e;
              for (size_t j = c; j < e; ++j) put(j, rgb + 3 * j);
              c = e;
              continue;
            }
            size_t e = c + 1;
            while (e < n && lm[e] && std::memcmp(rgb + 3 * e, rgb + 3 * c, 3 * sizeof(float)) == 0) ++e;
            const LabTerms t = lab_cache({rgb[3 * c], rgb[3 * c + 1], rgb[3 * c + 2]});
            add_luminance_terms_n(&t, zeros.data(), lum + c, out.data(), static_cast<int>(e - c));
            for (size_t j = c; j < e; ++j) put(j, out.data() + 3 * (j - c));
            c = e;
          }
          first = false;
          continue;
        }
        // The shaded pixels listed without branches, with their S and the
        // CIELAB terms of their colours (memoised along the row), then L + S
        // in one batch.
        int count = 0;
        for (size_t c = 0; c < n; ++c) {
          shaded[count] = static_cast<int>(c);
          s[count] = lum[c];
          count += (alpha[c] > 0) & (std::fabs(lum[c]) >= kNegligibleLuminance);
        }
        terms.clear();
        std::uint32_t memo[3] = {};
        int id = -1;
        for (int k = 0; k < count; ++k) {
          const float* p = rgb + 3 * static_cast<size_t>(shaded[k]);
          std::uint32_t bits[3];
          std::memcpy(bits, p, sizeof bits);
          if (id < 0 || bits[0] != memo[0] || bits[1] != memo[1] || bits[2] != memo[2]) {
            std::memcpy(memo, bits, sizeof bits);
            terms.push_back(lab_cache({p[0], p[1], p[2]}));
            ++id;
          }
          ids[k] = id;
        }
        add_luminance_terms_n(terms.data(), ids.data(), s.data(), out.data(), count);
        std::copy(rgb, rgb + n * 3, col.begin());
        for (int k = 0; k < count; ++k)
          std::copy(out.begin() + 3 * k, out.begin() + 3 * k + 3, col.begin() + 3 * shaded[k]);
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
