#include "subdivide/tessellate.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <span>
#include <string>
#include <utility>

#include "core/errors.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "subdivide/detail/neighbourhood.h"
#include "subdivide/detail/tessellate_rates.h"
#include "subdivide/evaluate.h"
#include "subdivide/patches.h"
#include "subdivide/refine_quad.h"
#include "subdivide/sharpness.h"
#include "subdivide/stencils.h"

namespace surf2d {
namespace {

using detail::check_tessellate_level;
using detail::check_tessellate_options;
using detail::face_rates;
using detail::has_boundary_edge;
using detail::semi_sharp_depth;
using detail::vertex_finite_sharpness;

int local_corner(const Level& L, int f, int v) {
  const int b = L.face_offsets[f];
  for (int i = 0; i < 4; ++i)
    if (L.face_verts[b + i] == v) return i;
  return 0;
}

// Corner i of a face as (row, column) of its Bezier points.
constexpr int kCornerR[4] = {0, 0, 3, 3}, kCornerC[4] = {0, 3, 3, 0};

struct Layout {
  std::vector<GridRate> rate;
  std::vector<int> edge_rate, edge_owner;
  std::vector<long long> edge_base, face_base;  // first vertex of an edge's / a face's own points
  std::vector<long long> out_face, out_corner;  // first output face / face-vertex slot per level face
  long long vertices = 0, faces = 0, corners = 0;
};

// The along-edge rate of face f at its edge e.
int along_rate(const Level& L, const std::vector<GridRate>& rate, int f, int e) {
  const int b = L.face_offsets[f];
  for (int s = 0; s < 4; ++s)
    if (L.face_edges[b + s] == e) return rate[f].along(s);
  return rate[f].u;
}

Layout make_layout(const Level& L, std::vector<GridRate> rate) {
  Layout y;
  const int E = L.num_edges(), F = L.num_faces();
  y.rate = std::move(rate);
  y.edge_rate.assign(E, 1);
  y.edge_owner.assign(E, -1);
  for (int e = 0; e < E; ++e) {
    const int f0 = L.edge_faces[2 * e], f1 = L.edge_faces[2 * e + 1];
    const int r0 = along_rate(L, y.rate, f0, e), r1 = f1 >= 0 ? along_rate(L, y.rate, f1, e) : -1;
    const bool second = f1 >= 0 && (r1 > r0 || (r1 == r0 && f1 < f0));
    y.edge_owner[e] = second ? f1 : f0;
    y.edge_rate[e] = second ? r1 : r0;
  }
  long long next = L.num_vertices;
  y.edge_base.resize(E);
  for (int e = 0; e < E; ++e) {
    y.edge_base[e] = next;
    next += (1LL << y.edge_rate[e]) - 1;
  }
  y.face_base.resize(F);
  y.out_face.resize(F + 1);
  y.out_corner.resize(F + 1);
  long long faces = 0, corners = 0;
  for (int f = 0; f < F; ++f) {
    const long long nu = 1LL << y.rate[f].u, nv = 1LL << y.rate[f].v;
    y.face_base[f] = next;
    next += (nu - 1) * (nv - 1);
    y.out_face[f] = faces, y.out_corner[f] = corners;
    long long tris = 0;
    for (int s = 0; s < 4; ++s)
      tris += (1LL << y.edge_rate[L.face_edges[L.face_offsets[f] + s]]) + (s % 2 == 0 ? nu : nv) - 2;
    faces += (nu - 2) * (nv - 2) + tris;
    corners += 4 * (nu - 2) * (nv - 2) + 3 * tris;
  }
  y.out_face[F] = faces, y.out_corner[F] = corners;
  y.vertices = next, y.faces = faces, y.corners = corners;
  return y;
}

// Writes values of one face's grid points into the output.
struct Writer {
  const Level& L;
  const Layout& y;
  int width;
  LimitTessellation& out;

