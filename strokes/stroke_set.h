#pragma once
// Stroke sets (dissertation §8.1): the thick strokes an artist paints over a
// photograph, each with a role.
//
//   edge     picks the image edge under it (strokes/edge_strokes.h): a
//            Cornsweet surface is modelled out from that edge only;
//   barrier  stops the surfaces' rays (Solution 1, termination case iii);
//   texture  raises (or lowers) the textureness measure under it, and so
//            the height of the surfaces whose neighbourhood M_i it covers.
//
// Two file formats (docs/strokes.md):
// - SVG: every shape with a stroke is a thick stroke of its stroke width
//   (round caps and joins); a shape with a fill and no stroke is the area it
//   fills (nonzero / evenodd), e.g. Inkscape's calligraphy strokes. The role
//   is the `data-surf2d-role` attribute of the shape or of its nearest group
//   that has one, else the paint's colour: green #00ff00 edge, red #ff0000
//   barrier, white #ffffff texture (raise), blue #0000ff texture (lower).
//   With data-surf2d-role the paint's colour is free and, for an edge, is
//   its halo colour (`--channel rgb`); `data-surf2d-strength` (-1..1, default
//   1) scales a texture stroke. The SVG's page (viewBox, else width x height)
//   is mapped onto the photo, as for `--edges EDGES.svg`.
// - PNG (or any photo format): a picture of the photo's size, painted with
//   those four colours on black or transparent. Every 8-connected patch of
//   one colour is one stroke, in the order of its first pixel (top row
//   first). Dark pixels (max channel < 25 %) are background, so are
//   transparent ones (alpha < 50 %); a bright pixel of another colour is an
//   error naming it.
//
// Readers are strict: a bad role, an unknown colour, a picture of another
// size, a shape without stroke or fill, a stroke set without strokes or
// without edge strokes, and strokes that lie wholly outside the photo are
// InputErrors naming the file, the element (or pixel) and what to do.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/errors.h"
#include "core/types.h"
#include "photo/photo.h"
#include "svg/document.h"

namespace surf2d::strokes {

enum class Role { Edge, Barrier, Texture };
const char* role_name(Role r);

struct Stroke {
  Role role = Role::Edge;
  /// For messages: `<path id="a"> (line 3)` or `the green patch at (12, 40)`.
  std::string label;
  /// Edge strokes: the halo colour of `--channel rgb` (sRGB-encoded, 0..1):
  /// the paint's colour when the role came from data-surf2d-role, else white
  /// (every channel alike: the luminance effect).
  Color3 color{1, 1, 1};
  /// Texture strokes: +1 raises the measure to its top (1.2) under the
  /// stroke, -1 lowers it to its bottom (1); between, proportionally.
  double strength = 1;
  /// Pixels covered (y * width + x), sorted, and their bounding box
  /// [x0, x1) x [y0, y1).
  std::vector<std::int32_t> pixels;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct StrokeSet {
  int width = 0, height = 0;
  std::string source;  ///< the file, for messages
  std::vector<Stroke> strokes;  ///< in painting order
  Warnings warnings;
  int count(Role r) const;
};

struct StrokeReadOptions {
  /// Work budget: strokes covering more than this many pixel visits per
  /// photo pixel are refused (a wrong page mapping or absurd widths).
  double max_coverage = 64;
};

/// The strokes of a parsed SVG for a width x height photo (see above).
StrokeSet svg_strokes(const svg::Document& doc, int width, int height, const StrokeReadOptions& options = {});
/// The strokes of a colour-coded picture (upright) for a width x height photo.
StrokeSet picture_strokes(const photo::Photo& picture, int width, int height, const std::string& source);
/// Reads STROKES.svg (svg::read_svg) or a picture (photo::read_photo, EXIF
/// orientation applied; pictures over max_pixels refused before decoding).
StrokeSet read_strokes(const std::filesystem::path& path, int width, int height, double max_pixels = 0);

/// The colour classes of both formats: the role (and texture strength sign)
/// of an sRGB colour, or false when it is none of the four. `colour` is
/// compared by its hue direction (divided by its largest channel).
bool role_of_color(const Color3& color, Role* role, double* strength);
/// "green #00ff00 edge, red #ff0000 barrier, ..." for messages.
std::string role_colors_text();

/// The union mask (0/1, width x height) of the strokes of one role.
std::vector<std::uint8_t> role_mask(const StrokeSet& set, Role role);

}  // namespace surf2d::strokes
