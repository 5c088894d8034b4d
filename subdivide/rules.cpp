#include "subdivide/rules.h"

#include <algorithm>
#include <cctype>

#include "core/errors.h"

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

VertexClass classify_vertex(std::span<const double> sharp, bool sharp_corner, double vertex_sharpness) {
  VertexClass vc;
  if (sharp_corner) {
    vc.parent = vc.child = VertexRule::Corner;
    return vc;
  }
  int n_parent = 0, n_child = 0, n_transition = 0;
  double transition_sum = 0;
  int parent_crease[2] = {-1, -1}, child_crease[2] = {-1, -1};
  for (int i = 0; i < static_cast<int>(sharp.size()); ++i) {
    const double s = sharp[i];
    if (s > 0) {
      if (n_parent < 2) parent_crease[n_parent] = i;
      ++n_parent;
      if (s > 1) {
        if (n_child < 2) child_crease[n_child] = i;
        ++n_child;
      } else {
        ++n_transition;
        transition_sum += s;
      }
    }
  }
  vc.parent = rule_from_sharp_count(n_parent);
  vc.child = rule_from_sharp_count(n_child);
  if (vertex_sharpness > 0) {
    vc.parent = VertexRule::Corner;
    if (vertex_sharpness > 1) {
      vc.child = VertexRule::Corner;
    } else {
      ++n_transition;
      transition_sum += vertex_sharpness;
    }
  }
  if (vc.parent != vc.child) vc.alpha = n_transition > 0 ? std::min(1.0, transition_sum / n_transition) : 1.0;
  const int* cr = vc.child == VertexRule::Crease ? child_crease : parent_crease;
  vc.crease[0] = cr[0];
  vc.crease[1] = cr[1];
  return vc;
}

void vertex_point_weights(const VertexClass& cls, int n_edges, int n_faces, double& vertex,
                          std::span<double> e, std::span<double> f) {
  if (static_cast<int>(e.size()) != n_edges || static_cast<int>(f.size()) != n_faces)
    throw ArgumentError("vertex_point_weights: span sizes do not match the valence");
  vertex = 0;
  std::fill(e.begin(), e.end(), 0.0);
  std::fill(f.begin(), f.end(), 0.0);
  auto add = [&](VertexRule r, double w) {
    if (w == 0) return;
    switch (r) {
      case VertexRule::Smooth: {
        const SmoothVertexMask m = smooth_vertex_mask(n_edges);
        vertex += w * m.vertex;
        for (auto& x : e) x += w * m.edge;
        for (auto& x : f) x += w * m.face;
        break;
      }
      case VertexRule::Crease:
        vertex += w * kCreaseVertexWeight;
        e[cls.crease[0]] += w * kCreaseNeighbourWeight;
        e[cls.crease[1]] += w * kCreaseNeighbourWeight;
        break;
      case VertexRule::Corner:
        vertex += w;
        break;
    }
  };
  if (cls.parent == cls.child) {
    add(cls.parent, 1.0);
  } else {
    add(cls.parent, cls.alpha);
    add(cls.child, 1.0 - cls.alpha);
  }
}

}  // namespace surf2d
