#pragma once
// --debug DIR: the pipeline's intermediates as files to look at.
//   input.png       the (upright) input, the background of the SVGs
//   edges.png       the edge image (after linking and pruning)
//   curves.svg      chains (grey), fitted B-splines (red), control points,
//                   corners (blue squares), junctions (green)
//   meshes.svg      Solution 1's control meshes, rays and medial axis (offset/)
//   textureness.png T, black 1 .. white 1.2
//   depth.png       D: red brightens, blue darkens (scaled to the largest |D|)
//   report.json     counts, repairs, wrong-side / fill / guard pixels, times
#include <filesystem>

#include "cornsweet/cornsweet.h"

namespace surf2d::cornsweet {

/// Writes the files above into `dir` (created if missing; files replaced
/// atomically). Throws IoError.
void write_debug(const std::filesystem::path& dir, const photo::Photo& input, const Result& result);

/// The curves.svg document (image coordinates, y down).
std::string curves_svg(const Result& result, int width, int height, const std::string& background);

}  // namespace surf2d::cornsweet
