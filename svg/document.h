#pragma once
// Reading SVG 1.1 / SVG 2 documents into shapes in user units.
//
// What is read: <path> (every command, svg/path.h), <rect> (rx/ry with SVG 2's
// auto rules), <circle>, <ellipse>, <line>, <polyline>, <polygon>; groups
// (<g>, <a>, <switch> — first child whose conditions hold —, nested <svg>
// viewports, <use> of elements, <symbol>s and <svg>s); `transform` on every
// element; the root's viewBox / width / height / preserveAspectRatio (the
// page); fill and stroke paints, widths, opacities, fill-rule, visibility,
// display and `color` from presentation attributes, `style` attributes and
// <style> sheets (svg/css.h), with CSS inheritance; every attribute of every
// shape as written (data-surf2d, data-surf2d-role, id, class, inkscape:label).
// Coordinates are the root's user units (the viewBox's); lengths with units
// use 96 px per inch.
//
// What is reported, never silently dropped (a warning naming the element and
// line, in Document::warnings): <text>, <image>, <foreignObject>, scripts,
// animation, unknown SVG elements, filter, clip-path, mask, markers,
// mix-blend-mode, a CSS `transform` property, nested-viewport clipping,
// paints referring to linear / radial gradients and patterns (replaced by the
// gradient's first stop colour, or the paint's fallback), dangling
// references. Group opacity is multiplied into the shapes (exact where a
// group's shapes do not overlap). Paints referring to SVG 2 <meshgradient>s
// are kept as Paint::Kind::Url with server "meshgradient" and no warning:
// the gradient elements are in Document::root for readers of mesh gradients
// (find_all("meshgradient"), with svg/path.h, transform.h and color.h).
// Elements of other namespaces (Inkscape's sodipodi:namedview, Illustrator's
// i:pgf) and non-rendering SVG elements (<defs> content, <title>, <desc>,
// <metadata>, paint servers) are skipped without a warning.
//
// Errors are strict: not well-formed XML, a root that is not <svg>,
// malformed path data, transforms, colours, lengths, numbers, style
// declarations, negative sizes, a viewBox without area, <use> cycles, or
// absurd sizes throw ParseError naming the file, the line, the element
// ("<path id="eye">") and the attribute, with what is expected.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/errors.h"
#include "core/types.h"
#include "svg/color.h"
#include "svg/css.h"
#include "svg/path.h"
#include "svg/transform.h"

namespace surf2d::svg {

struct Attribute {
  std::string name;   ///< as written: "d", "xlink:href", "inkscape:label", "data-surf2d"
  std::string value;  ///< entity references resolved
  friend bool operator==(const Attribute&, const Attribute&) = default;
};

/// The value of attribute `name` in `attributes`, or nullptr.
const std::string* find_attribute(const std::vector<Attribute>& attributes, std::string_view name);

/// An XML element as read, for what the reader does not interpret itself.
struct Element {
  /// The local name for SVG elements ("path", "meshgradient"); "prefix:name"
  /// for elements of other namespaces ("sodipodi:namedview").
  std::string tag;
  bool svg = true;  ///< in the SVG namespace (or in no namespace)
  int line = 0;     ///< 1-based line of its start tag
  std::vector<Attribute> attributes;
  std::vector<Element> children;
  std::string text;  ///< its character data (text and CDATA directly inside)

  const std::string* attribute(std::string_view name) const { return find_attribute(attributes, name); }
  std::string id() const;
  /// `<path id="eye">`, or `<path>` without an id.
  std::string label() const;
  /// Elements with this tag in the subtree (itself included), in document order.
  std::vector<const Element*> find_all(std::string_view tag) const;
};

enum class FillRule { NonZero, EvenOdd };

/// The computed style of a shape.
struct Style {
  Paint fill = Paint::flat({0, 0, 0});
  Paint stroke;                ///< none
  double fill_opacity = 1, stroke_opacity = 1;
  double opacity = 1;          ///< own opacity times every ancestor group's
  double stroke_width = 1;     ///< in the element's own user units
  FillRule fill_rule = FillRule::NonZero;
  bool visible = true;         ///< `visibility` is visible
  Color3 color{0, 0, 0};       ///< the `color` property (what currentColor resolved to)
  /// fill.alpha * fill_opacity * opacity (0 for no fill).
  double fill_alpha() const;
  double stroke_alpha() const;
};

enum class ShapeKind { Path, Rect, Circle, Ellipse, Line, Polyline, Polygon };
std::string to_string(ShapeKind k);  ///< the element name

struct Shape {
  ShapeKind kind = ShapeKind::Path;
  std::string id;
  int line = 0;
  std::vector<Attribute> attributes;  ///< every attribute of the element, as written
  /// The geometry in document user units (the element's CTM applied).
  Path path;
  /// The element's user space -> document user units.
  Transform transform;
  Style style;
  int group = -1;     ///< innermost enclosing group (Document::groups), -1 at the top
  int use_line = 0;   ///< > 0: drawn through the <use> at that line (the element lives elsewhere)