  // Output vertex of grid point (i, j) of face f (nu = 2^rate.u points
  // along u, nv along v), or -1 when the face does not write it (corners,
  // points of edges another face owns).
  long long slot(int f, int nu, int nv, int i, int j) const {
    const bool bi = i == 0 || i == nu, bj = j == 0 || j == nv;
    if (bi && bj) return -1;
    if (!bi && !bj) return y.face_base[f] + static_cast<long long>(j - 1) * (nu - 1) + (i - 1);
    int s, k, n;
    if (j == 0) s = 0, k = i, n = nu;
    else if (i == nu) s = 1, k = j, n = nv;
    else if (j == nv) s = 2, k = nu - i, n = nu;
    else s = 3, k = nv - j, n = nv;
    const int b = L.face_offsets[f];
    const int e = L.face_edges[b + s];
    if (y.edge_owner[e] != f) return -1;
    const bool fwd = L.face_verts[b + s] == L.edge_verts[2 * e];
    return y.edge_base[e] + (fwd ? k : n - k) - 1;
  }
  void put(long long v, const double* x) const {
    out.positions[v] = {x[0], x[1]};
    const int c = width - 2;
    std::copy(x + 2, x + width, out.values.data() + v * c);
  }
};

// Cubic Bernstein weights at i / n, i = 0..n (4 each).
std::vector<double> bernstein(int n) {
  std::vector<double> bern(static_cast<size_t>(n + 1) * 4);
  for (int i = 0; i <= n; ++i) {
    const double u = static_cast<double>(i) / n, s = 1 - u;
    double* b = bern.data() + 4 * i;
    b[0] = s * s * s, b[1] = 3 * u * s * s, b[2] = 3 * u * u * s, b[3] = u * u * u;
  }
  return bern;
}

// Closed-form evaluation of an exact patch on its whole grid.
void evaluate_grid(const BezierPatches& P, int f, int nu, int nv, const Writer& w) {
  const int W = P.width;
  const std::vector<double> bern_u = bernstein(nu), bern_v = nv == nu ? bern_u : bernstein(nv);
  std::vector<double> row(4 * W), x(W);
  for (int j = 0; j <= nv; ++j) {
    const double* bv = bern_v.data() + 4 * j;
    for (int c = 0; c < 4; ++c)
      for (int k = 0; k < W; ++k) {
        double a = 0;
        for (int r = 0; r < 4; ++r) a += bv[r] * P.point(f, r, c)[k];
        row[c * W + k] = a;
      }
    for (int i = 0; i <= nu; ++i) {
      const long long v = w.slot(f, nu, nv, i, j);
      if (v < 0) continue;
      const double* bu = bern_u.data() + 4 * i;
      for (int k = 0; k < W; ++k)
        x[k] = bu[0] * row[k] + bu[1] * row[W + k] + bu[2] * row[2 * W + k] + bu[3] * row[3 * W + k];
      w.put(v, x.data());
    }
  }
}

// Descendant of an inexact face being evaluated, in the local level: its
// parameters in the face's domain are o + s * U + t * V.
struct Track {
  int target;  // index of the face in the group
  int face;    // face of the local level
  double ox, oy, ux, uy, vx, vy;
};

struct LocalStats {
  int deepest = 0;
  long long faces = 0;
  long long approximated = 0;  // descendants evaluated from a patch within limit_tolerance
};

// One inexact face of a group: its grid and which grid points are done.
struct Target {
  int face, nu, nv, rate;  // rate: the deeper of the two (a descendant that deep is one grid cell or less)
  bool boundary;
  int semi_sharp;  // steps before the corners' limit masks hold (semi_sharp_depth())
  std::vector<std::uint8_t> done;
};

// Largest deviation, on screen (x, y) and in the other channels, of the
// parent's patch `pp` (16 points of width W) from the limit points at its
// edge midpoints and centre, which are corners of its four children's
// patches P(first + i) (children in the order made below: child i at parent
// corner i, its corner 1 on the parent's edge i, its corner 2 at the centre).
void approximation_error(const double* pp, int W, const BezierPatches& P, int first, const TessellateOptions& o,
                         double& pos_err, double& val_err) {
  static constexpr double mu[4] = {0.5, 1, 0.5, 0}, mv[4] = {0, 0.5, 1, 0.5};
  double x[kMaxPatchWidth];
  pos_err = 0, val_err = 0;
  auto compare = [&](double u, double v, const double* limit) {
    const double su = 1 - u, sv = 1 - v;
    const double bu[4] = {su * su * su, 3 * u * su * su, 3 * u * u * su, u * u * u};
    const double bv[4] = {sv * sv * sv, 3 * v * sv * sv, 3 * v * v * sv, v * v * v};
    std::fill(x, x + W, 0.0);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        const double wt = bv[r] * bu[c];
        const double* q = pp + (4 * r + c) * W;
        for (int k = 0; k < W; ++k) x[k] += wt * q[k];
      }
    pos_err = std::max(pos_err, std::hypot((x[0] - limit[0]) * o.sx, (x[1] - limit[1]) * o.sy));
    for (int k = 2; k < W; ++k) val_err = std::max(val_err, std::fabs(x[k] - limit[k]));
  };
  for (int i = 0; i < 4; ++i) compare(mu[i], mv[i], P.point(first + i, 0, 3));
  compare(0.5, 0.5, P.point(first, 3, 3));
}

// Feature-adaptive evaluation of a group of inexact faces that share an
// irregular corner (see the header): the faces and two rings of neighbours
// are refined together, one Catmull-Clark step at a time. At every depth a
// descendant is evaluated from its patch when the patch is exact, when the
// descendant is one grid cell (depth == the face's rate), or when its
// parent's patch was within o.limit_tolerance of the limit (measured at the
// parent's edge midpoints and centre; the patches' deviation shrinks with
// every step). Only the others are refined again.
void evaluate_group(const Level& L, const double* values, int W, const TessellateOptions& o,
                    std::span<const int> faces, const Layout& y, const Writer& w,
                    const std::vector<double>& sharpness, LocalStats& stats) {
  const CornerRule rule = o.corner_rule;
  std::vector<int> sel(faces.begin(), faces.end());
  detail::grow_face_rings(L, sel, 2);
  std::vector<int> verts;
  Level S = detail::extract_faces(L, sel, verts);
  std::vector<double> cur(static_cast<size_t>(S.num_vertices) * W), next;
  for (int i = 0; i < S.num_vertices; ++i)
    std::copy(values + static_cast<size_t>(verts[i]) * W, values + static_cast<size_t>(verts[i]) * W + W,
              cur.data() + static_cast<size_t>(i) * W);
  std::vector<Target> targets;
  std::vector<Track> tracks, keep;
  for (int f : faces) {
    const int nu = 1 << y.rate[f].u, nv = 1 << y.rate[f].v;
    targets.push_back({f, nu, nv, y.rate[f].max(), has_boundary_edge(L, f), semi_sharp_depth(L, f, sharpness),
                       std::vector<std::uint8_t>(static_cast<size_t>(nu + 1) * (nv + 1), 0)});
    const int root = static_cast<int>(std::lower_bound(sel.begin(), sel.end(), f) - sel.begin());
    tracks.push_back({static_cast<int>(targets.size()) - 1, root, 0, 0, 1, 0, 0, 1});
  }
  // The patches of the kept tracks' parents (16 * W each), and per track
  // the index of its parent in it (-1: the roots).
  std::vector<double> parents, kept_patches;
  std::vector<int> parent_of(tracks.size(), -1), next_parent_of;
  std::vector<int> track_faces;
  std::vector<double> parent_error;
  double x[kMaxPatchWidth];
  for (int depth = 0;; ++depth) {
    track_faces.clear();
    for (const Track& t : tracks) track_faces.push_back(t.face);
    const BezierPatches P = build_patches(S, rule, cur.data(), W, W, track_faces);
    parent_error.assign(2 * (parents.size() / (16 * static_cast<size_t>(W))), -1.0);  // (position, values) per parent
    keep.clear();
    kept_patches.clear();
    for (size_t ti = 0; ti < tracks.size(); ++ti) {
      const Track& t = tracks[ti];
      Target& g = targets[t.target];
      bool close = false;  // the parent's patch was close enough: so is this one
      if (!P.exact[ti] && depth < g.rate && depth > g.semi_sharp && parent_of[ti] >= 0 && o.limit_tolerance > 0) {
        const int pi = parent_of[ti];
        if (parent_error[2 * pi] < 0) {
          const size_t first = ti & ~size_t{3};  // (the four children of a parent are consecutive)
          approximation_error(parents.data() + static_cast<size_t>(pi) * 16 * W, W, P, static_cast<int>(first), o,
                              parent_error[2 * pi], parent_error[2 * pi + 1]);
        }
        const double ptol = g.boundary ? std::min(o.limit_tolerance, o.boundary_tolerance) : o.limit_tolerance;
        close = parent_error[2 * pi] <= ptol && parent_error[2 * pi + 1] <= 0.5 * o.value_tolerance;
        stats.approximated += close;
      }
      if (!P.exact[ti] && depth < g.rate && !close) {
        keep.push_back(t);
        const double* pp = P.point(static_cast<int>(ti), 0, 0);
        kept_patches.insert(kept_patches.end(), pp, pp + 16 * W);
        continue;
      }
      // Grid points of the descendant's square (exact dyadic arithmetic).
      // (A descendant spans 2^-depth of the face in u and v: i0..i1 may be
      // empty where the grid is coarser along u, j0..j1 along v.)
      const int nu = g.nu, nv = g.nv;
      const double xs[2] = {t.ox, t.ox + t.ux + t.vx}, ys[2] = {t.oy, t.oy + t.uy + t.vy};
      const int i0 = static_cast<int>(std::ceil(std::min(xs[0], xs[1]) * nu - 1e-9));
      const int i1 = static_cast<int>(std::floor(std::max(xs[0], xs[1]) * nu + 1e-9));
      const int j0 = static_cast<int>(std::ceil(std::min(ys[0], ys[1]) * nv - 1e-9));
      const int j1 = static_cast<int>(std::floor(std::max(ys[0], ys[1]) * nv + 1e-9));
      const double det = t.ux * t.vy - t.uy * t.vx;
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          std::uint8_t& d = g.done[static_cast<size_t>(j) * (nu + 1) + i];
          if (d) continue;
          d = 1;
          const long long v = w.slot(g.face, nu, nv, i, j);
          if (v < 0) continue;
          const double X = static_cast<double>(i) / nu - t.ox, Y = static_cast<double>(j) / nv - t.oy;
          const double su = (X * t.vy - Y * t.vx) / det, sv = (t.ux * Y - t.uy * X) / det;
          evaluate_patch(P, static_cast<int>(ti), std::clamp(su, 0.0, 1.0), std::clamp(sv, 0.0, 1.0), x);
          w.put(v, x);
        }
    }
    if (keep.empty()) break;
    stats.deepest = std::max(stats.deepest, depth + 1);
    // One Catmull-Clark step of the neighbourhood, then keep the children
    // of the open descendants and two rings around them.
    const CatmarkTable table = build_catmark_table(S, rule);
    const Level child = refine_quad(S, true, SharpnessUpdate::Decrement);
    next.assign(static_cast<size_t>(child.num_vertices) * W, 0.0);
    apply_catmark(S, table, cur.data(), W, next.data(), W, W, true);
    stats.faces += child.num_faces();
    static constexpr double px[4] = {0, 1, 1, 0}, py[4] = {0, 0, 1, 1};
    tracks.clear();
    next_parent_of.clear();
    for (size_t k = 0; k < keep.size(); ++k) {
      const Track& t = keep[k];
      const int base = S.face_offsets[t.face];
      for (int i = 0; i < 4; ++i) {
        // Child at corner i: (P_i, M_i, C, M_{i-1}) in the parent's parameters.
        const int ip = (i + 3) % 4, in = (i + 1) % 4;
        const double ax = px[i], ay = py[i];
        const double bx = 0.5 * (px[i] + px[in]), by = 0.5 * (py[i] + py[in]);
        const double qx = 0.5 * (px[i] + px[ip]), qy = 0.5 * (py[i] + py[ip]);
        auto map_x = [&t](double a, double b) { return t.ox + a * t.ux + b * t.vx; };
        auto map_y = [&t](double a, double b) { return t.oy + a * t.uy + b * t.vy; };
        Track c{t.target, base + i, map_x(ax, ay), map_y(ax, ay), 0, 0, 0, 0};
        c.ux = map_x(bx, by) - c.ox, c.uy = map_y(bx, by) - c.oy;
        c.vx = map_x(qx, qy) - c.ox, c.vy = map_y(qx, qy) - c.oy;
        tracks.push_back(c);
        next_parent_of.push_back(static_cast<int>(k));
      }
    }
    parents.swap(kept_patches);
    parent_of.swap(next_parent_of);
    sel.clear();
    for (const Track& t : tracks) sel.push_back(t.face);
    detail::grow_face_rings(child, sel, 2);
    S = detail::extract_faces(child, sel, verts);
    cur.resize(static_cast<size_t>(S.num_vertices) * W);
    for (int i = 0; i < S.num_vertices; ++i)
      std::copy(next.data() + static_cast<size_t>(verts[i]) * W, next.data() + static_cast<size_t>(verts[i]) * W + W,
                cur.data() + static_cast<size_t>(i) * W);
    for (Track& t : tracks) t.face = static_cast<int>(std::lower_bound(sel.begin(), sel.end(), t.face) - sel.begin());
  }
}

