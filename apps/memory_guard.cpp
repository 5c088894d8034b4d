#include "apps/memory_guard.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <set>
#include <utility>

#include "apps/diagnostics.h"
#include "core/errors.h"
#include "subdivide/refiner.h"

namespace surf2d::app {
namespace {

constexpr double kMiB = 1024.0 * 1024.0;

/// Corner count, edge count (exact) and the largest face of `mesh`.
struct Counts {
  double v = 0, f = 0, c = 0, e = 0;
};
Counts counts(const Mesh& m) {
  Counts k;
  k.v = m.num_vertices();
  k.f = m.num_faces();
  k.c = static_cast<double>(m.face_vertices.size());
  // Interior edges are shared by two corners: E = (C + boundary edges) / 2,
  // between C/2 and C; C/2 plus a boundary share is exact enough here, but
  // the refinement estimate wants E itself: count the undirected edges.
  std::vector<std::pair<int, int>> edges;
  edges.reserve(m.face_vertices.size());
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto fv = m.face(f);
    for (size_t i = 0; i < fv.size(); ++i) {
      const int a = fv[i], b = fv[(i + 1) % fv.size()];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  k.e = static_cast<double>(std::unique(edges.begin(), edges.end()) - edges.begin());
  return k;
}

}  // namespace

void guard_memory(const MemoryEstimate& estimate, const std::string& stage, const Blame& blame) {
  const double limit = memory_limit();
  const std::string& hint = blame.hint ? *blame.hint : command_memory_hint();
  if (std::getenv("SURF2D_MEMORY_REPORT"))
    std::cerr << "surf2d: memory: " << stage << ": estimated peak " << estimate.bytes() / kMiB << " MiB ("
              << estimate.breakdown() << "); limit " << format_bytes(limit) << "\n";
  if (estimate.bytes() <= limit) return;
  const std::string message =
      (blame.prefix.empty() ? "" : blame.prefix + ": ") + "'" + command_line() + "' would need about " +
      format_bytes(estimate.bytes()) + " of memory (" + estimate.breakdown() + "), more than the limit of " +
      format_bytes(limit) + memory_limit_source() +
      (hint.empty() ? "" : "; " + hint) + blame.suffix;
  if (blame.usage) throw ArgumentError(message);
  throw InputError(message);
}

long long add_refinement(MemoryEstimate& estimate, const Mesh& mesh, const RefineOptions& o, double factor) {
  const Counts k = counts(mesh);
  const int levels = std::max(o.levels, o.scheme == Scheme::CatmullClark && o.interpolate_positions ? 1 : 0);
  const RefineEstimate est = estimate_refinement(static_cast<long long>(k.v), static_cast<long long>(k.e),
                                                 static_cast<long long>(k.f), static_cast<long long>(k.c), o.scheme,
                                                 levels);
  estimate.add("the refinement to level " + std::to_string(o.levels) + ", which would have " +
                   std::to_string(est.vertices.back()) + " vertices and " + std::to_string(est.faces.back()) + " faces",
               factor * refine_bytes(mesh, o));
  return est.faces.back();
}

// The process at start: 45 MiB resident with every module linked (photo and
// cornsweet bring libjpeg, libtiff, Exiv2 and OpenCV: +8.5 MiB over 37 MiB).
double baseline_bytes() { return 48 * kMiB; }

double read_mesh_bytes(const std::filesystem::path&, double file_bytes) {
  // OBJ, PLY, OFF: the readers' arrays (positions, colours, z, line numbers,
  // raw face indices) and then the mesh and validation's arrays, per byte of
  // text. Measured 1.5-3 on typical files (tests/apps/memory_test.cpp).
  return 4.0 * file_bytes;
}

double mesh_bytes(const Mesh& m) {
  const Counts k{static_cast<double>(m.num_vertices()), static_cast<double>(m.num_faces()),
                 static_cast<double>(m.face_vertices.size()), 0};
  return 28 * k.v + 4 * (k.f + k.c) + 80.0 * static_cast<double>(m.weights.size() + m.sharpness.size() + m.corners.size());
}

double refine_bytes(const Mesh& mesh, const RefineOptions& o) {
  const Counts k = counts(mesh);
  const int levels = std::max(o.levels, o.scheme == Scheme::CatmullClark && o.interpolate_positions ? 1 : 0);
  const RefineEstimate est =
      estimate_refinement(static_cast<long long>(k.v), static_cast<long long>(k.e), static_cast<long long>(k.f),
                          static_cast<long long>(k.c), o.scheme, levels,
                          ternary_face_point_entries(mesh, o.scheme, o.interpolate_positions));
  // The limit pass (limit positions and colours, its temporaries, and what
  // the fold test and the rasteriser build per refined vertex): measured
  // ~88 bytes a final vertex beyond the refinement's own estimate.
  const double limit = o.limit ? 90.0 * static_cast<double>(est.vertices.back()) : 0;
  return 1.05 * (est.bytes + limit);  // (5 %: the allocator's slack, which varies from run to run)
}

double analysis_bytes(const Mesh& mesh) {
  const Counts k = counts(mesh);
  // OpenMesh: per vertex point, colour, handle and status; per halfedge
  // next, prev, vertex, face; per edge status; per face handle and status.
  return 48 * k.v + 2 * 24 * k.e + 12 * k.f;
}

double write_refined_bytes(const Mesh& mesh, const RefineOptions& o) {
  const Counts k = counts(mesh);
  const int levels = std::max(o.levels, 0);
  const RefineEstimate est = estimate_refinement(static_cast<long long>(k.v), static_cast<long long>(k.e),
                                                 static_cast<long long>(k.f), static_cast<long long>(k.c), o.scheme,
                                                 levels);
  const double v = static_cast<double>(est.vertices.back()), c = static_cast<double>(est.corners.back()),
               f = static_cast<double>(est.faces.back());
  // to_mesh(): the Mesh; the text: ~70 bytes a vertex line, ~8 bytes a corner.
  return 28 * v + 4 * (c + f) + 70 * v + 8 * c;
}

double image_bytes(int width, int height, int bit_depth) {
  const double px = static_cast<double>(width) * height;
  // The float image (16 bytes a pixel), the coverage (4), the encoder's rows
  // (4 or 8) and its output (at most about the rows).
  return px * (16 + 4 + 2 * (bit_depth == 16 ? 8 : 4));
}

double tessellation_bytes(long long vertices, long long faces) {
  // The tessellation (positions 16, values 24 bytes a vertex; quads and
  // strip triangles: ~20 bytes a face in CSR + its source face) and what the
  // rasteriser builds from it (pixel positions 16 and float values 12 bytes
  // a vertex; two triangles of 16 bytes, flags, bins and the boundary CSR per
  // face): measured against peaks in tests/apps/memory_test.cpp.
  return 70.0 * static_cast<double>(vertices) + 80.0 * static_cast<double>(faces);
}

double png_bytes(int width, int height, int bit_depth) {
  // The PNG's rows (4 or 8 bytes a pixel, render_png(): no float image) and
  // the compressed stream (at most about the rows; pages it does not reach
  // are never touched).
  const double rows = static_cast<double>(height) * (1 + 4.0 * width * (bit_depth / 8));
  return 2 * rows;
}

}  // namespace surf2d::app
