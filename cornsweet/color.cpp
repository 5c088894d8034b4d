#include "cornsweet/color.h"

#include <algorithm>
#include <cmath>

#include "core/color.h"
#include "core/errors.h"
#include "core/parallel.h"

namespace surf2d::cornsweet {
namespace {

constexpr int kEncodeSteps = 65536;

/// CIELAB's f (core/color.h) in float, for the tables.
float lab_f32(double t) { return static_cast<float>(lab_f(t)); }

/// Luminance Y in [0, 100] -> log10(1 + Y) and L*, by table with linear
/// interpolation (errors below 3e-5 in log10 units and 2e-3 in L*; the output
/// step computes its logarithm exactly).
constexpr int kLumaSteps = 8192;

struct Tables {
  std::vector<float> decode8, decode16, encode, log1p, lstar;
  Tables() : decode8(256), decode16(65536), encode(kEncodeSteps + 2), log1p(kLumaSteps + 2), lstar(kLumaSteps + 2) {
    for (int i = 0; i < 256; ++i) decode8[i] = static_cast<float>(srgb_to_linear(i / 255.0));
    for (int i = 0; i < 65536; ++i) decode16[i] = static_cast<float>(srgb_to_linear(i / 65535.0));
    for (int i = 0; i <= kEncodeSteps + 1; ++i)
      encode[i] = static_cast<float>(linear_to_srgb(std::min(1.0, double(i) / kEncodeSteps)));
    for (int i = 0; i <= kLumaSteps + 1; ++i) {
      const double y = 100.0 * std::min(1.0, double(i) / kLumaSteps);
      log1p[i] = static_cast<float>(std::log10(1.0 + y));
      lstar[i] = static_cast<float>(116.0 * lab_f32(y / 100.0) - 16.0);
    }
  }
  static float lerp(const std::vector<float>& t, float y) {
    const float x = std::clamp(y, 0.0f, 100.0f) * (kLumaSteps / 100.0f);
    const int i = static_cast<int>(x);
    const float f = x - i;
    return t[i] + f * (t[i + 1] - t[i]);
  }
};
const Tables& tables() {
  static const Tables t;
  return t;
}

}  // namespace

float srgb_decode(float v) {
  if (!(v > 0)) return 0;
  if (v >= 1) return 1;
  const float x = v * 65535.0f;
  const int i = static_cast<int>(x);
  const float f = x - i;
  const auto& t = tables().decode16;
  return i >= 65535 ? t[65535] : t[i] + f * (t[i + 1] - t[i]);
}

namespace {
// srgb_encode() with the table given (loops fetch it once, not per sample).
inline float encode_with(const float* t, float linear) {
  if (!(linear > 0)) return 0;
  if (linear >= 1) return 1;
  const float x = linear * kEncodeSteps;
  const int i = static_cast<int>(x);
  const float f = x - i;
  return t[i] + f * (t[i + 1] - t[i]);
}
}  // namespace

float srgb_encode(float linear) { return encode_with(tables().encode.data(), linear); }

LinearImage linearize(const photo::Photo& p, int threads) {
  if (p.width < 1 || p.height < 1 || p.samples.size() != p.pixel_count() * p.channels)
    throw ArgumentError("cornsweet: linearize: malformed photo");
  LinearImage L;
  L.width = p.width;
  L.height = p.height;
  L.grey = p.color_channels() == 1;
  const std::size_t n = p.pixel_count();
  L.rgb.resize(n * 3);
  L.Y = Plane(p.width, p.height);
  L.L = Plane(p.width, p.height);
  L.lstar = Plane(p.width, p.height);
  L.y_cap = Plane(p.width, p.height);
  L.y_floor = Plane(p.width, p.height);
  const auto& T = tables();
  const int C = p.channels, colors = p.color_channels();
  const int maxcode = p.bit_depth == 16 ? 65535 : 255;
  const std::vector<float>& lut = p.bit_depth == 16 ? T.decode16 : T.decode8;
  // a channel may rise to the linear value of (top code - 0.6) without being
  // written as the top code, and fall to that of 0.6 without becoming 0
  // (0.1 code of margin for rounding and the encoding table)
  const float top = static_cast<float>(srgb_to_linear((maxcode - 0.6) / maxcode));
  const float bottom = static_cast<float>(srgb_to_linear(0.6 / maxcode));
  for_range(threads, n, std::size_t{16384}, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i != e; ++i) {
      const float* s = p.samples.data() + i * C;
      float rgb[3];
      for (int c = 0; c < 3; ++c) {
        const float v = s[colors == 1 ? 0 : c];
        const int code = static_cast<int>(std::lrint(std::clamp(v, 0.0f, 1.0f) * maxcode));
        rgb[c] = lut[code];
      }
      std::copy(rgb, rgb + 3, L.rgb.data() + i * 3);
      const float y = static_cast<float>(100.0 * (kLumaR * rgb[0] + kLumaG * rgb[1] + kLumaB * rgb[2]));
      L.Y.v[i] = y;
      L.L.v[i] = Tables::lerp(T.log1p, y);
      L.lstar.v[i] = Tables::lerp(T.lstar, y);
      const float mx = std::max({rgb[0], rgb[1], rgb[2]});
      // the gain k with k * max(R, G, B) = top; a black pixel may become any grey
      L.y_cap.v[i] = mx > 0 ? y * std::max(1.0f, top / mx) : 100.0f * top;
      float kmin = 0;  // smallest gain keeping every non-zero channel above code 0
      for (int c = 0; c < 3; ++c)
        if (rgb[c] > 0) kmin = std::max(kmin, bottom / rgb[c]);
      L.y_floor.v[i] = y * std::min(1.0f, kmin);
    }
  });
  const auto [lo, hi] = std::minmax_element(L.Y.v.begin(), L.Y.v.end());
  L.y_min = *lo;
  L.y_max = *hi;
  return L;
}

