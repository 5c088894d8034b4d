#pragma once
// Applying the surfaces to the image (dissertation §7.3.4): the depth image D
// rendered by the rasteriser, wrong-side pixels zeroed, unpainted right-side
// pixels filled, the anti-aliasing mask, a clipping guard, and the output
// Y_o = 10^(D + log10(Y + 1)) - 1 with chromaticity kept (colour.h).
#include <cstdint>
#include <vector>

#include "cornsweet/colour.h"
#include "cornsweet/curves.h"
#include "cornsweet/raster.h"
#include "cornsweet/surfaces.h"

namespace surf2d::cornsweet {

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
                 bool parallel = true);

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

/// Zeroes, fills, anti-aliases and guards D in place (in that order).
/// `edges` is the binary edge image the curves came from.
ApplyStats finish_depth(DepthImage& depth, const SideMap& sides, const std::vector<CornsweetSurface>& surfaces,
                        const Mask& edges, const Headroom& room, const ApplyOptions& options = {});

}  // namespace surf2d::cornsweet
