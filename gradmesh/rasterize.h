#pragma once
// The rasteriser: a polygon mesh with N values per vertex -> an image of N
// interpolated channels plus exact coverage. Colour (working space -> sRGB)
// is one use of it; a height or depth image (shading curves' S, Cornsweet
// surfaces' D) is another.
//
// Input: RasterMesh, a view of plain arrays (no copy): positions, `channels`
// doubles per vertex and polygon faces in CSR form (any mesh, not only a
// subdivision result; raster_mesh() views a RefinedMesh's colours).
//
// * Faces are split into triangles by core/face_triangles.h: triangles as
//   they are; quads by a fan from their first vertex (v0 v1 v2, v0 v2 v3);
//   n-gons (n >= 5) by a fan around their centroid (position and values =
//   vertex averages, in double).
// * Values: the linear interpolation of the vertex values (rounded to float
//   per vertex) over the triangle whose inclusive edge test holds at the
//   pixel centre: the triangle's plane in double, evaluated per row in float
//   from a column fixed per triangle (thin triangles, longest edge^2 > 64 x
//   twice the area, by their barycentric weights in float); this agrees with
//   exact barycentric interpolation to float rounding (~1e-7 relative). The
//   edge test is exact only where a centre is within 1e-4 px of an edge;
//   elsewhere each row's span decides. Where triangles overlap (folds) the
//   triangle of the HIGHER face index wins (and, within a face, the later
//   triangle of the fan).
// * Colour seams (a mesh with `weld` labels: an edge shared by two faces
//   through different vertex copies of at least one of its ends, as
//   face-varying colours make; raster_mesh_with_seams()): the pixels whose
//   open square a seam edge crosses take the exact box filter of the
//   piecewise-linear values over their covered part instead of the sample at
//   their centre: the sum over the triangles meeting the pixel of (area of
//   the triangle inside the pixel) x (the triangle's values at the centroid
//   of that part), divided by the sum of the areas (so the two sides of a
//   seam are mixed by the area each covers, as the outline is by coverage;
//   overlapping triangles of a fold each count with their own area). Every
//   other pixel, and every mesh without seams, is drawn as below bit for
//   bit; RasterOptions::antialias_seams = false point-samples the seams too.
// * Coverage is the exact area fraction of the pixel covered by the mesh,
//   computed analytically from the mesh's boundary edges (signed trapezoid
//   areas accumulated per scanline cell, as font rasterisers do; |winding|
//   clamped to 1). Pixels fully inside get coverage exactly 1. A partially
//   covered pixel whose centre lies outside the mesh takes the values of the
//   nearest mesh point (barycentrics clamped to the nearest boundary or
//   folded triangle). Pixels not covered (or where no value was found) have
//   coverage 0 and all values 0.
// * Colour (rasterize() to an Image): the three channels are working-space
//   colours, converted to sRGB per pixel (core/color.h, clamped to
//   [0,1]); alpha is the coverage. The image is not cleared first: each
//   tile writes every one of its pixels (Image::uninitialized()).
// * Work is split into bands of tile_size rows (coverage computed per band,
//   no full-image buffer but the output) and tiles (triangles binned per tile
//   in face order), bands run with for_range() (core/parallel.h); serial and
//   parallel results are bit-identical, whatever the tile size,
//   and the N-channel result for 3 channels equals the colour path's
//   interpolated values bit for bit (before the sRGB conversion).
// * Any view window is rendered from the vectors (zooming never resamples).
// * A sub-window (RasterOptions::window, rasterize_channels() only): the
//   pixels [x0, x1) x [y0, y1) of the width x height image, and only those,
//   in an image of the window's size (pixel (col, row) of the result is pixel
//   (x0 + col, y0 + row) of the whole image) — the same bits as the whole
//   image's, because everything is computed in the whole image's pixel
//   coordinates: the tiles that meet the window are shaded whole (the same
//   bins, the same nearest-point passes) and their bands' coverage is
//   prefix-summed from column 0. Local updates (the Cornsweet stroke viewer's
//   D, strokes/incremental.h) re-render the window their change can reach.
//   Cost: the tiles meeting the window plus the full-width coverage rows of
//   their bands, besides the set-up (O(vertices + triangles)).
//
// Cost: O(pixels * channels + triangle rows + boundary-edge crossings); memory
// O(vertices * channels + triangles) besides the output image.
//
// Example: a height image S of a refined surface (shading curves, ch. 5), or
// a depth image D of a tessellated NURBS surface (Cornsweet, ch. 7):
//
//   std::vector<double> height(positions.size());            // one value per vertex
//   RasterMesh m;
//   m.positions = positions;                                  // std::vector<Vec2>
//   m.values = height.data(), m.channels = 1;
//   m.face_offsets = face_offsets, m.face_vertices = face_vertices;
//   RasterOptions o;
//   o.view = {x0, y0, x1, y1}, o.width = 1024, o.height = 768;
//   const ChannelImage S = rasterize_channels(m, o);
//   float s = S.pixel(col, row)[0], covered = S.coverage_at(col, row);
//
// Several channels of one interleaved buffer (say x, y, h, d per vertex) are
// viewed with values = buffer + 2, channels = 2, stride = 4.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/color.h"
#include "core/types.h"
#include "gradmesh/image.h"
#include "gradmesh/png.h"
#include "gradmesh/view.h"
#include "subdivide/refine.h"

