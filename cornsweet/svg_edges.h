#pragma once
// The user's own edges as SVG paths (`--edges EDGES.svg`): every subpath of
// every shape (stroked or filled; style is ignored), flattened and resampled
// at about one point per pixel, in image pixels: the SVG's page (its viewBox,
// else its width x height) is mapped onto the photo. Subpath ends closer than
// half a pixel to each other become junctions (one shared point).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "cornsweet/edges.h"
#include "core/errors.h"
#include "svg/document.h"

namespace surf2d::cornsweet {

/// Polylines (closed or not, image coordinates) as an edge network: each
/// resampled to `spacing` pixels, ends within `junction_tolerance` of each
/// other merged into junctions. Polylines shorter than 2 pixels are dropped.
EdgeNetwork network_from_polylines(const std::vector<std::vector<Vec2>>& lines, const std::vector<bool>& closed,
                                   int width, int height, double spacing = 1.0, double junction_tolerance = 0.5);

/// The paths of a parsed SVG as edges of a width x height photo: each
/// shape's subpaths (in the document's user units) mapped from the page onto
/// the photo and flattened to 0.1 px; parts outside the box of the photo's
/// pixel centres, [0.5, width - 0.5] x [0.5, height - 0.5], are dropped, so a
/// closed path that leaves the photo becomes open pieces.
/// Throws InputError naming doc.source when there are no paths, when none
/// reaches the photo, when the page cannot be mapped, or when the paths on
/// the photo are longer than 4 x its pixel count (a wrong page: the budget
/// keeps memory and time proportional to the photo). O(points on the photo).
EdgeNetwork svg_edges(const svg::Document& doc, int width, int height, Warnings* warnings = nullptr);

/// parse_svg_edges(): svg::parse_svg(text, source), then svg_edges().
EdgeNetwork parse_svg_edges(std::string_view text, const std::string& source, int width, int height,
                            Warnings* warnings = nullptr);

/// Reads an SVG file's paths as edges of a width x height photo. Throws what
/// svg::read_svg throws (ParseError naming the file, line and element); the
/// reader's warnings are appended to `warnings`; an SVG without paths throws
/// InputError.
EdgeNetwork read_svg_edges(const std::filesystem::path& path, int width, int height, Warnings* warnings = nullptr);

}  // namespace surf2d::cornsweet