  const std::string* attribute(std::string_view name) const { return find_attribute(attributes, name); }
  /// `<path id="eye"> (line 12)`.
  std::string label() const;
  /// Stroke width in document units (sqrt |det| of the CTM times the width).
  double document_stroke_width() const { return style.stroke_width * transform.mean_scale(); }
};

struct Group {
  std::string tag;    ///< "g", "a", "svg", "use", "switch", "symbol"
  std::string id;
  std::string label;  ///< inkscape:label, if any
  int line = 0;
  int parent = -1;
  bool layer = false;  ///< Inkscape layer (inkscape:groupmode="layer")
  std::vector<Attribute> attributes;
  Transform transform;  ///< its content's user space -> document user units
  double opacity = 1;   ///< its own opacity
  /// Its mix-blend-mode ("normal" unless set): consumers that composite
  /// groups (Inkscape layers' blend modes) read it; the reader warns about
  /// mix-blend-mode only on shapes.
  std::string mix_blend_mode = "normal";
};

struct ReadOptions {
  PathOptions path;                   ///< arc subdivision (svg/path.h)
  std::size_t max_shapes = 1000000;   ///< after expanding <use>; more is refused
  int max_depth = 256;                ///< element nesting (and <use> chains) refused beyond this
  std::size_t max_bytes = std::size_t(1) << 30;  ///< larger files are refused
};

struct Document {
  std::string source;  ///< file name (or the name given), for messages
  /// The page rectangle in user units: the root viewBox, else (0, 0, width,
  /// height) in px, else the shapes' bounding box (with a warning).
  Box2 page;
  /// Viewport size in CSS px (96 per inch): the root's width / height
  /// (missing ones from the viewBox's size and aspect).
  double width = 0, height = 0;
  /// User units -> viewport px (viewBox and preserveAspectRatio).
  Transform user_to_viewport;
  std::vector<Shape> shapes;  ///< in paint order
  std::vector<Group> groups;
  Element root;               ///< the whole document
  StyleSheet style_sheet;     ///< rules of every <style> element
  Warnings warnings;

  /// The element with this id (the first one if repeated), or nullptr.
  const Element* find(std::string_view id) const;
  /// Elements with this tag anywhere in the document ("meshgradient").
  std::vector<const Element*> find_all(std::string_view tag) const { return root.find_all(tag); }
  /// The target of the element's href / xlink:href ("#id"), or nullptr.
  const Element* href_target(const Element& e) const;
  /// The cascaded value of a property for an element (presentation attribute
  /// < style sheet < style attribute, !important honoured), without
  /// inheritance; nullopt when nothing sets it. Throws ParseError for a
  /// malformed style attribute. For <stop>s of mesh gradients: stop-color,
  /// stop-opacity.
  std::optional<std::string> declared(const Element& e, std::string_view property) const;
  /// A ParseError at the element: "SOURCE:LINE: <tag id="x">: MESSAGE".
  ParseError error(const Element& e, const std::string& message) const;
};

/// Reads an SVG file. IoError when it cannot be read; ParseError (see
/// above) for bad content.
Document read_svg(const std::filesystem::path& path, const ReadOptions& options = {});
/// The same from text; `source` names it in messages.
Document parse_svg(std::string_view text, const std::string& source = "svg", const ReadOptions& options = {});

}  // namespace surf2d::svg
