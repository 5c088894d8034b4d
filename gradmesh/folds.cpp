#include "gradmesh/folds.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/face_triangles.h"
#include "core/geometry.h"

namespace surf2d {

double face_area2(std::span<const Vec2> p, std::span<const int> fo, std::span<const int> fv, int f) {
  const int b = fo[f], e = fo[f + 1];
  if (b < 0 || e > static_cast<int>(fv.size()) || e - b < 3) return std::numeric_limits<double>::quiet_NaN();
  for (int k = b; k < e; ++k)
    if (fv[k] < 0 || fv[k] >= static_cast<int>(p.size())) return std::numeric_limits<double>::quiet_NaN();
  return signed_area2(p, fv.subspan(b, e - b));
}

bool face_folds(std::span<const Vec2> p, std::span<const int> fo, std::span<const int> fv, int f, double area2,
                int majority) {
  if (opposes(area2, majority) || !std::isfinite(area2)) return true;
  const int b = fo[f], n = fo[f + 1] - b;
  if (n == 3) return false;  // the face itself
  const int* v = fv.data() + b;
  Vec2 centroid{0, 0};
  if (face_uses_centroid(n)) {
    for (int k = 0; k < n; ++k) centroid = centroid + p[v[k]];
    centroid = (1.0 / n) * centroid;
  }
  for (int t = 0; t < face_triangle_count(n); ++t) {
    int slots[3];
    face_triangle_corners(n, t, slots);
    Vec2 q[3];
    for (int k = 0; k < 3; ++k) q[k] = slots[k] < 0 ? centroid : p[v[slots[k]]];
    if (opposes(cross(q[1] - q[0], q[2] - q[0]), majority)) return true;
  }
  return false;
}

int majority_orientation(const RefinedMesh& m) {
  OrientationVote vote;
  for (int f = 0; f < m.num_faces(); ++f) vote.add(face_area2(m.positions, m.face_offsets, m.face_vertices, f));
  return vote.majority();
}

std::vector<int> detect_folds(const RefinedMesh& m) { return detect_folds(m.positions, m.face_offsets, m.face_vertices); }

std::vector<int> detect_folds(std::span<const Vec2> p, std::span<const int> fo, std::span<const int> fv) {
  std::vector<int> folds;
  if (fo.empty()) return folds;
  const int nf = static_cast<int>(fo.size()) - 1;
  OrientationVote vote;
  for (int f = 0; f < nf; ++f) vote.add(face_area2(p, fo, fv, f));
  const int want = vote.majority();
  for (int f = 0; f < nf; ++f) {
    const double a = face_area2(p, fo, fv, f);
    if (face_folds(p, fo, fv, f, a, want)) folds.push_back(f);
  }
  return folds;
}

Vec2 face_centroid(const RefinedMesh& m, int f) {
  const int b = m.face_offsets[f], n = m.face_offsets[f + 1] - b;
  Vec2 c{0, 0};
  int used = 0;
  for (int k = 0; k < n; ++k) {
    const int v = m.face_vertices[b + k];
    if (v < 0 || v >= m.num_vertices()) continue;
    c = c + m.positions[v];
    ++used;
  }
  return used ? (1.0 / used) * c : c;
}

int locate_control_face(const Mesh& control, Vec2 p) {
  int nearest = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int f = 0; f < control.num_faces(); ++f) {
    const auto fv = control.face(f);
    const int n = static_cast<int>(fv.size());
    if (point_in_polygon(p, control.positions, fv)) return f;
    for (int i = 0, j = n - 1; i < n; j = i++) {
      const double d = distance2_to_segment(p, control.positions[fv[i]], control.positions[fv[j]]);
      if (d < best) best = d, nearest = f;
    }
  }
  return nearest;
}

std::vector<int> control_faces_of(const Mesh& control, Scheme scheme, const RefinedMesh& refined) {
  const int levels = refined.level;
  const int nf = control.num_faces();
  if (levels < 0) return {};
  // Descendant count of an n-gon after `levels` steps.
  auto descendants = [&](long long n) -> long long {
    if (levels == 0) return 1;
    if (scheme == Scheme::Ternary) {
      if (levels == 1) return 2 * n + 1;
      long long d = 9 * n;  // n quads from the centre n-gon + 4 * 2n from the quads
      for (int k = 2; k < levels && d < (1LL << 40); ++k) d *= 4;
      return d;
    }
    long long d = n;
    for (int k = 1; k < levels && d < (1LL << 40); ++k) d *= 4;
    return d;
  };
  long long total = 0;
  std::vector<long long> start(nf + 1, 0);
  for (int f = 0; f < nf; ++f) {
    total += descendants(control.face_size(f));
    start[f + 1] = total;
  }
  if (total != refined.num_faces()) return {};
  std::vector<int> out(refined.num_faces());
  for (int f = 0; f < nf; ++f)
    for (long long r = start[f]; r < start[f + 1]; ++r) out[r] = f;
  return out;
}

std::vector<int> folded_control_faces(const Mesh& control, Scheme scheme, const RefinedMesh& refined,
                                      const std::vector<int>& folds) {
  const std::vector<int> owner = control_faces_of(control, scheme, refined);
  if (owner.empty()) return {};
  std::vector<int> out;
  for (int f : folds)
    if (f >= 0 && f < static_cast<int>(owner.size())) out.push_back(owner[f]);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string fold_warning(const RefinedMesh& m, const std::vector<int>& folds, const Mesh* control, int max_named,
                         Scheme scheme) {
  if (folds.empty()) return {};
  std::vector<int> owner;
  if (control) owner = control_faces_of(*control, scheme, m);
  std::ostringstream s;
  s.precision(6);
  s << folds.size() << " of " << m.num_faces() << " refined faces (level " << m.level
    << ") fold over (orientation opposite to the rest of the mesh, or degenerate)";
  if (!owner.empty()) {
    const std::vector<int> cf = folded_control_faces(*control, scheme, m, folds);
    s << " in " << cf.size() << " control face" << (cf.size() == 1 ? "" : "s");
  }
  s << ": ";
  const int named = std::min<int>(static_cast<int>(folds.size()), std::max(0, max_named));
  for (int i = 0; i < named; ++i) {
    if (folds[i] < 0 || folds[i] >= m.num_faces()) {
      s << (i ? ", " : "") << "face " << folds[i] << " (out of range)";
      continue;
    }
    const Vec2 c = face_centroid(m, folds[i]);
    s << (i ? ", " : "") << "face " << folds[i] << " at (" << c.x << ", " << c.y << ")";
    if (!owner.empty())
      s << " in control face " << owner[folds[i]];
    else if (control && control->num_faces() > 0)
      s << " near control face " << locate_control_face(*control, c);
  }
  if (static_cast<int>(folds.size()) > named) s << ", ...";
  s << ". The picture shows the later face on top; move control points so each face's centroid lies inside "
       "it, or split concave faces (dissertation §6.3.3).";
  return s.str();
}

}  // namespace surf2d
