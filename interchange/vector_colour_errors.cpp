// The colour-error model of the vector export's splits (detail/vector_patches.h):
// bilinear-vs-bicubic colour errors of a face patch split a x b, and the
// corner colours and centre residuals of its sub-patches.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "interchange/colour_difference.h"
#include "interchange/detail/vector_patches.h"

namespace surf2d::detail::vector_export {
namespace {

/// CIEDE2000 of a and b, or a cheap upper bound of it when that bound is at
/// most `enough` (so the caller knows the difference is small enough).
double color_difference(const Lab& a, const Lab& b, double enough) {
  const double bound = delta_e76(a, b) * kDeltaE2000Over76;
  if (bound <= enough) return bound;
  return delta_e2000(a, b);
}

/// The bicubic colour of face patch P (16 x W) at the parameters
/// (i / (nu - 1), j / (nv - 1)): 3 per point, row j then column i, in grid.
void color_grid(const double* P, int nu, int nv, std::vector<double>& rowc_v, std::vector<double>& grid_v) {
  rowc_v.resize(static_cast<size_t>(4) * nu * 3);
  grid_v.resize(static_cast<size_t>(nu) * nv * 3);
  double* rowc = rowc_v.data();
  double* grid = grid_v.data();
  for (int i = 0; i < nu; ++i) {
    const double u = static_cast<double>(i) / (nu - 1), s = 1 - u;
    const double bu[4] = {s * s * s, 3 * u * s * s, 3 * u * u * s, u * u * u};
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 3; ++k) {
        double acc = 0;
        for (int c = 0; c < 4; ++c) acc += bu[c] * P[(4 * r + c) * W + 2 + k];
        rowc[(static_cast<size_t>(r) * nu + i) * 3 + k] = acc;
      }
  }
  for (int j = 0; j < nv; ++j) {
    const double v = static_cast<double>(j) / (nv - 1), s = 1 - v;
    const double bv[4] = {s * s * s, 3 * v * s * s, 3 * v * v * s, v * v * v};
    for (int i = 0; i < nu; ++i)
      for (int k = 0; k < 3; ++k) {
        double acc = 0;
        for (int r = 0; r < 4; ++r) acc += bv[r] * rowc[(static_cast<size_t>(r) * nu + i) * 3 + k];
        grid[(static_cast<size_t>(j) * nu + i) * 3 + k] = acc;
      }
  }
}

}  // namespace

FaceErrors split_errors(const double* P, int a, int b, const ColorSpaceOps& ops, double allowed, SplitScratch& sc,
                        bool coarse_only, const double* corner_rgb, double enough_fraction) {
  const int nu = kCheck * a + 1, nv = kCheck * b + 1;
  color_grid(P, nu, nv, sc.rowc, sc.grid);
  const double* grid = sc.grid.data();
  sc.corner.resize(static_cast<size_t>(a + 1) * (b + 1));
  for (int j = 0; j <= b; ++j)
    for (int i = 0; i <= a; ++i) {
      const size_t at = static_cast<size_t>(j) * (a + 1) + i;
      sc.corner[at] = corner_rgb ? std::array<double, 3>{corner_rgb[3 * at], corner_rgb[3 * at + 1], corner_rgb[3 * at + 2]}
                                 : ops.srgb(grid + (static_cast<size_t>(kCheck * j) * nu + kCheck * i) * 3);
    }
  FaceErrors e;
  constexpr double inv = 1.0 / kCheck;
  auto check = [&](int i, int j) {
    const int ri = i % kCheck, rj = j % kCheck;
    int ci = i / kCheck, cj = j / kCheck;
    if (ci == a) --ci;  // on the far edge: the last sub-patch
    if (cj == b) --cj;
    const double s = (i - kCheck * ci) * inv, t = (j - kCheck * cj) * inv;
    const auto& c00 = sc.corner[cj * (a + 1) + ci];
    const auto& c10 = sc.corner[cj * (a + 1) + ci + 1];
    const auto& c01 = sc.corner[(cj + 1) * (a + 1) + ci];
    const auto& c11 = sc.corner[(cj + 1) * (a + 1) + ci + 1];
    std::array<double, 3> bil;
    for (int k = 0; k < 3; ++k)
      bil[k] = (1 - s) * (1 - t) * c00[k] + s * (1 - t) * c10[k] + (1 - s) * t * c01[k] + s * t * c11[k];
    const double d =
        color_difference(ops.shown_lab(grid + (static_cast<size_t>(j) * nu + i) * 3), srgb_to_lab(bil),
                         enough_fraction * allowed);
    double& slot = (ri != 0 && rj != 0) || (ri == 0 && rj == 0) ? e.centre : ri != 0 ? e.u : e.v;
    slot = std::max(slot, d);
  };
  constexpr int half = kCheck / 2;
  for (int j = 0; j < nv; j += half)
    for (int i = 0; i < nu; i += half)
      if (corner_rgb || i % kCheck != 0 || j % kCheck != 0) check(i, j);
  if (coarse_only || e.max() <= kCoarseAccept * allowed) return e;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i)
      if (i % half != 0 || j % half != 0) check(i, j);
  return e;
}

void corner_residuals(const double* P, int a, int b, const ColorSpaceOps& ops, double* corners, double* residual) {
  const int nu = 2 * a + 1, nv = 2 * b + 1;  // half steps
  thread_local std::vector<double> rowc, grid;  // (one per thread, not two allocations a face)
  color_grid(P, nu, nv, rowc, grid);
  for (int j = 0; j <= b; ++j)
    for (int i = 0; i <= a; ++i) {
      const auto c = ops.srgb(grid.data() + (static_cast<size_t>(2 * j) * nu + 2 * i) * 3);
      std::copy(c.begin(), c.end(), corners + (static_cast<size_t>(j) * (a + 1) + i) * 3);
    }
  for (int j = 0; j < b; ++j)
    for (int i = 0; i < a; ++i) {
      const auto c = ops.srgb(grid.data() + (static_cast<size_t>(2 * j + 1) * nu + 2 * i + 1) * 3);
      for (int k = 0; k < 3; ++k) {
        auto q = [&](int di, int dj) { return corners[(static_cast<size_t>(j + dj) * (a + 1) + i + di) * 3 + k]; };
        residual[(static_cast<size_t>(j) * a + i) * 3 + k] = c[k] - 0.25 * (q(0, 0) + q(1, 0) + q(0, 1) + q(1, 1));
      }
    }
}

}  // namespace surf2d::detail::vector_export
