// Refiner: evaluation of primvar layouts (primvar.h) through the tables,
// level to level (apply) and to the limit (limit).
#include "subdivide/refiner.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <string>

#include "core/errors.h"
#include "subdivide/detail/control_solve.h"
#include "subdivide/detail/face_centroids.h"
#include "subdivide/evaluate.h"
#include "subdivide/limit.h"
#include "subdivide/refine_quad.h"
#include "subdivide/sharpness.h"

namespace surf2d {

namespace {

void check_desc(const PrimvarDesc& d, const char* where) {
  if (d.offset < 0 || d.length < 1 || d.stride < d.length)
    throw ArgumentError(std::string(where) + ": primvar descriptor (offset " + std::to_string(d.offset) +
                        ", length " + std::to_string(d.length) + ", stride " + std::to_string(d.stride) +
                        ") needs offset >= 0, length >= 1 and stride >= length");
}

void check_pair(const PrimvarDesc& s, const PrimvarDesc& d, const char* where) {
  check_desc(s, where);
  check_desc(d, where);
  if (s.length != d.length || s.channel != d.channel)
    throw ArgumentError(std::string(where) + ": source and destination primvars differ (length " +
                        std::to_string(s.length) + " vs " + std::to_string(d.length) +
                        ", or the channel); describe the same primvar in both buffers");
}

// b directly follows a in its buffer (same stride).
bool adjacent(const PrimvarDesc& a, const PrimvarDesc& b) {
  return b.stride == a.stride && b.offset == a.offset + a.length;
}

// Rows `n` of one primvar copied into a packed buffer.
std::vector<double> pack(const double* src, const PrimvarDesc& d, int n) {
  std::vector<double> out(static_cast<size_t>(n) * d.length);
  const double* s = src + d.offset;
  for (int v = 0; v < n; ++v)
    for (int c = 0; c < d.length; ++c) out[static_cast<size_t>(v) * d.length + c] = s[static_cast<size_t>(v) * d.stride + c];
  return out;
}

void unpack(const std::vector<double>& from, int n, double* dst, const PrimvarDesc& d) {
  double* o = dst + d.offset;
  for (int v = 0; v < n; ++v)
    for (int c = 0; c < d.length; ++c) o[static_cast<size_t>(v) * d.stride + c] = from[static_cast<size_t>(v) * d.length + c];
}

// Checks a layout pair and calls fn(src_desc, dst_desc) once per run of
// primvars that `same` groups and that are adjacent in both buffers (merged
// into one descriptor of the run's total length).
template <class Same, class Fn>
void for_each_run(std::span<const PrimvarDesc> sl, std::span<const PrimvarDesc> dl, const char* where,
                  const Same& same, const Fn& fn) {
  if (sl.size() != dl.size())
    throw ArgumentError(std::string(where) + ": " + std::to_string(sl.size()) + " source but " +
                        std::to_string(dl.size()) + " destination primvars");
  for (size_t i = 0; i < sl.size(); ++i) check_pair(sl[i], dl[i], where);
  for (size_t i = 0; i < sl.size();) {
    size_t j = i + 1;
    int length = sl[i].length;
    while (j < sl.size() && same(sl[j - 1], sl[j]) && adjacent(sl[j - 1], sl[j]) && adjacent(dl[j - 1], dl[j]))
      length += sl[j++].length;
    PrimvarDesc s = sl[i], d = dl[i];
    s.length = d.length = length;
    fn(s, d);
    i = j;
  }
}

}  // namespace

void check_primvar(const PrimvarDesc& desc, const char* where) { check_desc(desc, where); }

void Refiner::apply_one(int k, const double* src, const PrimvarDesc& sd, double* dst, const PrimvarDesc& dd) const {
  const int threads = options_.threads;
  const Step& s = steps_[k];
  const int w = sd.length;
  const double* in = src + sd.offset;
  double* out = dst + dd.offset;
  if (s.special && k == 0 && options_.scheme == Scheme::Ternary && !uses_color_rules(sd.channel) &&
      detail::has_factorised_faces(levels_[0])) {
    // Face points of large faces read their face's centroid (extended sources).
    const std::vector<double> ext = detail::centroid_sources(levels_[0], in, sd.stride, w);
    apply_stencils(s.tables.position, ext.data(), w, out, dd.stride, w, threads);
  } else if (s.special) {
    apply_stencils(uses_color_rules(sd.channel) ? s.tables.color : s.tables.position, in, sd.stride, out, dd.stride,
                   w, threads);
  } else if (k == 0 && control_solve_ && sd.channel == Channel::Position) {
    // catmull-clark + interpolate_positions: refine the control points whose
    // limit points are the given positions.
    const int n = levels_[0].num_vertices;
    std::vector<double> buf = pack(src, sd, n);
    Eigen::VectorXd b(n);
    for (int c = 0; c < w; ++c) {
      for (int v = 0; v < n; ++v) b[v] = buf[static_cast<size_t>(v) * w + c];
      const Eigen::VectorXd x = control_solve_->lu.solve(b);
      for (int v = 0; v < n; ++v) buf[static_cast<size_t>(v) * w + c] = x[v];
    }
    apply_catmark(levels_[0], s.catmark, buf.data(), w, out, dd.stride, w, threads);
  } else {
    apply_catmark(levels_[k], s.catmark, in, sd.stride, out, dd.stride, w, threads);
  }
}

void Refiner::apply(int k, const double* src, std::span<const PrimvarDesc> sl, double* dst,
                    std::span<const PrimvarDesc> dl) const {
  if (k < 0 || k + 1 >= num_levels_built())
    throw ArgumentError("Refiner::apply: step " + std::to_string(k) + " is out of range [0, " +
                        std::to_string(num_levels_built() - 1) + ")");
  const bool special = is_special_step(k);
  // Primvars evaluated by the same rules of this step (special steps: the
  // same table; Catmull-Clark: all, except positions under the level-0 solve).
  auto same_rules = [&](const PrimvarDesc& a, const PrimvarDesc& b) {
    if (special) return uses_color_rules(a.channel) == uses_color_rules(b.channel);
    return !(k == 0 && control_solve_ && (a.channel == Channel::Position || b.channel == Channel::Position));
  };
  for_each_run(sl, dl, "Refiner::apply", same_rules,
               [&](const PrimvarDesc& s, const PrimvarDesc& d) { apply_one(k, src, s, dst, d); });
}

void Refiner::apply(int k, const double* src, const PrimvarDesc& sd, double* dst, const PrimvarDesc& dd) const {
  apply(k, src, std::span<const PrimvarDesc>(&sd, 1), dst, std::span<const PrimvarDesc>(&dd, 1));
}

void Refiner::apply(int k, Channel channel, std::span<const double> src, std::span<double> dst, int width) const {
  if (width <= 0) throw ArgumentError("Refiner::apply: width must be positive");
  if (k < 0 || k + 1 >= num_levels_built())
    throw ArgumentError("Refiner::apply: step " + std::to_string(k) + " is out of range [0, " +
                        std::to_string(num_levels_built() - 1) + ")");
  const size_t need_src = static_cast<size_t>(num_vertices(k)) * width;
  const size_t need_dst = static_cast<size_t>(num_vertices(k + 1)) * width;
  if (src.size() < need_src || dst.size() < need_dst)
    throw ArgumentError("Refiner::apply: step " + std::to_string(k) + " needs " + std::to_string(need_src) +
                        " source and " + std::to_string(need_dst) + " destination values, got " +
                        std::to_string(src.size()) + " and " + std::to_string(dst.size()));
  const PrimvarDesc d = packed(channel, width);
  apply_one(k, src.data(), d, dst.data(), d);
}

void Refiner::limit_one(int k, const double* src, const PrimvarDesc& sd, double* dst, const PrimvarDesc& dd) const {
  const int nk = num_vertices(k);
  const int w = sd.length;
  const int fc = uses_color_rules(sd.channel) ? first_catmull_clark_level() : limit_level();
  const PrimvarDesc pk{0, w, w, sd.channel};
  if (k < fc) {
    // Limits of pre-Catmull-Clark levels: push through the special steps.
    std::vector<double> cur = pack(src, sd, nk), next;
    for (int j = k; j < fc; ++j) {
      next.assign(static_cast<size_t>(num_vertices(j + 1)) * w, 0.0);
      apply_one(j, cur.data(), pk, next.data(), pk);
      cur.swap(next);
    }
    std::vector<double> lim(cur.size());
    limit_one(fc, cur.data(), pk, lim.data(), pk);
    unpack(lim, nk, dst, dd);
    return;
  }
  const Level& L = level_with_adjacency(k);
  if (!has_semi_sharp_features(L) && !has_nonquad_dart(L)) {
    apply_limit(L, options_.corner_rule, src + sd.offset, sd.stride, dst + dd.offset, dd.stride, w, options_.threads);
    return;
  }
  // Semi-sharp creases or corners: refine until every sharpness is 0 or +inf (and at
  // least once, so that every dart sits among quads).
  const int extra =
      std::max(1, static_cast<int>(std::ceil(std::min(max_finite_sharpness(L), kSharpnessInfinite))));
  const RefineEstimate est =
      estimate_refinement(L.num_vertices, L.num_edges(), L.num_faces(), L.num_corners(), Scheme::CatmullClark, extra);
  try {
    check_refinement_size(est, "Refiner::limit (semi-sharp creases or corners)");
  } catch (const ArgumentError& e) {
    // The mesh asks for it, not the caller's levels: bad input, with its cause.
    char s[32];
    std::snprintf(s, sizeof s, "%g", max_finite_sharpness(L));
    std::string why = e.what();
    const std::string advice = " Use fewer levels.";
    if (why.size() >= advice.size() && why.compare(why.size() - advice.size(), advice.size(), advice) == 0)
      why.resize(why.size() - advice.size());
    throw InputError(std::string("the limit surface of semi-sharp creases or corners (sharpness up to ") + s +
                     " at level " + std::to_string(k) + ") needs " + std::to_string(extra) +
                     " more refinement levels, too many for this mesh (" + why +
                     "); lower those sharpnesses, or make them \"inf\" (10 and more is inf)");
  }
  std::vector<double> cur = pack(src, sd, nk), next;
  Level owned;
  const Level* P = &L;
  for (int j = 0; j < extra; ++j) {
    const CatmarkTable t = build_catmark_table(*P, options_.corner_rule);
    Level child = refine_quad(*P, true, SharpnessUpdate::Decrement);
    next.assign(static_cast<size_t>(child.num_vertices) * w, 0.0);
    apply_catmark(*P, t, cur.data(), w, next.data(), w, w, options_.threads);
    cur.swap(next);
    owned = std::move(child);
    P = &owned;
  }
  std::vector<double> lim(cur.size());
  apply_limit(*P, options_.corner_rule, cur.data(), w, lim.data(), w, w, options_.threads);
  unpack(lim, nk, dst, dd);
}

void Refiner::limit(int k, const double* src, std::span<const PrimvarDesc> sl, double* dst,
                    std::span<const PrimvarDesc> dl) const {
  if (k < 0 || k >= num_levels_built())
    throw ArgumentError("Refiner::limit: level " + std::to_string(k) + " is out of range [0, " +
                        std::to_string(num_levels_built() - 1) + "]");
  // Primvars whose limit takes the same path (the same special steps first,
  // or none) are evaluated together.
  auto start = [&](const PrimvarDesc& d) {
    return uses_color_rules(d.channel) ? first_catmull_clark_level() : limit_level();
  };
  auto same_path = [&](const PrimvarDesc& a, const PrimvarDesc& b) {
    if (start(a) != start(b)) return false;
    return k >= start(a) || uses_color_rules(a.channel) == uses_color_rules(b.channel);
  };
  for_each_run(sl, dl, "Refiner::limit", same_path,
               [&](const PrimvarDesc& s, const PrimvarDesc& d) { limit_one(k, src, s, dst, d); });
}

void Refiner::limit(int k, const double* src, const PrimvarDesc& sd, double* dst, const PrimvarDesc& dd) const {
  limit(k, src, std::span<const PrimvarDesc>(&sd, 1), dst, std::span<const PrimvarDesc>(&dd, 1));
}

void Refiner::limit(int k, Channel channel, std::span<const double> src, std::span<double> dst, int width) const {
  if (width <= 0) throw ArgumentError("Refiner::limit: width must be positive");
  if (k < 0 || k >= num_levels_built())
    throw ArgumentError("Refiner::limit: level " + std::to_string(k) + " is out of range");
  const size_t need = static_cast<size_t>(num_vertices(k)) * width;
  if (src.size() < need || dst.size() < need)
    throw ArgumentError("Refiner::limit: level " + std::to_string(k) + " needs " + std::to_string(need) + " values");
  const PrimvarDesc d = packed(channel, width);
  limit_one(k, src.data(), d, dst.data(), d);
}

std::vector<std::vector<double>> Refiner::evaluate_all(Channel channel, std::span<const double> level0,
                                                       int width) const {
  std::vector<std::vector<double>> out(levels() + 1);
  out[0].assign(level0.begin(), level0.end());
  for (int k = 0; k < levels(); ++k) {
    out[k + 1].assign(static_cast<size_t>(num_vertices(k + 1)) * width, 0.0);
    apply(k, channel, out[k], out[k + 1], width);
  }
  return out;
}

std::vector<double> Refiner::evaluate(Channel channel, std::span<const double> level0, int width, int k) const {
  if (k < 0 || k >= num_levels_built()) throw ArgumentError("Refiner::evaluate: level out of range");
  std::vector<double> cur(level0.begin(), level0.end()), next;
  for (int j = 0; j < k; ++j) {
    next.assign(static_cast<size_t>(num_vertices(j + 1)) * width, 0.0);
    apply(j, channel, cur, next, width);
    cur.swap(next);
  }
  return cur;
}

}  // namespace surf2d
