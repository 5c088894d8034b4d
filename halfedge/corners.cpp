#include "halfedge/corners.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "core/errors.h"

namespace surf2d {
namespace {

/// Twice the signed area of face f (> 0 counter-clockwise in a y-up frame).
double twice_area(const Mesh& m, int f) {
  const auto face = m.face(f);
  double a = 0;
  for (size_t i = 0; i < face.size(); ++i) {
    const Vec2 p = m.positions[face[i]], q = m.positions[face[(i + 1) % face.size()]];
    a += p.x * q.y - q.x * p.y;
  }
  return a;
}

/// The angle of face f at its corner i, inside the face, in [0, 2 pi).
double corner_angle(const Mesh& m, int f, int i) {
  const auto face = m.face(f);
  const int n = static_cast<int>(face.size());
  const Vec2 v = m.positions[face[i]];
  const Vec2 next = m.positions[face[(i + 1) % n]], prev = m.positions[face[(i + n - 1) % n]];
  Vec2 a{next.x - v.x, next.y - v.y}, b{prev.x - v.x, prev.y - v.y};
  if (twice_area(m, f) < 0) std::swap(a, b);  // (the face runs the other way: measure from the other side)
  double t = std::atan2(a.x * b.y - a.y * b.x, a.x * b.x + a.y * b.y);
  if (t < 0) t += 2 * std::numbers::pi;
  return t;
}

}  // namespace

double boundary_angle_degrees(const Mesh& m, int v) {
  double sum = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto face = m.face(f);
    for (size_t i = 0; i < face.size(); ++i)
      if (face[i] == v) sum += corner_angle(m, f, static_cast<int>(i));
  }
  return sum * 180.0 / std::numbers::pi;
}

std::vector<int> find_boundary_corners(const Mesh& m, double max_angle) {
  if (!(max_angle >= 0 && max_angle <= 360))
    throw ArgumentError("corner angle " + std::to_string(max_angle) +
                        " is outside 0..360 degrees (boundary vertices whose angle is below it become corners)");
  const int nv = m.num_vertices();
  // Edges used by one face are boundary edges; their ends are boundary vertices.
  std::vector<std::pair<int, int>> edges;
  edges.reserve(m.face_vertices.size());
  std::vector<int> faces_at(nv, 0);
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto face = m.face(f);
    for (size_t i = 0; i < face.size(); ++i) {
      const int a = face[i], b = face[(i + 1) % face.size()];
      edges.emplace_back(std::min(a, b), std::max(a, b));
      ++faces_at[a];
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<char> boundary(nv, 0);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) boundary[edges[i].first] = boundary[edges[i].second] = 1;
    i = j;
  }
  // Angles: one pass over the corners of the faces at boundary vertices.
  std::vector<double> angle(nv, 0.0);
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto face = m.face(f);
    for (size_t i = 0; i < face.size(); ++i)
      if (boundary[face[i]]) angle[face[i]] += corner_angle(m, f, static_cast<int>(i));
  }
  std::vector<int> out;
  for (int v = 0; v < nv; ++v)
    if (boundary[v] && (faces_at[v] == 1 || angle[v] * 180.0 / std::numbers::pi < max_angle)) out.push_back(v);
  return out;
}

int mark_boundary_corners(Mesh& m, double max_angle, double sharpness) {
  if (!(sharpness >= 0))
    throw ArgumentError("corner sharpness " + std::to_string(sharpness) + " is not a number >= 0 (or inf)");
  int changed = 0;
  for (int v : find_boundary_corners(m, max_angle))
    if (m.vertex_sharpness(v) < sharpness) {
      m.set_vertex_sharpness(v, sharpness);
      ++changed;
    }
  return changed;
}

}  // namespace surf2d
