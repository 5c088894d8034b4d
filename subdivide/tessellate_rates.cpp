// The grid rate of each face of a tessellation (subdivide/tessellate.h):
// from the Bezier control net on screen, semi-sharp depths and the rate step
// between neighbours; the option and level checks.
#include "subdivide/detail/tessellate_rates.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.h"
#include "core/parallel.h"
#include "subdivide/sharpness.h"

namespace surf2d {
namespace detail {
namespace {

// Faces at least this many times longer on screen in one direction than in
// the other get per-direction rates (patch_rate()).
constexpr double kThinFaceRatio = 4;

// Rates (u, v) of one patch from its control net on screen (see the header).
// `sides`: bit s set when side s of the face (corner s -> s + 1) is a
// boundary edge.
GridRate patch_rate(const BezierPatches& P, int f, unsigned sides, const TessellateOptions& o) {
  // boundary_outline_only: the face is tested as an interior face, and the
  // outline (the control rows / columns along its boundary sides) against
  // boundary_tolerance.
  const bool outline_only = o.boundary_outline_only && sides != 0;
  const bool boundary = sides != 0 && !outline_only;
  const int W = P.width;
  auto px = [&](int r, int c) {
    const double* p = P.point(f, r, c);
    return Vec2{(p[0] - o.x0) * o.sx, (p[1] - o.y0) * o.sy};
  };
  Vec2 q[4][4];  // q[r][c]: c runs along u (corner 0 -> 1), r along v (corner 0 -> 3)
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      q[r][c] = px(r, c);
      xmin = std::min(xmin, q[r][c].x), xmax = std::max(xmax, q[r][c].x);
      ymin = std::min(ymin, q[r][c].y), ymax = std::max(ymax, q[r][c].y);
    }
  if (!(std::isfinite(xmin) && std::isfinite(xmax) && std::isfinite(ymin) && std::isfinite(ymax))) return {1, 1};
  if (o.width > 0 && o.height > 0 && (xmax < 0 || ymax < 0 || xmin > o.width || ymin > o.height)) return {1, 1};
  // Longest control polygon along u (rows) and along v (columns), and the
  // second differences (flatness) in u, v and mixed.
  double lu = 0, lv = 0, duu = 0, dvv = 0, duv = 0;
  for (int a = 0; a < 4; ++a) {
    double row = 0, col = 0;
    for (int b = 0; b < 3; ++b) {
      const Vec2 e = q[a][b + 1] - q[a][b], g = q[b + 1][a] - q[b][a];
      row += std::sqrt(e.x * e.x + e.y * e.y);  // (not hypot: 4x slower, no overflow to fear in pixels)
      col += std::sqrt(g.x * g.x + g.y * g.y);
    }
    lu = std::max(lu, row), lv = std::max(lv, col);
  }
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 2; ++b) {
      const Vec2 u = q[a][b + 2] - 2.0 * q[a][b + 1] + q[a][b], v = q[b + 2][a] - 2.0 * q[b + 1][a] + q[b][a];
      duu = std::max(duu, std::sqrt(u.x * u.x + u.y * u.y)), dvv = std::max(dvv, std::sqrt(v.x * v.x + v.y * v.y));
    }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const Vec2 t = q[r + 1][c + 1] - q[r + 1][c] - q[r][c + 1] + q[r][c];
      duv = std::max(duv, std::sqrt(t.x * t.x + t.y * t.y));
    }
  // The outline's second differences: along u (sides 0 and 2: control rows 0
  // and 3) and along v (sides 1 and 3: columns 3 and 0).
  double ouu = 0, ovv = 0;
  if (outline_only)
    for (int b = 0; b < 2; ++b) {
      auto d2 = [](Vec2 p0, Vec2 p1, Vec2 p2) {
        const Vec2 t = p2 - 2.0 * p1 + p0;
        return std::sqrt(t.x * t.x + t.y * t.y);
      };
      if (sides & 1u) ouu = std::max(ouu, d2(q[0][b], q[0][b + 1], q[0][b + 2]));
      if (sides & 4u) ouu = std::max(ouu, d2(q[3][b], q[3][b + 1], q[3][b + 2]));
      if (sides & 2u) ovv = std::max(ovv, d2(q[b][3], q[b + 1][3], q[b + 2][3]));
      if (sides & 8u) ovv = std::max(ovv, d2(q[b][0], q[b + 1][0], q[b + 2][0]));
    }
  // The outline's deviation from its polyline at spacing 1/n: 6 |D| / 8 / n^2.
  auto outline_fine = [&](double nu, double nv) {
    return 6 * ouu / 8 <= o.boundary_tolerance * nu * nu && 6 * ovv / 8 <= o.boundary_tolerance * nv * nv;
  };
  double cuu = 0, cvv = 0, cuv = 0, slope = 0;
  for (int k = 2; k < W; ++k) {
    auto val = [&](int r, int c) { return P.point(f, r, c)[k]; };
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 2; ++b) {
        cuu = std::max(cuu, std::fabs(val(a, b + 2) - 2 * val(a, b + 1) + val(a, b)));
        cvv = std::max(cvv, std::fabs(val(b + 2, a) - 2 * val(b + 1, a) + val(b, a)));
      }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        cuv = std::max(cuv, std::fabs(val(r + 1, c + 1) - val(r + 1, c) - val(r, c + 1) + val(r, c)));
    if (o.interior_by_value && !boundary)  // steepest value change per pixel, per control cell
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          const Vec2 du = q[r][c + 1] - q[r][c], dv = q[r + 1][c] - q[r][c];
          const double fu = val(r, c + 1) - val(r, c), fv = val(r + 1, c) - val(r, c);
          const double det = du.x * dv.y - du.y * dv.x;
          const double gx = fu * dv.y - fv * du.y, gy = fv * du.x - fu * dv.x;
          slope = std::max(slope, std::sqrt(gx * gx + gy * gy) / std::fabs(det));  // (det 0: inf or NaN)
        }
  }
  const double ptol = boundary ? o.boundary_tolerance : o.position_tolerance;
  if (!std::isfinite(duu + dvv + duv + cuu + cvv + cuv + lu + lv + ouu + ovv)) return {o.max_rate, o.max_rate};
  // Interior faces by value: a position deviation d moves the values by at
  // most slope * d (control cells without a finite slope: no such test).
  const bool sloped = o.interior_by_value && !boundary && std::isfinite(slope);
  const double vtol = o.value_tolerance;
  const double ptol_plain = o.interior_by_value && !boundary ? std::min(ptol, o.interior_fallback_tolerance) : ptol;
  // A face about as long on screen in u as in v gets a square grid, the
  // smallest rate k with the classic bound (6 |D_uu| + 18 |D_uv| + 6 |D_vv|)
  // / 8 / n^2 within the tolerances (per-direction grids there only trade
  // points for elongated cells, whose strip triangles fold where the patch
  // bends: the binary flower and fan12 at 160 px reported folds).
  const double longest = std::max(lu, lv), shortest = std::min(lu, lv);
  if (!(longest >= kThinFaceRatio * shortest)) {
    const double pbound = (6 * duu + 6 * dvv + 18 * duv) / 8, cbound = (6 * cuu + 6 * cvv + 18 * cuv) / 8;
    auto fine_enough = [&](int rate) {
      const double n = static_cast<double>(1 << rate);
      if (longest > o.max_spacing * n) return false;
      if (longest <= o.min_spacing * n) return true;
      if (cbound > vtol * n * n) return false;
      if (!outline_fine(n, n)) return false;
      if (pbound <= ptol_plain * n * n) return true;  // the plain position test
      return sloped && pbound <= ptol * n * n && cbound + slope * pbound <= vtol * n * n;
    };
    int k = 1;
    while (k < o.max_rate && !fine_enough(k)) ++k;
    return {k, k};
  }
  // A thin face: per-direction rates, finer along the longer direction by
  // at most log2(longest / shortest) (cells no longer across than along on
  // screen). Deviation of the bilinear interpolation at spacings hu = 1/nu,
  // hv = 1/nv: (6 |D_uu| hu^2 + 18 |D_uv| hu hv + 6 |D_vv| hv^2) / 8; fine
  // without it once grid neighbours are within min_spacing in both directions.
  auto fine_enough = [&](int ru, int rv) {
    const double nu = static_cast<double>(1 << ru), nv = static_cast<double>(1 << rv);
    if (lu > o.max_spacing * nu || lv > o.max_spacing * nv) return false;
    if (lu <= o.min_spacing * nu && lv <= o.min_spacing * nv) return true;
    const double hu = 1 / nu, hv = 1 / nv;
    const double pdev = (6 * duu * hu * hu + 18 * duv * hu * hv + 6 * dvv * hv * hv) / 8;
    const double cdev = (6 * cuu * hu * hu + 18 * cuv * hu * hv + 6 * cvv * hv * hv) / 8;
    if (cdev > vtol) return false;
    if (!outline_fine(nu, nv)) return false;
    if (pdev <= ptol_plain) return true;  // the plain position test
    return sloped && pdev <= ptol && cdev + slope * pdev <= vtol;
  };
  const int spread = shortest > 0 ? static_cast<int>(std::floor(std::log2(longest / shortest))) : o.max_rate;
  // The cheapest passing grid (fewest points: smallest ru + rv, then the
  // most even); fine_enough is monotone in each rate.
  GridRate best{o.max_rate, o.max_rate};
  for (int fine = 1; fine <= o.max_rate; ++fine)
    for (int coarse = std::max(1, fine - spread); coarse <= fine; ++coarse) {
      if (fine + coarse > best.u + best.v) break;
      const GridRate r = lu >= lv ? GridRate{fine, coarse} : GridRate{coarse, fine};
      if (!fine_enough(r.u, r.v)) continue;
      if (fine + coarse < best.u + best.v || fine - coarse < std::abs(best.u - best.v)) best = r;
      break;  // (a higher coarse rate only costs more)
    }
  return best;
}

