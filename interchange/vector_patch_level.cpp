// The patch level of the vector export (detail/vector_patches.h): Bezier
// patches of the refined mesh at level L (colours from the value mesh with
// corner colours), their approximated faces checked against exact limit
// samples in image space, one level deeper while that error is too large or
// a face folds. Also the report line and the first patch level.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <sstream>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "core/progress.h"
#include "interchange/colour_difference.h"
#include "interchange/detail/vector_patches.h"
#include "subdivide/sharpness.h"

namespace surf2d::detail::vector_export {

int first_cc(Scheme s) { return s == Scheme::Ternary ? 1 : s == Scheme::Binary ? 2 : 0; }

std::string format_g3(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

PatchLevel fit_patch_level(const Mesh& control, const Edits& edits, const RefineOptions& refine,
                           const VectorExportOptions& opt, const std::optional<FVarMesh>& value_mesh,
                           const ColorSpaceOps& ops, int L, int L_max, bool strict) {
  const bool fvar = value_mesh.has_value();
  const double tol = opt.tolerance;
  RefineOptions ro = refine;
  ro.limit = false;
  PatchLevel out;
  std::unique_ptr<EditEvaluator>& eval = out.eval;
  std::unique_ptr<Refiner>& value_refiner = out.value_refiner;
  BezierPatches& patches = out.patches;
  std::vector<double>& approx_err = out.approx_err;
  double &pos_err = out.pos_err, &approx_color = out.approx_color;
  int& folds = out.folds;
  for (;;) {
    ro.levels = L;
    eval = std::make_unique<EditEvaluator>(control, edits, ro, strict);
    const Level& level = eval->topology(L);
    const int nv = level.num_vertices;
    FillVector<double> values(static_cast<size_t>(nv) * W);  // (every entry written below)
    const auto& P = eval->positions(L);
    const auto& C = eval->colors(L);
    for_range(opt.threads, nv, 8192, [&](int v0, int v1) {  // (first touch in parallel)
      for (int v = v0; v < v1; ++v) {
        values[W * v] = P[v].x;
        values[W * v + 1] = P[v].y;
        for (int k = 0; k < 3; ++k) values[W * v + 2 + k] = C[v][k];
      }
    });
    patches = build_patches(level, refine.corner_rule, values.data(), W, W, opt.threads);
    std::vector<double> fvar_values;  // the value level's colours
    BezierPatches fvar_patches;
    if (fvar) {
      RefineOptions vo = ro;
      vo.interpolate_positions = false;
      vo.corner_rule = CornerRule::Smooth;  // (the value mesh carries its corners as vertex sharpness)
      value_refiner = std::make_unique<Refiner>(value_mesh->mesh, vo);
      fvar_values = value_refiner->evaluate(Channel::Color, Refiner::control_colors(value_mesh->mesh), 3, L);
      const Level& vl = value_refiner->level_with_adjacency(L);
      if (vl.num_faces() != level.num_faces())
        throw std::logic_error("vector export: the value mesh's level has other faces than the geometry's");
      fvar_patches = build_patches(vl, CornerRule::Smooth, fvar_values.data(), 3, 3, opt.threads);
      for (int f = 0; f < level.num_faces(); ++f) {
        for (int q = 0; q < 16; ++q) {
          double* to = patches.point(f, q / 4, q % 4);
          const double* from = fvar_patches.point(f, q / 4, q % 4);
          for (int k = 0; k < 3; ++k) to[2 + k] = from[k];
        }
        patches.exact[f] = patches.exact[f] && fvar_patches.exact[f];
      }
    }
    std::vector<int> inexact;
    for (int f = 0; f < level.num_faces(); ++f)
      if (!patches.exact[f]) inexact.push_back(f);
    // Orientation of the surface: the sign of the majority of patch Jacobians at face centres.
    std::atomic<long long> positive{0}, negative{0};  // (counts: the same in any order)
    for_range(opt.threads, level.num_faces(), 4096, [&](int f0, int f1) {
      long long pos = 0, neg = 0;
      for (int f = f0; f < f1; ++f) {
        double val[W], d[2 * W];
        const double det = patch_point(patches, f, 0.5, 0.5, val, d).det;
        pos += det > 0;
        neg += det < 0;
      }
      positive += pos;
      negative += neg;
    });
    const double orientation = positive >= negative ? 1.0 : -1.0;
    // Exact samples in blocks of kSampleBlock faces (fixed blocks, whatever
    // the threads: the same bits), in parallel: sample_limit refines each
    // block's neighbourhood on its own, a smaller working set than all the
    // approximated faces' at once (10k irregular mesh, 24,340 faces: 1.58 s
    // serial in one call).
    constexpr int kSampleBlock = 512, kSamplesPerFace = 25;
    FillVector<double> samples(inexact.size() * kSamplesPerFace * W);  // (every block copied in below)
    const int blocks = static_cast<int>((inexact.size() + kSampleBlock - 1) / kSampleBlock);
    const Level* value_level = fvar ? &value_refiner->level_with_adjacency(L) : nullptr;
    for_range(opt.threads, blocks, 1, [&](int b0, int b1) {
      for (int blk = b0; blk < b1; ++blk) {
        const size_t first = static_cast<size_t>(blk) * kSampleBlock;
        const std::span<const int> part(inexact.data() + first, std::min<size_t>(kSampleBlock, inexact.size() - first));
        const std::vector<double> s = sample_limit(level, refine.corner_rule, values.data(), W, W, part, 2);
        std::copy(s.begin(), s.end(), samples.begin() + static_cast<std::ptrdiff_t>(first * kSamplesPerFace * W));
        if (fvar) {  // the samples' colours from the value level, at the same parameters
          const std::vector<double> vs = sample_limit(*value_level, CornerRule::Smooth,
                                                      fvar_values.data(), 3, 3, part, 2);
          for (size_t i = 0; i < vs.size() / 3; ++i)
            for (int k = 0; k < 3; ++k) samples[(first * kSamplesPerFace + i) * W + 2 + k] = vs[3 * i + k];
        }
      }
    });
    approx_err.assign(level.num_faces(), 0.0);
    // Image-space error: for each exact limit sample (position X, colour C),
    // the patch point at X (Newton from the sample's parameters) should have
    // colour C. Position offsets along the surface do not show in a picture;
    // only the colour found at a point does (and the outline, which is exact:
    // boundary curves are cubic B-splines).
    std::vector<double> face_pos(inexact.size(), 0.0);
    std::vector<std::uint8_t> face_fold(inexact.size(), 0);
    ProgressStage check_progress("checking " + std::to_string(inexact.size()) + " approximated faces at level " +
                                     std::to_string(L),
                                 static_cast<long long>(inexact.size()));  // (core/progress.h)
    for_range(opt.threads, static_cast<int>(inexact.size()), 64, [&](int t0, int t1) {
      for (int t = t0; t < t1; ++t) {
        const int f = inexact[t];
        double pe = 0, ce = 0;
        bool fold = false;
        for (int j = 0; j < 5; ++j)
          for (int i = 0; i < 5; ++i) {
            const double* s = samples.data() + ((static_cast<size_t>(t) * 5 + j) * 5 + i) * W;
            double u = i / 4.0, v = j / 4.0, val[W], d[2 * W];
            const PatchPoint first = patch_point(patches, f, u, v, val, d);
            pe = std::max(pe, std::hypot(val[0] - s[0], val[1] - s[1]));
            if (!invert_patch(patches, f, s[0], s[1], u, v, val, d)) {
              fold = true;
              continue;
            }
            if (first.det * orientation <= 0) fold = true;
            ce = std::max(ce, delta_e2000(ops.shown_lab(val + 2), ops.shown_lab(s + 2)));
          }
        face_pos[t] = pe;
        face_fold[t] = fold;
        approx_err[f] = ce;
      }
      check_progress.add(t1 - t0);
    });
    pos_err = 0;
    approx_color = 0;
    folds = 0;
    for (size_t t = 0; t < inexact.size(); ++t) {
      pos_err = std::max(pos_err, face_pos[t]);
      approx_color = std::max(approx_color, approx_err[inexact[t]]);
      folds += face_fold[t];
    }
    const bool good = folds == 0 && approx_color <= 0.5 * tol;
    if (good || L >= L_max || 4.0 * level.num_faces() > static_cast<double>(opt.max_patches)) break;
    ++L;
  }
  out.L = L;
  return out;
}

}  // namespace surf2d::detail::vector_export

namespace surf2d {

using detail::vector_export::first_cc;
using detail::vector_export::format_g3;

std::string VectorExportReport::summary() const {
  std::ostringstream os;
  os << "patch level " << level << ": " << faces << " faces (" << exact_faces << " exact, " << approximate_faces
     << " approximated";
  if (coarse_faces > 0) os << "; " << 4 * coarse_faces << " of them as " << coarse_faces << " level-" << level - 1 << " patches";
  os << "), " << patches << " patches";
  if (underlay_patches > 0) os << " (+ " << underlay_patches << " under T-junctions)";
  os << " (largest split " << max_split << "); colour error <= dE2000 "
     << format_g3(color_error) << " (tolerance " << format_g3(tolerance) << ")";
  if (approximate_faces > 0) os << ", of which approximation dE2000 " << format_g3(approximation_color_error);
  if (folded_faces > 0) os << ", " << folded_faces << " approximated faces fold";
  if (!met) os << " -- tolerance NOT met";
  return os.str();
}

int first_patch_level(const Mesh& control, const Edits& edits, Scheme scheme) {
  const int fc = first_cc(scheme);
  int level = fc;
  bool nonquad = false;
  for (int f = 0; f < control.num_faces(); ++f) nonquad = nonquad || control.face_size(f) != 4;
  if (nonquad && scheme != Scheme::Binary) level = fc + 1;
  double max_s = 0;
  for (const auto& [e, s] : control.sharpness)
    if (std::isfinite(effective_sharpness(s))) max_s = std::max(max_s, s);
  for (const auto& [v, s] : control.corners)  // (semi-sharp corners resolve like creases)
    if (std::isfinite(effective_sharpness(s))) max_s = std::max(max_s, s);
  level = std::max(level, fc + static_cast<int>(std::ceil(max_s)));
  return std::max(level, edits.max_level());
}

}  // namespace surf2d
