#include "cornsweet/baselines.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cornsweet/smooth.h"
#include "core/errors.h"

namespace surf2d::cornsweet {
namespace {

cv::Mat view(const Plane& p) { return cv::Mat(p.height, p.width, CV_32F, const_cast<float*>(p.v.data())); }

Plane to_plane(const cv::Mat& m) {
  Plane p(m.cols, m.rows);
  cv::Mat dst(p.height, p.width, CV_32F, p.v.data());
  m.convertTo(dst, CV_32F);
  return p;
}

void check_plane(const Plane& L, const char* what) {
  if (L.empty()) throw ArgumentError(std::string("cornsweet: ") + what + ": empty image");
}

/// Exact separable Gaussian (reflect-101 border) up to sigma 20; beyond, the
/// blur of an area-downsampled copy, upsampled bilinearly (the blurred image
/// is smooth at that scale).
cv::Mat gaussian(const cv::Mat& src, double sigma) {
  cv::Mat out;
  if (sigma <= 20) {
    const int k = 2 * static_cast<int>(std::ceil(3 * sigma)) + 1;
    cv::GaussianBlur(src, out, cv::Size(k, k), sigma, sigma, cv::BORDER_REFLECT_101);
    return out;
  }
  const int f = static_cast<int>(std::floor(sigma / 8));
  cv::Mat small, blurred;
  cv::resize(src, small, cv::Size(std::max(1, src.cols / f), std::max(1, src.rows / f)), 0, 0, cv::INTER_AREA);
  const double s = std::sqrt(std::max(1.0, sigma * sigma / (double(f) * f) - (1.0 - 1.0 / (double(f) * f)) / 12.0));
  const int k = 2 * static_cast<int>(std::ceil(3 * s)) + 1;
  cv::GaussianBlur(small, blurred, cv::Size(k, k), s, s, cv::BORDER_REFLECT_101);
  cv::resize(blurred, out, src.size(), 0, 0, cv::INTER_LINEAR);
  return out;
}

void check_sigma_lambda(double sigma, double lambda) {
  if (!(sigma > 0) || !std::isfinite(sigma)) throw ArgumentError("cornsweet: the Gaussian sigma must be finite and > 0");
  if (!(lambda >= 0) || !std::isfinite(lambda)) throw ArgumentError("cornsweet: lambda must be finite and >= 0");
}

}  // namespace

Plane unsharp_mask(const Plane& L, double sigma, double lambda) {
  check_plane(L, "unsharp mask");
  check_sigma_lambda(sigma, lambda);
  const cv::Mat l = view(L);
  return to_plane(lambda * (l - gaussian(l, sigma)));
}

Plane trentacoste_base(const Plane& L, const Plane& lstar, const TrentacosteOptions& o) {
  check_plane(L, "Trentacoste");
  if (lstar.width != L.width || lstar.height != L.height) throw ArgumentError("cornsweet: Trentacoste: L* size differs");
  std::vector<float> guide(lstar.v.size()), out;
  for (std::size_t i = 0; i < guide.size(); ++i) guide[i] = 2.55f * lstar.v[i];
  fast_global_smoother(guide, 1, L.v, 1, out, L.width, L.height, o.smooth_lambda, o.smooth_sigma * 2.55);
  Plane C(L.width, L.height);
  C.v = std::move(out);
  return C;
}

Plane trentacoste(const Plane& L, const Plane& lstar, double sigma, double lambda, const TrentacosteOptions& o) {
  check_sigma_lambda(sigma, lambda);
  const Plane C = trentacoste_base(L, lstar, o);
  const cv::Mat c = view(C);
  return to_plane(lambda * (c - gaussian(c, sigma)));
}

namespace {

int pyramid_levels(int w, int h, int wanted) {
  int n = 1;
  while ((std::min(w, h) >> n) >= 2 && n < 24) ++n;  // the coarsest level is at least 2 pixels
  return wanted > 0 ? std::min(wanted, n) : n;
}

std::vector<cv::Mat> gauss_pyramid(const cv::Mat& img, int n) {
  std::vector<cv::Mat> g(n);
  g[0] = img;
  for (int l = 1; l < n; ++l) cv::pyrDown(g[l - 1], g[l]);
  return g;
}

/// Laplacian pyramid level l of img (l < n-1), from its Gaussian pyramid.
cv::Mat laplacian_level(const std::vector<cv::Mat>& g, int l) {
  cv::Mat up;
  cv::pyrUp(g[l + 1], up, g[l].size());
  return g[l] - up;
}

cv::Mat collapse(const std::vector<cv::Mat>& lap) {
  cv::Mat img = lap.back().clone();
  for (int l = static_cast<int>(lap.size()) - 2; l >= 0; --l) {
    cv::Mat up;
    cv::pyrUp(img, up, lap[l].size());
    img = up + lap[l];
  }
  return img;
}

/// r_g(i) = i + lambda (i - g) exp(-(i - g)^2 / (2 sigma_r^2)).
void remap(const cv::Mat& src, cv::Mat& dst, double g, double lambda, double sigma_r) {
  dst.create(src.size(), CV_32F);
  const float k = static_cast<float>(-0.5 / (sigma_r * sigma_r));
  for (int y = 0; y < src.rows; ++y) {
    const float* s = src.ptr<float>(y);
    float* d = dst.ptr<float>(y);
    for (int x = 0; x < src.cols; ++x) {
      const float t = s[x] - static_cast<float>(g);
      d[x] = s[x] + static_cast<float>(lambda) * t * std::exp(k * t * t);
    }
  }
}

void check_ll(const Plane& L, double lambda, const LocalLaplacianOptions& o) {
  check_plane(L, "local Laplacian");
  if (!(lambda >= 0) || !std::isfinite(lambda)) throw ArgumentError("cornsweet: lambda must be finite and >= 0");
  if (!(o.sigma_r > 0)) throw ArgumentError("cornsweet: local Laplacian sigma_r must be > 0");
  if (o.samples < 2) throw ArgumentError("cornsweet: local Laplacian needs at least 2 samples");
}

}  // namespace

Plane local_laplacian(const Plane& L, double lambda, const LocalLaplacianOptions& o) {
  check_ll(L, lambda, o);
  const cv::Mat img = view(L).clone();
  const int n = pyramid_levels(img.cols, img.rows, o.levels);
  const std::vector<cv::Mat> g = gauss_pyramid(img, n);
  double lo = 0, hi = 0;
  cv::minMaxLoc(img, &lo, &hi);
  std::vector<cv::Mat> out(n);
  for (int l = 0; l + 1 < n; ++l) out[l] = cv::Mat::zeros(g[l].size(), CV_32F);
  out[n - 1] = g[n - 1].clone();
  if (hi - lo < 1e-9 || n < 2) return to_plane(img - img);
  const int K = o.samples;
  const double step = (hi - lo) / (K - 1);
  cv::Mat remapped;
  for (int j = 0; j < K; ++j) {
    const double gamma = lo + j * step;
    remap(img, remapped, gamma, lambda, o.sigma_r);
    const std::vector<cv::Mat> gr = gauss_pyramid(remapped, n);
    for (int l = 0; l + 1 < n; ++l) {
      const cv::Mat lap = laplacian_level(gr, l);
      // hat weight of this sample at each coefficient's g
      for (int y = 0; y < lap.rows; ++y) {
        const float* gv = g[l].ptr<float>(y);
        const float* lv = lap.ptr<float>(y);
        float* ov = out[l].ptr<float>(y);
        for (int x = 0; x < lap.cols; ++x) {
          const double w = 1.0 - std::abs(gv[x] - gamma) / step;
          if (w > 0) ov[x] += static_cast<float>(w) * lv[x];
        }
      }
    }
  }
  return to_plane(collapse(out) - img);
}

Plane local_laplacian_reference(const Plane& L, double lambda, const LocalLaplacianOptions& o) {
  check_ll(L, lambda, o);
  const cv::Mat img = view(L).clone();
  const int n = pyramid_levels(img.cols, img.rows, o.levels);
  const std::vector<cv::Mat> g = gauss_pyramid(img, n);
  std::vector<cv::Mat> out(n);
  out[n - 1] = g[n - 1].clone();
  cv::Mat remapped;
  for (int l = 0; l + 1 < n; ++l) {
    out[l] = cv::Mat::zeros(g[l].size(), CV_32F);
    for (int y = 0; y < g[l].rows; ++y)
      for (int x = 0; x < g[l].cols; ++x) {
        remap(img, remapped, g[l].at<float>(y, x), lambda, o.sigma_r);
        const std::vector<cv::Mat> gr = gauss_pyramid(remapped, l + 2);
        out[l].at<float>(y, x) = laplacian_level(gr, l).at<float>(y, x);
      }
  }
  return to_plane(collapse(out) - img);
}

}  // namespace surf2d::cornsweet
