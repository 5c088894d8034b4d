#pragma once
// Private: the channel-independent phases of the rasteriser (rasterize.h):
//   1. setup: pixel-space vertices (+ n-gon centroids), triangles in face
//      order with their orientation, boundary and fold flags, boundary edges;
//   2. coverage: per band of rows, the boundary edges' signed trapezoid areas
//      accumulated per cell and prefix-summed along each row (computed band
//      by band where the band is shaded, so no full-image buffer);
//   3. binning: triangles per tile, in ascending triangle order.
// Each phase is a parallel loop whose output does not depend on how the work
// is split, so serial == parallel bit for bit. rasterize.cpp interpolates the
// channels on top of these.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/types.h"
#include "gradmesh/rasterize.h"

namespace surf2d::detail {

struct RasterTri {
  int v[3];  ///< vertex ids (ids >= the mesh's vertex count are n-gon centroids)
  int face;
};

enum RasterTriFlag : std::uint8_t { kBoundary = 1, kFolded = 2, kPositive = 4, kNegative = 8 };

struct RasterSegment {
  Vec2 a, b;      ///< pixel coordinates
  double weight;  ///< net multiplicity of the directed boundary edge
};

struct RasterGeometry {
  std::vector<Vec2> pix;               ///< pixel-space vertices, then one centroid per drawn n-gon (n >= 5)
  std::vector<int> centroid_face;      ///< per centroid (id - num_vertices): its face
  std::vector<RasterTri> tris;
  std::vector<std::uint8_t> flags;     ///< RasterTriFlag per triangle
  std::vector<RasterSegment> segments; ///< boundary edges
  /// Colour seams (RasterOptions::antialias_seams; meshes with weld labels
  /// only): interior edges whose two faces meet through different vertices
  /// at one end or both, once per edge (weight 1, unused).
  std::vector<RasterSegment> seams;
  int num_vertices = 0;
};

/// Phase 1 (the mesh must have passed check_raster_mesh()).
RasterGeometry build_raster_geometry(const RasterMesh& mesh, const RasterOptions& options);

/// Phase 2: coverage per pixel, one band of tile_size rows at a time (the
/// boundary edges binned to bands once; any band in any order, same bits).
class CoverageBands {
 public:
  CoverageBands(const RasterGeometry& geometry, const RasterOptions& options);
  int count() const { return static_cast<int>(start_.size()) - 1; }
  /// Rows [band * tile_size, min(height, ...)) into out (width floats per
  /// row). `acc` is the caller's scratch (all zero, or empty): left all zero.
  void band(int band, std::vector<double>& acc, float* out) const;

 private:
  const std::vector<RasterSegment>* segments_;
  int width_, height_, rows_;
  std::vector<int> start_, ids_;  ///< segment ids per band (CSR, ascending)
};

struct RasterBins {
  int tiles_x = 0, tiles_y = 0;
  std::vector<int> start;  ///< CSR over tiles
  std::vector<int> tris;
  std::vector<int> seam_start;  ///< CSR over tiles of the seams (geometry.seams) by bounding box
  std::vector<int> seam_ids;    ///< (ascending per tile)
};
/// Phase 3: triangles (and colour seams) binned to tiles by bounding box
/// (each tile's list ascending).
RasterBins bin_raster_triangles(const RasterGeometry& geometry, const RasterOptions& options);

/// Throws ArgumentError unless the view, size, tile size, thread count,
/// channels, stride, values and faces are usable (rasterize.h).
void check_raster_input(const RasterMesh& mesh, const RasterOptions& options);

// floor(x) and ceil(x) clamped to [lo, hi], without libm calls (NaN -> lo).
// Branch-free (maxsd / minsd): the arguments are unpredictable per triangle.
inline int floor_clamped(double x, int lo, int hi) {
  const double dlo = lo, dhi = hi;
  x = x > dlo ? x : dlo;
  x = x < dhi ? x : dhi;
  const int i = static_cast<int>(x);
  return i - (x < i);
}
inline int ceil_clamped(double x, int lo, int hi) {
  const double dlo = lo, dhi = hi;
  x = x > dlo ? x : dlo;
  x = x < dhi ? x : dhi;
  const int i = static_cast<int>(x);
  return i + (x > i);
}

// Edge function of the directed edge (i -> j), value = a x + b y + c,
// evaluated canonically from the lower vertex index so that the two
// triangles sharing an edge see exactly opposite values (no gaps, no
// cracks). `sign` (+1 or -1) is applied on top (exact negation); written
// without data-dependent branches (the flips are unpredictable). Shared by
// rasterize_tiles.cpp and raster_height.cpp, which must agree bit for bit.
struct RasterEdge {
  double a, b, c;
};
inline RasterEdge raster_edge(Vec2 pi, Vec2 pj, int i, int j, double sign) {
  const bool flip = j < i;
  const Vec2 p = flip ? pj : pi, q = flip ? pi : pj;
  RasterEdge e{-(q.y - p.y), q.x - p.x, 0};
  e.c = -(e.a * p.x + e.b * p.y);
  const double m = flip ? -sign : sign;
  e.a *= m, e.b *= m, e.c *= m;
  return e;
}

}  // namespace surf2d::detail
