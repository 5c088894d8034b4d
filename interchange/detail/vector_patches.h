#pragma once
// Internal (not installed): the Bezier patch arithmetic and the colour-error
// model shared by the layers of the vector export (vector_surface.h):
//   vector_surface.cpp        the pipeline: colour splits shared along
//                             chords, the output lattice, the outline, the
//                             report
//   vector_patch_level.cpp    the patch level: patches of the refined mesh,
//                             deeper while their approximation is too coarse;
//                             the report line, the first patch level
//   vector_adaptive.cpp       per-face patch levels: coarse faces of level
//                             L - 1, their underlay under T-junctions, patch_at
//   vector_chords.cpp         the chords that grow for centre-only failures
//   vector_colour_errors.cpp  the bilinear-vs-bicubic colour errors of a split
//   vector_skirt.cpp          the skirt outside the outline
// The small kernels (patch evaluation, Newton inversion, cubic splits) stay
// inline here: they run per sample in the hot loops.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "core/color.h"
#include "edits/evaluator.h"
#include "interchange/colour_difference.h"
#include "interchange/vector_surface.h"
#include "subdivide/fvar.h"
#include "subdivide/patches.h"
#include "subdivide/refiner.h"

namespace surf2d::detail::vector_export {

constexpr int W = 5;  // xy + 3 colour channels

/// The first Catmull-Clark level of a scheme (after its special steps).
int first_cc(Scheme s);
/// "%.3g" (vector_patch_level.cpp).
std::string format_g3(double x);

/// Colour conversions of one working space.
struct ColorSpaceOps {
  ColorSpace space;
  /// Working colour -> the Lab of the sRGB colour the renderer shows (clamped).
  Lab shown_lab(const double* c) const {
    switch (space) {
      case ColorSpace::Lab: {
        std::array<double, 3> lin = lab_to_linear({c[0], c[1], c[2]});
        bool inside = true;
        for (double& x : lin)
          if (x < 0 || x > 1) {
            inside = false;
            x = std::clamp(x, 0.0, 1.0);
          }
        return inside ? Lab{c[0], c[1], c[2]} : linear_to_lab(lin);
      }
      case ColorSpace::SRGB: return srgb_to_lab({c[0], c[1], c[2]});
      case ColorSpace::Linear:
        return linear_to_lab({std::clamp(c[0], 0.0, 1.0), std::clamp(c[1], 0.0, 1.0), std::clamp(c[2], 0.0, 1.0)});
    }
    return {};
  }
  /// Working colour -> sRGB in [0,1] (working_to_srgb with the table
  /// encoding of colour_difference.h, within 1e-13 of it; the colours this
  /// gives are the ones written and checked).
  std::array<double, 3> srgb(const double* c) const {
    std::array<double, 3> s{c[0], c[1], c[2]};
    if (space != ColorSpace::SRGB) {
      const std::array<double, 3> lin = space == ColorSpace::Linear ? s : lab_to_linear(s);
      for (int k = 0; k < 3; ++k) s[k] = linear_to_srgb_fast(lin[k]);
    }
    for (double& x : s) x = std::clamp(x, 0.0, 1.0);
    return s;
  }
};

/// Points of a cubic (4 points of `w` channels, stride `stride` between
/// points) split at t = i / n into n pieces: 3 n + 1 points into out (stride w).
inline void split_cubic(const double* P, int stride, int w, int n, double* out) {
  auto blossom = [&](double t1, double t2, double t3, double* dst) {
    for (int k = 0; k < w; ++k) {
      double q0 = P[k], q1 = P[stride + k], q2 = P[2 * stride + k], q3 = P[3 * stride + k];
      q0 = (1 - t1) * q0 + t1 * q1;
      q1 = (1 - t1) * q1 + t1 * q2;
      q2 = (1 - t1) * q2 + t1 * q3;
      q0 = (1 - t2) * q0 + t2 * q1;
      q1 = (1 - t2) * q1 + t2 * q2;
      dst[k] = (1 - t3) * q0 + t3 * q1;
    }
  };
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    blossom(t, t, t, out + static_cast<size_t>(3 * i) * w);
    if (i < n) {
      const double t1 = static_cast<double>(i + 1) / n;
      blossom(t, t, t1, out + static_cast<size_t>(3 * i + 1) * w);
      blossom(t, t1, t1, out + static_cast<size_t>(3 * i + 2) * w);
    }
  }
}

