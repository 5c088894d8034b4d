#pragma once
// The user's own edges as SVG paths (`--edges EDGES.svg`): every subpath of
// every shape (stroked or filled; style is ignored), flattened and resampled
// at about one point per pixel, in image pixels: the SVG's page (its viewBox,
// else its width x height) is mapped onto the photo. Subpath ends closer than
// half a pixel to each other become junctions (one shared point).
#include <filesystem>
#include <vector>

#include "cornsweet/edges.h"
#include "core/errors.h"

namespace surf2d::cornsweet {

/// Polylines (closed or not, image coordinates) as an edge network: each
/// resampled to `spacing` pixels, ends within `junction_tolerance` of each
/// other merged into junctions. Polylines shorter than 2 pixels are dropped.
EdgeNetwork network_from_polylines(const std::vector<std::vector<Vec2>>& lines, const std::vector<bool>& closed,
                                   int width, int height, double spacing = 1.0, double junction_tolerance = 0.5);

/// Reads an SVG file's paths as edges of a width x height photo. Throws what
/// svg::read_svg throws (ParseError naming the file, line and element); the
/// reader's warnings are appended to `warnings`; an SVG without paths throws
/// InputError.
EdgeNetwork read_svg_edges(const std::filesystem::path& path, int width, int height, Warnings* warnings = nullptr);

}  // namespace surf2d::cornsweet
