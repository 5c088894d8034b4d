#include "cornsweet/smooth.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "core/parallel.h"

namespace surf2d::cornsweet {
namespace {

/// Solves (I + lambda L_w) u = f in place for `lines` independent lines of n
/// samples with C channels, laid out as f[(i * lines + k) * C + c] (sample i
/// of line k); w[i * lines + k] joins samples i and i + 1 of line k. The
/// lines run side by side (independent recurrences: the compiler overlaps
/// them). Thomas algorithm: a_i = -lambda w_{i-1}, b_i = 1 + lambda (w_{i-1} +
/// w_i), c_i = -lambda w_i.
void solve_lines(float* f, int n, int lines, int C, const float* w, float lambda, std::vector<float>& cp) {
  if (n < 2) return;
  cp.resize(std::size_t(n) * lines);
  for (int k = 0; k < lines; ++k) {
    const float inv = 1 / (1 + lambda * w[k]);
    cp[k] = -lambda * w[k] * inv;
    for (int c = 0; c < C; ++c) f[k * C + c] *= inv;
  }
  for (int i = 1; i < n; ++i) {
    const float* wp = w + std::size_t(i - 1) * lines;
    const float* wi = w + std::size_t(i) * lines;
    const float* cpp = cp.data() + std::size_t(i - 1) * lines;
    float* cpi = cp.data() + std::size_t(i) * lines;
    float* fi = f + std::size_t(i) * lines * C;
    const float* fp = f + std::size_t(i - 1) * lines * C;
    const bool last = i + 1 == n;
    for (int k = 0; k < lines; ++k) {
      const float a = -lambda * wp[k];
      const float wn = last ? 0.0f : wi[k];
      const float inv = 1 / (1 + lambda * (wp[k] + wn) - a * cpp[k]);
      cpi[k] = -lambda * wn * inv;
      for (int c = 0; c < C; ++c) fi[k * C + c] = (fi[k * C + c] - a * fp[k * C + c]) * inv;
    }
  }
  for (int i = n - 2; i >= 0; --i) {
    float* fi = f + std::size_t(i) * lines * C;
    const float* fn = f + std::size_t(i + 1) * lines * C;
    const float* cpi = cp.data() + std::size_t(i) * lines;
    for (int k = 0; k < lines; ++k)
      for (int c = 0; c < C; ++c) fi[k * C + c] -= cpi[k] * fn[k * C + c];
  }
}

/// Each thread's line buffers, kept between blocks and calls: a fresh
/// vector per block of lines (hundreds of KB, zeroed, often from mmap) cost
/// more than the solves.
struct Scratch {
  std::vector<float> buf, w, cp;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

void fast_global_smoother(const std::vector<float>& guide, int gc, const std::vector<float>& src, int sc,
                          std::vector<float>& dst, int W, int H, double lambda, double sigma, int iterations,
                          int threads) {
  if (W < 1 || H < 1) throw ArgumentError("cornsweet: fast_global_smoother: empty image");
  if (gc < 1 || sc < 1 || guide.size() != std::size_t(W) * H * gc || src.size() != std::size_t(W) * H * sc)
    throw ArgumentError("cornsweet: fast_global_smoother: guide / source sizes do not match the image");
  if (!(lambda >= 0) || !(sigma > 0) || iterations < 1)
    throw ArgumentError("cornsweet: fast_global_smoother: needs lambda >= 0, sigma > 0, iterations >= 1");
  if (&dst != &src) dst = src;
  if (lambda == 0) return;
  // neighbour weights, horizontal (W - 1 per row) and vertical (H - 1 per column)
  std::vector<float> wh(std::size_t(W) * H, 0.0f), wv(std::size_t(W) * H, 0.0f);
  const float inv_sigma = static_cast<float>(1 / sigma);
  auto weight = [&](std::size_t p, std::size_t q) {
    float d2 = 0;
    for (int c = 0; c < gc; ++c) {
      const float d = guide[p * gc + c] - guide[q * gc + c];
      d2 += d * d;
    }
    return std::exp(-std::sqrt(d2) * inv_sigma);
  };
  for_each_index(threads, H, 8, [&](int y) {
    for (int x = 0; x + 1 < W; ++x) wh[std::size_t(y) * W + x] = weight(std::size_t(y) * W + x, std::size_t(y) * W + x + 1);
    for (int x = 0; x < W && y + 1 < H; ++x) wv[std::size_t(y) * W + x] = weight(std::size_t(y) * W + x, std::size_t(y + 1) * W + x);
  });
  constexpr int kBlock = 16;  // lines solved side by side
  const int C = sc;
  for (int t = 1; t <= iterations; ++t) {
    const float lt = static_cast<float>(lambda * std::pow(0.25, t - 1));
    // rows, kBlock at a time, transposed into [x][row][c]
    for_each_index(threads, (H + kBlock - 1) / kBlock, 8, [&](int blk) {
      const int y0 = blk * kBlock, bh = std::min(H, y0 + kBlock) - y0;
      Scratch& sc = scratch();
      std::vector<float>&buf = sc.buf, &w = sc.w, &cp = sc.cp;
      buf.resize(std::size_t(W) * bh * C);  // (every element is written before it is read)
      w.resize(std::size_t(W) * bh);
      for (int k = 0; k < bh; ++k) {
        const float* row = dst.data() + std::size_t(y0 + k) * W * C;
        const float* wr = wh.data() + std::size_t(y0 + k) * W;
        for (int x = 0; x < W; ++x) {
          for (int c = 0; c < C; ++c) buf[(std::size_t(x) * bh + k) * C + c] = row[x * C + c];
          w[std::size_t(x) * bh + k] = wr[x];
        }
      }
      solve_lines(buf.data(), W, bh, C, w.data(), lt, cp);
      for (int k = 0; k < bh; ++k) {
        float* row = dst.data() + std::size_t(y0 + k) * W * C;
        for (int x = 0; x < W; ++x)
          for (int c = 0; c < C; ++c) row[x * C + c] = buf[(std::size_t(x) * bh + k) * C + c];
      }
    });
    // columns, kBlock at a time: a block of rows is already [y][column][c]
    for_each_index(threads, (W + kBlock - 1) / kBlock, 8, [&](int blk) {
      const int x0 = blk * kBlock, bw = std::min(W, x0 + kBlock) - x0;
      Scratch& sc = scratch();
      std::vector<float>&buf = sc.buf, &w = sc.w, &cp = sc.cp;
      buf.resize(std::size_t(H) * bw * C);
      w.resize(std::size_t(H) * bw);
      for (int y = 0; y < H; ++y) {
        std::copy(dst.begin() + (std::size_t(y) * W + x0) * C, dst.begin() + (std::size_t(y) * W + x0 + bw) * C,
                  buf.begin() + std::size_t(y) * bw * C);
        std::copy(wv.begin() + std::size_t(y) * W + x0, wv.begin() + std::size_t(y) * W + x0 + bw,
                  w.begin() + std::size_t(y) * bw);
      }
      solve_lines(buf.data(), H, bw, C, w.data(), lt, cp);
      for (int y = 0; y < H; ++y)
        std::copy(buf.begin() + std::size_t(y) * bw * C, buf.begin() + std::size_t(y + 1) * bw * C,
                  dst.begin() + (std::size_t(y) * W + x0) * C);
    });
  }
}

}  // namespace surf2d::cornsweet