// Side s (0..3) of face f's edge e, from face_edges.
int side_of(const Level& L, int f, int e) {
  const int b = L.face_offsets[f];
  for (int s = 0; s < 4; ++s)
    if (L.face_edges[b + s] == e) return s;
  return 0;
}

// Raises rates until neighbouring faces (across an edge) differ by at most
// `step` (0: unchanged) in their rates along that edge (u for sides 0 and 2,
// v for sides 1 and 3) and in their larger rates (a face more than `step`
// below its neighbour's larger rate is raised in both directions, as square
// grids were): a coarse face's strip fanning out to a much finer edge makes
// slivers that can fold, and so did rate-1 faces beside thin faces of rate
// (3, 1) (the binary flower at 160 px). Deterministic (passes over the
// edges in order until nothing changes; each pass raises only).
void balance_rates(const Level& L, std::vector<GridRate>& rate, int step) {
  if (step <= 0) return;
  std::vector<std::int8_t> side(2 * static_cast<size_t>(L.num_edges()), 0);
  for (int e = 0; e < L.num_edges(); ++e)
    for (int k = 0; k < 2; ++k)
      if (L.edge_faces[2 * e + k] >= 0) side[2 * e + k] = static_cast<std::int8_t>(side_of(L, L.edge_faces[2 * e + k], e));
  auto raise = [&](GridRate& r, int m) {
    if (r.max() >= m) return false;
    r.u = std::max(r.u, m), r.v = std::max(r.v, m);
    return true;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (int e = 0; e < L.num_edges(); ++e) {
      const int a = L.edge_faces[2 * e], b = L.edge_faces[2 * e + 1];
      if (b < 0) continue;
      if (raise(rate[b], rate[a].max() - step)) changed = true;
      if (raise(rate[a], rate[b].max() - step)) changed = true;
      int& ra = rate[a].along(side[2 * e]);
      int& rb = rate[b].along(side[2 * e + 1]);
      if (ra > rb + step) rb = ra - step, changed = true;
      if (rb > ra + step) ra = rb - step, changed = true;
    }
  }
}

