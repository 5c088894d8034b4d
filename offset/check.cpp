#include "offset/check.h"

#include <cstdio>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <mutex>
#include <sstream>
#include <tuple>
#include <span>
#include <unordered_map>
#include <utility>

#include "core/parallel.h"
#include "offset/geometry.h"

namespace surf2d::offset {

bool CheckReport::condition1() const {
  return std::none_of(problems.begin(), problems.end(), [](const Problem& p) { return p.kind == ProblemKind::Overlap; });
}
bool CheckReport::condition2() const {
  return std::all_of(problems.begin(), problems.end(), [](const Problem& p) { return p.kind == ProblemKind::Overlap; });
}

std::string CheckReport::describe(const std::vector<std::string>& names) const {
  auto name = [&](int m) {
    return m >= 0 && m < static_cast<int>(names.size()) ? "mesh '" + names[m] + "'" : "mesh " + std::to_string(m);
  };
  std::ostringstream os;
  os.precision(8);
  for (const Problem& p : problems) {
    char buf[96];
    std::snprintf(buf, sizeof buf, " near (%g, %g)", p.where.x, p.where.y);
    const std::string where = buf;
    switch (p.kind) {
      case ProblemKind::Overlap:
        os << "Condition 1: " << name(p.mesh_a) << " face " << p.face_a << " overlaps " << name(p.mesh_b) << " face "
           << p.face_b << where << "\n";
        break;
      case ProblemKind::SelfOverlap:
        os << "Condition 2 (fold): " << name(p.mesh_a) << " faces " << p.face_a << " and " << p.face_b << " overlap"
           << where << "\n";
        break;
      case ProblemKind::Flipped:
        os << "Condition 2 (fold): " << name(p.mesh_a) << " face " << p.face_a << " is flipped" << where << "\n";
        break;
      case ProblemKind::NotSimple:
        os << "Condition 2 (fold): " << name(p.mesh_a) << " face " << p.face_a << " intersects itself" << where << "\n";
        break;
      case ProblemKind::Degenerate:
        os << "Condition 2: " << name(p.mesh_a) << " face " << p.face_a << " has zero area" << where << "\n";
        break;
    }
  }
  return os.str();
}

namespace {

struct Tri {
  std::array<Vec2, 3> p;
  int mesh, face;
  Box2 box;
};

Vec2 centroid(const std::vector<Vec2>& poly) {
  Vec2 c;
  for (Vec2 p : poly) c = c + p;
  return (1.0 / poly.size()) * c;
}

/// A point inside both triangles (approximately), for messages.
Vec2 common_point(const Tri& a, const Tri& b) {
  for (Vec2 p : a.p) {
    const double s0 = orient(b.p[0], b.p[1], p), s1 = orient(b.p[1], b.p[2], p), s2 = orient(b.p[2], b.p[0], p);
    if ((s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0)) return p;
  }
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      Vec2 w;
      if (segment_contact(a.p[i], a.p[(i + 1) % 3], b.p[k], b.p[(k + 1) % 3], &w) != SegmentContact::None) return w;
    }
  return (1.0 / 3.0) * (a.p[0] + a.p[1] + a.p[2]);
}


/// The per-mesh part of a check: a function of the mesh's positions and
/// faces and of the tolerance eps only.
struct PerMesh {
  std::vector<std::vector<Vec2>> polys;  ///< per face: the reduced polygon
  std::vector<Problem> problems;
  std::vector<Tri> tris;
  int collapsed = 0, checked = 0;
  // what it was computed from (compared byte for byte)
  std::vector<Vec2> positions;
  std::vector<int> face_offsets, face_vertices;
  bool same_input(const Mesh& m) const {
    auto same = [](const auto& a, const auto& b) {
      return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
    };
    return same(positions, m.positions) && same(face_offsets, m.face_offsets) && same(face_vertices, m.face_vertices);
  }
};

}  // namespace

struct CheckCache::Impl {
  double tolerance = 0, scale = 0;
  Box2 all;
  std::vector<PerMesh> per;       ///< per mesh: its faces' polygons, problems and triangles
  std::vector<Problem> overlaps;  ///< every overlapping pair of triangles (before merging per face pair)
};



CheckCache::CheckCache() : impl(std::make_unique<Impl>()) {}
CheckCache::~CheckCache() = default;

CheckReport check_meshes(const std::vector<const Mesh*>& meshes, const CheckOptions& options) {
  CheckCache cache;
  return check_meshes(meshes, options, &cache);
}