void lab_opponents(const LinearImage& im, Plane& a, Plane& b, int threads) {
  a = Plane(im.width, im.height);
  b = Plane(im.width, im.height);
  // f(t) of CIELAB for t in [0, 1.2], by table
  constexpr int kSteps = 4096;
  static const std::vector<float> f = [] {
    std::vector<float> t(kSteps + 2);
    for (int i = 0; i <= kSteps + 1; ++i) t[i] = lab_f32(1.2 * std::min(1.0, double(i) / kSteps));
    return t;
  }();
  auto F = [&](float t) {
    const float x = std::clamp(t, 0.0f, 1.2f) * (kSteps / 1.2f);
    const int i = static_cast<int>(x);
    return f[i] + (x - i) * (f[i + 1] - f[i]);
  };
  // sRGB (D65) -> XYZ, divided by the white point (core/color_constants.h), in float
  using color::kLinearToXyz, color::kWhite;
  auto f32 = [](double v) { return static_cast<float>(v); };
  const float Xr = f32(kLinearToXyz.m[0][0]) / f32(kWhite[0]), Xg = f32(kLinearToXyz.m[0][1]) / f32(kWhite[0]),
              Xb = f32(kLinearToXyz.m[0][2]) / f32(kWhite[0]);
  const float Zr = f32(kLinearToXyz.m[2][0]) / f32(kWhite[2]), Zg = f32(kLinearToXyz.m[2][1]) / f32(kWhite[2]),
              Zb = f32(kLinearToXyz.m[2][2]) / f32(kWhite[2]);
  for_range(threads, a.v.size(), std::size_t{16384}, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) {
      const float* c = im.rgb.data() + 3 * i;
      const float fx = F(Xr * c[0] + Xg * c[1] + Xb * c[2]);
      const float fy = F(im.Y.v[i] / 100.0f);
      const float fz = F(Zr * c[0] + Zg * c[1] + Zb * c[2]);
      a.v[i] = 500.0f * (fx - fy);
      b.v[i] = 200.0f * (fy - fz);
    }
  });
}

namespace {

// Y_o = 10^(D + log10(1 + Y)) - 1 = (1 + Y) 10^D - 1 at pixel i, into s
// (`enc`: the encoding table, tables().encode).
inline void log_gain_pixel(const LinearImage& lin, std::size_t i, float d, int colors, float* s, const float* enc) {
  const float y = lin.Y.v[i];
  const float yo = std::max(0.0f, (1.0f + y) * std::exp(d * 2.302585093f) - 1.0f);
  const float* rgb = lin.rgb.data() + i * 3;
  if (y > 1e-6f) {
    const float k = yo / y;
    for (int c = 0; c < colors; ++c) s[c] = encode_with(enc, k * rgb[colors == 1 ? 0 : c]);
  } else {
    const float g = encode_with(enc, yo / 100.0f);
    for (int c = 0; c < colors; ++c) s[c] = g;
  }
}

}  // namespace

void apply_log_gain_in_place(photo::Photo& out, const LinearImage& lin, const Plane& D, int threads) {
  if (D.width != out.width || D.height != out.height || lin.width != out.width || lin.height != out.height ||
      out.samples.size() != out.pixel_count() * out.channels)
    throw ArgumentError("cornsweet: apply_log_gain: sizes differ");
  const std::size_t n = out.pixel_count();
  const int C = out.channels, colors = out.color_channels();
  const float* enc = tables().encode.data();
  for_range(threads, n, std::size_t{16384}, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i != e; ++i) {
      const float d = D.v[i];
      if (d == 0) continue;
      log_gain_pixel(lin, i, d, colors, out.samples.data() + i * C, enc);
    }
  });
}

photo::Photo apply_log_gain(const photo::Photo& in, const LinearImage& lin, const Plane& D, int threads) {
  if (D.width != in.width || D.height != in.height || lin.width != in.width || lin.height != in.height)
    throw ArgumentError("cornsweet: apply_log_gain: sizes differ");
  photo::Photo out = in;
  apply_log_gain_in_place(out, lin, D, threads);
  return out;
}

void apply_log_gain_rect(const photo::Photo& in, const LinearImage& lin, const Plane& D, int x0, int y0, int x1,
                         int y1, photo::Photo& out, int threads) {
  if (D.width != in.width || D.height != in.height || lin.width != in.width || lin.height != in.height ||
      out.width != in.width || out.height != in.height || out.channels != in.channels ||
      out.samples.size() != in.samples.size())
    throw ArgumentError("cornsweet: apply_log_gain_rect: sizes differ");
  x0 = std::max(0, x0), y0 = std::max(0, y0), x1 = std::min(in.width, x1), y1 = std::min(in.height, y1);
  if (x1 <= x0 || y1 <= y0) return;
  const int C = in.channels, colors = in.color_channels();
  const float* enc = tables().encode.data();
  for_each_index(threads, y1 - y0, 4, [&](int k) {
    const std::size_t row = std::size_t(y0 + k) * in.width;
    std::copy(in.samples.begin() + (row + x0) * C, in.samples.begin() + (row + x1) * C,
              out.samples.begin() + (row + x0) * C);
    for (std::size_t i = row + x0; i < row + x1; ++i) {
      const float d = D.v[i];
      if (d == 0) continue;
      log_gain_pixel(lin, i, d, colors, out.samples.data() + i * C, enc);
    }
  });
}

}  // namespace surf2d::cornsweet