// Output faces of level face f: quads of the interior grid, then per side a
// strip of triangles joining the side's edge points to the inner ring.
void emit_faces(const Level& L, const Layout& y, int f, LimitTessellation& out) {
  const int nu = 1 << y.rate[f].u, nv = 1 << y.rate[f].v;
  const int b = L.face_offsets[f];
  long long of = y.out_face[f], oc = y.out_corner[f];
  auto g = [&](int i, int j) { return static_cast<int>(y.face_base[f] + static_cast<long long>(j - 1) * (nu - 1) + (i - 1)); };
  auto face = [&](std::initializer_list<int> vs) {
    for (int v : vs) out.face_vertices[oc++] = v;
    out.source_face[of] = f;
    out.face_offsets[++of] = static_cast<int>(oc);
  };
  for (int j = 1; j + 1 < nv; ++j)
    for (int i = 1; i + 1 < nu; ++i) face({g(i, j), g(i + 1, j), g(i + 1, j + 1), g(i, j + 1)});
  for (int s = 0; s < 4; ++s) {
    const int n = s % 2 == 0 ? nu : nv;  // grid points along this side
    const int e = L.face_edges[b + s];
    const int a = 1 << y.edge_rate[e];
    const bool fwd = L.face_verts[b + s] == L.edge_verts[2 * e];
    const int c0 = L.face_verts[b + s], c1 = L.face_verts[b + (s + 1) % 4];
    auto outer = [&](int k) {
      if (k == 0) return c0;
      if (k == a) return c1;
      return static_cast<int>(y.edge_base[e] + (fwd ? k : a - k) - 1);
    };
    auto inner = [&](int m) {
      switch (s) {
        case 0: return g(m + 1, 1);
        case 1: return g(nu - 1, m + 1);
        case 2: return g(nu - 1 - m, nv - 1);
        default: return g(1, nv - 1 - m);
      }
    };
    // Zipper: outer points k / a, inner points (m + 1) / n along the side;
    // advance the one whose next segment's midpoint comes first.
    const int last = n - 2;
    int k = 0, m = 0;
    while (k < a || m < last) {
      const bool advance_outer = k < a && (m == last || static_cast<long long>(2 * k + 1) * n <
                                                            static_cast<long long>(2 * m + 3) * a);
      if (advance_outer) {
        face({outer(k), outer(k + 1), inner(m)});
        ++k;
      } else {
        face({outer(k), inner(m + 1), inner(m)});
        ++m;
      }
    }
  }
}

}  // namespace

