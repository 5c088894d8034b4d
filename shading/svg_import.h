#pragma once
// SVG documents as shading drawings (docs/drawing.md, "From SVG").
//
// - A closed shape with a fill (a closed subpath of a <path>, a <rect>,
//   <circle>, <ellipse> or <polygon>) is a region with that flat fill
//   (fill-opacity times opacity is its opacity), painted in document order.
// - A shape carrying data-surf2d, a JSON object with the keys of a curve
//   object of the drawing format (name, kind, ends, composition, left,
//   right, extent, height, alpha2, beta2, alpha3, beta3, weight, color;
//   not points or closed, which come from the geometry), is a shading curve
//   (each subpath one curve); a closed filled one is both. data-surf2d-role
//   overrides: "region" (no curve), "curve" (no region), "both", "ignore".
// - Inkscape layers (and other top-level groups) are layers; a layer's
//   mix-blend-mode (normal, multiply, screen) and opacity are its blend and
//   opacity, and data-surf2d on the group may give {"blend", "opacity",
//   "background", "composition"} and curve defaults ("defaults": {...}).
//   The page rectangle is the domain; the bottom layer's background is
//   white unless its data-surf2d says otherwise.
//
// Geometry: a cubic Bézier chain is converted into the control polygon whose
// curve (shading/curve_geometry.h: the subdivision curve the surfaces follow)
// stays within `tolerance` of the path: split at C0 joints (which become
// tagged corners, the only joints that make corner fans), fitted by least
// squares with control points added until the error bound holds. G1 and C2
// joints are not corners. The import is therefore exact up to the stated
// tolerance, and regions and surfaces follow the same fitted curve.
#include <string>

#include "shading/drawing.h"
#include "svg/document.h"

namespace surf2d::shading {

struct SvgImportOptions {
  /// Largest distance between the SVG path and the imported curve, in user
  /// units; 0: 1e-4 of the page diagonal.
  double tolerance = 0;
  /// Joints whose tangents turn by more than this many degrees are corners.
  double corner_degrees = 2;
  /// Use the §5.4 defaults where data-surf2d gives no extent / height.
  bool chapter5_defaults = true;
};

/// Converts a read SVG document. Warnings (unsupported paint, open shapes
/// with a fill, strokes, ...) are appended to `warnings`; errors (bad
/// data-surf2d JSON, crossing curves) throw InputError naming the element.
ShadingDrawing from_svg(const svg::Document& doc, const SvgImportOptions& options, Warnings& warnings);

/// read_svg() then from_svg(); the document's warnings come first.
ShadingDrawing read_svg_drawing(const std::filesystem::path& path, const SvgImportOptions& options,
                                Warnings& warnings);

}  // namespace surf2d::shading
