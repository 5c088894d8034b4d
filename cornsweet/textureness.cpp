#include "cornsweet/textureness.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "core/parallel.h"

namespace surf2d::cornsweet {
namespace {

void check(const Plane& guide, const Plane& src, double sigma_s, double sigma_r) {
  if (guide.width != src.width || guide.height != src.height || guide.empty())
    throw ArgumentError("cornsweet: cross_bilateral: guide and source must have the same, non-zero size");
  if (!(sigma_s > 0) || !(sigma_r > 0)) throw ArgumentError("cornsweet: cross_bilateral: sigmas must be > 0");
}

}  // namespace

Plane cross_bilateral(const Plane& guide, const Plane& src, double sigma_s, double sigma_r, int threads) {
  check(guide, src, sigma_s, sigma_r);
  const int W = guide.width, H = guide.height;
  const auto [gmin_it, gmax_it] = std::minmax_element(guide.v.begin(), guide.v.end());
  const double gmin = *gmin_it, gmax = *gmax_it;
  // grid: cell (gx, gy, gz) at x = (gx - 2) * sigma_s, ..., with a 2-cell margin for the blur
  const int GX = static_cast<int>(std::ceil(W / sigma_s)) + 5;
  const int GY = static_cast<int>(std::ceil(H / sigma_s)) + 5;
  const int GZ = static_cast<int>(std::ceil((gmax - gmin) / sigma_r)) + 5;
  const std::size_t cells = std::size_t(GX) * GY * GZ;
  std::vector<float> num(cells, 0.0f), den(cells, 0.0f);
  auto cell = [&](int x, int y, int z) { return (std::size_t(z) * GY + y) * GX + x; };
  auto coords = [&](int x, int y, float g, float& fx, float& fy, float& fz) {
    fx = static_cast<float>((x + 0.5) / sigma_s + 2);
    fy = static_cast<float>((y + 0.5) / sigma_s + 2);
    fz = static_cast<float>((g - gmin) / sigma_r + 2);
  };
  // splat, in bands of 8 grid rows (8 sigma_s image rows): a pixel of band b
  // touches grid rows of band b and the first of band b + 1 only, so the even
  // bands and then the odd ones run in parallel without sharing a cell
  auto splat_rows = [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < W; ++x) {
        float fx, fy, fz;
        coords(x, y, guide.at(x, y), fx, fy, fz);
        const int ix = static_cast<int>(fx), iy = static_cast<int>(fy), iz = static_cast<int>(fz);
        const float ax = fx - ix, ay = fy - iy, az = fz - iz;
        const float v = src.at(x, y);
        for (int c = 0; c < 8; ++c) {
          const int dx = c & 1, dy = (c >> 1) & 1, dz = c >> 2;
          const float w = (dx ? ax : 1 - ax) * (dy ? ay : 1 - ay) * (dz ? az : 1 - az);
          const std::size_t k = cell(ix + dx, iy + dy, iz + dz);
          num[k] += w * v;
          den[k] += w;
        }
      }
  };
  const int band_rows = std::max(1, static_cast<int>(std::floor(8 * sigma_s)));
  const int bands = (H + band_rows - 1) / band_rows;
  for (int parity = 0; parity < 2; ++parity)
    for_each_index(threads, (bands + 1 - parity) / 2, 8, [&](int k) {
      const int b = 2 * k + parity;
      splat_rows(b * band_rows, std::min(H, (b + 1) * band_rows));
    });
  // [1 4 6 4 1] / 16 along each axis
  auto blur = [&](std::vector<float>& g, int axis) {
    std::vector<float> out(g.size(), 0.0f);
    const int len = axis == 0 ? GX : axis == 1 ? GY : GZ;
    const std::size_t stride = axis == 0 ? 1 : axis == 1 ? std::size_t(GX) : std::size_t(GX) * GY;
    const int lines_a = axis == 0 ? GY : GX, lines_b = axis == 2 ? GY : GZ;
    for_each_index(threads, lines_b, 8, [&](int b) {
      for (int a = 0; a < lines_a; ++a) {
        const std::size_t base = axis == 0 ? cell(0, a, b) : axis == 1 ? cell(a, 0, b) : cell(a, b, 0);
        for (int i = 0; i < len; ++i) {
          float s = 6 * g[base + i * stride];
          if (i >= 1) s += 4 * g[base + (i - 1) * stride];
          if (i >= 2) s += g[base + (i - 2) * stride];
          if (i + 1 < len) s += 4 * g[base + (i + 1) * stride];
          if (i + 2 < len) s += g[base + (i + 2) * stride];
          out[base + i * stride] = s / 16;
        }
      }
    });
    g.swap(out);
  };
  for (int axis = 0; axis < 3; ++axis) {
    blur(num, axis);
    blur(den, axis);
  }
  Plane out(W, H);
  for_each_index(threads, H, 8, [&](int y) {
    for (int x = 0; x < W; ++x) {
      float fx, fy, fz;
      coords(x, y, guide.at(x, y), fx, fy, fz);
      const int ix = static_cast<int>(fx), iy = static_cast<int>(fy), iz = static_cast<int>(fz);
      const float ax = fx - ix, ay = fy - iy, az = fz - iz;
      float n = 0, d = 0;
      for (int c = 0; c < 8; ++c) {
        const int dx = c & 1, dy = (c >> 1) & 1, dz = c >> 2;
        const float w = (dx ? ax : 1 - ax) * (dy ? ay : 1 - ay) * (dz ? az : 1 - az);
        const std::size_t k = cell(ix + dx, iy + dy, iz + dz);
        n += w * num[k];
        d += w * den[k];
      }
      out.at(x, y) = d > 0 ? n / d : src.at(x, y);
    }
  });
  return out;
}

