#pragma once
// The rasteriser: a refined mesh (working-space colours) -> an sRGB image.
//
// * Faces are split into triangles by core/face_triangles.h: triangles as they
//   are; quads by a fan from their first vertex (v0 v1 v2, v0 v2 v3); n-gons
//   (n >= 5) by a fan around their centroid (position and working-space colour
//   = vertex averages).
// * Colour: the pixel centre's barycentric coordinates in the triangle that
//   contains it interpolate the WORKING-space vertex colours; the result is
//   converted to sRGB per pixel (core/color.h, clamped to [0,1]).
//   Where triangles overlap (folds) the triangle of the HIGHER face index wins
//   (and, within a face, the later triangle of the fan).
// * Alpha is the exact area fraction of the pixel covered by the mesh,
//   computed analytically from the mesh's boundary edges (signed trapezoid
//   areas accumulated per scanline cell, as font rasterisers do; |winding|
//   clamped to 1). Pixels fully inside get alpha exactly 1, pixels fully
//   outside are (0,0,0,0). A partially covered pixel whose centre lies outside
//   the mesh takes the colour of the nearest mesh point (barycentrics clamped
//   to the nearest boundary triangle).
// * Work is split into tiles (triangles binned per tile in face order) run
//   with tbb::parallel_for; serial and parallel results are bit-identical.
// * Any view window is rendered from the vectors (zooming never resamples).
#include "gradmesh/image.h"
#include "gradmesh/view.h"
#include "subdivide/refine.h"

namespace surf2d {

struct RasterOptions {
  View view;                 ///< mesh-coordinate window (see view.h)
  int width = 0, height = 0; ///< image size in pixels (validated: 1..32768, <= 2^28 pixels)
  int threads = 0;           ///< 0: all cores, 1: serial, K: K threads (core/parallel.h); same bits
  int tile_size = 64;        ///< tile side in pixels: a power of two in 8..1024
};

/// Rasterises `mesh`. Throws ArgumentError for a bad view, size or tile size,
/// or for a mesh whose face indices are out of range or with faces of < 3
/// vertices. Non-finite positions or colours are ignored face by face (such
/// faces are not drawn). O(pixels + triangles + boundary-edge crossings).
Image rasterize(const RefinedMesh& mesh, const RasterOptions& options);

}  // namespace surf2d
