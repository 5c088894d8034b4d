// Per-face patch levels of the vector export (detail/vector_patches.h):
// regular faces of level L - 1 written as one patch instead of their four
// children of level L.
//
// A quad of level L - 1 whose four corners are regular interior vertices
// (valence 4, no sharpness) is a uniform bicubic B-spline patch, and the
// Catmull-Clark step splits it into its four children exactly: the children's
// Bezier patches are its de Casteljau quarters. Where the parent's bilinear
// colour already meets the tolerance, one patch replaces four. Each candidate
// is also checked numerically: its quarters must equal the children's patches
// (this catches edits of level L and anything else that makes the children
// differ), so the coarse patch is the same surface, not an approximation.
//
// The coarse patch's corners take the level-L bits of the same vertices (the
// limit point computed at level L), so every corner the fine patches share
// with it is the same bits. Its sides are exact unions of the fine sides
// beside it (a T-junction where a fine neighbour splits the side: the same
// curve, the fine side's split points lie on the coarse cubic to rounding);
// build_vector_surface() gives the split points on such a side the coarse
// side's linear colour, so colour is continuous across it too.
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "interchange/detail/vector_patches.h"

namespace surf2d::detail::vector_export {
namespace {

/// True when a and b agree to rounding (relative 1e-8, absolute 1e-8).
bool same_value(double a, double b) { return std::fabs(a - b) <= 1e-8 * (1 + std::max(std::fabs(a), std::fabs(b))); }

/// The 4 x 4 B-spline control vertices of quad p (G[r][c], r along corner
/// 0 -> 3, c along corner 0 -> 1; the face is G[1..2][1..2]) when its four
/// corners are interior vertices of valence 4 with only quads around them;
/// false otherwise.
bool control_grid(const Level& P, int p, int G[4][4]) {
  const int b = P.face_offsets[p];
  int v[4];
  for (int i = 0; i < 4; ++i) v[i] = P.face_verts[b + i];
  for (int i = 0; i < 4; ++i) {
    if (P.vert_valence(v[i]) != 4 || P.faces_of(v[i]).size() != 4) return false;
    for (int g : P.faces_of(v[i]))
      if (P.face_size(g) != 4) return false;
  }
  G[1][1] = v[0], G[1][2] = v[1], G[2][2] = v[2], G[2][1] = v[3];
  // Across side i the neighbour g runs the side the other way: its corner t
  // is v[i + 1], t + 1 is v[i], t + 2 the far vertex beside v[i], t + 3 the
  // far vertex beside v[i + 1].
  constexpr int kNear[4][2] = {{0, 1}, {1, 3}, {3, 2}, {2, 0}};  // (r, c) of the far vertex beside v[i]
  constexpr int kNext[4][2] = {{0, 2}, {2, 3}, {3, 1}, {1, 0}};  // beside v[i + 1]
  for (int i = 0; i < 4; ++i) {
    const int e = P.face_edges[b + i];
    if (P.is_boundary_edge(e)) return false;
    const int g = P.edge_faces[2 * e] == p ? P.edge_faces[2 * e + 1] : P.edge_faces[2 * e];
    const int gb = P.face_offsets[g];
    int t = 0;
    while (t < 4 && P.face_verts[gb + t] != v[(i + 1) % 4]) ++t;
    if (t == 4 || P.face_verts[gb + (t + 1) % 4] != v[i]) return false;
    G[kNear[i][0]][kNear[i][1]] = P.face_verts[gb + (t + 2) % 4];
    G[kNext[i][0]][kNext[i][1]] = P.face_verts[gb + (t + 3) % 4];
  }
  // Diagonal corners: the vertex opposite v[i] in the fourth face around it.
  constexpr int kDiag[4][2] = {{0, 0}, {0, 3}, {3, 3}, {3, 0}};
  const int side_pts[4][2][2] = {{{0, 1}, {1, 0}}, {{1, 3}, {0, 2}}, {{3, 2}, {2, 3}}, {{2, 0}, {3, 1}}};
  for (int i = 0; i < 4; ++i) {
    const int x = G[side_pts[i][0][0]][side_pts[i][0][1]], y = G[side_pts[i][1][0]][side_pts[i][1][1]];
    int found = -1;
    for (int g : P.faces_of(v[i])) {
      const int gb = P.face_offsets[g];
      bool hx = false, hy = false;
      for (int k = 0; k < 4; ++k) hx = hx || P.face_verts[gb + k] == x, hy = hy || P.face_verts[gb + k] == y;
      if (!(hx && hy)) continue;
      for (int k = 0; k < 4; ++k)
        if (P.face_verts[gb + k] == v[i]) found = P.face_verts[gb + (k + 2) % 4];
    }
    if (found < 0) return false;
    G[kDiag[i][0]][kDiag[i][1]] = found;
  }
  return true;
}

/// Bezier points (16 x W, (r, c) at (4 r + c) W) of the uniform bicubic
/// B-spline patch of control vertices G (values: W per vertex).
void bspline_to_bezier(const int G[4][4], const double* values, double* out) {
  // Per direction: b0 = (P0 + 4 P1 + P2) / 6, b1 = (2 P1 + P2) / 3,
  // b2 = (P1 + 2 P2) / 3, b3 = (P1 + 4 P2 + P3) / 6.
  auto convert = [](const double* P0, const double* P1, const double* P2, const double* P3, int stride, double* o,
                    int ostride) {
    for (int k = 0; k < W; ++k) {
      o[k] = (P0[k] + 4 * P1[k] + P2[k]) / 6;
      o[ostride + k] = (2 * P1[k] + P2[k]) / 3;
      o[2 * ostride + k] = (P1[k] + 2 * P2[k]) / 3;
      o[3 * ostride + k] = (P1[k] + 4 * P2[k] + P3[k]) / 6;
    }
    (void)stride;
  };
  double rows[4][4 * W];  // rows of G converted along u
  for (int r = 0; r < 4; ++r)
    convert(values + W * G[r][0], values + W * G[r][1], values + W * G[r][2], values + W * G[r][3], W, rows[r], W);
  for (int c = 0; c < 4; ++c)
    convert(rows[0] + c * W, rows[1] + c * W, rows[2] + c * W, rows[3] + c * W, W, out + c * W, 4 * W);
}

/// Lattice (7 x 7 points of W channels, row = v index, column = u index) index
/// of child i's Bezier point (r, c); child i is the quad at parent corner i
/// (refine_quad.h: (v_i, EP(e_i), FP, EP(e_i-1))), its u along parent side i.
int child_lattice(int i, int r, int c) {
  switch (i) {
    case 0: return r * 7 + c;              // parent (u, v) = (s / 2, t / 2)
    case 1: return c * 7 + (6 - r);        // (1 - t / 2, s / 2)
    case 2: return (6 - r) * 7 + (6 - c);  // (1 - s / 2, 1 - t / 2)
    default: return (6 - c) * 7 + r;       // (t / 2, 1 - s / 2)
  }
}

}  // namespace

CoarseFaces find_coarse_faces(const EditEvaluator& eval, int L, CornerRule rule, const BezierPatches& fine,
                              const ColorSpaceOps& ops, double allowed, int threads) {
  CoarseFaces out;
  const Level& fine_level = eval.topology(L);
  out.parent_of.assign(fine_level.num_faces(), -1);
  const Level& P = eval.topology(L - 1);
  const auto& pos = eval.positions(L - 1);
  const auto& col = eval.colors(L - 1);
  FillVector<double> values(static_cast<size_t>(P.num_vertices) * W);  // (every entry written below)
  for (int v = 0; v < P.num_vertices; ++v) {
    values[W * v] = pos[v].x;
    values[W * v + 1] = pos[v].y;
    for (int k = 0; k < 3; ++k) values[W * v + 2 + k] = col[v][k];
  }
  // Candidates: quads with four regular interior corners whose children
  // (faces face_offsets[p] + i of level L) are exact patches.
  // (Each face's test reads only the level: in parallel, then listed in face order.)
  const PatchCornerTable table = patch_corner_table(P);
  std::vector<std::uint8_t> is_cand(P.num_faces(), 0);
  for_range(threads, P.num_faces(), 1024, [&](int p0, int p1) {
    for (int p = p0; p < p1; ++p) {
      if (P.face_size(p) != 4) continue;
      bool ok = true;
      for (int i = 0; i < 4 && ok; ++i)
        ok = classify_patch_corner(P, p, i, rule, table) == PatchCorner::Smooth && fine.exact[P.face_offsets[p] + i];
      int G[4][4];
      is_cand[p] = ok && control_grid(P, p, G);
    }
  });
  std::vector<int> cand;
  for (int p = 0; p < P.num_faces(); ++p)
    if (is_cand[p]) cand.push_back(p);
  if (cand.empty()) return out;
  BezierPatches coarse;
  coarse.width = W;
  coarse.points.resize(cand.size() * 16 * W);
  coarse.exact.assign(cand.size(), 1);
  std::vector<std::uint8_t> keep(cand.size(), 0);
  for_range(threads, static_cast<int>(cand.size()), 256, [&](int t0, int t1) {
    std::vector<double> rows, lat;
    SplitScratch scratch;
    for (int t = t0; t < t1; ++t) {
      const int first_child = P.face_offsets[cand[t]];
      double* patch = coarse.point(t, 0, 0);
      int G[4][4];
      control_grid(P, cand[t], G);  // (true: a candidate)
      bspline_to_bezier(G, values.data(), patch);
      // Corners: the level-L bits of the same vertices (child i's corner 0).
      constexpr int kCornerPoint[4] = {0, 3, 15, 12};  // (r, c) = (0,0), (0,3), (3,3), (3,0)
      for (int i = 0; i < 4; ++i)
        std::copy(fine.point(first_child + i, 0, 0), fine.point(first_child + i, 0, 0) + W, patch + kCornerPoint[i] * W);
      split_patch(patch, 2, 2, rows, lat);
      bool same = true;
      for (int i = 0; i < 4 && same; ++i)
        for (int r = 0; r < 4 && same; ++r)
          for (int c = 0; c < 4 && same; ++c) {
            const double* x = fine.point(first_child + i, r, c);
            const double* y = lat.data() + static_cast<size_t>(child_lattice(i, r, c)) * W;
            for (int k = 0; k < W && same; ++k) same = same_value(x[k], y[k]);
          }
      if (!same) continue;
      const FaceErrors e = split_errors(patch, 1, 1, ops, allowed, scratch);
      keep[t] = e.max() <= allowed;
    }
  });
  std::vector<int> kept;  // per coarse face m: its candidate
  for (size_t t = 0; t < cand.size(); ++t) {
    if (!keep[t]) continue;
    const int m = static_cast<int>(out.parents.size());
    const int first_child = P.face_offsets[cand[t]];
    out.parents.push_back(cand[t]);
    out.first_child.push_back(first_child);
    kept.push_back(static_cast<int>(t));
    for (int i = 0; i < 4; ++i) out.parent_of[first_child + i] = m;
  }
  out.patches.width = W;
  out.patches.points.resize(out.parents.size() * 16 * W);
  out.patches.exact.assign(out.parents.size(), 1);
  std::vector<int> coarse_index(P.num_faces(), -1);
  for (int m = 0; m < out.size(); ++m) coarse_index[out.parents[m]] = m;
  // A side shared by two coarse faces: the later face takes the earlier
  // one's points (the same cubic, now the same bits; corners already are).
  // The earlier face's points on that side are its own (only a side shared
  // with a still earlier face is overwritten), so the faces run in parallel.
  for_range(threads, out.size(), 256, [&](int m0, int m1) {
    for (int m = m0; m < m1; ++m)
      std::copy(coarse.point(kept[m], 0, 0), coarse.point(kept[m], 0, 0) + 16 * W, out.patches.point(m, 0, 0));
  });
  for_range(threads, out.size(), 256, [&](int m0, int m1) {
    for (int m = m0; m < m1; ++m) {
      const int p = out.parents[m], b = P.face_offsets[p];
      for (int i = 0; i < 4; ++i) {
        const int e = P.face_edges[b + i];
        const int g = P.edge_faces[2 * e] == p ? P.edge_faces[2 * e + 1] : P.edge_faces[2 * e];
        const int mg = g >= 0 ? coarse_index[g] : -1;
        if (mg < 0 || mg > m) continue;
        int t = 0;
        while (P.face_edges[P.face_offsets[g] + t] != e) ++t;
        for (int k = 1; k < 3; ++k) {
          const double* src = out.patches.point(mg, kEdgeR[t][3 - k], kEdgeC[t][3 - k]);
          std::copy(src, src + W, out.patches.point(m, kEdgeR[i][k], kEdgeC[i][k]));
        }
      }
    }
  });
  return out;
}

namespace {

/// Blossoms of the cubic q[0..3] (stride 1) re-parameterised to [t0, t1].
void repar(const double q[4], double t0, double t1, double out[4]) {
  auto blossom = [&](double a, double b, double c) {
    double r[4] = {q[0], q[1], q[2], q[3]};
    const double ts[3] = {a, b, c};
    for (int level = 0; level < 3; ++level)
      for (int k = 0; k < 3 - level; ++k) r[k] = r[k] * (1 - ts[level]) + r[k + 1] * ts[level];
    return r[0];
  };
  out[0] = blossom(t0, t0, t0);
  out[1] = blossom(t0, t0, t1);
  out[2] = blossom(t0, t1, t1);
  out[3] = blossom(t1, t1, t1);
}

}  // namespace

void t_junction_underlay(const TensorPatches& patches, long long p, unsigned t_sides, double* xy_out, float* rgb_out) {
  const double* xy = patches.xy.data() + 32 * p;
  auto pt = [&](int r, int c) { return Vec2{xy[2 * (4 * r + c)], xy[2 * (4 * r + c) + 1]}; };
  // The centre of the patch (its (1/2, 1/2) point).
  Vec2 centre{0, 0};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      const double w = (r == 0 || r == 3 ? 1.0 : 3.0) * (c == 0 || c == 3 ? 1.0 : 3.0) / 64;
      centre = centre + pt(r, c) * w;
    }
  // Every T-junction side is covered. Viewers draw each patch side as
  // chords at their own parameters: where the side bends towards the coarse
  // face the coarse side's longer chords lie further inside than the fine
  // sides' (a sliver of the width of the chords' sagitta), and even on a
  // straight side the fine split points, rounded to the writer's grid, are a
  // fraction of a grid step off the coarse chord (MuPDF at 4 x showed 6
  // page-white pixels on the 144 T-junction sides of the test mesh when only
  // sides bending towards the coarse face were covered).
  // The coarse patch's polynomial over its domain extended by eps beyond
  // each T-junction side (eps from the side's sagitta h, 0.02 .. 0.25 of the
  // face): its own sides there lie far from the slivers; hidden elsewhere.
  double ext[4] = {0, 0, 0, 0};
  for (int side = 0; side < 4; ++side) {
    if (!(t_sides & (1u << side))) continue;
    Vec2 B[4];
    for (int k = 0; k < 4; ++k) B[k] = pt(kEdgeR[side][k], kEdgeC[side][k]);
    double h = 0;  // largest distance of an inner control point from the chord
    const Vec2 chord = B[3] - B[0];
    for (int k = 1; k < 3; ++k)
      h = std::max(h, std::fabs(cross(chord, B[k] - B[0])) / std::max(1e-300, norm(chord)));
    const double depth = 2 * norm(centre - 0.5 * (B[0] + B[3]));
    ext[side] = std::clamp(depth > 0 ? 4 * h / depth : 0.25, 0.02, 0.25);
  }
  const double u0 = -ext[3], u1 = 1 + ext[1], v0 = -ext[0], v1 = 1 + ext[2];
  double tmp[4][4][2], out[4][4][2];
  for (int ch = 0; ch < 2; ++ch) {
    for (int r = 0; r < 4; ++r) {
      double q[4], o[4];
      for (int c = 0; c < 4; ++c) q[c] = xy[2 * (4 * r + c) + ch];
      repar(q, u0, u1, o);
      for (int c = 0; c < 4; ++c) tmp[r][c][ch] = o[c];
    }
    for (int c = 0; c < 4; ++c) {
      double q[4], o[4];
      for (int r = 0; r < 4; ++r) q[r] = tmp[r][c][ch];
      repar(q, v0, v1, o);
      for (int r = 0; r < 4; ++r) out[r][c][ch] = o[r];
    }
  }
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      for (int ch = 0; ch < 2; ++ch) *xy_out++ = out[r][c][ch];
  // Corner colours: the coarse patch's bilinear colour at the extended corners.
  const float* rgb = patches.rgb.data() + 12 * p;
  const double cu[4] = {u0, u1, u1, u0}, cv[4] = {v0, v0, v1, v1};
  for (int k = 0; k < 4; ++k)
    for (int ch = 0; ch < 3; ++ch) {
      const double a = rgb[ch] * (1 - cu[k]) + rgb[3 + ch] * cu[k], b = rgb[9 + ch] * (1 - cu[k]) + rgb[6 + ch] * cu[k];
      *rgb_out++ = static_cast<float>(std::clamp(a * (1 - cv[k]) + b * cv[k], 0.0, 1.0));
    }
}

}  // namespace surf2d::detail::vector_export