GridRate face_rate(const Level& L, const BezierPatches& P, int f, const TessellateOptions& o,
                   const std::vector<double>& vertex_sharpness) {
  unsigned sides = 0;
  for (int k = 0; k < 4; ++k)
    if (L.is_boundary_edge(L.face_edges[L.face_offsets[f] + k])) sides |= 1u << k;
  const GridRate r = patch_rate(P, f, sides, o);
  const int s = semi_sharp_depth(L, f, vertex_sharpness);
  return {std::min(o.max_rate, std::max(r.u, s)), std::min(o.max_rate, std::max(r.v, s))};
}

}  // namespace

void check_tessellate_options(const TessellateOptions& o) {
  for (const double t : {o.max_spacing, o.min_spacing, o.position_tolerance, o.boundary_tolerance, o.value_tolerance,
                         o.interior_fallback_tolerance})
    if (!(t > 0) || !std::isfinite(t))
      throw ArgumentError("tessellate_limit: max_spacing and the tolerances must be positive numbers");
  if (!(o.limit_tolerance >= 0) || !std::isfinite(o.limit_tolerance))
    throw ArgumentError("tessellate_limit: limit_tolerance must be a number >= 0 (0: exact limit points only)");
  if (o.max_rate < 1 || o.max_rate > 14)
    throw ArgumentError("tessellate_limit: max_rate must be in 1..14 (got " + std::to_string(o.max_rate) + ")");
  if (!(std::isfinite(o.sx) && std::isfinite(o.sy) && o.sx != 0 && o.sy != 0 && std::isfinite(o.x0) &&
        std::isfinite(o.y0)))
    throw ArgumentError("tessellate_limit: the screen map must be finite with non-zero scales");
}