/// Lattice of a patch split a x b: (3b+1) rows x (3a+1) columns, W channels.
inline void split_patch(const double* patch16, int a, int b, std::vector<double>& rows, std::vector<double>& lattice) {
  const int cols = 3 * a + 1, nrows = 3 * b + 1;
  rows.resize(static_cast<size_t>(4) * cols * W);
  for (int r = 0; r < 4; ++r) split_cubic(patch16 + 4 * r * W, W, W, a, rows.data() + static_cast<size_t>(r) * cols * W);
  lattice.resize(static_cast<size_t>(nrows) * cols * W);
  thread_local std::vector<double> col;  // (one per thread, not one allocation a face)
  col.resize(static_cast<size_t>(nrows) * W);
  for (int q = 0; q < cols; ++q) {
    split_cubic(rows.data() + static_cast<size_t>(q) * W, cols * W, W, b, col.data());
    for (int r = 0; r < nrows; ++r)
      std::copy(col.data() + static_cast<size_t>(r) * W, col.data() + static_cast<size_t>(r + 1) * W,
                lattice.data() + (static_cast<size_t>(r) * cols + q) * W);
  }
}

/// (r, c) of the k-th point (k = 0..3) of face edge i, from corner i to i+1.
constexpr int kEdgeR[4][4] = {{0, 0, 0, 0}, {0, 1, 2, 3}, {3, 3, 3, 3}, {3, 2, 1, 0}};
constexpr int kEdgeC[4][4] = {{0, 1, 2, 3}, {3, 3, 3, 3}, {3, 2, 1, 0}, {0, 0, 0, 0}};

struct FaceErrors {
  double u = 0, v = 0, centre = 0;  // at u-edge midpoints, v-edge midpoints, centres
  double max() const { return std::max({u, v, centre}); }
};

/// Bilinear-vs-bicubic colour errors of face patch P (16 x W) split a x b.
/// Checked on a grid of kCheck x kCheck points per sub-patch (its corners,
/// where the error is 0, excluded), in two passes: first the centre and edge
/// midpoints, where the error of bilinear interpolation of a smooth function
/// peaks; when those are all below kCoarseAccept * `allowed` the sub-patches
/// pass; otherwise the quarter points too, which catch the shift of the peak
/// by cubic terms (up to ~20 % more error than at the midpoints).
constexpr int kCheck = 4;
constexpr double kCoarseAccept = 0.7;
struct SplitScratch {
  std::vector<double> rowc, grid;
  std::vector<std::array<double, 3>> corner;
};
/// With `corner_rgb` ((a + 1) x (b + 1) sRGB triples, row j then column i)
/// the sub-patches' corners have those colours instead of the surface's, and
/// the corners are checked too (their error counts as a centre error).
/// Differences whose cheap upper bound (delta_e76 scaled) is at most
/// enough_fraction * allowed are recorded as that bound, not computed exactly:
/// with the coarse-accept fraction this changes no decision (every value
/// compared against kCoarseAccept * allowed or allowed is either exact or a
/// bound already below both), only skips CIEDE2000 evaluations.
FaceErrors split_errors(const double* P, int a, int b, const ColorSpaceOps& ops, double allowed, SplitScratch& sc,
                        bool coarse_only = false, const double* corner_rgb = nullptr, double enough_fraction = 0.5);

/// sRGB of the bicubic colour of face patch P (16 x W) at the corners of its
/// a x b sub-patches ((a + 1) x (b + 1) triples, row j then column i) and the
/// sub-patches' centre residuals: the colour at each centre minus the mean of
/// its four corners (a x b triples), what bilinear interpolation misses there
/// (corners and residual have room for them).
void corner_residuals(const double* P, int a, int b, const ColorSpaceOps& ops, double* corners, double* residual);

struct PatchPoint {
  double det = 0;  // Jacobian determinant of the position at (u, v)
};

/// Value (W channels) and u / v derivatives (W each) of patch f at (u, v).
inline PatchPoint patch_point(const BezierPatches& P, int f, double u, double v, double* val, double* d) {
  const double su = 1 - u, sv = 1 - v;
  const double bu[4] = {su * su * su, 3 * u * su * su, 3 * u * u * su, u * u * u};
  const double bv[4] = {sv * sv * sv, 3 * v * sv * sv, 3 * v * v * sv, v * v * v};
  const double du[4] = {-3 * su * su, 3 * su * su - 6 * u * su, 6 * u * su - 3 * u * u, 3 * u * u};
  const double dv[4] = {-3 * sv * sv, 3 * sv * sv - 6 * v * sv, 6 * v * sv - 3 * v * v, 3 * v * v};
  for (int k = 0; k < 3 * W; ++k) (k < W ? val[k] : d[k - W]) = 0;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      const double* x = P.point(f, r, c);
      const double w0 = bv[r] * bu[c], wu = bv[r] * du[c], wv = dv[r] * bu[c];
      for (int k = 0; k < W; ++k) {
        val[k] += w0 * x[k];
        d[k] += wu * x[k];
        d[W + k] += wv * x[k];
      }
    }
  return {d[0] * d[W + 1] - d[1] * d[W]};
}

