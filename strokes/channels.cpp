#include "strokes/channels.h"

#include <algorithm>
#include <cmath>

#include "core/color.h"
#include "core/errors.h"
#include "core/parallel.h"

namespace surf2d::strokes {

namespace cs = cornsweet;

const char* channel_name(Channel c) {
  switch (c) {
    case Channel::Luminance: return "luminance";
    case Channel::Grey: return "grey";
    case Channel::Rgb: return "rgb";
    case Channel::Chroma: return "chroma";
    case Channel::Saturation: return "saturation";
  }
  return "?";
}

std::optional<Channel> parse_channel(const std::string& s) {
  for (Channel c : {Channel::Luminance, Channel::Grey, Channel::Rgb, Channel::Chroma, Channel::Saturation})
    if (s == channel_name(c)) return c;
  if (s == "gray") return Channel::Grey;
  return std::nullopt;
}

namespace {

template <class F>
void pixels(std::size_t n, const F& f) {
  for_each_index(0, n, std::size_t{16384}, f);  // (core/parallel.h: the caller's arena)
}

bool in_gamut(const std::array<double, 3>& rgb) {
  constexpr double e = 1e-9;
  return rgb[0] >= -e && rgb[1] >= -e && rgb[2] >= -e && rgb[0] <= 1 + e && rgb[1] <= 1 + e && rgb[2] <= 1 + e;
}

void need_color(const photo::Photo& p, Channel c) {
  if (p.color_channels() != 3)
    throw InputError(p.source + ": the photo is grey: it has no " + channel_name(c) +
                     " to enhance; use --channel luminance (or grey)");
}

/// In `out` (of in's size), pixels [x0, x1) x [y0, y1) set to in's samples,
/// then f(i, d, samples of pixel i) run on every pixel i there whose D is d
/// != 0 (in parallel).
template <class F>
void where_changed_rect(const photo::Photo& in, const cs::Plane& D, const F& f, int x0, int y0, int x1, int y1,
                        photo::Photo& out) {
  const int C = in.channels;
  for_each_index(0, y1 - y0, 4, [&](int k) {
    const std::size_t row = std::size_t(y0 + k) * in.width;
    std::copy(in.samples.begin() + (row + x0) * C, in.samples.begin() + (row + x1) * C,
              out.samples.begin() + (row + x0) * C);
    for (std::size_t i = row + x0; i < row + x1; ++i)
      if (D.v[i] != 0) f(i, D.v[i], out.samples.data() + i * C);
  });
}

}  // namespace

double max_chroma(double L, double h) {
  if (L <= 0 || L >= 100) return 0;
  const double ca = std::cos(h), sa = std::sin(h);
  double lo = 0, hi = 200;
  for (int k = 0; k < 40 && hi - lo > 1e-4; ++k) {
    const double m = 0.5 * (lo + hi);
    (in_gamut(lab_to_linear({L, m * ca, m * sa})) ? lo : hi) = m;
  }
  return lo;
}

cs::Plane channel_plane(const photo::Photo& p, const cs::LinearImage& lin, Channel c) {
  switch (c) {
    case Channel::Luminance:
    case Channel::Grey:
    case Channel::Rgb: return lin.L;
    case Channel::Chroma: {
      need_color(p, c);
      cs::Plane a, b;
      cs::lab_opponents(lin, a, b);
      cs::Plane C(p.width, p.height);
      pixels(C.v.size(), [&](std::size_t i) { C.v[i] = std::hypot(a.v[i], b.v[i]); });
      return C;
    }
    case Channel::Saturation: {
      need_color(p, c);
      cs::Plane S(p.width, p.height);
      pixels(S.v.size(), [&](std::size_t i) {
        const float* s = p.samples.data() + i * p.channels;
        const float mx = std::max({s[0], s[1], s[2]}), mn = std::min({s[0], s[1], s[2]});
        S.v[i] = mx > 0 ? (mx - mn) / mx : 0.0f;
      });
      return S;
    }
  }
  return lin.L;
}

photo::Photo grey_photo(const photo::Photo& in, const cs::LinearImage& lin) {
  photo::Photo out = photo::make_photo(in.width, in.height, in.has_alpha() ? 2 : 1, in.bit_depth);
  out.meta = in.meta;
  out.meta.icc.clear();  // a grey picture in an RGB profile would be invalid
  out.format = in.format;
  out.source = in.source;
  const int C = in.channels, O = out.channels;
  pixels(in.pixel_count(), [&](std::size_t i) {
    out.samples[i * O] = in.color_channels() == 1 ? in.samples[i * C] : cs::srgb_encode(lin.Y.v[i] / 100.0f);
    if (in.has_alpha()) out.samples[i * O + 1] = in.samples[i * C + C - 1];
  });
  return out;
}

void apply_channel_rect(const photo::Photo& in, const cs::LinearImage& lin, const cs::Plane& D, Channel c,
                        const std::vector<Color3>* weights, int x0, int y0, int x1, int y1, photo::Photo& out) {
  if (D.width != in.width || D.height != in.height) throw ArgumentError("strokes: apply_channel: sizes differ");
  if (out.width != in.width || out.height != in.height || out.channels != in.channels ||
      out.samples.size() != in.samples.size())
    throw ArgumentError("strokes: apply_channel_rect: the output is not of the input's size");
  x0 = std::max(0, x0), y0 = std::max(0, y0), x1 = std::min(in.width, x1), y1 = std::min(in.height, y1);
  if (x1 <= x0 || y1 <= y0) return;
  switch (c) {
    case Channel::Luminance:
    case Channel::Grey: return cs::apply_log_gain_rect(in, lin, D, x0, y0, x1, y1, out);
    case Channel::Rgb:
      if (in.color_channels() != 3 || !weights) return cs::apply_log_gain_rect(in, lin, D, x0, y0, x1, y1, out);
      if (weights->size() != in.pixel_count()) throw ArgumentError("strokes: apply_channel: weights' size");
      return where_changed_rect(
          in, D,
          [&](std::size_t i, float d, float* s) {
            const float y = lin.Y.v[i];
            const float yo = std::max(0.0f, (1.0f + y) * std::exp(d * 2.302585093f) - 1.0f);
            const Color3& w = (*weights)[i];
            const float* rgb = lin.rgb.data() + i * 3;
            if (y > 1e-6f) {
              const float k = yo / y;
              for (int ch = 0; ch < 3; ++ch)
                if (w[ch] > 0)  // (a weight of 0 keeps the sample bit for bit)
                  s[ch] = cs::srgb_encode(std::min(1.0f, rgb[ch] * std::pow(k, std::min(w[ch], 1.0f))));
            } else {
              for (int ch = 0; ch < 3; ++ch)
                if (w[ch] > 0) s[ch] = cs::srgb_encode(std::min(w[ch], 1.0f) * yo / 100.0f);
            }
          },
          x0, y0, x1, y1, out);
    case Channel::Chroma:
      need_color(in, c);
      return where_changed_rect(
          in, D,
          [&](std::size_t i, float d, float* s) {
            const float* rgb = lin.rgb.data() + i * 3;
            const auto lab = linear_to_lab({rgb[0], rgb[1], rgb[2]});
            const double chroma = std::hypot(lab[1], lab[2]);
            if (chroma < 1e-6) return;  // grey: no hue to keep, nothing to scale
            const double h = std::atan2(lab[2], lab[1]);
            const double cmax = std::max(chroma, max_chroma(lab[0], h));
            const double cn = bounded_gain(chroma / cmax, std::pow(10.0, d)) * cmax;
            const auto o = lab_to_linear({lab[0], cn * std::cos(h), cn * std::sin(h)});
            for (int ch = 0; ch < 3; ++ch) s[ch] = cs::srgb_encode(static_cast<float>(std::clamp(o[ch], 0.0, 1.0)));
          },
          x0, y0, x1, y1, out);
    case Channel::Saturation:
      need_color(in, c);
      return where_changed_rect(
          in, D,
          [](std::size_t, float d, float* s) {
            const double mx = std::max({s[0], s[1], s[2]}), mn = std::min({s[0], s[1], s[2]});
            if (mx <= 0 || mx == mn) return;  // black or grey: no hue
            const double S = (mx - mn) / mx, So = bounded_gain(S, std::pow(10.0, d));
            const double f = So / S;
            for (int ch = 0; ch < 3; ++ch) s[ch] = static_cast<float>(std::clamp(mx - (mx - s[ch]) * f, 0.0, 1.0));
          },
          x0, y0, x1, y1, out);
  }
}

photo::Photo apply_channel(const photo::Photo& in, const cs::LinearImage& lin, const cs::Plane& D, Channel c,
                           const std::vector<Color3>* weights) {
  if (D.width != in.width || D.height != in.height) throw ArgumentError("strokes: apply_channel: sizes differ");
  if (c == Channel::Luminance || c == Channel::Grey || (c == Channel::Rgb && (in.color_channels() != 3 || !weights)))
    return cs::apply_log_gain(in, lin, D);
  photo::Photo out = in;
  apply_channel_rect(in, lin, D, c, weights, 0, 0, in.width, in.height, out);
  return out;
}

}  // namespace surf2d::strokes
