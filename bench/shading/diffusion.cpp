#include "diffusion.h"

#include <Eigen/Sparse>

#include <algorithm>
#include <cmath>

#include "core/parallel.h"

namespace surf2d::bench {
namespace {

/// One level: x (3 channels), right-hand side b, fixed mask, degree d.
struct Level {
  int w = 0, h = 0;
  std::vector<float> x, b;
  std::vector<std::uint8_t> fixed;
  std::vector<std::uint8_t> degree;
};

template <class F>
void rows(int threads, int h, const F& f) {
  for_each_index(h < 64 ? 1 : threads, h, 1, f);  // (core/parallel.h)
}

void compute_degree(Level& L) {
  L.degree.assign(static_cast<size_t>(L.w) * L.h, 0);
  for (int r = 0; r < L.h; ++r)
    for (int c = 0; c < L.w; ++c)
      L.degree[static_cast<size_t>(r) * L.w + c] = (c > 0) + (c + 1 < L.w) + (r > 0) + (r + 1 < L.h);
}

/// Red-black Gauss-Seidel: d_i x_i - sum x_j = b_i on free pixels.
void smooth(Level& L, int sweeps, int threads) {
  const int w = L.w, h = L.h;
  for (int s = 0; s < sweeps; ++s)
    for (int color = 0; color < 2; ++color)
      rows(threads, h, [&](int r) {
        for (int c = (r + color) & 1; c < w; c += 2) {
          const size_t i = static_cast<size_t>(r) * w + c;
          if (L.fixed[i]) continue;
          float sum[3] = {L.b[i * 3], L.b[i * 3 + 1], L.b[i * 3 + 2]};
          auto add = [&](size_t j) {
            for (int k = 0; k < 3; ++k) sum[k] += L.x[j * 3 + k];
          };
          if (c > 0) add(i - 1);
          if (c + 1 < w) add(i + 1);
          if (r > 0) add(i - w);
          if (r + 1 < h) add(i + w);
          const float inv = 1.0f / L.degree[i];
          for (int k = 0; k < 3; ++k) L.x[i * 3 + k] = sum[k] * inv;
        }
      });
}

/// res = b - A x on free pixels (0 on fixed ones); returns the squared norm.
double residual(const Level& L, std::vector<float>& res, int threads) {
  const int w = L.w, h = L.h;
  res.assign(L.x.size(), 0.0f);
  std::vector<double> row_sum(h, 0.0);
  rows(threads, h, [&](int r) {
    double acc = 0;
    for (int c = 0; c < w; ++c) {
      const size_t i = static_cast<size_t>(r) * w + c;
      if (L.fixed[i]) continue;
      for (int k = 0; k < 3; ++k) {
        float s = L.b[i * 3 + k] - L.degree[i] * L.x[i * 3 + k];
        if (c > 0) s += L.x[(i - 1) * 3 + k];
        if (c + 1 < w) s += L.x[(i + 1) * 3 + k];
        if (r > 0) s += L.x[(i - w) * 3 + k];
        if (r + 1 < h) s += L.x[(i + w) * 3 + k];
        res[i * 3 + k] = s;
        acc += static_cast<double>(s) * s;
      }
    }
    row_sum[r] = acc;
  });
  double total = 0;
  for (double v : row_sum) total += v;
  return total;
}

/// The coarse values at the centre of fine cell (r, c), bilinear: out[3].
void bilinear(const Level& C, int r, int c, float* out) {
  const double cy = std::clamp((r + 0.5) / 2 - 0.5, 0.0, C.h - 1.0);
  const int y0 = static_cast<int>(cy), y1 = std::min(y0 + 1, C.h - 1);
  const float fy = static_cast<float>(cy - y0);
  const double cx = std::clamp((c + 0.5) / 2 - 0.5, 0.0, C.w - 1.0);
  const int x0 = static_cast<int>(cx), x1 = std::min(x0 + 1, C.w - 1);
  const float fx = static_cast<float>(cx - x0);
  for (int k = 0; k < 3; ++k) {
    const float a = C.x[(static_cast<size_t>(y0) * C.w + x0) * 3 + k], b = C.x[(static_cast<size_t>(y0) * C.w + x1) * 3 + k];
    const float d = C.x[(static_cast<size_t>(y1) * C.w + x0) * 3 + k], e = C.x[(static_cast<size_t>(y1) * C.w + x1) * 3 + k];
    out[k] = (1 - fy) * ((1 - fx) * a + fx * b) + fy * ((1 - fx) * d + fx * e);
  }
}

void vcycle(std::vector<Level>& levels, int l, int threads) {
  Level& L = levels[l];
  if (l + 1 == static_cast<int>(levels.size())) {
    smooth(L, 60, false);
    return;
  }
  smooth(L, 2, threads);
  std::vector<float> res;
  residual(L, res, threads);
  Level& C = levels[l + 1];
  std::fill(C.x.begin(), C.x.end(), 0.0f);
  std::fill(C.b.begin(), C.b.end(), 0.0f);
  for (int r = 0; r < L.h; ++r)
    for (int c = 0; c < L.w; ++c) {
      const size_t i = static_cast<size_t>(r) * L.w + c;
      const size_t j = static_cast<size_t>(std::min(r / 2, C.h - 1)) * C.w + std::min(c / 2, C.w - 1);
      for (int k = 0; k < 3; ++k) C.b[j * 3 + k] += res[i * 3 + k];
    }
  vcycle(levels, l + 1, threads);
  // Bilinear prolongation of the coarse correction (cell centres).
  rows(threads, L.h, [&](int r) {
    for (int c = 0; c < L.w; ++c) {
      const size_t i = static_cast<size_t>(r) * L.w + c;
      if (L.fixed[i]) continue;
      float e[3];
      bilinear(C, r, c, e);
      for (int k = 0; k < 3; ++k) L.x[i * 3 + k] += e[k];
    }
  });
  smooth(L, 2, threads);
}

}  // namespace

DiffusionResult solve_multigrid(const DiffusionProblem& p, double tolerance, int max_cycles, int threads) {
  std::vector<Level> levels;
  std::vector<std::vector<float>> values;  // per level: the constraint colours (fixed cells)
  Level top;
  top.w = p.width;
  top.h = p.height;
  top.fixed = p.fixed;
  top.b.assign(static_cast<size_t>(p.width) * p.height * 3, 0.0f);
  top.x.assign(top.b.size(), 0.0f);
  compute_degree(top);
  values.push_back(p.value);
  levels.push_back(std::move(top));
  while (levels.back().w > 4 && levels.back().h > 4) {
    const Level& f = levels.back();
    const std::vector<float>& fv = values.back();
    Level c;
    c.w = (f.w + 1) / 2;
    c.h = (f.h + 1) / 2;
    c.fixed.assign(static_cast<size_t>(c.w) * c.h, 0);
    std::vector<float> cv(static_cast<size_t>(c.w) * c.h * 3, 0.0f);
    std::vector<int> count(static_cast<size_t>(c.w) * c.h, 0);
    for (int r = 0; r < f.h; ++r)
      for (int col = 0; col < f.w; ++col) {
        const size_t i = static_cast<size_t>(r) * f.w + col;
        if (!f.fixed[i]) continue;
        const size_t j = static_cast<size_t>(r / 2) * c.w + col / 2;
        c.fixed[j] = 1;
        ++count[j];
        for (int k = 0; k < 3; ++k) cv[j * 3 + k] += fv[i * 3 + k];
      }
    for (size_t j = 0; j < count.size(); ++j)
      if (count[j])
        for (int k = 0; k < 3; ++k) cv[j * 3 + k] /= count[j];
    c.x.assign(static_cast<size_t>(c.w) * c.h * 3, 0.0f);
    c.b = c.x;
    compute_degree(c);
    values.push_back(std::move(cv));
    levels.push_back(std::move(c));
  }
  // The reference residual: the constraints' mean everywhere else.
  double mean[3] = {0, 0, 0};
  long n = 0;
  for (size_t i = 0; i < p.fixed.size(); ++i)
    if (p.fixed[i]) {
      for (int k = 0; k < 3; ++k) mean[k] += p.value[i * 3 + k];
      ++n;
    }
  std::vector<float> res;
  {
    Level& L = levels[0];
    for (size_t i = 0; i < p.fixed.size(); ++i)
      for (int k = 0; k < 3; ++k) L.x[i * 3 + k] = p.fixed[i] ? p.value[i * 3 + k] : static_cast<float>(n ? mean[k] / n : 0);
  }
  const double r0 = std::sqrt(residual(levels[0], res, threads));
  // Full multigrid: solve the coarsest, then at each finer level start from
  // the coarser solution (bilinear) and run one V-cycle.
  const int nl = static_cast<int>(levels.size());
  {
    Level& C = levels[nl - 1];
    for (size_t i = 0; i < C.fixed.size(); ++i)
      for (int k = 0; k < 3; ++k) C.x[i * 3 + k] = C.fixed[i] ? values[nl - 1][i * 3 + k] : static_cast<float>(n ? mean[k] / n : 0);
    std::fill(C.b.begin(), C.b.end(), 0.0f);
    smooth(C, 60, false);
  }
  for (int l = nl - 2; l >= 0; --l) {
    Level& L = levels[l];
    const Level& C = levels[l + 1];
    std::fill(L.b.begin(), L.b.end(), 0.0f);
    rows(threads, L.h, [&](int r) {
      for (int c = 0; c < L.w; ++c) {
        const size_t i = static_cast<size_t>(r) * L.w + c;
        if (L.fixed[i]) {
          for (int k = 0; k < 3; ++k) L.x[i * 3 + k] = values[l][i * 3 + k];
        } else {
          bilinear(C, r, c, &L.x[i * 3]);
        }
      }
    });
    vcycle(levels, l, threads);
  }
  DiffusionResult out;
  out.cycles = 1;  // the full-multigrid pass
  double rr = std::sqrt(residual(levels[0], res, threads));
  while (out.cycles < max_cycles && rr > tolerance * r0 && r0 > 0) {
    vcycle(levels, 0, threads);
    ++out.cycles;
    rr = std::sqrt(residual(levels[0], res, threads));
  }
  out.residual = r0 > 0 ? rr / r0 : 0;
  out.color = std::move(levels[0].x);
  return out;
}

DiffusionResult solve_direct(const DiffusionProblem& p) {
  const int w = p.width, h = p.height;
  std::vector<int> index(static_cast<size_t>(w) * h, -1);
  int n = 0;
  for (size_t i = 0; i < index.size(); ++i)
    if (!p.fixed[i]) index[i] = n++;
  std::vector<Eigen::Triplet<double>> t;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 3);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const size_t i = static_cast<size_t>(r) * w + c;
      if (p.fixed[i]) continue;
      int d = 0;
      auto nb = [&](int rr, int cc) {
        if (rr < 0 || rr >= h || cc < 0 || cc >= w) return;
        ++d;
        const size_t j = static_cast<size_t>(rr) * w + cc;
        if (p.fixed[j]) {
          for (int k = 0; k < 3; ++k) rhs(index[i], k) += p.value[j * 3 + k];
        } else {
          t.emplace_back(index[i], index[j], -1.0);
        }
      };
      nb(r, c - 1);
      nb(r, c + 1);
      nb(r - 1, c);
      nb(r + 1, c);
      t.emplace_back(index[i], index[i], d);
    }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  const Eigen::MatrixXd x = solver.solve(rhs);
  DiffusionResult out;
  out.color.assign(static_cast<size_t>(w) * h * 3, 0.0f);
  for (size_t i = 0; i < index.size(); ++i)
    for (int k = 0; k < 3; ++k)
      out.color[i * 3 + k] = p.fixed[i] ? p.value[i * 3 + k] : static_cast<float>(x(index[i], k));
  return out;
}

}  // namespace surf2d::bench
