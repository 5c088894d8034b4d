// validate(): explicit checks on sorted halfedge arrays, so that every problem
// is reported with the face, vertex or edge it concerns. (OpenMesh's add_face
// refuses the same meshes but only prints to stderr; analysis.cpp builds an
// OpenMesh mesh from a mesh that passed these checks.)
#include "halfedge/validate.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <map>

#include "core/format.h"

namespace surf2d {
namespace {

using Key = std::pair<int, int>;

std::string fmt(double v) {
  // In words where it is not a number: "nan" reads like a program's slip.
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "infinity" : "-infinity";
  return format_number(v, 17);
}

/// The first element number in messages: 0, or 1 for a file that numbers
/// from 1 (OBJ), set by validate() for its duration.
thread_local int g_first_index = 0;
std::string id(long long i) { return std::to_string(i + g_first_index); }

std::string edge_name(int a, int b) { return "edge (" + id(a) + ", " + id(b) + ")"; }

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

void check_structure(const Mesh& m, const std::string& src) {
  if (m.colors.size() != m.positions.size())
    throw InputError(src + ": " + std::to_string(m.positions.size()) + " positions but " +
                     std::to_string(m.colors.size()) + " colours; give every vertex one colour");
  if (m.face_offsets.empty() || m.face_offsets.front() != 0 ||
      m.face_offsets.back() != static_cast<int>(m.face_vertices.size()))
    throw InputError(src + ": face_offsets must start at 0 and end at face_vertices.size()");
  for (int f = 0; f < m.num_faces(); ++f)
    if (m.face_offsets[f + 1] < m.face_offsets[f])
      throw InputError(src + ": face_offsets decrease at face " + id(f));
}

}  // namespace

bool face_has_zero_area(const Mesh& mesh, int f) {
  const auto face = mesh.face(f);
  // Shoelace area relative to the face's size, so that the test is scale invariant.
  const Vec2 o = mesh.positions[face[0]];
  double area2 = 0;
  for (size_t i = 1; i + 1 < face.size(); ++i) area2 += cross(mesh.positions[face[i]] - o, mesh.positions[face[i + 1]] - o);
  double diam2 = 0;
  for (int v : face) {
    const Vec2 d = mesh.positions[v] - o;
    diam2 = std::max(diam2, dot(d, d));
  }
  return diam2 == 0 || std::fabs(area2) <= 1e-12 * diam2;
}

void validate(Mesh& mesh, const std::string& source, Warnings* warnings, int first_index) {
  struct FirstIndex {  // (restored on every exit, also by an exception)
    int saved = g_first_index;
    ~FirstIndex() { g_first_index = saved; }
  } restore;
  g_first_index = first_index;
  const std::string& src = source;
  check_structure(mesh, src);
  const int nv = mesh.num_vertices();
  const int nf = mesh.num_faces();

  if (nf == 0) throw TopologyError(src + ": the mesh has no faces; a gradient mesh needs at least one face");

  for (int v = 0; v < nv; ++v) {
    const Vec2 p = mesh.positions[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw InputError(src + ": vertex " + id(v) + " has a non-finite coordinate (" + fmt(p.x) +
                       ", " + fmt(p.y) + "); give it finite x and y");
    if (std::fabs(p.x) > kMaxCoordinate || std::fabs(p.y) > kMaxCoordinate)
      throw InputError(src + ": vertex " + id(v) + " lies at (" + fmt(p.x) + ", " + fmt(p.y) +
                       "), beyond surf2d's coordinate range of +-1e15" +
                       " (arithmetic on it would overflow); scale or translate the mesh");
  }
  for (int v = 0; v < nv; ++v) {
    const Color3& c = mesh.colors[v];
    for (int k = 0; k < 3; ++k)
      if (!(c[k] >= 0.0f && c[k] <= 1.0f))
        throw InputError(src + ": vertex " + id(v) + " has colour channel " + std::to_string(k) +
                         " = " + fmt(c[k]) + ", outside [0, 1]; colours are sRGB-encoded in [0, 1]");
  }
  for (int f = 0; f < nf; ++f)
    for (int v : mesh.face(f))
      if (v < 0 || v >= nv)
        throw TopologyError(src + ": face " + id(f) + " refers to vertex " + id(v) +
                            ", but the mesh has " + std::to_string(nv) + " vertices (valid: " + id(0) + ".." +
                            id(nv - 1) + ")");
  for (int f = 0; f < nf; ++f) {
    const auto face = mesh.face(f);
    if (face.size() < 3)
      throw TopologyError(src + ": face " + id(f) + " has " + std::to_string(face.size()) +
                          " vertices; every face needs at least 3");
    std::vector<int> sorted(face.begin(), face.end());
    std::sort(sorted.begin(), sorted.end());
    const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
    if (dup != sorted.end())
      throw TopologyError(src + ": face " + id(f) + " uses vertex " + id(*dup) +
                          " more than once; split the face or remove the repeated vertex");
  }
  {
    // Faces of zero area are accepted: a refined net has them where it
    // degenerates (a weight of 0 puts a vertex's whole one-ring on it; a
    // binary-scheme weight above 1 puts an edge point past the edge's
    // midpoint, §6.3.2, and the next Catmull-Clark step a column of zero
    // width at that fold line; a folding control mesh), and every surf2d
    // command must read back what `refine` writes. Such a face draws
    // nothing; the warning names them. A mesh of nothing but such faces has
    // no area to draw (and no extent to fit a view to): refused.
    std::vector<int> zero;
    for (int f = 0; f < nf; ++f)
      if (face_has_zero_area(mesh, f)) zero.push_back(f);
    if (static_cast<int>(zero.size()) == nf)
      throw TopologyError(src + ": every face has zero area (its vertices are coincident or collinear), so the mesh " +
                          "covers nothing to draw; move the vertices of face " + id(0) + " apart");
    if (warnings && !zero.empty()) {
      std::string names;
      const size_t listed = std::min<size_t>(zero.size(), 10);
      for (size_t i = 0; i < listed; ++i) names += (i ? ", " : "") + id(zero[i]);
      if (zero.size() > listed) names += ", ...";
      warnings->push_back(src + ": " + (zero.size() == 1 ? "face " : std::to_string(zero.size()) + " faces (") +
                          names + (zero.size() == 1 ? " has" : ") have") +
                          " zero area (vertices coincident or collinear) and draw nothing; a refined mesh degenerates"
                          " so where a weight is 0, where a binary-scheme weight exceeds 1 or where its control mesh "
                          "folds; in a control mesh, move the vertices apart");
    }
  }

  {
    std::vector<int> faces_at(nv, 0);
    for (int v : mesh.face_vertices)
      if (++faces_at[v] > kMaxValence)
        throw TopologyError(src + ": vertex " + id(v) + " lies in more than " + std::to_string(kMaxValence) +
                            " faces (2^20), surf2d's limit of faces around a vertex; split the fan");
  }

  // Every corner k (vertex v = face_vertices[k]) starts the halfedge v -> next(k).
  // Sorting the halfedges by undirected edge groups each edge's faces.
  const int nc = static_cast<int>(mesh.face_vertices.size());
  std::vector<int> corner_face(nc), corner_next(nc);
  for (int f = 0; f < nf; ++f)
    for (int k = mesh.face_offsets[f]; k < mesh.face_offsets[f + 1]; ++k) {
      corner_face[k] = f;
      corner_next[k] = k + 1 < mesh.face_offsets[f + 1] ? k + 1 : mesh.face_offsets[f];
    }
  struct HalfEdge {
    int lo, hi, corner;
  };
  std::vector<HalfEdge> hes(nc);
  for (int k = 0; k < nc; ++k) {
    const int a = mesh.face_vertices[k], b = mesh.face_vertices[corner_next[k]];
    hes[k] = {std::min(a, b), std::max(a, b), k};
  }
  std::sort(hes.begin(), hes.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.corner < y.corner;
  });
  // Groups [begin, end) of halfedges on the same undirected edge.
  std::vector<std::pair<int, int>> groups;
  for (int i = 0; i < nc;) {
    int j = i + 1;
    while (j < nc && hes[j].lo == hes[i].lo && hes[j].hi == hes[i].hi) ++j;
    groups.push_back({i, j});
    i = j;
  }
  for (const auto& [i, j] : groups)
    if (j - i > 2) {
      std::string list;
      for (int k = i; k < j; ++k) list += (k > i ? ", " : "") + id(corner_face[hes[k].corner]);
      throw TopologyError(src + ": non-manifold " + edge_name(hes[i].lo, hes[i].hi) + " is shared by " +
                          std::to_string(j - i) + " faces (" + list + "); an edge may border at most two faces");
    }
  std::vector<int> twin(nc, -1);
  for (const auto& [i, j] : groups) {
    if (j - i != 2) continue;
    const int c0 = hes[i].corner, c1 = hes[i + 1].corner;
    if (mesh.face_vertices[c0] == mesh.face_vertices[c1]) {
      const int a = mesh.face_vertices[c0], b = mesh.face_vertices[corner_next[c0]];
      throw TopologyError(src + ": faces " + id(corner_face[c0]) + " and " +
                          id(corner_face[c1]) + " both traverse " + edge_name(a, b) +
                          " in the same direction (inconsistent orientation); reverse the vertex order of one "
                          "of them so that all faces are oriented alike");
    }
    twin[c0] = c1;
    twin[c1] = c0;
  }

  // Fans: across every interior edge (v, next) / (next, v), the corners of v
  // in the two faces are neighbours. One union-find class per fan.
  std::vector<int> parent(nc);
  std::iota(parent.begin(), parent.end(), 0);
  for (int k = 0; k < nc; ++k) {
    const int t = twin[k];
    if (t < 0) continue;
    // Halfedge k is v -> next in f, t is next -> v in g: v's corner in g is next(t).
    const int a = find_root(parent, k), b = find_root(parent, corner_next[t]);
    if (a != b) parent[a] = b;
  }
  {
    std::vector<int> first_root(nv, -1);
    int bad = -1;
    for (int k = 0; k < nc && bad < 0; ++k) {
      const int v = mesh.face_vertices[k];
      const int r = find_root(parent, k);
      if (first_root[v] < 0) first_root[v] = r;
      else if (first_root[v] != r) bad = v;
    }
    if (bad >= 0) {
      std::map<int, std::vector<int>> by_root;  // fan root -> faces, ascending
      for (int f = 0; f < nf; ++f)
        for (int k = mesh.face_offsets[f]; k < mesh.face_offsets[f + 1]; ++k)
          if (mesh.face_vertices[k] == bad) by_root[find_root(parent, k)].push_back(f);
      std::vector<std::vector<int>> groups_list;
      for (auto& [root, faces] : by_root) groups_list.push_back(std::move(faces));
      std::sort(groups_list.begin(), groups_list.end());
      std::string fan_text;
      const int count = static_cast<int>(groups_list.size());
      for (size_t g = 0; g < groups_list.size(); ++g) {
        fan_text += g ? ", {" : "{";
        for (size_t i = 0; i < groups_list[g].size(); ++i) fan_text += (i ? ", " : "") + id(groups_list[g][i]);
        fan_text += "}";
      }
      throw TopologyError(src + ": vertex " + id(bad) + " is non-manifold (a bow-tie): its faces form " +
                          std::to_string(count) + " separate fans " + fan_text +
                          "; give each fan its own copy of the vertex");
    }
  }

  auto edge_exists = [&](int a, int b) {
    const HalfEdge key{std::min(a, b), std::max(a, b), -1};
    const auto it = std::lower_bound(hes.begin(), hes.end(), key, [](const HalfEdge& x, const HalfEdge& y) {
      return x.lo != y.lo ? x.lo < y.lo : x.hi < y.hi;
    });
    return it != hes.end() && it->lo == key.lo && it->hi == key.hi;
  };
  for (const auto& [key, d] : mesh.weights) {
    const auto [a, b] = key;
    if (a < 0 || a >= nv || b < 0 || b >= nv || a == b || !edge_exists(a, b))
      throw TopologyError(src + ": weight on halfedge (" + id(a) + " -> " + id(b) +
                          ") but the mesh has no edge between vertices " + id(a) + " and " +
                          id(b) + "; remove it");
    if (!(d >= 0.0 && d <= 2.0))
      throw InputError(src + ": weight of halfedge (" + id(a) + " -> " + id(b) + ") is " +
                       fmt(d) + ", outside [0, 2]");
  }
  {
    std::map<Key, double> normalised;
    for (const auto& [key, s] : mesh.sharpness) {
      const auto [a, b] = key;
      if (a < 0 || a >= nv || b < 0 || b >= nv || a == b || !edge_exists(a, b))
        throw TopologyError(src + ": sharpness on " + edge_name(a, b) + " but the mesh has no such edge; remove it");
      if (std::isnan(s) || s < 0)
        throw InputError(src + ": sharpness of " + edge_name(a, b) + " is " + fmt(s) +
                         "; it must be >= 0 (0 smooth, inf sharp)");
      const Key k{std::min(a, b), std::max(a, b)};
      if (!normalised.emplace(k, s).second)
        throw InputError(src + ": sharpness of " + edge_name(k.first, k.second) + " is given twice");
    }
    mesh.sharpness = std::move(normalised);
  }
  for (const auto& [v, s] : mesh.corners) {
    if (v < 0 || v >= nv)
      throw TopologyError(src + ": corner sharpness on vertex " + id(v) + " but the mesh has " + std::to_string(nv) +
                          " vertices; remove it");
    if (std::isnan(s) || s < 0)
      throw InputError(src + ": corner sharpness of vertex " + id(v) + " is " + fmt(s) +
                       "; it must be >= 0 (0 smooth, inf a sharp corner)");
  }

  // Face-varying colours: finite table colours in [0,1]; each listed corner
  // (face, vertex) exists and names a table entry.
  {
    const CornerColors& cc = mesh.corner_colors;
    for (size_t k = 0; k < cc.colors.size(); ++k)
      for (int c = 0; c < 3; ++c)
        if (!(cc.colors[k][c] >= 0.0f && cc.colors[k][c] <= 1.0f))
          throw InputError(src + ": corner colour " + std::to_string(k) + " has channel " + std::to_string(c) + " = " +
                           fmt(cc.colors[k][c]) + "; colours must lie in [0, 1]");
    for (const auto& [key, k] : cc.corners) {
      const int f = key.first, v = key.second;
      if (f < 0 || f >= nf)
        throw TopologyError(src + ": corner colour of face " + id(f) + " but the mesh has " + std::to_string(nf) +
                            " faces; remove it");
      const auto face = mesh.face(f);
      if (std::find(face.begin(), face.end(), v) == face.end())
        throw TopologyError(src + ": corner colour of face " + id(f) + " at vertex " + id(v) +
                            ", which is not a corner of that face; give one of its vertices");
      if (k < 0 || k >= static_cast<int>(cc.colors.size()))
        throw InputError(src + ": corner (face " + id(f) + ", vertex " + id(v) + ") names colour " + std::to_string(k) +
                         " but the corner colour table has " + std::to_string(cc.colors.size()) + " entries");
    }
  }

  // Folds (§6.3.3): along an edge, d_ab + d_ba must not exceed 2.
  if (warnings) {
    std::vector<Key> edges;
    for (const auto& [key, d] : mesh.weights) edges.push_back({std::min(key.first, key.second), std::max(key.first, key.second)});
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (const auto& [a, b] : edges) {
      const double dab = mesh.weight(a, b), dba = mesh.weight(b, a);
      if (dab + dba > 2.0 + 1e-12)
        warnings->push_back(src + ": " + edge_name(a, b) + ": weights d(" + id(a) + "->" +
                            id(b) + ") = " + fmt(dab) + " and d(" + id(b) + "->" +
                            id(a) + ") = " + fmt(dba) + " sum to " + fmt(dab + dba) +
                            " > 2, which folds the colour surface (dissertation §6.3.3); lower one to at most " +
                            fmt(2.0 - dab));
    }
  }

  // Unused vertices.
  std::vector<char> used(nv, 0);
  for (int v : mesh.face_vertices) used[v] = 1;
  const int unused = static_cast<int>(std::count(used.begin(), used.end(), 0));
  if (unused > 0) {
    std::vector<int> remap(nv, -1);
    std::string names;
    int next = 0, listed = 0;
    for (int v = 0; v < nv; ++v) {
      if (used[v]) {
        remap[v] = next;
        mesh.positions[next] = mesh.positions[v];
        mesh.colors[next] = mesh.colors[v];
        ++next;
      } else if (listed < 10) {
        names += (listed++ ? ", " : "") + id(v);
      }
    }
    if (unused > listed) names += ", ...";
    mesh.positions.resize(next);
    mesh.colors.resize(next);
    for (int& v : mesh.face_vertices) v = remap[v];
    std::map<Key, double> w, s;
    for (const auto& [k, d] : mesh.weights) w[{remap[k.first], remap[k.second]}] = d;
    for (const auto& [k, d] : mesh.sharpness) s[{remap[k.first], remap[k.second]}] = d;
    mesh.weights = std::move(w);
    mesh.sharpness = std::move(s);
    std::map<int, double> c;  // (an unused vertex's corner goes with it)
    for (const auto& [v, d] : mesh.corners)
      if (remap[v] >= 0) c[remap[v]] = d;
    mesh.corners = std::move(c);
    std::map<Key, int> cc;  // (corners lie on used vertices)
    for (const auto& [k, i] : mesh.corner_colors.corners) cc[{k.first, remap[k.second]}] = i;
    mesh.corner_colors.corners = std::move(cc);
    if (warnings)
      warnings->push_back(src + ": removed " + std::to_string(unused) + (unused == 1 ? " unused vertex" : " unused vertices") + " (" + names + "); later vertices are renumbered");
  }
}

}  // namespace surf2d
