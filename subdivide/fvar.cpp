#include "subdivide/fvar.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <tuple>
#include <utility>

#include "core/errors.h"
#include "subdivide/refiner.h"

namespace surf2d {
namespace {

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

FVarMesh build_fvar_mesh(const Mesh& control, CornerRule corner_rule) {
  const int nv = control.num_vertices(), nf = control.num_faces();
  const int nc = static_cast<int>(control.face_vertices.size());
  const CornerColors& cc = control.corner_colors;
  const FVarInterpolation mode = cc.interpolation;
  const bool linear_all = mode == FVarInterpolation::All;
  const bool linear_boundaries = linear_all || mode == FVarInterpolation::Boundaries;
  const bool dependent = mode == FVarInterpolation::CornersPlus1 || mode == FVarInterpolation::CornersPlus2;
  const bool plus2 = mode == FVarInterpolation::CornersPlus2;
  const bool corners_sharp = mode != FVarInterpolation::None;
  const bool sharpen_darts = plus2 || linear_boundaries;

  // Corners: their face, the next corner of the face, their colour source.
  std::vector<int> corner_face(nc), next(nc), source(nc);
  for (int f = 0; f < nf; ++f) {
    const int b = control.face_offsets[f], e = control.face_offsets[f + 1];
    for (int c = b; c < e; ++c) {
      corner_face[c] = f;
      next[c] = c + 1 < e ? c + 1 : b;
      source[c] = cc.index(f, control.face_vertices[c]);
    }
  }
  // Opposite halfedges: the corner d whose halfedge (b -> a) opposes c's (a -> b), or -1.
  std::vector<std::tuple<int, int, int>> halfedges(nc);
  for (int c = 0; c < nc; ++c) halfedges[c] = {control.face_vertices[c], control.face_vertices[next[c]], c};
  std::sort(halfedges.begin(), halfedges.end());
  std::vector<int> opposite(nc, -1);
  for (int c = 0; c < nc; ++c) {
    const std::tuple<int, int, int> key{control.face_vertices[next[c]], control.face_vertices[c], -1};
    const auto it = std::lower_bound(halfedges.begin(), halfedges.end(), key);
    if (it != halfedges.end() && std::get<0>(*it) == std::get<0>(key) && std::get<1>(*it) == std::get<1>(key))
      opposite[c] = std::get<2>(*it);
  }
  // Values: corners of one vertex joined across the interior edges at it when
  // their sources agree. Corner c's halfedge (a -> b) joins c with the corner
  // of a in the opposite face, next[opposite].
  std::vector<int> parent(nc);
  std::iota(parent.begin(), parent.end(), 0);
  for (int c = 0; c < nc; ++c) {
    const int d = opposite[c];
    if (d < 0) continue;
    const int other = next[d];
    if (source[c] == source[other]) parent[find_root(parent, c)] = find_root(parent, other);
  }
  FVarMesh out;
  std::vector<int> value(nc), value_of_root(nc, -1);
  for (int c = 0; c < nc; ++c) {
    const int r = find_root(parent, c);
    if (value_of_root[r] < 0) {
      value_of_root[r] = static_cast<int>(out.vertex.size());
      out.vertex.push_back(control.face_vertices[c]);
    }
    value[c] = value_of_root[r];
  }
  const int nvalues = static_cast<int>(out.vertex.size());

  // Per value: faces at its vertex (span size), infinitely sharp interior
  // edges inside the span, disjointness. Per vertex: sources, values,
  // geometric boundary, a seam edge at it.
  std::vector<int> span(nvalues, 0), span_inf(nvalues, 0), value_source(nvalues, -1);
  std::vector<char> disjoint(nvalues, 0), boundary(nv, 0), seam_at(nv, 0);
  std::vector<int> faces_at(nv, 0);
  for (int c = 0; c < nc; ++c) {
    ++span[value[c]];
    value_source[value[c]] = source[c];
    ++faces_at[control.face_vertices[c]];
    const int a = control.face_vertices[c], b = control.face_vertices[next[c]];
    const int d = opposite[c];
    if (d < 0) {
      boundary[a] = boundary[b] = 1;
      continue;
    }
    const bool seam = value[c] != value[next[d]] || value[next[c]] != value[d];
    if (seam) {
      seam_at[a] = seam_at[b] = 1;
      if (c < d) ++out.seam_edges;
    } else if (std::isinf(control.edge_sharpness(a, b))) {
      ++span_inf[value[c]];  // (the other direction counts it for b's value)
    }
  }
  // Values per vertex, in value order; several values of one source at a vertex are disjoint spans.
  std::vector<int> vv_offsets(nv + 1, 0), vv(nvalues);
  for (int i = 0; i < nvalues; ++i) ++vv_offsets[out.vertex[i] + 1];
  for (int v = 0; v < nv; ++v) vv_offsets[v + 1] += vv_offsets[v];
  {
    std::vector<int> cursor(vv_offsets.begin(), vv_offsets.end() - 1);
    for (int i = 0; i < nvalues; ++i) vv[cursor[out.vertex[i]]++] = i;
  }

  Mesh& m = out.mesh;
  m.space = control.space;
  m.positions.resize(nvalues);
  m.colors.resize(nvalues);
  for (int i = 0; i < nvalues; ++i) {
    m.positions[i] = control.positions[out.vertex[i]];
    m.colors[i] = value_source[i] < 0 ? control.colors[out.vertex[i]] : cc.colors[value_source[i]];
  }
  m.face_offsets = control.face_offsets;
  m.face_vertices = value;

  // Corner sharpness of the values (OpenSubdiv's tags, fvar.h).
  std::vector<double> sharp(nvalues, 0.0);
  std::vector<std::pair<int, int>> by_source;  // (source, value) of one vertex
  for (int v = 0; v < nv; ++v) {
    const int b = vv_offsets[v], e = vv_offsets[v + 1];
    const bool geometric_corner = corner_rule == CornerRule::Sharp && boundary[v] && faces_at[v] == 1;
    const double vs = geometric_corner ? kInfiniteSharpness : control.vertex_sharpness(v);
    // Sources at v (sorted: O(n log n) for a vertex of n values); every value
    // of a source that has several values here is a disjoint span.
    by_source.clear();
    for (int j = b; j < e; ++j) by_source.push_back({value_source[vv[j]], vv[j]});
    std::sort(by_source.begin(), by_source.end());
    int sources = 0;
    for (size_t j = 0; j < by_source.size(); ++j) {
      const bool same_prev = j > 0 && by_source[j - 1].first == by_source[j].first;
      const bool same_next = j + 1 < by_source.size() && by_source[j + 1].first == by_source[j].first;
      if (same_prev || same_next) disjoint[by_source[j].second] = 1;
      if (!same_prev) ++sources;
    }
    const bool mismatch = (e - b) > 1 || seam_at[v] || (linear_boundaries && boundary[v]) ||
                          (boundary[v] && faces_at[v] == 1 && corners_sharp);
    if (e - b > 1 || seam_at[v]) ++out.seam_vertices;
    bool all_sharp = linear_all || std::isinf(vs);
    if (mismatch && !all_sharp) {
      all_sharp = linear_boundaries || (dependent && sources > 2) || (sharpen_darts && e - b == 1 && !boundary[v]);
      if (!all_sharp && dependent && sources == 2)
        for (int j = b; j < e; ++j) {
          const int i = vv[j];
          all_sharp = all_sharp || span_inf[i] > 0 || disjoint[i] || (plus2 && span[i] == 1);
        }
    }
    for (int j = b; j < e; ++j) {
      const int i = vv[j];
      double s = vs;
      if (all_sharp || disjoint[i] || (mismatch && (span_inf[i] > 0 || (span[i] == 1 && corners_sharp))))
        s = kInfiniteSharpness;
      sharp[i] = s;
    }
  }
  for (int i = 0; i < nvalues; ++i) m.set_vertex_sharpness(i, sharp[i]);

  // Edges: the geometry's crease sharpness on the interior edges of the value
  // mesh (seams and the mesh boundary are its boundary); `all`: every edge.
  // Directional weights follow each halfedge.
  for (int c = 0; c < nc; ++c) {
    const int a = control.face_vertices[c], b = control.face_vertices[next[c]];
    const int va = value[c], vb = value[next[c]];
    for (const auto& [from, to, vfrom, vto] : {std::tuple{a, b, va, vb}, std::tuple{b, a, vb, va}}) {
      const auto w = control.weights.find({from, to});
      if (w != control.weights.end()) m.set_weight(vfrom, vto, w->second);
    }
    const int d = opposite[c];
    if (d < 0 || c > d || value[c] != value[next[d]] || value[next[c]] != value[d]) continue;
    const double s = linear_all ? kInfiniteSharpness : control.edge_sharpness(a, b);
    if (s > 0) m.set_sharpness(va, vb, s);
  }
  return out;
}

FVarColors refine_fvar_colors(const Mesh& control, const RefineOptions& options) {
  const FVarMesh vm = build_fvar_mesh(control, options.corner_rule);
  RefineOptions o = options;
  o.interpolate_positions = false;
  o.corner_rule = CornerRule::Smooth;
  const Refiner r(vm.mesh, o);
  const int n = options.levels;
  std::vector<double> level = r.evaluate(Channel::Color, Refiner::control_colors(vm.mesh), 3, n);
  if (options.limit) {
    std::vector<double> lim(level.size());
    r.limit(n, Channel::Color, level, lim, 3);
    level.swap(lim);
  }
  FVarColors out;
  out.values.resize(level.size() / 3);
  for (size_t i = 0; i < out.values.size(); ++i) out.values[i] = {level[3 * i], level[3 * i + 1], level[3 * i + 2]};
  const auto faces = r.face_vertices(n);
  out.corners.assign(faces.begin(), faces.end());
  return out;
}

}  // namespace surf2d