namespace surf2d {

struct RasterOptions {
  View view;                 ///< mesh-coordinate window (see view.h)
  int width = 0, height = 0; ///< image size in pixels (validated: 1..32768, <= 2^28 pixels)
  int threads = 0;           ///< 0: all cores, 1: serial, K: K threads (core/parallel.h); same bits
  int tile_size = 64;        ///< tile side in pixels: a power of two in 8..1024
  /// Pixels crossed by a colour seam (see above) get the exact area average
  /// of both sides; false: sampled at their centre like every other pixel.
  bool antialias_seams = true;
  /// Pixels of the width x height image to produce, [x0, x1) x [y0, y1)
  /// (rasterize_channels() only; see above). Empty (x1 <= x0): all.
  struct Window {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    friend bool operator==(const Window&, const Window&) = default;
  } window;
};

/// Most channels rasterize_channels() accepts.
inline constexpr int kMaxRasterChannels = 256;

/// A polygon mesh to rasterise, as views of the caller's arrays (which must
/// outlive the call). Vertex v is at positions[v]; its channel c is
/// values[v * stride + c]. Faces: face f has the vertices
/// face_vertices[face_offsets[f] .. face_offsets[f+1]), at least 3, in either
/// orientation.
struct RasterMesh {
  std::span<const Vec2> positions;
  const double* values = nullptr;  ///< num_vertices * stride doubles (the last vertex needs only `channels`)
  int channels = 0;                ///< values per vertex: 1..kMaxRasterChannels
  int stride = 0;                  ///< doubles from one vertex's values to the next (>= channels; 0: channels)
  std::span<const int> face_offsets;   ///< num_faces + 1 entries, starting at 0
  std::span<const int> face_vertices;  ///< face_offsets.back() entries
  /// Optional point labels in [0, num_vertices): vertices with the same label
  /// are one point of the mesh (same position), so an edge between two faces
  /// that use different copies of its ends is interior, not outline. A mesh
  /// split along colour seams (face-varying colours: one vertex per value)
  /// labels each copy with its vertex; the seams then get no coverage edge.
  /// Empty: every vertex is its own point.
  std::span<const int> weld;

  int num_vertices() const { return static_cast<int>(positions.size()); }
  int num_faces() const { return face_offsets.empty() ? 0 : static_cast<int>(face_offsets.size()) - 1; }
};

/// The RasterMesh of a refined mesh: its positions, its three working-space
/// colour channels and its faces (a view: `mesh` must outlive it).
RasterMesh raster_mesh(const RefinedMesh& mesh);
/// The same with the refined mesh's face-varying colours when it has them
/// (one raster vertex per colour value, welded by vertex so that the outline
/// and the coverage see no seam; `positions` holds their positions for as
/// long as the result is used); else raster_mesh(mesh). Throws
/// ArgumentError for face-varying data that does not match the mesh.
RasterMesh raster_mesh_with_seams(const RefinedMesh& mesh, std::vector<Vec2>& positions);

/// N interpolated channels and coverage per pixel. Row 0 is the top row
/// (view.h); pixel (col, row)'s channel c is values[(row * width + col) *
/// channels + c].
struct ChannelImage {
  int width = 0, height = 0, channels = 0;
  int x0 = 0, y0 = 0;  ///< where pixel (0, 0) lies in the whole image (RasterOptions::window)
  std::vector<float> values;    ///< width * height * channels (0 where coverage is 0)
  std::vector<float> coverage;  ///< width * height, in [0, 1]: exact covered area fraction

