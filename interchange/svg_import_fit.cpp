// The fitting steps of the SVG mesh-gradient import (detail/svg_mesh_fit.h):
// level-1 edits that put the ternary points onto the patches' Bezier control
// points and colours, corner offsets that restore the corners' limit colours,
// and the side error of the boundary sides against the limit boundary.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "core/color.h"
#include "edits/evaluator.h"
#include "interchange/bicubic_slopes.h"
#include "interchange/detail/svg_mesh_fit.h"
#include "subdivide/level.h"
#include "subdivide/refiner.h"

namespace surf2d::detail::svg_import {

// Level-1 edits: the ternary points onto the Bezier control points.
void fit_handles(ImportedMesh& im, const std::vector<Side>& sides, const PatchGrid& grid,
                 const SvgMeshOptions& options, double tol) {
  const Mesh& m = im.mesh;
  const int R = grid.R, C = grid.C;
  const bool bicubic = grid.bicubic;
  const std::vector<int>& corner_id = *grid.corner_id;
  const std::vector<int>& remap = *grid.remap;
  const std::vector<std::pair<int, int>>& face_patch = *grid.face_patch;
  auto N = [&](int i, int j) { return grid.node_at(i, j); };
  RefineOptions ro;
  ro.scheme = Scheme::Ternary;
  ro.levels = 1;
  Refiner rf(m, ro);
  const auto pos = rf.evaluate(Channel::Position, Refiner::control_positions(m), 2, 1);
  const auto col = rf.evaluate(Channel::Color, Refiner::control_colors(m), 3, 1);
  const int nv = m.num_vertices();
  const auto ev = rf.edge_vertices(0);
  const int ne = static_cast<int>(ev.size() / 2);
  std::map<std::pair<int, int>, int> edge_of;
  for (int e = 0; e < ne; ++e) edge_of[{ev[2 * e], ev[2 * e + 1]}] = edge_of[{ev[2 * e + 1], ev[2 * e]}] = e;
  im.edits.scheme = Scheme::Ternary;
  im.edits.space = m.space;
  auto add_move = [&](int vertex, Vec2 target) {
    const Vec2 now{pos[2 * vertex], pos[2 * vertex + 1]};
    const Vec2 d = target - now;
    if (norm(d) <= tol) return;
    VertexEdit e = im.edits.get(1, vertex);
    e.move = d;
    im.edits.set(1, vertex, e);
  };
  // Colours: the level-1 points take the colour the patch has at their
  // parameter, as working-space offsets: bilinear in sRGB for coons (as
  // Inkscape renders it); for bicubic the bicubic Hermite interpolant (zero
  // twist) Inkscape 1.2 renders, with its slope rule at the corners
  // (bicubic_slopes.h).
  auto grid_index = [&](int i, int j) {
    return remap[corner_id[static_cast<size_t>(std::clamp(i, 0, R)) * (C + 1) + std::clamp(j, 0, C)]];
  };
  auto grid_color = [&](int i, int j) -> const Color3& { return m.colors[grid_index(i, j)]; };
  auto grid_point = [&](int i, int j) { return m.positions[grid_index(i, j)]; };
  BicubicSlopes slopes;
  if (bicubic) {
    std::vector<Vec2> corner_points;
    std::vector<Color3> corner_colors;
    for (int i = 0; i <= R; ++i)
      for (int j = 0; j <= C; ++j) {
        corner_points.push_back(grid_point(i, j));
        corner_colors.push_back(grid_color(i, j));
      }
    slopes = bicubic_slopes(R, C, corner_points, corner_colors);
  }
  auto patch_color = [&](int r, int c, double u, double v) {
    std::array<double, 3> out{0, 0, 0};
    const double H0u = 2 * u * u * u - 3 * u * u + 1, H1u = 1 - H0u, H2u = u * u * u - 2 * u * u + u,
                 H3u = u * u * u - u * u;
    const double H0v = 2 * v * v * v - 3 * v * v + 1, H1v = 1 - H0v, H2v = v * v * v - 2 * v * v + v,
                 H3v = v * v * v - v * v;
    for (int ci = 0; ci <= 1; ++ci)      // v end
      for (int cj = 0; cj <= 1; ++cj) {  // u end
        const int gi = r + ci, gj = c + cj;
        const Color3& col0 = grid_color(gi, gj);
        // The slopes per unit of the patch's parameter: per unit length
        // times the length of the patch side they run along.
        const double len_u = bicubic ? norm(grid_point(gi, c + 1) - grid_point(gi, c)) : 0;
        const double len_v = bicubic ? norm(grid_point(r + 1, gj) - grid_point(r, gj)) : 0;
        for (int ch = 0; ch < 3; ++ch) {
          if (!bicubic) {
            out[ch] += (cj ? u : 1 - u) * (ci ? v : 1 - v) * col0[ch];
            continue;
          }
          const double Hu = cj ? H1u : H0u, Hv = ci ? H1v : H0v, Du = cj ? H3u : H2u, Dv = ci ? H3v : H2v;
          out[ch] += Hu * Hv * col0[ch] + Du * Hv * slopes.along_u(gi, gj, ch) * len_u +
                     Hu * Dv * slopes.along_v(gi, gj, ch) * len_v;
        }
      }
    return out;
  };
  auto add_color = [&](int vertex, int r, int c, double u, double v) {
    if (!options.fit_colors) return;
    const std::array<double, 3> srgb = patch_color(r, c, u, v);
    const Color3 target{static_cast<float>(std::clamp(srgb[0], 0.0, 1.0)), static_cast<float>(std::clamp(srgb[1], 0.0, 1.0)),
                        static_cast<float>(std::clamp(srgb[2], 0.0, 1.0))};
    const std::array<double, 3> wt = srgb_to_working(target, m.space);
    std::array<double, 3> d;
    double size = 0;
    for (int ch = 0; ch < 3; ++ch) {
      d[ch] = wt[ch] - col[3 * static_cast<size_t>(vertex) + ch];
      size = std::max(size, std::abs(d[ch]));
    }
    if (size <= 1e-9) return;
    VertexEdit e = im.edits.get(1, vertex);
    e.color_mode = ColorEditMode::Offset;
    e.color_offset = d;
    im.edits.set(1, vertex, e);
  };
  for (const Side& sd : sides) {
    const int e = edge_of.at({sd.a, sd.b});
    const bool a_first = ev[2 * e] == sd.a;
    const int near_a = nv + 2 * e + (a_first ? 0 : 1), near_b = nv + 2 * e + (a_first ? 1 : 0);
    add_move(near_a, sd.h1);
    add_move(near_b, sd.h2);
    for (const double t : {1.0 / 3, 2.0 / 3}) {
      // (u, v) of the point at t along side s (clockwise from corner s).
      const double u = sd.s == 0 ? t : sd.s == 1 ? 1 : sd.s == 2 ? 1 - t : 0;
      const double v = sd.s == 0 ? 0 : sd.s == 1 ? t : sd.s == 2 ? 1 : 1 - t;
      add_color(t < 0.5 ? near_a : near_b, sd.r, sd.c, u, v);
    }
  }
  for (int f = 0; f < m.num_faces(); ++f) {
    if (m.face_size(f) != 4) continue;  // a collapsed patch: its face points stay where the ternary step puts them
    const auto [r, c] = face_patch[f];
    static constexpr int tr[4] = {1, 1, 2, 2}, tc[4] = {1, 2, 2, 1};
    for (int k = 0; k < 4; ++k) {
      add_move(nv + 2 * ne + m.face_offsets[f] + k, N(3 * r + tr[k], 3 * c + tc[k]));
      // Parameter (u along corner 0 -> 1, v along 0 -> 3) of the point next to corner k.
      const double u = tc[k] / 3.0, v = tr[k] / 3.0;
      add_color(nv + 2 * ne + m.face_offsets[f] + k, r, c, u, v);
    }
  }
}

// The colour offsets move the limit colour at the corners (a corner's
// limit averages its level-1 neighbours): an offset on each corner itself
// restores it (Condition 1). The scheme is linear and no two corners share
// a level-1 neighbourhood, so one measured response per corner suffices.
void restore_corner_colors(ImportedMesh& im) {
  const Mesh& m = im.mesh;
  RefineOptions lo;
  lo.scheme = Scheme::Ternary;
  lo.levels = 1;
  lo.limit = true;
  auto limit_colors = [&] { return EditEvaluator(m, im.edits, lo, false).result().colors; };
  const int nv = m.num_vertices();
  std::vector<std::array<double, 3>> target(nv), miss(nv);
  for (int v = 0; v < nv; ++v) target[v] = srgb_to_working(m.colors[v], m.space);
  const auto before = limit_colors();
  const Edits fitted = im.edits;
  for (int v = 0; v < nv; ++v) {
    for (int ch = 0; ch < 3; ++ch) miss[v][ch] = target[v][ch] - before[v][ch];
    VertexEdit e = im.edits.get(1, v);
    e.color_mode = ColorEditMode::Offset;
    for (int ch = 0; ch < 3; ++ch) e.color_offset[ch] += miss[v][ch];
    im.edits.set(1, v, e);
  }
  const auto probe = limit_colors();
  im.edits = fitted;
  for (int v = 0; v < nv; ++v) {
    int ch = 0;  // the channel with the largest miss gives the response
    for (int k = 1; k < 3; ++k)
      if (std::abs(miss[v][k]) > std::abs(miss[v][ch])) ch = k;
    if (std::abs(miss[v][ch]) <= 1e-9) continue;
    const double response = (probe[v][ch] - before[v][ch]) / miss[v][ch];
    if (!(response > 1e-3)) continue;
    VertexEdit e = im.edits.get(1, v);
    e.color_mode = ColorEditMode::Offset;
    for (int k = 0; k < 3; ++k) e.color_offset[k] += miss[v][k] / response;
    im.edits.set(1, v, e);
  }
}

// Side error: boundary sides against the limit boundary.
double side_error(const ImportedMesh& im, const std::vector<Side>& sides, double extent, double tol) {
  const Mesh& m = im.mesh;
  RefineOptions ro;
  ro.scheme = Scheme::Ternary;
  ro.levels = m.num_faces() <= 2000 ? 4 : m.num_faces() <= 20000 ? 3 : 2;
  ro.limit = true;
  EditEvaluator ev(m, im.edits, ro, false);
  const RefinedMesh lim = ev.result();
  Level L;
  L.num_vertices = lim.num_vertices();
  L.face_offsets = lim.face_offsets;
  L.face_verts = lim.face_vertices;
  build_adjacency(L);
  std::vector<std::pair<Vec2, Vec2>> segs;
  for (int e = 0; e < L.num_edges(); ++e)
    if (L.is_boundary_edge(e)) segs.emplace_back(lim.positions[L.edge_verts[2 * e]], lim.positions[L.edge_verts[2 * e + 1]]);
  // Segments bucketed in a grid of about one segment per cell. A segment
  // whose box spans more than kMaxCells cells (a far handle makes a long
  // side: the grid would need cells by the square of the segment count) is
  // kept in a list every query reads instead.
  constexpr double kMaxCells = 16;
  const double cellsz = std::max(extent / std::sqrt(static_cast<double>(std::max<size_t>(segs.size(), 1))), tol);
  std::map<std::pair<long long, long long>, std::vector<int>> grid;
  std::vector<int> long_segs;
  for (size_t i = 0; i < segs.size(); ++i) {
    const auto& [a, b] = segs[i];
    const double x0 = std::floor(std::min(a.x, b.x) / cellsz), x1 = std::floor(std::max(a.x, b.x) / cellsz);
    const double y0 = std::floor(std::min(a.y, b.y) / cellsz), y1 = std::floor(std::max(a.y, b.y) / cellsz);
    if (!((x1 - x0 + 1) * (y1 - y0 + 1) <= kMaxCells)) {
      long_segs.push_back(static_cast<int>(i));
      continue;
    }
    for (long long gx = std::llround(x0); gx <= std::llround(x1); ++gx)
      for (long long gy = std::llround(y0); gy <= std::llround(y1); ++gy) grid[{gx, gy}].push_back(static_cast<int>(i));
  }
  auto segment_distance = [&](Vec2 q, int i) {
    const auto& [a, b] = segs[i];
    const Vec2 ab = b - a;
    const double l2 = dot(ab, ab);
    const double u = l2 > 0 ? std::clamp(dot(q - a, ab) / l2, 0.0, 1.0) : 0.0;
    return norm(q - (a + u * ab));
  };
  auto distance_to_boundary = [&](Vec2 q) {
    const long long gx = std::llround(std::floor(q.x / cellsz)), gy = std::llround(std::floor(q.y / cellsz));
    double best = INFINITY;
    for (int i : long_segs) best = std::min(best, segment_distance(q, i));
    for (int ring = 1; ring <= 64; ++ring) {
      for (long long dx = -ring; dx <= ring; ++dx)
        for (long long dy = -ring; dy <= ring; ++dy) {
          auto it = grid.find({gx + dx, gy + dy});
          if (it == grid.end()) continue;
          for (int i : it->second) best = std::min(best, segment_distance(q, i));
        }
      if (best <= (ring - 1) * cellsz) break;  // nothing outside this ring can be closer
    }
    return best;
  };
  // Boundary sides: sides whose edge lies in one face.
  std::map<std::pair<int, int>, int> uses;
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto fv = m.face(f);
    for (size_t k = 0; k < fv.size(); ++k)
      ++uses[{std::min(fv[k], fv[(k + 1) % fv.size()]), std::max(fv[k], fv[(k + 1) % fv.size()])}];
  }
  double worst = 0;
  for (const Side& sd : sides) {
    if (uses[{std::min(sd.a, sd.b), std::max(sd.a, sd.b)}] != 1) continue;
    const Vec2 P0 = m.positions[sd.a], P3 = m.positions[sd.b];
    for (int k = 0; k <= 16; ++k) {
      const double t = k / 16.0, s = 1 - t;
      const Vec2 q = (s * s * s) * P0 + (3 * t * s * s) * sd.h1 + (3 * t * t * s) * sd.h2 + (t * t * t) * P3;
      worst = std::max(worst, distance_to_boundary(q));
    }
  }
  return worst;
}

}  // namespace surf2d::detail::svg_import