/// Newton's method for the parameters (u, v) of patch f at point (x, y),
/// starting from (u, v); val / d receive the patch there. False when it does
/// not converge (a fold, a singular Jacobian) or leaves [-0.5, 1.5]^2.
inline bool invert_patch(const BezierPatches& P, int f, double x, double y, double& u, double& v, double* val, double* d) {
  const Vec2 c0{P.point(f, 0, 0)[0], P.point(f, 0, 0)[1]}, c2{P.point(f, 3, 3)[0], P.point(f, 3, 3)[1]};
  const double scale = std::max(1e-300, norm(c2 - c0));
  for (int it = 0; it < 30; ++it) {
    const double det = patch_point(P, f, u, v, val, d).det;
    const double ex = x - val[0], ey = y - val[1];
    if (std::hypot(ex, ey) <= 1e-11 * scale) return true;
    if (!(std::fabs(det) > 1e-300)) return false;
    u += (ex * d[W + 1] - ey * d[W]) / det;
    v += (d[0] * ey - d[1] * ex) / det;
    if (!(u > -0.5 && u < 1.5 && v > -0.5 && v < 1.5)) return false;
  }
  patch_point(P, f, u, v, val, d);
  return std::hypot(x - val[0], y - val[1]) <= 1e-7 * scale;
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

/// The patches of the first level from L (up to L_max) whose approximated
/// faces are within half the tolerance and do not fold (vector_patch_level.cpp).
struct PatchLevel {
  int L = 0;
  std::unique_ptr<EditEvaluator> eval;
  std::unique_ptr<Refiner> value_refiner;  // fvar: the value mesh's refinement to L
  BezierPatches patches;
  std::vector<double> approx_err;  // per face: colour error of the approximation (0 on exact faces)
  double pos_err = 0, approx_color = 0;
  int folds = 0;
};
/// Centre-only failures (faces that fail only at sub-patch centres or
/// corners, `centre_only`, wanting target_u or target_v): grows, serially
/// and in face order, the chords that serve them at the least patch cost
/// (vector_chords.cpp); records the choice in need_u / need_v. Faces with
/// coarse_of >= 0 take no part.
struct CentreChords {
  int nf, ne;
  const std::vector<int>&chord_u, &chord_v, &a_of, &b_of, &count, &coarse_of;
  const std::vector<std::uint8_t>& centre_only;
  const std::vector<int>&target_u, &target_v;
  std::vector<int>&need_u, &need_v;
};
void choose_centre_chords(const CentreChords& in);

/// Per-face patch levels (vector_adaptive.cpp): the faces of level L - 1
/// written as one patch instead of their four children of level L (regular
/// interior quads whose quarters are the children's patches and whose
/// bilinear colour is within `allowed`).
struct CoarseFaces {
  std::vector<int> parent_of;    ///< per face of level L: its coarse face m, or -1
  std::vector<int> parents;      ///< per coarse face m: the face of level L - 1
  std::vector<int> first_child;  ///< per coarse face m: its child at parent corner 0 (the face that carries it)
  BezierPatches patches;         ///< per coarse face m: the parent's patch, corners with level L's bits
  int size() const { return static_cast<int>(parents.size()); }
};
CoarseFaces find_coarse_faces(const EditEvaluator& eval, int L, CornerRule rule, const BezierPatches& fine,
                              const ColorSpaceOps& ops, double allowed, int threads);

/// Coarse patch p of `patches` extended beyond its T-junction sides (bit s
/// of t_sides, not 0: side s), by an eps from each side's curvature, with its
/// bilinear colours there (VectorSurface::underlay): 32 coordinates into
/// xy_out, 12 colour values into rgb_out.
void t_junction_underlay(const TensorPatches& patches, long long p, unsigned t_sides, double* xy_out, float* rgb_out);

PatchLevel fit_patch_level(const Mesh& control, const Edits& edits, const RefineOptions& refine,
                           const VectorExportOptions& opt, const std::optional<FVarMesh>& value_mesh,
                           const ColorSpaceOps& ops, int L, int L_max, bool strict);

}  // namespace surf2d::detail::vector_export
