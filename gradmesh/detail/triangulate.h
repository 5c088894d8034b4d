#pragma once
// Private: the face -> triangle split shared by the rasteriser and fold
// detection. Triangles keep the face's orientation:
//   n == 3: (v0 v1 v2);  n == 4: (v0 v1 v2), (v0 v2 v3);
//   n >= 5: (c v_i v_{i+1}) for i = 0..n-1 around the centroid c.
// Face edge (v_i, v_{i+1}) lies in triangle edge_triangle(n, i) of the face.
namespace surf2d::detail {

inline int triangle_count(int n) { return n == 3 ? 1 : n == 4 ? 2 : n; }

inline int edge_triangle(int n, int i) {
  if (n == 3) return 0;
  if (n == 4) return i < 2 ? 0 : 1;
  return i;
}

/// Vertex slots of triangle t of an n-gon: indices into the face's vertex
/// list, or -1 for the centroid.
inline void triangle_slots(int n, int t, int out[3]) {
  if (n == 3) {
    out[0] = 0, out[1] = 1, out[2] = 2;
  } else if (n == 4) {
    out[0] = 0, out[1] = t + 1, out[2] = t + 2;
  } else {
    out[0] = -1, out[1] = t, out[2] = (t + 1) % n;
  }
}

}  // namespace surf2d::detail
