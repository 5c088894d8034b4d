#include "subdivide/refine.h"

#include <algorithm>
#include <cctype>
#include <memory>

#include "core/errors.h"
#include "subdivide/refiner.h"

namespace surf2d {

std::string to_string(Scheme s) {
  switch (s) {
    case Scheme::Ternary: return "ternary";
    case Scheme::Binary: return "binary";
    case Scheme::CatmullClark: return "catmull-clark";
  }
  return "ternary";
}

std::optional<Scheme> parse_scheme(std::string_view s) {
  std::string t(s);
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (t == "ternary") return Scheme::Ternary;
  if (t == "binary") return Scheme::Binary;
  if (t == "catmull-clark" || t == "catmull_clark" || t == "catmullclark") return Scheme::CatmullClark;
  return std::nullopt;
}

RefinedMesh refine(const Mesh& control, const RefineOptions& options) {
  if (options.levels < 0)
    throw ArgumentError("refine: levels must be >= 0 (got " + std::to_string(options.levels) + ")");
  Refiner r(control, options);
  const int n = options.levels;
  // One interleaved xy + colour buffer (width 5), two rolling levels,
  // allocated once without zero-filling. Unless limits are wanted, the last
  // step writes straight into the output arrays.
  const int V0 = control.num_vertices();
  const int last_buffered = options.limit ? n : std::max(n - 1, 0);
  size_t cap = 0;
  for (int k = 0; k <= last_buffered; ++k) cap = std::max(cap, 5 * static_cast<size_t>(r.num_vertices(k)));
  std::unique_ptr<double[]> cur(new double[cap]), next(new double[cap]);
  for (int v = 0; v < V0; ++v) {
    cur[5 * v] = control.positions[v].x;
    cur[5 * v + 1] = control.positions[v].y;
    const auto c = srgb_to_working(control.colors[v], control.space);
    cur[5 * v + 2] = c[0];
    cur[5 * v + 3] = c[1];
    cur[5 * v + 4] = c[2];
  }
  RefinedMesh out;
  out.space = control.space;
  out.level = n;
  out.num_control_vertices = V0;
  const int V = r.num_vertices(n);
  out.positions.resize(V);
  out.colors.resize(V);
  static_assert(sizeof(Vec2) == 2 * sizeof(double) && sizeof(out.colors[0]) == 3 * sizeof(double));
  double* out_p = reinterpret_cast<double*>(out.positions.data());
  double* out_c = out.colors.data()->data();
  const bool direct = !options.limit && n > 0;
  for (int k = 0; k < (direct ? n - 1 : n); ++k) {
    r.apply_strided(k, Refiner::Columns::Both, cur.get(), 5, next.get(), 5, 5);
    std::swap(cur, next);
  }
  if (direct) {
    r.apply_strided(n - 1, Refiner::Columns::Position, cur.get(), 5, out_p, 2, 2);
    r.apply_strided(n - 1, Refiner::Columns::Colour, cur.get() + 2, 5, out_c, 3, 3);
  } else {
    if (options.limit) {
      r.limit_strided(n, Refiner::Columns::Both, cur.get(), 5, next.get(), 5, 5);
      std::swap(cur, next);
    }
    for (int v = 0; v < V; ++v) {
      const double* x = &cur[5 * static_cast<size_t>(v)];
      out.positions[v] = {x[0], x[1]};
      out.colors[v] = {x[2], x[3], x[4]};
    }
  }
  // The Refiner is local: hand its finest faces over instead of copying.
  Level& L = r.levels_[n];
  out.face_offsets = std::move(L.face_offsets);
  out.face_vertices = std::move(L.face_verts);
  return out;
}

Mesh to_mesh(const RefinedMesh& refined) {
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
  return m;
}

}  // namespace surf2d
