// The vector export's pipeline (vector_surface.h): the first usable patch
// level, the patch level (vector_patch_level.cpp), colour splits shared along
// chords (errors: vector_colour_errors.cpp), canonical edge splits and the
// output lattice, the outline, the report. The skirt is vector_skirt.cpp.
#include "interchange/vector_surface.h"

#include <algorithm>
#include <atomic>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include "edits/evaluator.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/color.h"
#include "interchange/colour_difference.h"
#include "subdivide/sharpness.h"
#include "subdivide/fvar.h"
#include "subdivide/patches.h"
#include "subdivide/refiner.h"

#include "interchange/detail/vector_patches.h"

namespace surf2d {

using namespace detail::vector_export;

VectorSurface build_vector_surface(const Mesh& control, const Edits& edits, const RefineOptions& refine,
                                   const VectorExportOptions& opt, Warnings* warnings) {
  if (!(opt.tolerance > 0) || !std::isfinite(opt.tolerance))
    throw ArgumentError("vector export: the colour tolerance must be a positive number (got " + format_g3(opt.tolerance) +
                        ")");
  if (opt.max_extra_levels < 0 || opt.max_extra_levels > 10)
    throw ArgumentError("vector export: max_extra_levels must be in 0..10");
  const ColorSpaceOps ops{control.space};
  const double tol = opt.tolerance;
  // Corner colours (face-varying, subdivide/fvar.h): the colour channels of
  // the patches come from the value mesh's level (same faces, corner by
  // corner), whose seams are boundaries; lattice points on a seam take each
  // face's own colours, and corners the surface's exact colour (no minimax
  // sharing across the seam).
  const bool fvar = control.has_corner_colors();
  std::optional<FVarMesh> value_mesh;
  if (fvar) {
    for (const auto& [key, e] : edits.vertices)
      if (e.has_color())
        throw InputError("vector export: colour edits (level " + std::to_string(key.first) + " vertex " +
                         std::to_string(key.second) + ") on a mesh with corner colours are not supported; remove "
                         "the colour edits or \"corner_colors\"");
    value_mesh = build_fvar_mesh(control, refine.corner_rule);
  }
  // --- 1. The first usable patch level. ------------------------------------
  const int L0 = first_patch_level(control, edits, refine.scheme);
  int L = L0;
  if (opt.level) {
    if (*opt.level < L0) {
      const std::string msg = "vector export: patch level " + std::to_string(*opt.level) +
                              " is too shallow (the first level whose faces are all quads, with every edit applied "
                              "and semi-sharp creases resolved, is " + std::to_string(L0) + "); using " +
                              std::to_string(L0);
      if (!warnings) throw InputError(msg);
      warnings->push_back(msg);
    } else {
      L = *opt.level;
    }
  }
  const int L_max = opt.level ? L : L0 + opt.max_extra_levels;

  // --- 2. Patches at level L, deeper while approximations are too coarse
  // (vector_patch_level.cpp). ----------------------------------------------
  PatchLevel fitted = fit_patch_level(control, edits, refine, opt, value_mesh, ops, L, L_max, warnings == nullptr);
  L = fitted.L;
  const std::unique_ptr<EditEvaluator>& eval = fitted.eval;
  const std::unique_ptr<Refiner>& value_refiner = fitted.value_refiner;
  BezierPatches& patches = fitted.patches;
  const std::vector<double>& approx_err = fitted.approx_err;
  const double pos_err = fitted.pos_err, approx_color = fitted.approx_color;
  const int folds = fitted.folds;
  if (warnings)
    for (const auto& p : eval->problems()) warnings->push_back(p);
  const Level& level = eval->topology(L);
  const int nf = level.num_faces(), ne = level.num_edges();
  // fvar: the edges of level L across which the colour is discontinuous (the
  // two faces use different edges of the value level there).
  std::vector<std::uint8_t> seam(fvar ? ne : 0, 0);
  if (fvar) {
    const Level& vl = value_refiner->level_with_adjacency(L);
    std::vector<int> value_edge(ne, -1);
    for (int c = 0; c < level.num_corners(); ++c) {
      int& ve = value_edge[level.face_edges[c]];
      if (ve >= 0 && ve != vl.face_edges[c]) seam[level.face_edges[c]] = 1;
      ve = vl.face_edges[c];
    }
  }

  // --- 3. Per-face patch levels (vector_adaptive.cpp): regular faces of
  // level L - 1 as one patch for their four children; then colour splits,
  // shared along chords of the faces that stay at level L. ----------------
  const bool minimax = opt.minimax_corners && !fvar;
  CoarseFaces coarse;
  if (opt.adaptive_levels && minimax && L - 1 >= first_cc(refine.scheme))
    coarse = find_coarse_faces(*eval, L, refine.corner_rule, patches, ops, 0.9 * tol, opt.threads);
  std::vector<int>& coarse_of = coarse.parent_of;
  coarse_of.resize(nf, -1);
  // A coarse face is carried by its first child; the other three write nothing.
  auto absorbed = [&](int f) { return coarse_of[f] >= 0 && coarse.first_child[coarse_of[f]] != f; };
  auto face_patch = [&](int f) { return coarse_of[f] >= 0 ? coarse.patches.point(coarse_of[f], 0, 0) : patches.point(f, 0, 0); };
  auto across = [&](int f, int side) {
    const int e = level.face_edges[level.face_offsets[f] + side];
    return level.edge_faces[2 * e] == f ? level.edge_faces[2 * e + 1] : level.edge_faces[2 * e];
  };
  UnionFind uf(ne);
  auto unite_face = [&](int f) {
    const int b = level.face_offsets[f];
    uf.unite(level.face_edges[b], level.face_edges[b + 2]);
    uf.unite(level.face_edges[b + 1], level.face_edges[b + 3]);
  };
  for (int f = 0; f < nf; ++f)
    if (coarse_of[f] < 0) unite_face(f);
  std::vector<int> chord_u(nf), chord_v(nf);
  auto find_chords = [&] {
    for (int f = 0; f < nf; ++f) {
      chord_u[f] = uf.find(level.face_edges[level.face_offsets[f]]);
      chord_v[f] = uf.find(level.face_edges[level.face_offsets[f] + 1]);
    }
  };
  find_chords();
  std::vector<double> budget(nf);
  for (int f = 0; f < nf; ++f) budget[f] = std::max(0.1 * tol, tol - approx_err[f]);
  std::vector<int> need_u(nf, 1), need_v(nf, 1);
  auto model_need = [](double err, double allowed) {
    if (err <= allowed) return 1;
    return static_cast<int>(std::ceil(std::sqrt(err / allowed)));
  };
  // Initial estimate from the unsplit patch: error ~ E_u / a^2 + E_v / b^2
  // (faces inside coarse faces: when they go back to their children).
  auto estimate = [&](int f, SplitScratch& scratch) {
    const FaceErrors e = split_errors(patches.point(f, 0, 0), 1, 1, ops, 0.9 * budget[f], scratch, true);
    const double sum = e.u + e.v;
    const double eu = std::max(e.u, sum > 0 ? e.centre * e.u / sum : 0.0);
    const double ev = std::max(e.v, sum > 0 ? e.centre * e.v / sum : 0.0);
    const double gain = minimax ? 0.5 : 1.0;  // minimax corners halve the error of a smooth colour
    // Aiming at 0.6 (not 0.45) of the budget: the first rounds then find
    // the few faces that need more, and chords (whole strips of faces) are
    // not widened for faces the model over-estimates (10k irregular mesh:
    // 496,882 -> 427,357 patches; the grid is unchanged).
    need_u[f] = model_need(gain * eu, 0.6 * budget[f]);
    need_v[f] = model_need(gain * ev, 0.6 * budget[f]);
    if (sum == 0 && gain * e.centre > 0.9 * budget[f])
      need_u[f] = need_v[f] = model_need(gain * e.centre, 0.6 * budget[f]);
  };
  for_range(opt.threads, nf, 512, [&](int f0, int f1) {
    SplitScratch scratch;
    for (int f = f0; f < f1; ++f)
      if (coarse_of[f] < 0) estimate(f, scratch);
  });
  std::vector<int> count(ne, 1);
  FillVector<FaceErrors> ferr(nf);  // (FillVector: huge pages for the large per-face arrays, core/fill_vector.h)
  std::vector<int> a_of(nf, 0), b_of(nf, 0);
  std::vector<std::uint8_t> dirty(nf, 1), split_changed(nf, 1);
  bool met_color = false;
  constexpr int kMaxRounds = 12;
  // Minimax corner colours (opt.minimax_corners): every sub-patch corner is
  // one "lattice corner" (a vertex of the level, a split point inside an
  // edge, or a point inside a face), whose colour is the surface's plus the
  // mean of half the centre residuals of the sub-patches around it. For a
  // smooth colour that halves the largest bilinear error (it is shared
  // between corners and centres), so fewer sub-patches meet the tolerance;
  // the corners are checked like every other point. One value per lattice
  // corner, so neighbouring patches keep identical corner colours.
  const int nlv = level.num_vertices;
  FillVector<long long> edge_corner_off(ne + 1, 0), face_corner_off(nf + 1, 0);
  // Per face (not absorbed), in flat arrays (one slot per face, a new slot
  // at the end when a new split needs more room): the sRGB of the bicubic
  // colour at its sub-patch corners ((a + 1) x (b + 1) triples at rgb_at),
  // the corner colours last checked (the same layout) and the sub-patches'
  // centre residuals (a x b triples at res_at).
  FillVector<double> rgb_store, used_store, res_store;  // (each slot written before it is read)
  FillVector<long long> rgb_at(minimax ? nf : 0), res_at(minimax ? nf : 0);
  std::vector<int> rgb_room(minimax ? nf : 0, 0), res_room(minimax ? nf : 0, 0);
  long long rgb_end = 0, res_end = 0;
  std::vector<std::uint8_t> relaid(minimax ? nf : 0, 0);  // residuals new this round: corner colours not yet checked
  auto exact_rgb = [&](int f) { return rgb_store.data() + rgb_at[f]; };
  auto residual = [&](int f) { return res_store.data() + res_at[f]; };
  auto corner_used = [&](int f) { return used_store.data() + rgb_at[f]; };
  FillVector<double> delta;  // 3 per lattice corner (the colour itself where forced)
  std::vector<std::uint8_t> forced;  // per lattice corner: a split point on a coarse face's side
  auto corner_id = [&](int f, int i, int j) -> long long {
    const int a = a_of[f], b = b_of[f], base = level.face_offsets[f];
    const bool ei = i == 0 || i == a, ej = j == 0 || j == b;
    const int k = j == 0 ? (i == 0 ? 0 : 1) : (i == a ? 2 : 3);
    if (coarse_of[f] >= 0) return level.face_verts[level.face_offsets[f + k]];  // (child k's corner 0: parent corner k)
    if (ei && ej) return level.face_verts[base + k];
    if (!ei && !ej) return nlv + edge_corner_off[ne] + face_corner_off[f] + static_cast<long long>(j - 1) * (a - 1) + (i - 1);
    const int side = j == 0 ? 0 : i == a ? 1 : j == b ? 2 : 3;
    const int n = side % 2 == 0 ? a : b;
    const int along = side == 0 ? i : side == 1 ? j : side == 2 ? a - i : b - j;  // from the side's first corner
    const int e = level.face_edges[base + side];
    const bool forward = level.face_verts[base + side] == level.edge_verts[2 * e];
    return nlv + edge_corner_off[e] + (forward ? along : n - along) - 1;
  };
  // T-junctions: the lattice corners on a coarse face's side where the fine
  // face beside it splits the side (its midpoint, the fine edges' split
  // points) take the coarse side's linear colour, so the colour is the same
  // on both sides of the side; delta holds that colour itself there.
  auto force_split_points = [&](long long n) {
    forced.assign(static_cast<size_t>(n), 0);
    for (int m = 0; m < coarse.size(); ++m) {
      const int c0 = coarse.first_child[m];
      if (coarse_of[c0] != m) continue;  // (split back into its children)
      constexpr int kAt[4] = {0, 1, 3, 2};  // parent corner -> exact_rgb corner of the 1 x 1 face
      for (int s = 0; s < 4; ++s) {
        const int cs = c0 + s, cn = c0 + (s + 1) % 4;
        const int g = across(cs, 0);
        if (g < 0 || coarse_of[g] >= 0) continue;  // (a coarse neighbour: the same single cubic)
        const int A = level.face_verts[level.face_offsets[cs]], B = level.face_verts[level.face_offsets[cn]];
        const int M = level.face_verts[level.face_offsets[cs] + 1];
        double ca[3], cb[3];
        for (int k = 0; k < 3; ++k) {
          ca[k] = std::clamp(exact_rgb(c0)[3 * kAt[s] + k] + delta[3 * A + k], 0.0, 1.0);
          cb[k] = std::clamp(exact_rgb(c0)[3 * kAt[(s + 1) % 4] + k] + delta[3 * B + k], 0.0, 1.0);
        }
        auto set = [&](long long id, double t) {
          forced[id] = 1;
          for (int k = 0; k < 3; ++k) delta[3 * id + k] = (1 - t) * ca[k] + t * cb[k];
        };
        set(M, 0.5);
        const int halves[2] = {level.face_edges[level.face_offsets[cs]], level.face_edges[level.face_offsets[cn] + 3]};
        for (int h = 0; h < 2; ++h) {
          const int e = halves[h], pieces = count[uf.find(e)];
          const bool forward = level.edge_verts[2 * e] == (h == 0 ? A : M);
          for (int q = 1; q < pieces; ++q)
            set(nlv + edge_corner_off[e] + q - 1, 0.5 * h + 0.5 * (forward ? q : pieces - q) / pieces);
        }
      }
    }
  };
  auto update_deltas = [&] {
    for (int e = 0; e < ne; ++e) edge_corner_off[e + 1] = edge_corner_off[e] + count[uf.find(e)] - 1;
    for (int f = 0; f < nf; ++f)
      face_corner_off[f + 1] = face_corner_off[f] + static_cast<long long>(std::max(0, a_of[f] - 1)) * std::max(0, b_of[f] - 1);
    // Faces whose split changed get new residuals (they depend on the split
    // only, not on the corner colours), in their slot or a new one.
    for (int f = 0; f < nf; ++f) {
      if (absorbed(f) || !split_changed[f]) continue;
      const int nr = (a_of[f] + 1) * (b_of[f] + 1) * 3, ns = a_of[f] * b_of[f] * 3;
      if (nr > rgb_room[f]) {
        rgb_at[f] = rgb_end;
        rgb_room[f] = nr;
        rgb_end += nr;
      }
      if (ns > res_room[f]) {
        res_at[f] = res_end;
        res_room[f] = ns;
        res_end += ns;
      }
    }
    if (rgb_store.capacity() < static_cast<size_t>(rgb_end)) {  // (room for later slots: reserved, not touched)
      rgb_store.reserve(static_cast<size_t>(rgb_end) * 3 / 2);
      used_store.reserve(static_cast<size_t>(rgb_end) * 3 / 2);
    }
    if (res_store.capacity() < static_cast<size_t>(res_end)) res_store.reserve(static_cast<size_t>(res_end) * 3 / 2);
    rgb_store.resize(static_cast<size_t>(rgb_end));
    used_store.resize(static_cast<size_t>(rgb_end));
    res_store.resize(static_cast<size_t>(res_end));
    for_range(opt.threads, nf, 256, [&](int f0, int f1) {
      for (int f = f0; f < f1; ++f)
        if (split_changed[f] && !absorbed(f)) {
          corner_residuals(face_patch(f), a_of[f], b_of[f], ops, exact_rgb(f), residual(f));
          split_changed[f] = 0;
          relaid[f] = 1;
        }
    });
    const long long n = nlv + edge_corner_off[ne] + face_corner_off[nf];
    delta.assign(static_cast<size_t>(3 * n), 0.0);
    std::vector<int> around(static_cast<size_t>(n), 0);
    for (int f = 0; f < nf; ++f)  // serial: the same sums in the same order whatever the threads
      for (int j = 0; j < b_of[f]; ++j)
        for (int i = 0; i < a_of[f]; ++i) {
          const double* r = residual(f) + (static_cast<size_t>(j) * a_of[f] + i) * 3;
          for (int q = 0; q < 4; ++q) {
            const long long id = corner_id(f, i + (q == 1 || q == 2), j + (q >= 2));
            for (int k = 0; k < 3; ++k) delta[3 * id + k] += 0.5 * r[k];
            ++around[id];
          }
        }
    for (long long id = 0; id < n; ++id)
      if (around[id] > 1)
        for (int k = 0; k < 3; ++k) delta[3 * id + k] /= around[id];
    force_split_points(n);
    for_range(opt.threads, nf, 256, [&](int f0, int f1) {
      std::vector<double> scratch;
      for (int f = f0; f < f1; ++f) {
        if (absorbed(f)) continue;
        const int a = a_of[f], b = b_of[f];
        const int len = (a + 1) * (b + 1) * 3;
        scratch.resize(static_cast<size_t>(len));
        double* adj = relaid[f] ? corner_used(f) : scratch.data();  // (a new split: its face is dirty already)
        for (int j = 0; j <= b; ++j)
          for (int i = 0; i <= a; ++i) {
            const long long id = corner_id(f, i, j);
            const size_t at = (static_cast<size_t>(j) * (a + 1) + i) * 3;
            for (int k = 0; k < 3; ++k)
              adj[at + k] = forced[id] ? delta[3 * id + k] : std::clamp(exact_rgb(f)[at + k] + delta[3 * id + k], 0.0, 1.0);
          }
        if (relaid[f]) {
          relaid[f] = 0;
          dirty[f] = 1;
        } else if (!std::equal(adj, adj + len, corner_used(f))) {  // (changed since its last check)
          std::copy(adj, adj + len, corner_used(f));
          dirty[f] = 1;
        }
      }
    });
  };
  // Centre-only failures: the chords that grow for them are chosen
  // together, at the least patch cost (vector_chords.cpp).
  std::vector<std::uint8_t> centre_only(nf, 0);
  std::vector<int> target_u(nf, 0), target_v(nf, 0);
  auto choose_centre_splits = [&] {
    choose_centre_chords({nf, ne, chord_u, chord_v, a_of, b_of, count, coarse_of, centre_only, target_u, target_v,
                          need_u, need_v});
  };
  // A coarse face that fails, or whose fine neighbour fails, goes back to
  // its four children (their chords join the others); such rounds do not
  // count against kMaxRounds (coarse faces only ever go back, so this ends).
  std::vector<std::uint8_t> failed(nf, 0);
  // Faces whose split estimate is due; estimate() reads only the face's own
  // patch and budget, so the estimates run afterwards, in parallel (the same
  // values as one by one).
  std::vector<std::uint8_t> pending(nf, 0);
  auto estimate_pending = [&] {
    for_range(opt.threads, nf, 512, [&](int f0, int f1) {
      SplitScratch scratch;
      for (int f = f0; f < f1; ++f)
        if (pending[f]) {
          estimate(f, scratch);
          pending[f] = 0;
        }
    });
  };
  auto split_back = [&](int m) {
    const int c0 = coarse.first_child[m];
    if (coarse_of[c0] != m) return false;
    for (int c = c0; c < c0 + 4; ++c) {
      coarse_of[c] = -1;
      unite_face(c);
      pending[c] = 1;
      dirty[c] = split_changed[c] = 1;
    }
    return true;
  };
  // A coarse face beside fine faces pays an extended copy of itself under
  // the surface (VectorSurface::underlay): with three or four fine
  // neighbours it would save little, so it goes back to its children (fewer
  // T-junctions), until none is left.
  bool thinned = false;
  for (bool changed = true; changed;) {
    changed = false;
    for (int m = 0; m < coarse.size(); ++m) {
      const int c0 = coarse.first_child[m];
      if (coarse_of[c0] != m) continue;
      int fine = 0;
      for (int side = 0; side < 4; ++side) {
        const int g = across(c0 + side, 0);
        fine += g >= 0 && coarse_of[g] < 0;
      }
      if (fine >= 3) changed = split_back(m) || changed;
    }
    thinned = thinned || changed;
  }
  if (thinned) {
    estimate_pending();
    find_chords();
  }
  for (int round = 0, extra = 0; round < kMaxRounds + extra; ++round) {
    std::fill(count.begin(), count.end(), 1);
    for (int f = 0; f < nf; ++f) {
      if (coarse_of[f] >= 0) continue;
      count[chord_u[f]] = std::max(count[chord_u[f]], need_u[f]);
      count[chord_v[f]] = std::max(count[chord_v[f]], need_v[f]);
    }
    long long total = 0;
    for (int f = 0; f < nf; ++f) {
      const int a = coarse_of[f] < 0 ? count[chord_u[f]] : absorbed(f) ? 0 : 1;
      const int b = coarse_of[f] < 0 ? count[chord_v[f]] : absorbed(f) ? 0 : 1;
      if (a != a_of[f] || b != b_of[f]) dirty[f] = split_changed[f] = 1;
      a_of[f] = a;
      b_of[f] = b;
      total += static_cast<long long>(a) * b;
    }
    if (total > opt.max_patches)
      throw ArgumentError("vector export: " + std::to_string(total) + " patches would be needed for dE2000 " +
                          format_g3(tol) + " at level " + std::to_string(L) + " (limit " +
                          std::to_string(opt.max_patches) + "); raise --tolerance");
    if (minimax) update_deltas();
    std::atomic<int> failures{0};
    // Faces that fail only at centres / corners (their edge midpoints pass):
    // splitting either direction helps, so which chords grow is chosen
    // afterwards, serially, at the least patch cost (below).
    std::fill(centre_only.begin(), centre_only.end(), 0);
    std::fill(failed.begin(), failed.end(), 0);
    ProgressStage fit_progress("fitting " + std::to_string(total) + " patches to dE2000 " + format_g3(tol) +
                                   (round ? " (round " + std::to_string(round + 1) + ")" : std::string()),
                               nf);
    for_range(opt.threads, nf, 256, [&](int f0, int f1) {
      fit_progress.add(f1 - f0);
      SplitScratch scratch;
      for (int f = f0; f < f1; ++f) {
        if (!dirty[f] || absorbed(f)) continue;
        const double allowed = 0.9 * budget[f];
        ferr[f] = split_errors(face_patch(f), a_of[f], b_of[f], ops, allowed, scratch, false,
                               minimax ? corner_used(f) : nullptr, kCoarseAccept);
        dirty[f] = 0;
        if (ferr[f].max() <= allowed) continue;
        ++failures;
        failed[f] = 1;
        if (coarse_of[f] >= 0) continue;
        const FaceErrors& e = ferr[f];
        const double grow = std::max(1.2, std::sqrt(e.max() / (0.8 * budget[f])));
        const int grown_u = std::max(a_of[f] + 1, static_cast<int>(std::ceil(a_of[f] * grow)));
        const int grown_v = std::max(b_of[f] + 1, static_cast<int>(std::ceil(b_of[f] * grow)));
        if (e.u <= allowed && e.v <= allowed) {
          centre_only[f] = 1;
          target_u[f] = grown_u;
          target_v[f] = grown_v;
          continue;
        }
        if (e.u > allowed) need_u[f] = grown_u;
        if (e.v > allowed) need_v[f] = grown_v;
      }
    });
    if (failures == 0) {
      met_color = true;
      break;
    }
    bool went_back = false;
    for (int f = 0; f < nf; ++f) {
      if (!failed[f]) continue;
      if (coarse_of[f] >= 0) {
        went_back = split_back(coarse_of[f]) || went_back;
        continue;
      }
      bool beside = false;
      for (int side = 0; side < 4; ++side) {
        const int g = across(f, side);
        if (g >= 0 && coarse_of[g] >= 0) beside = split_back(coarse_of[g]) || beside;
      }
      if (beside) {  // (its failure may come from the coarse side's colours: start it afresh)
        pending[f] = 1;
        centre_only[f] = 0;
        went_back = true;
      }
    }
    if (went_back) {
      estimate_pending();
      find_chords();
      extra = std::min(extra + 1, kMaxRounds);
    }
    choose_centre_splits();
  }

  // --- 4. Canonical edge splits and the output lattice. ---------------------
  // The points of edge e split into count pieces, from its first face's
  // patch side, in edge order (edge_verts[2e] -> edge_verts[2e + 1]): each
  // face side and the outline read them from here, so the two faces of an
  // edge get the same bits. (Computed where they are read, not stored: 83 MB
  // on the 10k-face irregular mesh.)
  auto edge_points = [&](int e, double* out_pts) {
    double curve[4 * W];
    const int f = level.edge_faces[2 * e];
    const int base = level.face_offsets[f];
    int i = 0;
    while (level.face_edges[base + i] != e) ++i;
    const bool forward = level.face_verts[base + i] == level.edge_verts[2 * e];
    for (int k = 0; k < 4; ++k) {
      const int kk = forward ? k : 3 - k;
      const double* src = patches.point(f, kEdgeR[i][kk], kEdgeC[i][kk]);
      std::copy(src, src + W, curve + k * W);
    }
    split_cubic(curve, W, W, count[uf.find(e)], out_pts);
  };
  std::vector<long long> patch_off(nf + 1, 0);
  for (int f = 0; f < nf; ++f) patch_off[f + 1] = patch_off[f] + static_cast<long long>(a_of[f]) * b_of[f];
  VectorSurface out;
  out.space = control.space;
  out.patches.xy.resize(static_cast<size_t>(patch_off[nf]) * 32);
  out.patches.rgb.resize(static_cast<size_t>(patch_off[nf]) * 12);
  ProgressStage lattice_progress("writing " + std::to_string(patch_off[nf]) + " patches", nf);
  for_range(opt.threads, nf, 256, [&](int f0, int f1) {
    lattice_progress.add(f1 - f0);
    std::vector<double> rows, lat, side_pts;
    std::vector<Color3> corner_rgb;
    for (int f = f0; f < f1; ++f) {
      if (absorbed(f)) continue;
      const int a = a_of[f], b = b_of[f];
      const int cols = 3 * a + 1, nrows = 3 * b + 1;
      split_patch(face_patch(f), a, b, rows, lat);
      auto at = [&](int r, int c) { return lat.data() + (static_cast<size_t>(r) * cols + c) * W; };
      // Boundary lines from the canonical edge splits (a coarse face keeps
      // its own sides: exact unions of the fine sides beside it).
      const int base = level.face_offsets[f];
      for (int i = 0; i < 4 && coarse_of[f] < 0; ++i) {
        const int e = level.face_edges[base + i];
        const bool forward = level.face_verts[base + i] == level.edge_verts[2 * e];
        const int n = (i % 2 == 0) ? a : b;
        const int len = 3 * n + 1;
        side_pts.resize(static_cast<size_t>(len) * W);
        edge_points(e, side_pts.data());
        const double* ep = side_pts.data();
        for (int k = 0; k < len; ++k) {
          const double* src = ep + static_cast<size_t>(forward ? k : len - 1 - k) * W;
          double* dst = i == 0 ? at(0, k) : i == 1 ? at(k, 3 * a) : i == 2 ? at(3 * b, 3 * a - k) : at(3 * b - k, 0);
          std::copy(src, src + (fvar && seam[e] ? 2 : W), dst);  // (a colour seam: the face keeps its own colours)
        }
      }
      (void)nrows;
      // sRGB at the lattice corners, once per corner.
      corner_rgb.resize(static_cast<size_t>(a + 1) * (b + 1));
      for (int j = 0; j <= b; ++j)
        for (int i = 0; i <= a; ++i) {
          auto c = ops.srgb(at(3 * j, 3 * i) + 2);
          if (minimax) {
            const long long id = corner_id(f, i, j);
            for (int k = 0; k < 3; ++k)
              c[k] = forced[id] ? delta[3 * id + k] : std::clamp(c[k] + delta[3 * id + k], 0.0, 1.0);
          }
          corner_rgb[j * (a + 1) + i] = {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
        }
      // Serpentine order: consecutive sub-patches share an edge, which the
      // PDF / PS writers encode with edge-sharing flags.
      for (int j = 0; j < b; ++j)
        for (int ii = 0; ii < a; ++ii) {
          const int i = (j % 2 == 0) ? ii : a - 1 - ii;
          const size_t p = static_cast<size_t>(patch_off[f] + static_cast<long long>(j) * a + ii);
          double* xy = out.patches.xy.data() + 32 * p;
          for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) {
              const double* q = at(3 * j + r, 3 * i + c);
              xy[2 * (4 * r + c)] = q[0];
              xy[2 * (4 * r + c) + 1] = q[1];
            }
          float* rgb = out.patches.rgb.data() + 12 * p;
          const int cj[4] = {0, 0, 1, 1}, ci[4] = {0, 1, 1, 0};
          for (int k = 0; k < 4; ++k) {
            const Color3& c = corner_rgb[(j + cj[k]) * (a + 1) + i + ci[k]];
            for (int ch = 0; ch < 3; ++ch) rgb[3 * k + ch] = c[ch];
          }
        }
    }
  });
  // The underlay: one extended copy of each coarse face beside fine faces,
  // in coarse-face order (each written in parallel into its own slot).
  std::vector<unsigned> t_sides_of(coarse.size(), 0);
  std::vector<long long> under_off(coarse.size() + 1, 0);
  for (int m = 0; m < coarse.size(); ++m) {
    const int c0 = coarse.first_child[m];
    if (coarse_of[c0] == m)
      for (int side = 0; side < 4; ++side) {
        const int g = across(c0 + side, 0);
        if (g >= 0 && coarse_of[g] < 0) t_sides_of[m] |= 1u << side;
      }
    under_off[m + 1] = under_off[m] + (t_sides_of[m] != 0);
  }
  out.underlay.xy.resize(static_cast<size_t>(under_off[coarse.size()]) * 32);
  out.underlay.rgb.resize(static_cast<size_t>(under_off[coarse.size()]) * 12);
  for_range(opt.threads, coarse.size(), 512, [&](int m0, int m1) {
    for (int m = m0; m < m1; ++m)
      if (t_sides_of[m])
        t_junction_underlay(out.patches, patch_off[coarse.first_child[m]], t_sides_of[m],
                            out.underlay.xy.data() + 32 * under_off[m], out.underlay.rgb.data() + 12 * under_off[m]);
  });
  out.faces.resize(nf);
  out.neighbors.resize(nf);
  for_range(opt.threads, nf, 4096, [&](int f0, int f1) {  // (each face writes its own entries)
    for (int f = f0; f < f1; ++f) {
      out.faces[f] = {patch_off[f], a_of[f], b_of[f]};
      out.neighbors[f] = {-1, -1, -1, -1};
      const int base = level.face_offsets[f];
      for (int i = 0; i < 4 && coarse_of[f] < 0; ++i) {
        const int e = level.face_edges[base + i];
        if (level.is_boundary_edge(e) || (fvar && seam[e])) continue;
        const int g = level.edge_faces[2 * e] == f ? level.edge_faces[2 * e + 1] : level.edge_faces[2 * e];
        if (coarse_of[g] >= 0) continue;  // (a T-junction side: no SVG grid spans it)
        const int gb = level.face_offsets[g];
        for (int t = 0; t < 4; ++t)
          if (level.face_edges[gb + t] == e && (g != f || t != i)) out.neighbors[f][i] = 4 * g + t;
      }
    }
  });
  // Bounds of every control point: per fixed block of patches (whatever the
  // threads), then the blocks in order; min / max pick the same values in
  // any grouping, so this is the serial fold's box.
  {
    const long long np = out.patches.size(), block = 8192, nb = (np + block - 1) / block;
    std::vector<Box2> boxes(static_cast<size_t>(nb));
    for_range(opt.threads, nb, 1LL, [&](long long b0, long long b1) {
      for (long long b = b0; b < b1; ++b)
        for (long long i = 32 * b * block; i < 32 * std::min(np, (b + 1) * block); i += 2)
          boxes[b].add({out.patches.xy[i], out.patches.xy[i + 1]});
    });
    for (const Box2& bx : boxes)
      if (!bx.empty()) {
        if (out.bounds.empty()) {
          out.bounds = bx;
        } else {
          out.bounds.x0 = std::fmin(out.bounds.x0, bx.x0);
          out.bounds.y0 = std::fmin(out.bounds.y0, bx.y0);
          out.bounds.x1 = std::fmax(out.bounds.x1, bx.x1);
          out.bounds.y1 = std::fmax(out.bounds.y1, bx.y1);
        }
      }
  }

  // --- 5. Outline: boundary edges chained into loops. -----------------------
  {
    std::vector<int> start_edge(level.num_vertices, -1);  // boundary edge leaving v along its face
    std::vector<std::uint8_t> forward_of(ne, 0);
    for (int e = 0; e < ne; ++e) {
      if (!level.is_boundary_edge(e)) continue;
      const int f = level.edge_faces[2 * e];
      const int base = level.face_offsets[f];
      int i = 0;
      while (level.face_edges[base + i] != e) ++i;
      const int from = level.face_verts[base + i];
      forward_of[e] = from == level.edge_verts[2 * e];
      start_edge[from] = e;
    }
    std::vector<std::uint8_t> used(ne, 0);
    for (int e0 = 0; e0 < ne; ++e0) {
      if (!level.is_boundary_edge(e0) || used[e0]) continue;
      std::vector<Vec2> loop;
      std::vector<Color3> colors;
      std::vector<double> ep_v;
      int e = e0;
      while (e >= 0 && !used[e]) {
        used[e] = 1;
        const int len = 3 * count[uf.find(e)] + 1;
        ep_v.resize(static_cast<size_t>(len) * W);
        edge_points(e, ep_v.data());
        const double* ep = ep_v.data();
        for (int k = loop.empty() ? 0 : 1; k < len; ++k) {
          const double* q = ep + static_cast<size_t>(forward_of[e] ? k : len - 1 - k) * W;
          loop.push_back({q[0], q[1]});
          if (k % 3 == 0) {
            auto c = ops.srgb(q + 2);
            if (minimax) {  // the colour of the lattice corner there (corner_id's numbering)
              const int n = count[uf.find(e)], m = forward_of[e] ? k / 3 : n - k / 3;  // in edge order
              const long long id = m == 0   ? level.edge_verts[2 * e]
                                   : m == n ? level.edge_verts[2 * e + 1]
                                            : nlv + edge_corner_off[e] + m - 1;
              for (int ch = 0; ch < 3; ++ch) c[ch] = std::clamp(c[ch] + delta[3 * id + ch], 0.0, 1.0);
            }
            colors.push_back({static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])});
          }
        }
        const int to = forward_of[e] ? level.edge_verts[2 * e + 1] : level.edge_verts[2 * e];
        e = start_edge[to];
      }
      out.outline.push_back(std::move(loop));
      out.outline_colors.push_back(std::move(colors));
    }
  }

  // --- Report. --------------------------------------------------------------
  VectorExportReport& rep = out.report;
  rep.level = L;
  rep.faces = nf;
  rep.approximate_faces = 0;
  for (int f = 0; f < nf; ++f) rep.approximate_faces += patches.exact[f] ? 0 : 1;
  rep.exact_faces = nf - rep.approximate_faces;
  rep.underlay_patches = out.underlay.size();
  rep.coarse_faces = 0;
  for (int m = 0; m < coarse.size(); ++m) rep.coarse_faces += coarse_of[coarse.first_child[m]] == m;
  rep.patches = patch_off[nf];
  rep.max_split = 1;
  for (int c : count) rep.max_split = std::max(rep.max_split, c);
  rep.tolerance = tol;
  rep.approximation_color_error = approx_color;
  rep.parameter_deviation = pos_err;
  rep.folded_faces = folds;
  double ce = 0;
  for (int f = 0; f < nf; ++f) ce = std::max(ce, ferr[f].max() + approx_err[f]);
  rep.color_error = ce;
  rep.met = met_color && ce <= tol && folds == 0;
  return out;
}

}  // namespace surf2d