Plane cross_bilateral_exact(const Plane& guide, const Plane& src, double sigma_s, double sigma_r) {
  check(guide, src, sigma_s, sigma_r);
  const int W = guide.width, H = guide.height, r = static_cast<int>(std::ceil(3 * sigma_s));
  Plane out(W, H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      double n = 0, d = 0;
      const double gp = guide.at(x, y);
      for (int qy = std::max(0, y - r); qy <= std::min(H - 1, y + r); ++qy)
        for (int qx = std::max(0, x - r); qx <= std::min(W - 1, x + r); ++qx) {
          const double ds = double(qx - x) * (qx - x) + double(qy - y) * (qy - y);
          const double dr = gp - guide.at(qx, qy);
          const double w = std::exp(-ds / (2 * sigma_s * sigma_s) - dr * dr / (2 * sigma_r * sigma_r));
          n += w * src.at(qx, qy);
          d += w;
        }
      out.at(x, y) = static_cast<float>(n / d);
    }
  return out;
}

Plane textureness_raw(const Plane& L, const TextureOptions& o, int threads) {
  if (L.empty()) throw ArgumentError("cornsweet: textureness: empty image");
  const int W = L.width, H = L.height;
  Plane lap(W, H);  // |4-neighbour Laplacian| (replicated border)
  for_each_index(threads, H, 8, [&](int y) {
    for (int x = 0; x < W; ++x) {
      const float c = L.at(x, y);
      const float l = L.at(std::max(0, x - 1), y), r = L.at(std::min(W - 1, x + 1), y);
      const float u = L.at(x, std::max(0, y - 1)), d = L.at(x, std::min(H - 1, y + 1));
      lap.at(x, y) = std::abs(l + r + u + d - 4 * c);
    }
  });
  return cross_bilateral(L, lap, o.sigma_s, o.sigma_r, threads);
}

TextureScale texture_scale(const Plane& t, const TextureOptions& o) {
  if (t.empty()) throw ArgumentError("cornsweet: textureness: empty image");
  // quantiles from a histogram (4096 bins over the range): nth_element on a
  // copy of every pixel costs more than the filter
  const auto [mn_it, mx_it] = std::minmax_element(t.v.begin(), t.v.end());
  const float mn = *mn_it, mx = *mx_it;
  constexpr int kBins = 4096;
  std::vector<std::size_t> hist(kBins, 0);
  const float scale = mx > mn ? (kBins - 1) / (mx - mn) : 0.0f;
  for (float v : t.v) ++hist[static_cast<std::size_t>((v - mn) * scale)];
  auto quantile = [&](double q) {
    const std::size_t want = static_cast<std::size_t>(q * (t.v.size() - 1));
    std::size_t acc = 0;
    for (int b = 0; b < kBins; ++b) {
      acc += hist[b];
      if (acc > want) return mn + (b + 0.5f) / std::max(scale, 1e-30f);
    }
    return mx;
  };
  const float lo = mx > mn ? quantile(o.quantile_low) : mn, hi = mx > mn ? quantile(o.quantile_high) : mx;
  return {lo, hi > lo ? hi - lo : 1.0f};
}

void scale_textureness(Plane& t, const TextureScale& s, const TextureOptions& o, int threads) {
  const float a = static_cast<float>(o.low), b = static_cast<float>(o.high - o.low);
  for_each_index(threads, t.height, 8, [&](int y) {
    float* row = t.v.data() + std::size_t(y) * t.width;
    for (int x = 0; x < t.width; ++x) row[x] = a + b * std::clamp((row[x] - s.low) / s.span, 0.0f, 1.0f);
  });
}

Plane textureness(const Plane& L, const TextureOptions& o, int threads) {
  if (L.empty()) throw ArgumentError("cornsweet: textureness: empty image");
  if (!(o.high >= o.low)) throw ArgumentError("cornsweet: textureness: high must be >= low");
  Plane t = textureness_raw(L, o, threads);
  scale_textureness(t, texture_scale(t, o), o, threads);
  return t;
}

}  // namespace surf2d::cornsweet