  float* pixel(int col, int row) {
    return values.data() + (static_cast<std::size_t>(row) * width + col) * channels;
  }
  const float* pixel(int col, int row) const {
    return values.data() + (static_cast<std::size_t>(row) * width + col) * channels;
  }
  float coverage_at(int col, int row) const { return coverage[static_cast<std::size_t>(row) * width + col]; }
};

/// Rasterises `mesh`'s channels (of options.window when it is not empty).
/// Throws ArgumentError for a bad view, size, window (outside the image),
/// tile size or thread count, for channels outside 1..kMaxRasterChannels, a
/// stride smaller than channels, a null `values`, faces whose indices are
/// out of range or with fewer than 3 vertices (naming the face). Faces with a
/// non-finite position or value at a vertex are not drawn.
ChannelImage rasterize_channels(const RasterMesh& mesh, const RasterOptions& options);

/// One shaded tile of rasterize_channel_tiles(): pixels [x0, x0 + w) x
/// [y0, y0 + h) of the width x height image (a whole tile: it may reach
/// beyond the window). Pixel (x0 + c, y0 + r) is drawn when drawn[r * w + c]
/// != 0 and coverage[r * coverage_stride + c] > 0; then its channels are
/// values[(r * w + c) * channels ..] and its coverage that coverage — what
/// rasterize_channels() stores there, bit for bit; otherwise it stores
/// coverage 0 and values 0. The pointers are valid during the call only.
struct ChannelTile {
  int x0 = 0, y0 = 0, w = 0, h = 0, channels = 0;
  const float* values = nullptr;
  const std::uint8_t* drawn = nullptr;
  const float* coverage = nullptr;
  int coverage_stride = 0;
};

/// rasterize_channels() without the image: each tile that meets
/// options.window (every tile without one) is handed to `sink` once, as it
/// is shaded — from several threads at once when options.threads allows
/// (the tiles are disjoint). For callers that store the pixels in planes of
/// their own (cornsweet::render_depth_rect()): no image is allocated,
/// zeroed and copied. Same checks and errors as rasterize_channels().
void rasterize_channel_tiles(const RasterMesh& mesh, const RasterOptions& options,
                             const std::function<void(const ChannelTile&)>& sink);

/// Rasterises a 3-channel mesh whose channels are working-space colours of
/// `space` into an sRGB image with coverage as alpha (straight alpha;
/// uncovered pixels are (0,0,0,0)). Same checks as rasterize_channels(), and
/// mesh.channels must be 3.
Image rasterize(const RasterMesh& mesh, ColorSpace space, const RasterOptions& options);

/// rasterize() into `out`: an image of the right size is kept (its memory
/// reused, its old contents overwritten: every pixel is written, the
/// uncovered ones with 0), any other is replaced by a new one. Same bits as
/// rasterize(); same checks (on a throw `out` may be partly written).
void rasterize_into(const RasterMesh& mesh, ColorSpace space, const RasterOptions& options, Image& out);

/// rasterize() straight into PNG scanlines of `bit_depth` (8 or 16) bits per
/// sample: the samples encode_png(rasterize(mesh, space, options)) would
/// store, bit for bit, without the float image (16 bytes a pixel); the
/// scanlines are 4 or 8 bytes a pixel, written once by the tiles' sink. Same
/// checks as rasterize(), and ArgumentError for another bit depth.
PngScanlines rasterize_scanlines(const RasterMesh& mesh, ColorSpace space, const RasterOptions& options,
                                 int bit_depth = 8);
/// rasterize_scanlines(raster_mesh(mesh), mesh.space, ...), with the checks of rasterize(RefinedMesh).
PngScanlines rasterize_scanlines(const RefinedMesh& mesh, const RasterOptions& options, int bit_depth = 8);

/// rasterize(raster_mesh(mesh), mesh.space, options); also throws
/// ArgumentError when the mesh has not one colour per position. A mesh with
/// face-varying colours (mesh.has_fvar()) is drawn with one raster vertex
/// per value (its vertex's position, its colour) and `weld` labels, so its
/// outline and coverage are those of the mesh without the seams.
Image rasterize(const RefinedMesh& mesh, const RasterOptions& options);

}  // namespace surf2d
