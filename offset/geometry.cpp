#include "offset/geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace surf2d::offset {

bool self_intersects(std::span<const Vec2> poly) {
  const size_t n = poly.size();
  if (n < 4) return false;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const Vec2 a = poly[i], b = poly[(i + 1) % n], c = poly[j], d = poly[(j + 1) % n];
      if ((j == i + 1) || (i == 0 && j == n - 1)) {  // adjacent: only an overlap counts
        // (segment_contact says Overlap only when c and d are both on the line of [a, b])
        if (orientation(a, b, c) == 0 && orientation(a, b, d) == 0 &&
            segment_contact(a, b, c, d) == SegmentContact::Overlap)
          return true;
      } else if (segment_contact(a, b, c, d) != SegmentContact::None) {
        return true;
      }
    }
  }
  return false;
}

std::vector<std::array<int, 3>> triangulate(std::span<const Vec2> poly) {
  const int n = static_cast<int>(poly.size());
  std::vector<std::array<int, 3>> tris;
  if (n < 3) return tris;
  const double area = signed_area2(poly);
  if (area == 0) return tris;
  const int s = area > 0 ? 1 : -1;
  if (n == 3) return {{0, 1, 2}};
  std::vector<int> idx(n);
  for (int i = 0; i < n; ++i) idx[i] = i;
  int guard = 0;
  while (idx.size() > 3 && guard < 4 * n * n) {
    bool clipped = false;
    const int m = static_cast<int>(idx.size());
    for (int k = 0; k < m; ++k) {
      const int i0 = idx[(k + m - 1) % m], i1 = idx[k], i2 = idx[(k + 1) % m];
      if (s * orient(poly[i0], poly[i1], poly[i2]) <= 0) continue;
      bool inside = false;
      for (int q = 0; q < m && !inside; ++q) {
        const int j = idx[q];
        if (j == i0 || j == i1 || j == i2) continue;
        const double a = s * orient(poly[i0], poly[i1], poly[j]), b = s * orient(poly[i1], poly[i2], poly[j]),
                     c = s * orient(poly[i2], poly[i0], poly[j]);
        if (a >= 0 && b >= 0 && c >= 0) inside = true;
      }
      if (inside) continue;
      tris.push_back({i0, i1, i2});
      idx.erase(idx.begin() + k);
      clipped = true;
      break;
    }
    if (!clipped) return {};
    ++guard;
  }
  if (idx.size() == 3) {
    if (s * orient(poly[idx[0]], poly[idx[1]], poly[idx[2]]) <= 0) return {};
    tris.push_back({idx[0], idx[1], idx[2]});
  }
  return tris;
}

bool triangles_overlap(const std::array<Vec2, 3>& t, const std::array<Vec2, 3>& u, double eps) {
  for (const auto* tri : {&t, &u}) {
    for (int e = 0; e < 3; ++e) {
      const Vec2 a = (*tri)[e], b = (*tri)[(e + 1) % 3];
      const Vec2 d = b - a;
      const double len = norm(d);
      if (len == 0) continue;
      const Vec2 axis{-d.y / len, d.x / len};
      double t0 = std::numeric_limits<double>::infinity(), t1 = -t0, u0 = t0, u1 = -t0;
      for (Vec2 p : t) { const double v = dot(p, axis); t0 = std::min(t0, v); t1 = std::max(t1, v); }
      for (Vec2 p : u) { const double v = dot(p, axis); u0 = std::min(u0, v); u1 = std::max(u1, v); }
      if (t1 <= u0 + eps || u1 <= t0 + eps) return false;
    }
  }
  return true;
}

}  // namespace surf2d::offset
