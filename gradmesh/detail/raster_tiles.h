#pragma once
// Private: the rasteriser's channel phase (rasterize_tiles.cpp), on top of
// detail/raster_geometry.h: per tile, the triangles binned to the tile
// (ascending index) are scan-converted at pixel centres (later triangles
// overwrite earlier ones; triangles under 6 columns wide by the exact edge
// test at every column of their box, wider ones by row spans that are certain
// where the test cannot differ: the same pixels), and partially covered pixels whose centre is
// outside the mesh take the values of the nearest point of a boundary (or
// folded) triangle; pixels crossed by a colour seam then take the area
// average of the triangles over them. rasterize_tiles() hands each shaded tile to a sink
// (rasterize.cpp: float channels + coverage, sRGB + alpha, PNG rows). The
// kernels are instantiated for 1..4 channels known at compile time (0: any
// count, read at run time).
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <vector>

#include "core/fill_vector.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "gradmesh/detail/raster_geometry.h"
#include "gradmesh/rasterize.h"

namespace surf2d::detail {

// One tile's interpolated values: owner[i] != 0 where pixel i got values
// (1: from the triangle whose interior holds its centre, 2: from the nearest
// point), val[i * n ..] its n values.
struct TileValues {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<std::uint8_t> owner;
  std::vector<float> val;
  std::vector<double> best;
  std::vector<int> seam_slot;      ///< (colour seams: scratch)
  std::vector<double> seam_sum;
  const float* alpha = nullptr;  ///< coverage of the tile's rows (row r at alpha + r * width + x0)
};

/// Per-vertex values as floats: the vertices', then the n-gon centroids' (the
/// double average of their face's values). C: channels (0: mesh.channels).
template <int C>
std::vector<float> vertex_values(const RasterMesh& mesh, const RasterGeometry& geometry, const RasterOptions& options);

/// Shades tile `tile` (row-major over bins.tiles_x) into tv; `alpha` is the
/// coverage of the tile's band (rows of options.width floats).
template <int C>
void shade_tile(const RasterGeometry& geometry, const std::vector<float>& vals, int n_rt, const RasterBins& bins,
                const float* alpha, const RasterOptions& options, int tile, TileValues& tv);

#define SURF2D_RASTER_TILES_EXTERN(C)                                                                          \
  extern template std::vector<float> vertex_values<C>(const RasterMesh&, const RasterGeometry&,              \
                                                      const RasterOptions&);                                 \
  extern template void shade_tile<C>(const RasterGeometry&, const std::vector<float>&, int, const RasterBins&, \
                                     const float*, const RasterOptions&, int, TileValues&);
SURF2D_RASTER_TILES_EXTERN(0)
SURF2D_RASTER_TILES_EXTERN(1)
SURF2D_RASTER_TILES_EXTERN(2)
SURF2D_RASTER_TILES_EXTERN(3)
SURF2D_RASTER_TILES_EXTERN(4)
#undef SURF2D_RASTER_TILES_EXTERN

// The band loop's scratch (rasterize_tiles()): the band's coverage
// accumulator (CoverageBands::band(): all zero between uses), its coverage
// rows (written in full by band() before they are read, so never cleared)
// and the tile buffers. Kept per thread between calls: allocated per piece
// of the loop, the 1.5 MB of a 1920-pixel band were zeroed and often paged
// in again on every render (in a loop of 1080p render_into() calls, 12% of
// the CPU in page faults and 8.5% in memset; bench/README.md, scan14).
struct RasterScratch {
  TileValues tv;
  std::vector<double> acc;
  FillVector<float> alpha;
  bool busy = false;  ///< leased (ScratchLease)
};
/// This thread's scratch (thread_local).
RasterScratch& thread_raster_scratch();
/// Frees the memory of a scratch that holds more than a few MB (a very wide
/// image's), so that no thread keeps it after the render.
void trim_raster_scratch(RasterScratch& scratch);

/// The calling thread's scratch while the lease lives; a fresh one when that
/// is already leased (a sink whose parallel work let this thread take up
/// another band of a rasteriser loop). A lease ended by an exception
/// frees the scratch (its accumulator may not be zero).
class ScratchLease {
 public:
  ScratchLease() : tls_(thread_raster_scratch()), exceptions_(std::uncaught_exceptions()) {
    if (tls_.busy) {
      own_ = std::make_unique<RasterScratch>();
    } else {
      tls_.busy = true;
    }
  }
  ~ScratchLease() {
    if (own_) return;
    if (std::uncaught_exceptions() > exceptions_) tls_ = RasterScratch{};
    trim_raster_scratch(tls_);
    tls_.busy = false;
  }
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;
  RasterScratch& get() { return own_ ? *own_ : tls_; }

 private:
  RasterScratch& tls_;
  int exceptions_;
  std::unique_ptr<RasterScratch> own_;
};

// Runs the phases and hands each shaded tile to sink(tile_values): per band
// of tile_size rows its coverage, then its tiles from left to right; with a
// window only the bands and tiles that meet it, whole (so that each of its
// pixels is computed exactly as in the whole image).
template <int C, class Sink>
void rasterize_tiles(const RasterMesh& mesh, const RasterOptions& o, const Sink& sink) {
  auto setup = std::make_unique<ProgressStage>("preparing the rasteriser", 1);  // (core/progress.h)
  const RasterGeometry s = build_raster_geometry(mesh, o);
  const std::vector<float> vals = vertex_values<C>(mesh, s, o);
  const CoverageBands coverage(s, o);
  const RasterBins bins = bin_raster_triangles(s, o);
  setup.reset();
  // the tiles that meet the window (all without one)
  const int T = o.tile_size;
  const bool all = o.window.empty();
  const int bx0 = all ? 0 : o.window.x0 / T, bx1 = all ? bins.tiles_x : (o.window.x1 + T - 1) / T;
  const int by0 = all ? 0 : o.window.y0 / T, by1 = all ? bins.tiles_y : (o.window.y1 + T - 1) / T;
  const size_t ntiles = static_cast<size_t>(bx1 - bx0) * (by1 - by0);
  ProgressStage progress("rasterising", static_cast<long long>(ntiles));  // (core/progress.h)
  for_range(o.threads, size_t(by1 - by0), size_t{1}, [&](size_t b, size_t e) {
    ScratchLease lease;
    TileValues& tv = lease.get().tv;
    std::vector<double>& acc = lease.get().acc;
    FillVector<float>& alpha = lease.get().alpha;
    alpha.resize(static_cast<size_t>(o.tile_size) * o.width);
    for (size_t k = b; k < e; ++k) {
      const int band = by0 + static_cast<int>(k);
      coverage.band(band, acc, alpha.data());
      tv.alpha = alpha.data();
      for (int tx = bx0; tx < bx1; ++tx) {
        shade_tile<C>(s, vals, mesh.channels, bins, alpha.data(), o, band * bins.tiles_x + tx, tv);
        sink(tv);
      }
    }
    progress.add(static_cast<long long>(e - b) * (bx1 - bx0));
  });
}

}  // namespace surf2d::detail
