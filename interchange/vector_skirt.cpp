// skirt_patches (vector_surface.h): patches just outside a vector surface's
// outline, in the outline's colour, for viewers that anti-alias the clip but
// not the shading.
#include <algorithm>
#include <vector>

#include "interchange/vector_surface.h"

namespace surf2d {

TensorPatches skirt_patches(const VectorSurface& s, double width) {
  TensorPatches out;
  if (!(width > 0)) return out;
  // Which side is outside: the sign of the surface's total signed area
  // (y down), from the patches' corner quads.
  double area = 0;
  for (long long p = 0; p < s.patches.size(); ++p) {
    const Vec2 q[4] = {s.patches.point(p, 0, 0), s.patches.point(p, 0, 3), s.patches.point(p, 3, 3),
                       s.patches.point(p, 3, 0)};
    for (int k = 0; k < 4; ++k) area += cross(q[k], q[(k + 1) % 4]);
  }
  const double side = area >= 0 ? 1.0 : -1.0;  // outward normal = side * (t.y, -t.x)
  auto unit_normal = [&](Vec2 t) {
    const double n = norm(t);
    if (!(n > 0)) return Vec2{0, 0};
    return Vec2{side * t.y / n, -side * t.x / n};
  };
  for (size_t k = 0; k < s.outline.size(); ++k) {
    const auto& loop = s.outline[k];
    const auto& col = s.outline_colors[k];
    const size_t segs = loop.size() / 3;
    if (segs == 0) continue;
    // Offset direction at each on-curve point: the mean of the two sides' normals.
    std::vector<Vec2> dir(segs + 1);
    for (size_t i = 0; i <= segs; ++i) {
      const size_t prev = (i == 0 ? segs : i) - 1, next = i == segs ? 0 : i;
      Vec2 tin = loop[3 * prev + 3] - loop[3 * prev + 2];
      if (norm(tin) == 0) tin = loop[3 * prev + 3] - loop[3 * prev];
      Vec2 tout = loop[3 * next + 1] - loop[3 * next];
      if (norm(tout) == 0) tout = loop[3 * next + 3] - loop[3 * next];
      Vec2 d = unit_normal(tin) + unit_normal(tout);
      const double nd = norm(d);
      dir[i] = nd > 1e-12 ? (1.0 / nd) * d : unit_normal(tout);
    }
    for (size_t i = 0; i < segs; ++i) {
      const Vec2 B[4] = {loop[3 * i], loop[3 * i + 1], loop[3 * i + 2], loop[3 * i + 3]};
      const Vec2 n0 = width * dir[i], n3 = width * dir[i + 1];
      const Vec2 off[4] = {n0, (1.0 / 3.0) * (2.0 * n0 + n3), (1.0 / 3.0) * (n0 + 2.0 * n3), n3};
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
          const Vec2 q = r == 0 ? B[c] : B[c] + (r / 3.0) * off[c];
          out.xy.push_back(q.x);
          out.xy.push_back(q.y);
        }
      const Color3 a = col[i], b = col[std::min(i + 1, col.size() - 1)];
      for (const Color3& c : {a, b, b, a}) out.rgb.insert(out.rgb.end(), c.begin(), c.end());
    }
  }
  return out;
}

}  // namespace surf2d
