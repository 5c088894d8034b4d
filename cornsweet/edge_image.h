#pragma once
// The user's own edges as an image (`--edges EDGES.png|jpg|tif`): a picture
// the size of the photo whose bright pixels are edges (or whose dark pixels
// are, when most pixels are bright: dark lines on white paper). Any width;
// link_edges() thins it.
#include <filesystem>
#include <string>

#include "cornsweet/edges.h"
#include "photo/photo.h"

namespace surf2d::cornsweet {

/// The edge mask of an edge picture (upright: apply_orientation() first) for
/// a width x height photo. A pixel is an edge when its mean colour sample is
/// above 0.5 (alpha ignored); when more than half the pixels are, the mask is
/// inverted. Throws InputError naming `source` when the sizes differ or the
/// picture has no edge pixel at all (uniform). O(pixels).
Mask edge_mask_from_photo(const photo::Photo& edges, int width, int height, const std::string& source);

/// Reads `path` (PNG, JPEG or TIFF; photo::read_photo's errors), applies its
/// EXIF orientation and calls edge_mask_from_photo(). Pictures over
/// `max_pixels` are refused before decoding (0: no limit).
Mask read_edge_image(const std::filesystem::path& path, int width, int height, double max_pixels = 0);

}  // namespace surf2d::cornsweet
