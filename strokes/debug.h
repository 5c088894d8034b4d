#pragma once
// --debug DIR with --strokes: besides cornsweet's files (cornsweet/debug.h),
//   strokes.png  the photo dimmed, each stroke's pixels tinted by its role
//                (green edge, red barrier, white / blue texture), the edge
//                strokes' skeletons before snapping (cyan) and the snapped
//                chains (yellow; junctions magenta)
#include <filesystem>

#include "strokes/strokes.h"

namespace surf2d::strokes {

/// The picture above, the photo's size, RGB.
photo::Photo strokes_picture(const photo::Photo& input, const StrokeSet& set,
                             const std::vector<cornsweet::EdgeNetwork>& skeletons, const cornsweet::EdgeNetwork& network);

/// Writes strokes.png into `dir` (created if missing). Throws IoError.
void write_stroke_debug(const std::filesystem::path& dir, const photo::Photo& input, const StrokeSet& set,
                        const std::vector<cornsweet::EdgeNetwork>& skeletons, const cornsweet::EdgeNetwork& network);

}  // namespace surf2d::strokes
