#include "subdivide/refine.h"

#include <algorithm>
#include <cctype>

#include "halfedge/errors.h"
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
  const Refiner r(control, options);
  const int n = options.levels;
  // One interleaved xy + colour buffer (width 5), two rolling levels.
  const int V0 = control.num_vertices();
  std::vector<double> cur(5 * static_cast<size_t>(V0)), next;
  for (int v = 0; v < V0; ++v) {
    cur[5 * v] = control.positions[v].x;
    cur[5 * v + 1] = control.positions[v].y;
    const auto c = srgb_to_working(control.colors[v], control.space);
    cur[5 * v + 2] = c[0];
    cur[5 * v + 3] = c[1];
    cur[5 * v + 4] = c[2];
  }
  for (int k = 0; k < n; ++k) {
    next.resize(5 * static_cast<size_t>(r.num_vertices(k + 1)));
    r.apply_strided(k, Refiner::Columns::Both, cur.data(), 5, next.data(), 5, 5);
    cur.swap(next);
  }
  if (options.limit) {
    next.resize(cur.size());
    r.limit_strided(n, Refiner::Columns::Both, cur.data(), 5, next.data(), 5, 5);
    cur.swap(next);
  }
  RefinedMesh out;
  out.space = control.space;
  out.level = n;
  out.num_control_vertices = V0;
  const int V = r.num_vertices(n);
  out.positions.resize(V);
  out.colors.resize(V);
  for (int v = 0; v < V; ++v) {
    out.positions[v] = {cur[5 * static_cast<size_t>(v)], cur[5 * static_cast<size_t>(v) + 1]};
    out.colors[v] = {cur[5 * static_cast<size_t>(v) + 2], cur[5 * static_cast<size_t>(v) + 3],
                     cur[5 * static_cast<size_t>(v) + 4]};
  }
  const Level& L = r.level(n);
  out.face_offsets = L.face_offsets;
  out.face_vertices = L.face_verts;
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