CheckReport check_meshes(const std::vector<const Mesh*>& meshes, const CheckOptions& options, CheckCache* cache) {
  check_threads(options.threads, "check_meshes: CheckOptions::threads");
  CheckCache::Impl& memo = *cache->impl;
  CheckReport report;
  Box2 all;
  for (const Mesh* m : meshes)
    for (Vec2 p : m->positions) all.add(p);
  if (all.empty()) {
    memo = CheckCache::Impl{};
    return report;
  }
  const double scale = std::max(std::hypot(all.x1 - all.x0, all.y1 - all.y0), 1e-300);
  const double eps = options.tolerance * scale;
  const double area_eps = eps * eps;  // exactly flat, up to rounding

  // Against the cache: usable for meshes of as many faces with the same
  // tolerance and box (so the same eps).
  const bool same_eps = memo.per.size() == meshes.size() && memo.tolerance == options.tolerance &&
                        memo.scale == scale && memo.all.x0 == all.x0 && memo.all.y0 == all.y0 &&
                        memo.all.x1 == all.x1 && memo.all.y1 == all.y1;
  // Per mesh, in parallel: its faces' problems and triangles, joined in mesh
  // order afterwards (the same lists as one serial pass). A mesh whose
  // positions and faces are those of the cached one has the cached part (a
  // function of them and eps only); `reused` marks those.
  std::vector<PerMesh> per(meshes.size());
  std::vector<char> reused(meshes.size(), 0);
  for_each_index(options.threads, static_cast<int>(meshes.size()), 4, [&](int mi) {
    const Mesh& mesh = *meshes[mi];
    if (same_eps && memo.per[mi].same_input(mesh)) {
      per[mi] = std::move(memo.per[mi]);
      reused[mi] = 1;
      return;
    }
    per[mi].positions = mesh.positions;
    per[mi].face_offsets = mesh.face_offsets;
    per[mi].face_vertices = mesh.face_vertices;
    std::vector<Problem>& problems = per[mi].problems;
    std::vector<Tri>& tris = per[mi].tris;
    // reduced polygons
    std::vector<std::vector<Vec2>>& polys = per[mi].polys;
    polys.resize(mesh.num_faces());
    double total = 0;
    for (int f = 0; f < mesh.num_faces(); ++f) {
      std::vector<Vec2> g;
      for (int v : mesh.face(f)) {
        const Vec2 p = mesh.positions[v];
        if (g.empty() || norm(p - g.back()) > eps) g.push_back(p);
      }
      while (g.size() > 1 && norm(g.front() - g.back()) <= eps) g.pop_back();
      polys[f] = std::move(g);
      if (polys[f].size() >= 3) total += signed_area2(polys[f]);
    }
    const int sign = total >= 0 ? 1 : -1;
    for (int f = 0; f < mesh.num_faces(); ++f) {
      const std::vector<Vec2>& poly = polys[f];
      if (poly.size() < 3) { ++per[mi].collapsed; continue; }
      ++per[mi].checked;
      const double a = signed_area2(poly);
      if (self_intersects(poly)) {
        problems.push_back({ProblemKind::NotSimple, mi, f, -1, -1, centroid(poly)});
        continue;
      }
      if (std::abs(a) <= area_eps) {
        problems.push_back({ProblemKind::Degenerate, mi, f, -1, -1, centroid(poly)});
        continue;
      }
      if (a * sign < 0) problems.push_back({ProblemKind::Flipped, mi, f, -1, -1, centroid(poly)});
      for (const auto& t : triangulate(poly)) {
        Tri tri{{poly[t[0]], poly[t[1]], poly[t[2]]}, mi, f, {}};
        for (Vec2 p : tri.p) tri.box.add(p);
        tris.push_back(tri);
      }
    }
  });
  // Against the cache: which faces changed (all of them without a usable one).
  bool incremental = same_eps;
  for (size_t mi = 0; incremental && mi < meshes.size(); ++mi)
    incremental = reused[mi] || memo.per[mi].polys.size() == per[mi].polys.size();
  std::vector<std::vector<char>> changed(meshes.size());
  for (size_t mi = 0; mi < meshes.size(); ++mi) {
    changed[mi].assign(per[mi].polys.size(), incremental ? 0 : 1);  // (a reused mesh: no face changed)
    if (incremental && !reused[mi])
      for (size_t f = 0; f < per[mi].polys.size(); ++f) changed[mi][f] = memo.per[mi].polys[f] != per[mi].polys[f];
  }
  std::vector<Problem> problems;
  std::vector<Tri> tris;
  for (PerMesh& pm : per) {
    problems.insert(problems.end(), pm.problems.begin(), pm.problems.end());
    tris.insert(tris.end(), pm.tris.begin(), pm.tris.end());
    report.faces_collapsed += pm.collapsed;
    report.faces_checked += pm.checked;
  }
  std::vector<char> tri_changed(tris.size());
  for (size_t i = 0; i < tris.size(); ++i) tri_changed[i] = changed[tris[i].mesh][tris[i].face];
  // The overlaps of two unchanged faces are the earlier ones (their triangles,
  // and the order of their indices, are the same); the pairs with a changed
  // triangle are tested below.
  std::vector<Problem> overlaps;
  if (incremental)
    for (const Problem& p : memo.overlaps)
      if (!changed[p.mesh_a][p.face_a] && !changed[p.mesh_b][p.face_b]) overlaps.push_back(p);

  // Broad phase: uniform grid with about one triangle per cell.
  if (!tris.empty()) {
    double avg = 0;
    for (const Tri& t : tris) avg += std::max(t.box.x1 - t.box.x0, t.box.y1 - t.box.y0);
    avg /= tris.size();
    const double cell = std::max({avg, scale / 4096.0, 1e-300});
    auto cx = [&](double x) { return static_cast<long>(std::floor((x - all.x0) / cell)); };
    auto cy = [&](double y) { return static_cast<long>(std::floor((y - all.y0) / cell)); };
    const long long stride = cx(all.x1) + 2;
    // Every cell's triangles in increasing index order, the cells holding
    // two or more in `cells` (as index ranges of `ids`). Which order the
    // cells are in does not matter (the overlaps are sorted below). A grid
    // of at most 4 cells per triangle-cell entry (and 2^26 cells) is counted
    // into one dense array; a larger one is hashed.
    std::vector<int> ids;
    std::vector<std::pair<size_t, size_t>> cells;  // [begin, end) in ids
    std::vector<long long> keys;
    {
      long long entries = 0;
      for (const Tri& t : tris)
        entries += static_cast<long long>(cy(t.box.y1) - cy(t.box.y0) + 1) * (cx(t.box.x1) - cx(t.box.x0) + 1);
      const long long dense = stride * (cy(all.y1) + 1);
      if (dense <= std::max(4 * entries, 1LL << 16) && dense <= (1LL << 26) && entries < (1LL << 31) - 1) {
        std::vector<int> start(static_cast<size_t>(dense) + 1, 0);
        for (const Tri& t : tris)
          for (long y = cy(t.box.y0); y <= cy(t.box.y1); ++y)
            for (long x = cx(t.box.x0); x <= cx(t.box.x1); ++x) ++start[y * stride + x + 1];
        for (long long k = 0; k < dense; ++k) start[k + 1] += start[k];
        ids.resize(static_cast<size_t>(entries));
        std::vector<int> cursor(start.begin(), start.end() - 1);
        for (int i = 0; i < static_cast<int>(tris.size()); ++i) {
          const Box2& b = tris[i].box;
          for (long y = cy(b.y0); y <= cy(b.y1); ++y)
            for (long x = cx(b.x0); x <= cx(b.x1); ++x) ids[cursor[y * stride + x]++] = i;
        }
        for (long long k = 0; k < dense; ++k)
          if (start[k + 1] - start[k] > 1) {
            cells.push_back({static_cast<size_t>(start[k]), static_cast<size_t>(start[k + 1])});
            keys.push_back(k);
          }
      } else {
        std::unordered_map<long long, std::vector<int>> grid;
        for (int i = 0; i < static_cast<int>(tris.size()); ++i) {
          const Box2& b = tris[i].box;
          for (long y = cy(b.y0); y <= cy(b.y1); ++y)
            for (long x = cx(b.x0); x <= cx(b.x1); ++x) grid[y * stride + x].push_back(i);
        }
        for (auto& [k, v] : grid)
          if (v.size() > 1) {
            cells.push_back({ids.size(), ids.size() + v.size()});
            keys.push_back(k);
            ids.insert(ids.end(), v.begin(), v.end());
          }
      }
    }
    std::mutex mutex;
    auto work = [&](size_t c0, size_t c1) {
      std::vector<Problem> local;
      std::vector<int> moved;
      for (size_t c = c0; c < c1; ++c) {
        const std::span<const int> v(ids.data() + cells[c].first, cells[c].second - cells[c].first);
        const long x = static_cast<long>(keys[c] % stride), y = static_cast<long>(keys[c] / stride);
        // the pair of triangles ia < ib (the lower index is a)
        auto test = [&](int ia, int ib) {
          const Tri &a = tris[ia], &b = tris[ib];
          if (a.mesh == b.mesh && a.face == b.face) return;
          // test each pair once: in the cell of the lower-left corner of the boxes' intersection
          const double ix = std::max(a.box.x0, b.box.x0), iy = std::max(a.box.y0, b.box.y0);
          if (ix > std::min(a.box.x1, b.box.x1) || iy > std::min(a.box.y1, b.box.y1)) return;
          if (cx(ix) != x || cy(iy) != y) return;
          if (!triangles_overlap(a.p, b.p, eps)) return;
          const bool same = a.mesh == b.mesh;
          Problem p{same ? ProblemKind::SelfOverlap : ProblemKind::Overlap, a.mesh, a.face, b.mesh, b.face,
                    common_point(a, b)};
          if (std::tie(p.mesh_a, p.face_a) > std::tie(p.mesh_b, p.face_b)) {
            std::swap(p.mesh_a, p.mesh_b);
            std::swap(p.face_a, p.face_b);
          }
          local.push_back(p);
        };
        if (!incremental) {
          for (size_t i = 0; i < v.size(); ++i)
            for (size_t k = i + 1; k < v.size(); ++k) test(v[i], v[k]);
          continue;
        }
        // only the pairs with a changed triangle (both changed: once, from the lower)
        moved.clear();
        for (int t : v)
          if (tri_changed[t]) moved.push_back(t);
        for (int i : moved)
          for (int k : v) {
            if (k == i || (tri_changed[k] && k < i)) continue;
            test(std::min(i, k), std::max(i, k));
          }
      }
      std::lock_guard<std::mutex> lock(mutex);
      overlaps.insert(overlaps.end(), local.begin(), local.end());
    };
    for_range(options.threads, cells.size(), size_t{64}, work);
  }
  // Per face pair the overlap with the least point (below); the cache keeps
  // just that one: a pair of unchanged faces has the same triangle pairs.
  auto key = [](const Problem& p) { return std::make_tuple(static_cast<int>(p.kind), p.mesh_a, p.face_a, p.mesh_b, p.face_b); };
  auto before = [&](const Problem& a, const Problem& b) {
    const auto ka = key(a), kb = key(b);
    if (ka != kb) return ka < kb;
    return std::pair{a.where.x, a.where.y} < std::pair{b.where.x, b.where.y};
  };
  std::sort(overlaps.begin(), overlaps.end(), before);
  overlaps.erase(std::unique(overlaps.begin(), overlaps.end(), [&](const Problem& a, const Problem& b) { return key(a) == key(b); }),
                 overlaps.end());
  problems.insert(problems.end(), overlaps.begin(), overlaps.end());
  memo.tolerance = options.tolerance;
  memo.scale = scale;
  memo.all = all;
  memo.per = std::move(per);
  memo.overlaps = std::move(overlaps);
  // A face pair overlapping in several triangle pairs is found once per pair,
  // in whatever order the parallel broad phase runs: of its duplicates keep
  // the one with the least point, so every run (serial or parallel) reports
  // the same point.
  std::sort(problems.begin(), problems.end(), [&](const Problem& a, const Problem& b) {
    const auto ka = key(a), kb = key(b);
    if (ka != kb) return ka < kb;
    return std::pair{a.where.x, a.where.y} < std::pair{b.where.x, b.where.y};
  });
  problems.erase(std::unique(problems.begin(), problems.end(),
                             [&](const Problem& a, const Problem& b) { return key(a) == key(b); }),
                 problems.end());
  if (static_cast<int>(problems.size()) > options.max_problems) problems.resize(options.max_problems);
  report.problems = std::move(problems);
  return report;
}

CheckReport check_control_meshes(const std::vector<ControlMesh>& meshes, const CheckOptions& options) {
  CheckCache cache;
  return check_control_meshes(meshes, options, &cache);
}

CheckReport check_control_meshes(const std::vector<ControlMesh>& meshes, const CheckOptions& options, CheckCache* cache) {
  std::vector<const Mesh*> ptrs;
  for (const ControlMesh& m : meshes) ptrs.push_back(&m.mesh);
  return check_meshes(ptrs, options, cache);
}

}  // namespace surf2d::offset
