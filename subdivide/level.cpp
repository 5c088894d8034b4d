#include "subdivide/level.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"

namespace surf2d {

bool Level::all_quads() const {
  const int nf = num_faces();
  for (int f = 0; f < nf; ++f)
    if (face_offsets[f + 1] - face_offsets[f] != 4) return false;
  return true;
}

void build_adjacency(Level& L) {
  const int V = L.num_vertices;
  const int F = L.num_faces();
  const int C = L.num_corners();
  // Halfedge c runs from face_verts[c] to the next corner of its face.
  std::vector<int> next_vert(C), corner_face(C);
  for (int f = 0; f < F; ++f) {
    const int b = L.face_offsets[f], e = L.face_offsets[f + 1];
    for (int c = b; c < e; ++c) {
      next_vert[c] = L.face_verts[c + 1 == e ? b : c + 1];
      corner_face[c] = f;
    }
  }
  // Bucket the halfedges by their smaller endpoint (counting sort, stable).
  std::vector<int> bucket_off(V + 1, 0);
  for (int c = 0; c < C; ++c) {
    const int a = L.face_verts[c], b = next_vert[c];
    if (a < 0 || a >= V || b < 0 || b >= V)
      throw TopologyError("subdivide: corner " + std::to_string(c) + " references a vertex out of range");
    ++bucket_off[std::min(a, b) + 1];
  }
  for (int v = 0; v < V; ++v) bucket_off[v + 1] += bucket_off[v];
  std::vector<int> bucket(C);
  {
    std::vector<int> fill(bucket_off.begin(), bucket_off.end() - 1);
    for (int c = 0; c < C; ++c) bucket[fill[std::min(L.face_verts[c], next_vert[c])]++] = c;
  }
  L.face_edges.assign(C, -1);
  L.edge_verts.clear();
  L.edge_faces.clear();
  L.edge_verts.reserve(C + 2);
  L.edge_faces.reserve(C + 2);
  std::vector<std::pair<int, int>> sorted;  // (other end, corner) for large buckets
  auto connect = [&](int c, int c_prev_edge_corner) {
    // c joins the edge created by corner c_prev_edge_corner.
    const int e = L.face_edges[c_prev_edge_corner];
    if (L.edge_faces[2 * e + 1] >= 0)
      throw TopologyError("subdivide: edge (" + std::to_string(L.edge_verts[2 * e]) + ", " +
                          std::to_string(L.edge_verts[2 * e + 1]) + ") lies in more than two faces");
    if (L.edge_verts[2 * e] == L.face_verts[c])
      throw TopologyError("subdivide: edge (" + std::to_string(L.edge_verts[2 * e]) + ", " +
                          std::to_string(L.edge_verts[2 * e + 1]) +
                          ") is used twice in the same direction (inconsistent face orientation)");
    L.edge_faces[2 * e + 1] = corner_face[c];
    L.face_edges[c] = e;
  };
  auto create = [&](int c) {
    const int e = static_cast<int>(L.edge_verts.size() / 2);
    L.edge_verts.push_back(L.face_verts[c]);
    L.edge_verts.push_back(next_vert[c]);
    L.edge_faces.push_back(corner_face[c]);
    L.edge_faces.push_back(-1);
    L.face_edges[c] = e;
  };
  for (int v = 0; v < V; ++v) {
    const int b = bucket_off[v], e = bucket_off[v + 1];
    if (e - b <= 24) {
      for (int j = b; j < e; ++j) {
        const int c = bucket[j];
        const int other = std::max(L.face_verts[c], next_vert[c]);
        int match = -1;
        for (int i = b; i < j; ++i) {
          const int ci = bucket[i];
          if (std::max(L.face_verts[ci], next_vert[ci]) == other) {
            // the first corner of that edge (its creator) or its partner
            match = ci;
            break;
          }
        }
        if (match < 0) create(c);
        else connect(c, match);
      }
    } else {
      sorted.clear();
      for (int j = b; j < e; ++j) {
        const int c = bucket[j];
        sorted.emplace_back(std::max(L.face_verts[c], next_vert[c]), c);
      }
      std::sort(sorted.begin(), sorted.end());
      for (size_t i = 0; i < sorted.size(); ++i) {
        if (i > 0 && sorted[i].first == sorted[i - 1].first) connect(sorted[i].second, sorted[i - 1].second);
        else create(sorted[i].second);
      }
    }
  }
  build_vertex_adjacency(L);
}

void build_vertex_adjacency(Level& L) {
  const int V = L.num_vertices;
  const int F = L.num_faces();
  const int C = L.num_corners();
  const int E = L.num_edges();
  L.edge_sharpness.assign(E, 0.0);
  L.vert_boundary.assign(V, 0);
  for (int e = 0; e < E; ++e) {
    if (L.edge_faces[2 * e + 1] < 0) {
      L.edge_sharpness[e] = std::numeric_limits<double>::infinity();
      L.vert_boundary[L.edge_verts[2 * e]] = 1;
      L.vert_boundary[L.edge_verts[2 * e + 1]] = 1;
    }
  }
  // vert_edges (ascending edge id) and vert_faces (ascending face id).
  L.vert_edge_offsets.assign(V + 1, 0);
  for (int e = 0; e < E; ++e) {
    ++L.vert_edge_offsets[L.edge_verts[2 * e] + 1];
    ++L.vert_edge_offsets[L.edge_verts[2 * e + 1] + 1];
  }
  for (int v = 0; v < V; ++v) L.vert_edge_offsets[v + 1] += L.vert_edge_offsets[v];
  L.vert_edges.resize(2 * static_cast<size_t>(E));
  {
    std::vector<int> fill(L.vert_edge_offsets.begin(), L.vert_edge_offsets.end() - 1);
    for (int e = 0; e < E; ++e) {
      L.vert_edges[fill[L.edge_verts[2 * e]]++] = e;
      L.vert_edges[fill[L.edge_verts[2 * e + 1]]++] = e;
    }
  }
  L.vert_face_offsets.assign(V + 1, 0);
  for (int c = 0; c < C; ++c) ++L.vert_face_offsets[L.face_verts[c] + 1];
  for (int v = 0; v < V; ++v) L.vert_face_offsets[v + 1] += L.vert_face_offsets[v];
  L.vert_faces.resize(C);
  {
    std::vector<int> fill(L.vert_face_offsets.begin(), L.vert_face_offsets.end() - 1);
      for (int f = 0; f < F; ++f)
      for (int c = L.face_offsets[f]; c < L.face_offsets[f + 1]; ++c) L.vert_faces[fill[L.face_verts[c]]++] = f;
  }
}

void Level::validate() const {
  auto fail = [](const std::string& what) { throw TopologyError("subdivide: level check failed: " + what); };
  const int F = num_faces();
  if (face_offsets.empty() || face_offsets[0] != 0) fail("face_offsets must start at 0");
  if (face_offsets.back() != num_corners()) fail("face_offsets must end at face_verts.size()");
  for (int f = 0; f < F; ++f) {
    if (face_size(f) < 3) fail("face " + std::to_string(f) + " has fewer than 3 corners");
    auto fv = face(f);
    if (fv.size() > 32) {
      // Large faces: sorted (vertex, position) pairs instead of the O(n^2)
      // pairwise check; the same message (the first position that repeats an
      // earlier vertex, after the first out-of-range vertex before it).
      std::vector<std::pair<int, int>> sorted(fv.size());
      for (size_t i = 0; i < fv.size(); ++i) sorted[i] = {fv[i], static_cast<int>(i)};
      std::sort(sorted.begin(), sorted.end());
      size_t repeat = fv.size();
      for (size_t k = 1; k < sorted.size(); ++k)
        if (sorted[k].first == sorted[k - 1].first) repeat = std::min(repeat, static_cast<size_t>(sorted[k].second));
      for (size_t i = 0; i < fv.size(); ++i) {
        if (fv[i] < 0 || fv[i] >= num_vertices)
          fail("face " + std::to_string(f) + " references vertex " + std::to_string(fv[i]) + ", out of range");
        if (i == repeat) fail("face " + std::to_string(f) + " repeats vertex " + std::to_string(fv[i]));
      }
      continue;
    }
    for (size_t i = 0; i < fv.size(); ++i) {
      if (fv[i] < 0 || fv[i] >= num_vertices)
        fail("face " + std::to_string(f) + " references vertex " + std::to_string(fv[i]) + ", out of range");
      for (size_t j = 0; j < i; ++j)
        if (fv[j] == fv[i]) fail("face " + std::to_string(f) + " repeats vertex " + std::to_string(fv[i]));
    }
  }
  if (!vert_sharpness.empty()) {
    if (static_cast<int>(vert_sharpness.size()) != num_vertices) fail("vert_sharpness size");
    for (int v = 0; v < num_vertices; ++v)
      if (!(vert_sharpness[v] >= 0)) fail("vertex " + std::to_string(v) + " has negative or NaN corner sharpness");
  }
  if (!has_adjacency()) return;
  const int E = num_edges();
  if (static_cast<int>(face_edges.size()) != num_corners()) fail("face_edges size");
  if (static_cast<int>(edge_faces.size()) != 2 * E || static_cast<int>(edge_sharpness.size()) != E) fail("edge array sizes");
  for (int f = 0; f < F; ++f) {
    const int b = face_offsets[f], n = face_size(f);
    for (int i = 0; i < n; ++i) {
      const int a = face_verts[b + i], c = face_verts[b + (i + 1) % n];
      const int e = face_edges[b + i];
      if (e < 0 || e >= E) fail("face " + std::to_string(f) + " corner " + std::to_string(i) + " has no edge");
      const int x = edge_verts[2 * e], y = edge_verts[2 * e + 1];
      if (!((x == a && y == c) || (x == c && y == a)))
        fail("edge " + std::to_string(e) + " does not join the corners of face " + std::to_string(f));
      if (edge_faces[2 * e] != f && edge_faces[2 * e + 1] != f)
        fail("edge " + std::to_string(e) + " does not list face " + std::to_string(f));
    }
  }
  for (int e = 0; e < E; ++e) {
    if (edge_verts[2 * e] == edge_verts[2 * e + 1]) fail("edge " + std::to_string(e) + " is a loop");
    if (edge_faces[2 * e] < 0) fail("edge " + std::to_string(e) + " has no face");
    const bool boundary = edge_faces[2 * e + 1] < 0;
    if (boundary && !std::isinf(edge_sharpness[e]))
      fail("boundary edge " + std::to_string(e) + " is not infinitely sharp");
    if (!(edge_sharpness[e] >= 0)) fail("edge " + std::to_string(e) + " has negative sharpness");
  }
  if (static_cast<int>(vert_edge_offsets.size()) != num_vertices + 1 ||
      static_cast<int>(vert_face_offsets.size()) != num_vertices + 1)
    fail("vertex offset sizes");
  for (int v = 0; v < num_vertices; ++v) {
    for (int e : edges_of(v))
      if (edge_verts[2 * e] != v && edge_verts[2 * e + 1] != v)
        fail("vertex " + std::to_string(v) + " lists edge " + std::to_string(e) + " that does not touch it");
    for (int f : faces_of(v)) {
      bool found = false;
      for (int u : face(f)) found = found || u == v;
      if (!found) fail("vertex " + std::to_string(v) + " lists face " + std::to_string(f) + " that does not touch it");
    }
    if (vert_valence(v) == 0) fail("vertex " + std::to_string(v) + " is isolated");
  }
}

}  // namespace surf2d
