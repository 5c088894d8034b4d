#include "subdivide/patches.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/errors.h"
#include "core/fill_vector.h"
#include "core/parallel.h"
#include "subdivide/detail/neighbourhood.h"
#include "subdivide/evaluate.h"
#include "subdivide/limit.h"
#include "subdivide/refine_quad.h"
#include "subdivide/stencils.h"

namespace surf2d {
namespace {

bool is_inf_sharp(double s) { return std::isinf(s) && s > 0; }
bool is_semi_sharp(double s) { return s > 0 && std::isfinite(s); }
/// Sharp for the patch construction (exactness is decided separately).
bool acts_sharp(double s) { return s >= 1.0; }

int local_corner(const Level& L, int f, int v) {
  const int b = L.face_offsets[f];
  for (int i = 0; i < 4; ++i)
    if (L.face_verts[b + i] == v) return i;
  return -1;
}

int other_face(const Level& L, int e, int f) {
  const int f0 = L.edge_faces[2 * e], f1 = L.edge_faces[2 * e + 1];
  return f0 == f ? f1 : f0;
}

/// Edges of face f at its corner i: the one leaving towards corner i+1 and
/// the one arriving from corner i-1.
int edge_next(const Level& L, int f, int i) { return L.face_edges[L.face_offsets[f] + i]; }
int edge_prev(const Level& L, int f, int i) { return L.face_edges[L.face_offsets[f] + (i + 3) % 4]; }

int sharp_count(const Level& L, int v, bool& any_semi) {
  int k = 0;
  any_semi = false;
  for (int e : L.edges_of(v)) {
    const double s = L.edge_sharpness[e];
    if (is_semi_sharp(s)) any_semi = true;
    if (s > 0) ++k;
  }
  return k;
}

/// Effective valence of the interior-point formula at vertex v.
int effective_valence(const Level& L, int v) {
  if (L.vert_boundary[v]) return 4;
  int k = 0;
  for (int e : L.edges_of(v))
    if (acts_sharp(L.edge_sharpness[e])) ++k;
  return k <= 1 ? L.vert_valence(v) : 4;
}

void check_level(const Level& L, const char* what) {
  if (!L.has_adjacency()) throw ArgumentError(std::string(what) + ": the level needs adjacency (build_adjacency)");
  for (int f = 0; f < L.num_faces(); ++f)
    if (L.face_size(f) != 4)
      throw ArgumentError(std::string(what) + ": face " + std::to_string(f) + " has " +
                          std::to_string(L.face_size(f)) +
                          " corners; patches need an all-quad level (refine once more by Catmull-Clark)");
}

}  // namespace

namespace {

// classify_patch_corner() with the corner vertex's sharp edge count k (3
// stands for 3 or more) and whether one of its edges is semi-sharp.
PatchCorner classify_corner(const Level& L, int f, int i, CornerRule corner_rule, int k, bool semi) {
  const int v = L.face_verts[L.face_offsets[f] + i];
  const double corner = L.vertex_sharpness(v);
  if (semi || is_semi_sharp(corner)) return PatchCorner::Irregular;
  const int en = edge_next(L, f, i), ep = edge_prev(L, f, i);
  const bool sn = is_inf_sharp(L.edge_sharpness[en]), sp = is_inf_sharp(L.edge_sharpness[ep]);
  const bool sharp_corner = is_corner_vertex(L, v, corner_rule);
  // A corner vertex is regular only between two sharp edges of f (the
  // B-spline corner patch); elsewhere (inside, or on a crease or boundary
  // beside a smooth edge of f) no regular patch has its fixed limit point.
  if (corner > 0 && !(sn && sp)) return PatchCorner::Irregular;
  if (k == 0) {
    if (L.vert_boundary[v] || L.vert_valence(v) != 4) return PatchCorner::Irregular;
    for (int g : L.faces_of(v))
      if (L.face_size(g) != 4) return PatchCorner::Irregular;
    return PatchCorner::Smooth;
  }
  if (sn && sp) {
    // Alone between two sharp edges: regular when the vertex is fixed.
    return (k >= 3 || sharp_corner) ? PatchCorner::Corner : PatchCorner::Irregular;
  }
  if (k == 2 && !sharp_corner && (sn || sp)) {
    // The face beside f across its smooth edge must close the side.
    const int smooth_edge = sn ? ep : en;
    const int g = other_face(L, smooth_edge, f);
    if (g < 0 || L.face_size(g) != 4) return PatchCorner::Irregular;
    const int j = local_corner(L, g, v);
    if (j < 0) return PatchCorner::Irregular;
    const int gn = edge_next(L, g, j), gp = edge_prev(L, g, j);
    const int other = gn == smooth_edge ? gp : gn;
    return is_inf_sharp(L.edge_sharpness[other]) ? PatchCorner::Crease : PatchCorner::Irregular;
  }
  return PatchCorner::Irregular;
}

}  // namespace

PatchCorner classify_patch_corner(const Level& L, int f, int i, CornerRule corner_rule) {
  bool semi = false;
  const int k = sharp_count(L, L.face_verts[L.face_offsets[f] + i], semi);
  return classify_corner(L, f, i, corner_rule, std::min(k, 3), semi);
}

PatchCornerTable patch_corner_table(const Level& L) {
  PatchCornerTable t;
  t.sharp.assign(L.num_vertices, 0);
  for (int e = 0; e < L.num_edges(); ++e) {
    const double s = L.edge_sharpness[e];
    for (int k = 0; k < 2; ++k) {
      std::uint8_t& x = t.sharp[L.edge_verts[2 * e + k]];
      if (is_semi_sharp(s)) x |= 4;
      if (s > 0 && (x & 3) < 3) ++x;
    }
  }
  return t;
}

PatchCorner classify_patch_corner(const Level& L, int f, int i, CornerRule corner_rule, const PatchCornerTable& t) {
  const std::uint8_t x = t.sharp[L.face_verts[L.face_offsets[f] + i]];
  return classify_corner(L, f, i, corner_rule, x & 3, (x & 4) != 0);
}

bool is_exact_patch(const Level& L, int f, CornerRule corner_rule) {
  if (L.face_size(f) != 4) return false;
  for (int i = 0; i < 4; ++i)
    if (classify_patch_corner(L, f, i, corner_rule) == PatchCorner::Irregular) return false;
  return true;
}

bool is_exact_patch(const Level& L, int f, CornerRule corner_rule, const PatchCornerTable& t) {
  if (L.face_size(f) != 4) return false;
  for (int i = 0; i < 4; ++i)
    if (classify_patch_corner(L, f, i, corner_rule, t) == PatchCorner::Irregular) return false;
  return true;
}

namespace {

struct PatchBuilder {
  const Level& L;
  const double* values;
  int stride, width;
  const double* limit;  // width per vertex
  const int* valence;   // effective valence per vertex