long long tessellation_vertices(const Level& L, const std::vector<GridRate>& rates) {
  return make_layout(L, rates).vertices;
}

LimitTessellation tessellate_limit(const Level& L, const double* values, int W, const TessellateOptions& o) {
  check_tessellate_options(o);
  check_tessellate_level(L, W);
  const int F = L.num_faces();
  const BezierPatches P = build_patches(L, o.corner_rule, values, W, W, o.threads);
  const Layout y = make_layout(L, face_rates(L, P, o));
  LimitTessellation out;
  out.planned_vertices = y.vertices, out.planned_faces = y.faces;
  if (o.max_vertices > 0 && y.vertices > o.max_vertices) {
    out.over_budget = true;  // (nothing allocated: the caller chooses another way)
    return out;
  }
  if (o.on_size) o.on_size(y.vertices, y.faces);
  if (y.vertices > INT_MAX || y.corners > INT_MAX || y.faces >= INT_MAX)
    throw ArgumentError("tessellate_limit: the tessellation would have " + std::to_string(y.vertices) +
                        " vertices and " + std::to_string(y.corners) +
                        " face corners (more than 2^31 - 1); use a smaller image or a larger max_spacing");
  out.channels = W - 2;
  out.positions.resize(y.vertices);
  out.values.resize(static_cast<size_t>(y.vertices) * (W - 2));
  out.face_offsets.assign(y.faces + 1, 0);
  out.face_vertices.resize(y.corners);
  out.source_face.resize(y.faces);
  const Writer writer{L, y, W, out};
  const std::vector<double> sharpness = vertex_finite_sharpness(L);

  // The level's vertices: their limit points (the patches' corners), except
  // where a semi-sharp edge or corner meets the vertex: its limit mask holds
  // only once the sharpness has run out, ceil(s) steps later, so those are
  // refined locally first (sample_limit(); e.g. the binary scheme's level 2
  // keeps the control mesh's sharpness).
  for_range(o.threads, L.num_vertices, 4096, [&](int v0, int v1) {
    std::vector<double> zero(W, 0.0);
    for (int v = v0; v < v1; ++v) {
      const auto faces = L.faces_of(v);
      if (faces.empty()) {
        writer.put(v, zero.data());
        continue;
      }
      const int i = local_corner(L, faces[0], v);
      // (sample_limit refines at most 6 steps)
      const int depth = std::min(6, static_cast<int>(std::ceil(std::min(sharpness[v], kSharpnessInfinite))));
      if (depth == 0) {
        writer.put(v, P.point(faces[0], kCornerR[i], kCornerC[i]));
        continue;
      }
      const int f[1] = {faces[0]};
      const int g = (1 << depth) + 1;
      const std::vector<double> grid = sample_limit(L, o.corner_rule, values, W, W, f, depth);
      static constexpr int kGridI[4] = {0, 1, 1, 0}, kGridJ[4] = {0, 0, 1, 1};  // corner i at (i, j) / (g - 1)
      writer.put(v, grid.data() + (static_cast<size_t>(kGridJ[i] * (g - 1)) * g + kGridI[i] * (g - 1)) * W);
    }
  });
  // Inexact faces in groups, one per irregular vertex (the face's lowest
  // irregular corner), refined together: faces around one extraordinary
  // vertex share their neighbourhood.
  std::vector<std::pair<int, int>> keyed;  // (vertex, face)
  const PatchCornerTable corner_table = patch_corner_table(L);
  for (int f = 0; f < F; ++f) {
    if (P.exact[f]) continue;
    int key = INT_MAX;
    const int b = L.face_offsets[f];
    for (int i = 0; i < 4; ++i)
      if (classify_patch_corner(L, f, i, o.corner_rule, corner_table) == PatchCorner::Irregular)
        key = std::min(key, L.face_verts[b + i]);
    keyed.emplace_back(key, f);  // (INT_MAX: none found; cannot happen for an inexact face)
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<int> group_faces(keyed.size()), group_start{0};
  for (size_t i = 0; i < keyed.size(); ++i) {
    group_faces[i] = keyed[i].second;
    if (i + 1 == keyed.size() || keyed[i + 1].first != keyed[i].first) group_start.push_back(static_cast<int>(i + 1));
  }
  const int groups = static_cast<int>(group_start.size()) - 1;
  std::vector<LocalStats> stats(std::max(groups, 0));
  const ProgressStage progress("tessellating the limit surface", F);  // (core/progress.h)
  for_range(o.threads, groups, 1, [&](int g0, int g1) {
    for (int g = g0; g < g1; ++g) {
      const std::span<const int> members(group_faces.data() + group_start[g], group_start[g + 1] - group_start[g]);
      evaluate_group(L, values, W, o, members, y, writer, sharpness, stats[g]);
      progress_add(static_cast<long long>(members.size()));
    }
  });
  for_range(o.threads, F, 16, [&](int f0, int f1) {
    for (int f = f0; f < f1; ++f) {
      if (P.exact[f]) evaluate_grid(P, f, 1 << y.rate[f].u, 1 << y.rate[f].v, writer);
      emit_faces(L, y, f, out);
    }
    progress_add(f1 - f0 - std::count(P.exact.begin() + f0, P.exact.begin() + f1, std::uint8_t{0}));
  });
  for (const LocalStats& st : stats) {
    out.deepest = std::max(out.deepest, st.deepest);
    out.local_faces += st.faces;
    out.approximated += st.approximated;
  }
  for (int f = 0; f < F; ++f) out.max_rate = std::max(out.max_rate, y.rate[f].max());
  out.refined_faces = static_cast<int>(group_faces.size());
  out.exact_faces = F - out.refined_faces;
  return out;
}

}  // namespace surf2d