namespace surf2d {

PatchAt patch_at(const VectorSurface& surface, int f, double u, double v) {
  const std::vector<FacePatchLayout>& faces = surface.faces;
  if (f < 0 || f >= static_cast<int>(faces.size()))
    throw ArgumentError("patch_at: face " + std::to_string(f) + " is not a face of the patch level");
  int i = 0;  // child index in a coarse face: its carrier (a > 0) is 1 to 3 faces before an empty layout
  while (faces[f - i].a == 0) {
    ++i;
    if (i > 3 || f - i < 0) throw ArgumentError("patch_at: face " + std::to_string(f) + " has no covering patch");
  }
  if (i > 0 || (f + 1 < static_cast<int>(faces.size()) && faces[f + 1].a == 0)) {
    // Child i of a coarse face (refine_quad.h): its (u, v) in the parent's patch.
    const double pu[4] = {u / 2, 1 - v / 2, 1 - u / 2, v / 2}, pv[4] = {v / 2, u / 2, 1 - v / 2, 1 - u / 2};
    return {faces[f - i].first, pu[i], pv[i]};
  }
  const FacePatchLayout& lay = faces[f];
  const int pi = std::min(lay.a - 1, static_cast<int>(u * lay.a)), pj = std::min(lay.b - 1, static_cast<int>(v * lay.b));
  return {lay.index(pi, pj), u * lay.a - pi, v * lay.b - pj};
}

}  // namespace surf2d