  const double* val(int v) const { return values + static_cast<size_t>(v) * stride; }

  /// Interior point of face f at its corner i.
  void interior(int f, int i, double* out) const {
    const int b = L.face_offsets[f];
    const int v = L.face_verts[b + i], a = L.face_verts[b + (i + 1) % 4], d = L.face_verts[b + (i + 2) % 4],
              p = L.face_verts[b + (i + 3) % 4];
    const double n = valence[v];
    const double inv = 1.0 / (n + 5.0);
    const double *xv = val(v), *xa = val(a), *xd = val(d), *xp = val(p);
    for (int k = 0; k < width; ++k) out[k] = (n * xv[k] + 2.0 * xa[k] + 2.0 * xp[k] + xd[k]) * inv;
  }

  /// Edge point of face f next to corner i on the edge towards corner i+dir.
  void edge_point(int f, int i, int dir, double* out, double* tmp_a, double* tmp_b) const {
    const int b = L.face_offsets[f];
    const int v = L.face_verts[b + i];
    const int e = dir > 0 ? edge_next(L, f, i) : edge_prev(L, f, i);
    const int a = L.face_verts[b + (i + (dir > 0 ? 1 : 3)) % 4];
    if (acts_sharp(L.edge_sharpness[e])) {
      const double *xv = val(v), *xa = val(a);
      for (int k = 0; k < width; ++k) out[k] = (2.0 * xv[k] + xa[k]) * (1.0 / 3.0);
      return;
    }
    const int g = other_face(L, e, f);
    const int j = local_corner(L, g, v);
    interior(f, i, tmp_a);
    interior(g, j, tmp_b);
    for (int k = 0; k < width; ++k) out[k] = 0.5 * (tmp_a[k] + tmp_b[k]);
  }

