#include "subdivide/refine.h"

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "core/enum_names.h"
#include "core/errors.h"
#include "core/fill_vector.h"
#include "core/huge_pages.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "subdivide/detail/catmark_output.h"
#include "subdivide/edit_layer.h"
#include "subdivide/evaluate.h"
#include "subdivide/fvar.h"
#include "subdivide/refiner.h"

namespace surf2d {

RefinedMesh refine(const Mesh& control, const RefineOptions& options) {
  if (options.levels < 0)
    throw ArgumentError("refine: levels must be >= 0 (got " + std::to_string(options.levels) + ")");
  check_threads(options.threads, "refine: RefineOptions::threads");
  return with_threads(options.threads,
                      [&] { return refine(Refiner(control, options, /*one_shot=*/true), control, nullptr); });
}

RefinedMesh refine(Refiner&& r, const Mesh& control, const EditLayer* edits) {
  const RefineOptions& options = r.options();
  const int n = options.levels;
  const int V0 = control.num_vertices();
  if (V0 != r.num_vertices(0))
    throw ArgumentError("refine: the control mesh has " + std::to_string(V0) + " vertices, the refiner's level 0 " +
                        std::to_string(r.num_vertices(0)));
  // One interleaved xy + colour buffer (width 5), two rolling levels,
  // allocated once without zero-filling. Unless limits are wanted, the last
  // step writes straight into the output arrays.
  constexpr int W = 5;
  const PrimvarDesc xy{0, 2, W, Channel::Position}, rgb{2, 3, W, Channel::Color};
  const PrimvarDesc layout[2] = {xy, rgb};
  const int last_buffered = options.limit ? n : std::max(n - 1, 0);
  size_t cap = 0;
  for (int k = 0; k <= last_buffered; ++k) cap = std::max(cap, W * static_cast<size_t>(r.num_vertices(k)));
  std::unique_ptr<double[]> cur(new double[cap]), next(new double[cap]);
  advise_huge_pages(cur.get(), cap * sizeof(double));  // (first touched by the steps that write them)
  advise_huge_pages(next.get(), cap * sizeof(double));
  for (int v = 0; v < V0; ++v) {
    cur[W * v] = control.positions[v].x;
    cur[W * v + 1] = control.positions[v].y;
    const auto c = srgb_to_working(control.colors[v], control.space);
    cur[W * v + 2] = c[0];
    cur[W * v + 3] = c[1];
    cur[W * v + 4] = c[2];
  }
  // The edit layer on level k's values (`descs` of `values`).
  auto edit = [&](int k, double* values, std::initializer_list<PrimvarDesc> descs) {
    if (!edits) return;
    for (const PrimvarDesc& d : descs)
      if (edits->changes_level(k, d.channel)) edits->apply(k, r.level_with_adjacency(k), values, d);
  };
  edit(0, cur.get(), {xy, rgb});
  RefinedMesh out;
  out.space = control.space;
  out.level = n;
  out.num_control_vertices = V0;
  const int V = r.num_vertices(n);
  static_assert(sizeof(Vec2) == 2 * sizeof(double) && sizeof(out.colors[0]) == 3 * sizeof(double));
  const bool direct = !options.limit && n > 0;
  auto out_p = [&] { return reinterpret_cast<double*>(out.positions.data()); };
  auto out_c = [&] { return out.colors.data()->data(); };
  // progress (core/progress.h): units = vertices computed, the limit's included (apply_limit adds its own)
  long long units = options.limit ? V : 0;
  for (int k = 1; k <= n; ++k) units += r.num_vertices(k);
  ProgressStage progress("refining " + std::to_string(n) + " level" + (n == 1 ? "" : "s"), units);
  for (int k = 0; k < (direct ? n - 1 : n); ++k) {
    r.apply(k, cur.get(), layout, next.get(), layout);
    progress.add(r.num_vertices(k + 1));
    std::swap(cur, next);
    edit(k + 1, cur.get(), {xy, rgb});
  }
  if (direct) {
    const PrimvarDesc out_xy{0, 2, 2, Channel::Position}, out_rgb{0, 3, 3, Channel::Color};
    const int k = n - 1;
    if (r.fused_) {
      // The one-shot refiner's fused step (refiner.h): from level n - 1's
      // values with level n - 2's topology; L's face points go to the scratch.
      const Level& G = r.levels_[n - 2];
      const size_t need = W * static_cast<size_t>(G.num_corners());
      FillVector<double> own(need <= cap ? 0 : need);
      detail::fused_catmark_step_into(G, *r.fused_, cur.get(), need <= cap ? next.get() : own.data(), out.positions,
                                      out.colors, options.threads);
    } else if (!r.is_special_step(k) && !(k == 0 && r.control_solve_)) {
      // A Catmull-Clark step: all five channels at once, written into the
      // outputs in index order (detail/catmark_output.h; bit-identical to
      // apply_catmark_split(), and to the two calls below). The face points
      // go first into a scratch buffer: `next`, free now, when it is large
      // enough.
      const Level& P = r.levels_[k];
      const size_t need = W * static_cast<size_t>(P.num_faces());
      FillVector<double> own(need <= cap ? 0 : need);
      detail::catmark_step_into(P, r.steps_[k].catmark, cur.get(), need <= cap ? next.get() : own.data(),
                                out.positions, out.colors, options.threads);
    } else {
      out.positions.resize(V);
      out.colors.resize(V);
      r.apply(k, cur.get(), xy, out_p(), out_xy);
      r.apply(k, cur.get(), rgb, out_c(), out_rgb);
    }
    edit(n, out_p(), {out_xy});
    edit(n, out_c(), {out_rgb});
  } else {
    if (options.limit) {
      r.limit(n, cur.get(), layout, next.get(), layout);
      std::swap(cur, next);
    }
    out.positions.resize(V);
    out.colors.resize(V);
    for (int v = 0; v < V; ++v) {
      const double* x = &cur[W * static_cast<size_t>(v)];
      out.positions[v] = {x[0], x[1]};
      out.colors[v] = {x[2], x[3], x[4]};
    }
  }
  // The Refiner is consumed: hand its finest faces over instead of copying.
  Level& L = r.levels_[n];
  out.face_offsets = std::move(L.face_offsets);
  out.face_vertices = std::move(L.face_verts);
  if (control.has_corner_colors()) {
    if (edits)
      for (int k = 0; k <= n; ++k)
        if (edits->changes_level(k, Channel::Color))
          throw InputError("colour edits (level " + std::to_string(k) + ") on a mesh with corner colours are not "
                           "supported: set the colours of the corners instead (surf2d edit --corner-color), or remove "
                           "\"corner_colors\" or the colour edits");
    FVarColors fv = refine_fvar_colors(control, options);
    if (fv.corners.size() != out.face_vertices.size())
      throw std::logic_error("refine: the face-varying level has other corners than the geometry's");
    out.fvar_vertex.assign(fv.values.size(), -1);
    for (size_t c = 0; c < fv.corners.size(); ++c) {
      int& v = out.fvar_vertex[static_cast<size_t>(fv.corners[c])];
      if (v >= 0 && v != out.face_vertices[c])
        throw std::logic_error("refine: a face-varying value lies at two vertices");
      v = out.face_vertices[c];
    }
    out.fvar_colors = std::move(fv.values);
    out.fvar_corners = std::move(fv.corners);
  }
  return out;
}

Mesh to_mesh(const RefinedMesh& refined, FVarInterpolation fvar_mode) {
  Mesh m;
  m.space = refined.space;
  m.positions = refined.positions;
  m.colors.resize(refined.colors.size());
  for (size_t i = 0; i < refined.colors.size(); ++i) {
    const auto s = working_to_srgb(refined.colors[i], refined.space);
    for (int c = 0; c < 3; ++c) m.colors[i][c] = static_cast<float>(std::clamp(s[c], 0.0, 1.0));
  }
  m.face_offsets = refined.face_offsets;
  m.face_vertices = refined.face_vertices;
  if (refined.has_fvar()) {
    auto srgb = [&](const std::array<double, 3>& w) {
      const auto x = working_to_srgb(w, refined.space);
      Color3 c;
      for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(std::clamp(x[k], 0.0, 1.0));
      return c;
    };
    // Each vertex takes its first corner's value; other values get a table entry.
    std::vector<int> first(m.positions.size(), -1), entry(refined.fvar_colors.size(), -1);
    m.corner_colors.interpolation = fvar_mode;
    for (int f = 0; f < refined.num_faces(); ++f)
      for (int c = refined.face_offsets[f]; c < refined.face_offsets[f + 1]; ++c) {
        const int v = refined.face_vertices[c], value = refined.fvar_corners[c];
        if (first[v] < 0) {
          first[v] = value;
          m.colors[v] = srgb(refined.fvar_colors[value]);
        }
        if (value == first[v]) continue;
        if (entry[value] < 0) {
          entry[value] = static_cast<int>(m.corner_colors.colors.size());
          m.corner_colors.colors.push_back(srgb(refined.fvar_colors[value]));
        }
        m.corner_colors.corners[{f, v}] = entry[value];
      }
  }
  return m;
}

}  // namespace surf2d
