#pragma once
// The view window: which rectangle of mesh coordinates becomes the image.
// y grows downwards as in SVG: pixel (col, row) of a W x H image covers
//   x in [x0 + col (x1-x0)/W, x0 + (col+1) (x1-x0)/W],
//   y in [y0 + row (y1-y0)/H, y0 + (row+1) (y1-y0)/H],
// so its centre is x = x0 + (col + 1/2)(x1-x0)/W, y = y0 + (row + 1/2)(y1-y0)/H.
// Row 0 is at y0 (the top of the image).
#include <optional>

#include "core/types.h"
#include "halfedge/mesh.h"

namespace surf2d {

struct RefinedMesh;

struct View {
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;  ///< requires x0 < x1 and y0 < y1
  friend bool operator==(const View&, const View&) = default;
};

/// Largest accepted width or height, and the largest pixel count (2^28).
inline constexpr int kMaxImageSide = 32768;
inline constexpr long long kMaxImagePixels = 1LL << 28;
/// Longest side used when neither width nor height is given.
inline constexpr int kDefaultImageSide = 1024;

struct ImageSize {
  int width = 0, height = 0;
  friend bool operator==(const ImageSize&, const ImageSize&) = default;
};

/// `box` grown by `margin` times its width (height) on the left and right
/// (top and bottom). A zero-width or zero-height box is grown by
/// max(margin, 0.05) times the other extent (or by 1 when both are zero) so
/// the view is never empty. Throws ArgumentError for an empty or non-finite
/// box or a negative margin.
View view_of_box(const Box2& box, double margin = 0.05);
/// Bounding box of the control points plus a 5 % margin on each side.
/// Throws ArgumentError for a mesh without vertices.
View default_view(const Mesh& mesh);
View default_view(const RefinedMesh& mesh);

/// Throws ArgumentError (with the numbers) unless the view is finite with
/// x0 < x1 and y0 < y1.
void validate_view(const View& view);
/// Throws ArgumentError (with the numbers) unless 1 <= width, height <= 32768
/// and width * height <= 2^28.
void validate_size(int width, int height);

/// Fills a missing width or height from the view's aspect ratio (rounded,
/// at least 1); when both are missing the longer side is kDefaultImageSide.
/// Validates the view and the result (see above).
ImageSize resolve_size(const View& view, std::optional<int> width, std::optional<int> height);

/// Centre of pixel (col, row) in mesh coordinates.
Vec2 pixel_center(const View& view, int width, int height, int col, int row);
/// Mesh point -> continuous pixel coordinates (pixel (c, r) is [c,c+1]x[r,r+1]).
Vec2 to_pixel(const View& view, int width, int height, Vec2 p);

}  // namespace surf2d
