#pragma once
// Artistic filters that mask extreme enhancements (dissertation §8.2.3,
// Fig. 8.6): they add high frequencies, and visual masking then hides how
// far the (low-frequency) Cornsweet profile went. Applied to the enhanced
// picture, OpenCV's non-photorealistic filters:
//
//   stylization    cv::stylization (edge-preserving smoothing, dark edges; a
//                  watercolour look), sigma_s 60, sigma_r 0.45
//   pencil         cv::pencilSketch, the grey sketch (an RGB picture of it)
//   pencil-colour  cv::pencilSketch, the coloured sketch
//   oil            cv::xphoto::oilPainting, size 7, dynamic ratio 1 (painterly)
//   detail         cv::detailEnhance (local detail boosted), sigma_s 10, sigma_r 0.15
//
// Filters work on 8-bit RGB; a 16-bit picture is filtered at 8 bits and
// written back at 16; a grey one is filtered as RGB and made grey again.
// Alpha is kept as it was. Deterministic for a given OpenCV build.
#include <optional>
#include <string>

#include "photo/photo.h"

namespace surf2d::strokes {

enum class Filter { None, Stylization, Pencil, PencilColor, Oil, Detail };
const char* filter_name(Filter f);
std::optional<Filter> parse_filter(const std::string& s);

photo::Photo artistic_filter(const photo::Photo& picture, Filter filter);

}  // namespace surf2d::strokes