void check_tessellate_level(const Level& L, int width) {
  if (width < 2 || width > kMaxPatchWidth)
    throw ArgumentError("tessellate_limit: width must be in 2.." + std::to_string(kMaxPatchWidth) + " (got " +
                        std::to_string(width) + ")");
  if (!L.has_adjacency()) throw ArgumentError("tessellate_limit: the level needs adjacency (build_adjacency)");
  for (int f = 0; f < L.num_faces(); ++f)
    if (L.face_size(f) != 4)
      throw ArgumentError("tessellate_limit: face " + std::to_string(f) + " has " + std::to_string(L.face_size(f)) +
                          " corners; the level must be all quads (refine once more by Catmull-Clark)");
}

std::vector<double> vertex_finite_sharpness(const Level& L) {
  std::vector<double> s(L.num_vertices, 0.0);
  for (int v = 0; v < L.num_vertices; ++v)
    if (std::isfinite(L.vertex_sharpness(v))) s[v] = std::max(s[v], L.vertex_sharpness(v));
  for (int e = 0; e < L.num_edges(); ++e)
    if (std::isfinite(L.edge_sharpness[e]))
      for (int k = 0; k < 2; ++k) s[L.edge_verts[2 * e + k]] = std::max(s[L.edge_verts[2 * e + k]], L.edge_sharpness[e]);
  return s;
}

// Semi-sharp edges around face f (edges of its corners) and semi-sharp
// corners of f need ceil(s) local refinements before their faces' patches are
// exact: the grid is at least that deep, so no cell is left to limit masks at
// a semi-sharp level.
int semi_sharp_depth(const Level& L, int f, const std::vector<double>& vertex_sharpness) {
  double s = 0;
  for (int v : L.face(f)) s = std::max(s, vertex_sharpness[v]);
  return static_cast<int>(std::ceil(std::min(s, kSharpnessInfinite)));
}

bool has_boundary_edge(const Level& L, int f) {
  for (int k = L.face_offsets[f]; k < L.face_offsets[f + 1]; ++k)
    if (L.is_boundary_edge(L.face_edges[k])) return true;
  return false;
}

std::vector<GridRate> face_rates(const Level& L, const BezierPatches& P, const TessellateOptions& o) {
  std::vector<GridRate> rate(L.num_faces());
  const std::vector<double> sharpness = vertex_finite_sharpness(L);
  for_range(o.threads, L.num_faces(), 128, [&](int f0, int f1) {
    for (int f = f0; f < f1; ++f) rate[f] = face_rate(L, P, f, o, sharpness);
  });
  balance_rates(L, rate, o.max_rate_step);
  return rate;
}

}  // namespace detail

std::vector<GridRate> tessellation_rates(const Level& L, const double* values, int width, const TessellateOptions& o) {
  detail::check_tessellate_options(o);
  detail::check_tessellate_level(L, width);
  return detail::face_rates(L, build_patches(L, o.corner_rule, values, width, width, o.threads), o);
}

}  // namespace surf2d
