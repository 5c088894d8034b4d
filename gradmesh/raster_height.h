#pragma once
// A specialised path of the rasteriser (rasterize.h) for one channel over an
// image that is one tile: the shading surfaces' heights S (shading/raster.h),
// small refined quad meshes (triangles of 2-3 px) each drawn into its own
// pixel window. The same pixels as rasterize_channels() bit for bit: the
// same per-triangle arithmetic (edge functions, the plane in double from a
// reference column, the exact edge test at pixel centres, the barycentric
// values of thin triangles, the nearest-point pass, the coverage of the
// boundary edges) without the general path's per-image set-up (triangle
// records, per-point edge lists, tile bins, tile buffers copied to a sink).
//
// Applicable when the mesh has 1 channel, every face is a triangle or a
// quad, every position and value is finite, the image (options.width x
// options.height) is no larger than one tile (options.tile_size, the tile
// the general path would shade) and options.window is empty; otherwise
// rasterize_height_tile() returns false and writes nothing (callers fall
// back to rasterize_channels() or rasterize_channel_tiles()).
#include "gradmesh/rasterize.h"

namespace surf2d {

/// True when rasterize_height_tile() can draw `mesh` with `options` (see above).
bool height_tile_applies(const RasterMesh& mesh, const RasterOptions& options);

/// Rasterises `mesh` (1 channel) into values[row * width + col] and
/// coverage[row * width + col] (width * height floats each, any contents
/// before: every pixel is written), exactly what rasterize_channels() stores
/// (values and coverage where drawn, 0 elsewhere). Serial. Returns false,
/// writing nothing, when height_tile_applies() is false. Throws what
/// rasterize_channels() throws for bad options or faces.
bool rasterize_height_tile(const RasterMesh& mesh, const RasterOptions& options, float* values, float* coverage);

namespace detail {
/// Tests: false makes rasterize_height_tile() use its SSE2 column pairs even
/// where the CPU has AVX2 (four columns a step; the same bits). Not thread-safe.
void allow_raster_height_avx2(bool allow);
}  // namespace detail

}  // namespace surf2d