  void face(int f, double* out) const {
    // out: 16 points, (r, c) at (4 r + c) * width.
    double ta[kMaxPatchWidth], tb[kMaxPatchWidth];
    auto P = [&](int r, int c) { return out + (4 * r + c) * width; };
    // Corners in (r, c): corner 0 (0,0), 1 (0,3), 2 (3,3), 3 (3,0).
    static constexpr int cr[4] = {0, 0, 3, 3}, cc[4] = {0, 3, 3, 0};
    // Interior point next to corner i.
    static constexpr int ir[4] = {1, 1, 2, 2}, ic[4] = {1, 2, 2, 1};
    // Edge points next to corner i: towards i+1 and towards i-1.
    static constexpr int nr[4] = {0, 1, 3, 2}, nc[4] = {1, 3, 2, 0};
    static constexpr int pr[4] = {1, 0, 2, 3}, pc[4] = {0, 2, 3, 1};
    const int b = L.face_offsets[f];
    for (int i = 0; i < 4; ++i) {
      const int v = L.face_verts[b + i];
      const double* lv = limit + static_cast<size_t>(v) * width;
      std::copy(lv, lv + width, P(cr[i], cc[i]));
      interior(f, i, P(ir[i], ic[i]));
      edge_point(f, i, +1, P(nr[i], nc[i]), ta, tb);
      edge_point(f, i, -1, P(pr[i], pc[i]), ta, tb);
    }
  }
};

}  // namespace

BezierPatches build_patches(const Level& L, CornerRule corner_rule, const double* values, int stride, int width,
                            int threads) {
  if (width < 1 || width > kMaxPatchWidth)
    throw ArgumentError("build_patches: width must be in 1.." + std::to_string(kMaxPatchWidth) + " (got " +
                        std::to_string(width) + ")");
  check_level(L, "build_patches");
  const int nv = L.num_vertices, nf = L.num_faces();
  FillVector<double> limit(static_cast<size_t>(nv) * width);  // (every row written by apply_limit)
  apply_limit(L, corner_rule, values, stride, limit.data(), width, width, threads);
  FillVector<int> valence(nv);
  for_range(threads, nv, 4096, [&](int v0, int v1) {
    for (int v = v0; v < v1; ++v) valence[v] = effective_valence(L, v);
  });
  BezierPatches out;
  out.width = width;
  out.points.resize(static_cast<size_t>(nf) * 16 * width);  // (every point written below, in parallel)
  out.exact.assign(nf, 0);
  const PatchBuilder builder{L, values, stride, width, limit.data(), valence.data()};
  const PatchCornerTable table = patch_corner_table(L);
  auto body = [&](int f0, int f1) {
    for (int f = f0; f < f1; ++f) {
      builder.face(f, out.point(f, 0, 0));
      out.exact[f] = is_exact_patch(L, f, corner_rule, table) ? 1 : 0;
    }
  };
  for_range(threads, nf, 256, body);
  return out;
}

BezierPatches build_patches(const Level& L, CornerRule corner_rule, const double* values, int stride, int width,
                            std::span<const int> faces) {
  if (width < 1 || width > kMaxPatchWidth)
    throw ArgumentError("build_patches: width must be in 1.." + std::to_string(kMaxPatchWidth) + " (got " +
                        std::to_string(width) + ")");
  check_level(L, "build_patches");
  const int nv = L.num_vertices, nf = L.num_faces();
  std::vector<int> corners;
  corners.reserve(4 * faces.size());
  for (int f : faces) {
    if (f < 0 || f >= nf) throw ArgumentError("build_patches: face " + std::to_string(f) + " out of range");
    for (int v : L.face(f)) corners.push_back(v);
  }
  std::sort(corners.begin(), corners.end());
  corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
  // Only the faces' corners are read (limit points, valences): the same
  // per-face arithmetic as the whole-level build, so the patches are bit-identical.
  std::vector<double> limit(static_cast<size_t>(nv) * width, 0.0);
  apply_limit_subset(L, corner_rule, corners, values, stride, limit.data(), width, width, 1);
  std::vector<int> valence(nv, 0);
  for (int v : corners) valence[v] = effective_valence(L, v);
  BezierPatches out;
  out.width = width;
  out.points.resize(faces.size() * 16 * width);  // (every point written below)
  out.exact.assign(faces.size(), 0);
  const PatchBuilder builder{L, values, stride, width, limit.data(), valence.data()};
  const PatchCornerTable table = patch_corner_table(L);
  for (size_t i = 0; i < faces.size(); ++i) {
    builder.face(faces[i], out.point(static_cast<int>(i), 0, 0));
    out.exact[i] = is_exact_patch(L, faces[i], corner_rule, table) ? 1 : 0;
  }
  return out;
}

void evaluate_patch(const BezierPatches& p, int f, double u, double v, double* out) {
  const double su = 1 - u, sv = 1 - v;
  const double bu[4] = {su * su * su, 3 * u * su * su, 3 * u * u * su, u * u * u};
  const double bv[4] = {sv * sv * sv, 3 * v * sv * sv, 3 * v * v * sv, v * v * v};
  const int w = p.width;
  for (int k = 0; k < w; ++k) out[k] = 0;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      const double wt = bv[r] * bu[c];
      const double* x = p.point(f, r, c);
      for (int k = 0; k < w; ++k) out[k] += wt * x[k];
    }
}

