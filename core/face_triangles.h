#pragma once
// The one split of a mesh face (a polygon given by its corners in order)
// into triangles, shared by the rasteriser, fold detection and the viewer so
// that what is drawn, what is checked and what is shown are the same
// triangles. Triangles keep the face's orientation:
//   n == 3: (v0 v1 v2);  n == 4: (v0 v1 v2), (v0 v2 v3);
//   n >= 5: (c v_i v_{i+1}) for i = 0..n-1 around the centroid c (the
//   average of the corners: callers add it as an extra vertex).
// Face edge (v_i, v_{i+1}) lies in triangle face_edge_triangle(n, i).
// All O(1); n >= 3.
namespace surf2d {

/// Number of triangles of an n-gon.
inline int face_triangle_count(int n) { return n == 3 ? 1 : n == 4 ? 2 : n; }

/// The triangle of an n-gon that contains face edge i (corner i -> i + 1).
inline int face_edge_triangle(int n, int i) {
  if (n == 3) return 0;
  if (n == 4) return i < 2 ? 0 : 1;
  return i;
}

/// The face needs its centroid as an extra vertex (n >= 5).
inline bool face_uses_centroid(int n) { return n >= 5; }

/// Corners of triangle t of an n-gon: indices into the face's corner list,
/// or -1 for the centroid.
inline void face_triangle_corners(int n, int t, int out[3]) {
  if (n == 3) {
    out[0] = 0, out[1] = 1, out[2] = 2;
  } else if (n == 4) {
    out[0] = 0, out[1] = t + 1, out[2] = t + 2;
  } else {
    out[0] = -1, out[1] = t, out[2] = (t + 1) % n;
  }
}

}  // namespace surf2d
