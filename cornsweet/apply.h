#pragma once
// Applying the surfaces to the image (dissertation §7.3.4): the depth image D
// rendered by the rasteriser, wrong-side pixels zeroed, unpainted right-side
// pixels filled, the anti-aliasing mask, a clipping guard, and the output
// Y_o = 10^(D + log10(Y + 1)) - 1 with chromaticity kept (color.h).
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "cornsweet/color.h"
#include "cornsweet/curves.h"
#include "cornsweet/raster.h"
#include "cornsweet/surfaces.h"

namespace surf2d::cornsweet {

/// A rectangle of pixels [x0, x1) x [y0, y1).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  /// Grown by r on every side and clipped to [0, w) x [0, h).
  PixelRect grown(int r, int w, int h) const {
    return {std::max(0, x0 - r), std::max(0, y0 - r), std::min(w, x1 + r), std::min(h, y1 + r)};
  }
  /// The smallest rectangle holding both (an empty one holds nothing).
  PixelRect joined(const PixelRect& o) const {
    if (empty()) return o;
    if (o.empty()) return *this;
    return {std::min(x0, o.x0), std::min(y0, o.y0), std::max(x1, o.x1), std::max(y1, o.y1)};
  }
  friend bool operator==(const PixelRect&, const PixelRect&) = default;
};
/// D per pixel (log10 gain), the surface that painted it (-1: none) and the
/// mesh coverage (exact area fraction).
struct DepthImage {
  Plane D;
  std::vector<int> owner;
  Plane coverage;
};

/// Renders the tessellated surfaces over the image [0, width] x [0, height].
/// D and owner are those of the triangle containing the pixel centre.
DepthImage render_depth(const SurfaceMesh& mesh, int width, int height, int threads = 0);

/// render_depth() of the pixels of `rect` (of the width x height image)
/// only, into `out` (the whole image's planes; only `rect` is written): the
/// same bits as render_depth() there (gradmesh/rasterize.h's sub-window).
void render_depth_rect(const SurfaceMesh& mesh, int width, int height, const PixelRect& rect,
                       DepthImage& out, int threads = 0);

/// For every pixel: the nearest edge (the curve index whose chain of edge
/// pixels is nearest), the side of that chain it lies on (0 left, 1 right,
/// -1 on it) and the distance. From the labelled distance transform of the
/// chains' polylines (distance/).
struct SideMap {
  int width = 0, height = 0;
  std::vector<int> curve;
  std::vector<std::int8_t> side;
  Plane distance;
};
SideMap side_map(const std::vector<FittedCurve>& curves, const EdgeNetwork& network, int width, int height,
                 int threads = 0);
/// A curve as a polyline for side_map() (closed: the last point joins the first).
struct SideLine {
  std::vector<Vec2> points;
  bool closed = false;
};
/// side_map() of polylines: line k is curve k (lines of fewer than 2 points
/// are left out). For curves that are not image edges (chapter 8's shading
/// curves on a photograph, strokes/shade_photo.h: their limit polylines).
/// Unlike the chains' map, a pixel whose nearest point is an open line's end
/// point (beyond the end, past the normal there) is on neither side (-1).
/// `within` (optional): only its pixels are mapped (the others get curve -1),
/// at the cost of that window's EDT.
SideMap side_map(const std::vector<SideLine>& lines, int width, int height, int threads = 0,
                 const PixelRect* within = nullptr);

struct ApplyOptions {
  bool zero_wrong_side = true;
  bool fill = true;
  int fill_radius = 3;      ///< pixels from the edge that may be filled, and how far the fill looks
  bool antialias = true;    ///< the 3 x 3-dilated edge band blurred with a Gaussian, sigma = 1
  double aa_sigma = 1;
  bool guard = true;        ///< clamp D per pixel to the headroom (counts what it changed)
};

struct ApplyStats {
  long long wrong_side = 0;  ///< pixels zeroed: painted by the mesh of the other side of their edge
  long long filled = 0;      ///< unpainted right-side pixels filled
  long long guarded = 0;     ///< pixels whose D the clipping guard reduced
};

/// Per surface, the (curve, side) pairs it lies on (sorted, unique; side 0
/// left, 1 right): all that the finish needs to know of the surfaces.
using SurfaceSides = std::vector<std::vector<std::pair<int, int>>>;
SurfaceSides surface_sides(const std::vector<CornsweetSurface>& surfaces);

/// Zeroes, fills, anti-aliases and guards D in place (in that order).
/// `edges` is the binary edge image the curves came from. `threads`:
/// core/parallel.h (the same D for any).
ApplyStats finish_depth(DepthImage& depth, const SideMap& sides, const std::vector<CornsweetSurface>& surfaces,
                        const Mask& edges, const Headroom& room, const ApplyOptions& options = {}, int threads = 0);

/// How far a change of the rendered D or owner, of the side map, of the edge
/// image, of the headroom can move finish_depth()'s result, in pixels (the
/// fill's reach 2 fill_radius + 2 along rows and columns, plus 1 for the
/// anti-aliasing).
int finish_reach(const ApplyOptions& options);
/// finish_depth() of the pixels of `rect` only (chapter 8's local updates,
/// strokes/incremental.h): `raw` is D and owner as render_depth() gave them
/// (the whole image), `out` the whole image's finished D and owner, of which
/// only `rect` is written — with the bits finish_depth() gives there. The
/// stats count the pixels of `rect`; `flags` (optional, one byte a pixel of
/// the whole image) gets per pixel of `rect` bit 1 zeroed as wrong side, 2
/// filled, 4 guarded. Cost O(area of rect grown by finish_reach()).
ApplyStats finish_depth_rect(const DepthImage& raw, DepthImage& out, const SideMap& sides,
                             const std::vector<CornsweetSurface>& surfaces, const Mask& edges, const Headroom& room,
                             const ApplyOptions& options, const PixelRect& rect,
                             std::vector<std::uint8_t>* flags = nullptr, int threads = 0);
/// The same for any surfaces (`owner` indexes `surfaces`), e.g. chapter 8's
/// shading surfaces on a photograph (strokes/shade_photo.h). `edges` may be
/// null when !options.antialias, `room` when !options.guard (ArgumentError
/// otherwise).
ApplyStats finish_depth_rect(const DepthImage& raw, DepthImage& out, const SideMap& sides, const SurfaceSides& surfaces,
                             const Mask* edges, const Headroom* room, const ApplyOptions& options,
                             const PixelRect& rect, std::vector<std::uint8_t>* flags = nullptr, int threads = 0);

}  // namespace surf2d::cornsweet