std::vector<double> sample_limit(const Level& L, CornerRule corner_rule, const double* values, int stride, int width,
                                 std::span<const int> faces, int m) {
  if (m < 0 || m > 6) throw ArgumentError("sample_limit: m must be in 0..6 (got " + std::to_string(m) + ")");
  if (width < 1) throw ArgumentError("sample_limit: width must be >= 1");
  if (!L.has_adjacency()) throw ArgumentError("sample_limit: the level needs adjacency");
  for (int f : faces) {
    if (f < 0 || f >= L.num_faces()) throw ArgumentError("sample_limit: face " + std::to_string(f) + " out of range");
    if (L.face_size(f) != 4) throw ArgumentError("sample_limit: face " + std::to_string(f) + " is not a quad");
  }
  const int g = (1 << m) + 1;
  std::vector<double> out(faces.size() * static_cast<size_t>(g) * g * width, 0.0);
  if (faces.empty()) return out;

  // Neighbourhood: the faces, then two rings of faces sharing a vertex.
  // Edges on the neighbourhood's own boundary stay sharp (wrong, but two
  // rings away from the targets).
  std::vector<int> sel(faces.begin(), faces.end());
  detail::grow_face_rings(L, sel, 2);
  std::vector<int> verts;
  Level S = detail::extract_faces(L, sel, verts);
  std::vector<double> cur(static_cast<size_t>(S.num_vertices) * width), next;
  for (int i = 0; i < S.num_vertices; ++i)
    for (int k = 0; k < width; ++k) cur[static_cast<size_t>(i) * width + k] = values[static_cast<size_t>(verts[i]) * stride + k];

  // Track each target's descendants with the affine map child -> root
  // parameters: root = o + s * du + t * dv.
  struct Track {
    int target, face;
    double ox, oy, ux, uy, vx, vy;
  };
  std::vector<Track> tracks;
  for (size_t t = 0; t < faces.size(); ++t) {
    const int sf = static_cast<int>(std::lower_bound(sel.begin(), sel.end(), faces[t]) - sel.begin());
    tracks.push_back({static_cast<int>(t), sf, 0, 0, 1, 0, 0, 1});
  }
  Level owned = std::move(S);
  for (int step = 0; step < m; ++step) {
    const CatmarkTable table = build_catmark_table(owned, corner_rule);
    Level child = refine_quad(owned, true, SharpnessUpdate::Decrement);
    next.assign(static_cast<size_t>(child.num_vertices) * width, 0.0);
    apply_catmark(owned, table, cur.data(), width, next.data(), width, width, true);
    cur.swap(next);
    std::vector<Track> nt;
    nt.reserve(tracks.size() * 4);
    static constexpr double px[4] = {0, 1, 1, 0}, py[4] = {0, 0, 1, 1};
    for (const Track& tr : tracks) {
      const int base = owned.face_offsets[tr.face];
      for (int i = 0; i < 4; ++i) {
        // Child for corner i: (P_i, M_i, C, M_{i-1}) in the parent's parameters.
        const int ip = (i + 3) % 4, in1 = (i + 1) % 4;
        const double Pi_x = px[i], Pi_y = py[i];
        const double Mi_x = 0.5 * (px[i] + px[in1]), Mi_y = 0.5 * (py[i] + py[in1]);
        const double Mp_x = 0.5 * (px[i] + px[ip]), Mp_y = 0.5 * (py[i] + py[ip]);
        auto map = [&](double s, double t, double& X, double& Y) {
          X = tr.ox + s * tr.ux + t * tr.vx;
          Y = tr.oy + s * tr.uy + t * tr.vy;
        };
        Track c{tr.target, base + i, 0, 0, 0, 0, 0, 0};
        double ax, ay, bx, by, qx, qy;
        map(Pi_x, Pi_y, ax, ay);
        map(Mi_x, Mi_y, bx, by);
        map(Mp_x, Mp_y, qx, qy);
        c.ox = ax;
        c.oy = ay;
        c.ux = bx - ax;
        c.uy = by - ay;
        c.vx = qx - ax;
        c.vy = qy - ay;
        nt.push_back(c);
      }
    }
    tracks.swap(nt);
    owned = std::move(child);
  }
  // The limit only at the tracked faces' corners (the samples), with the
  // same per-vertex arithmetic as apply_limit() (so the same bits): 10k
  // irregular mesh, 0.6 M of the 3.4 M vertices of the refined neighbourhoods.
  std::vector<std::uint8_t> wanted(static_cast<size_t>(owned.num_vertices), 0);
  std::vector<int> corners;
  corners.reserve(tracks.size() * 2);
  for (const Track& tr : tracks)
    for (int v : owned.face(tr.face))
      if (!wanted[v]) {
        wanted[v] = 1;
        corners.push_back(v);
      }
  FillVector<double> lim(cur.size());  // (only the rows of `corners` are written and read)
  apply_limit_subset(owned, corner_rule, corners, cur.data(), width, lim.data(), width, width, 1);
  const double scale = g - 1;
  static constexpr double cx[4] = {0, 1, 1, 0}, cy[4] = {0, 0, 1, 1};
  for (const Track& tr : tracks) {
    const int base = owned.face_offsets[tr.face];
    for (int i = 0; i < 4; ++i) {
      const double X = tr.ox + cx[i] * tr.ux + cy[i] * tr.vx, Y = tr.oy + cx[i] * tr.uy + cy[i] * tr.vy;
      const int ci = static_cast<int>(std::lround(X * scale)), cj = static_cast<int>(std::lround(Y * scale));
      const int v = owned.face_verts[base + i];
      double* dst = out.data() + ((static_cast<size_t>(tr.target) * g + cj) * g + ci) * width;
      const double* src = lim.data() + static_cast<size_t>(v) * width;
      std::copy(src, src + width, dst);
    }
  }
  return out;
}

}  // namespace surf2d
