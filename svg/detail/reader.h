#pragma once
// Internal: the state of one document read, shared by document.cpp (the
// tree walk and geometry) and style.cpp (cascade and computed styles).
#include <map>
#include <string>
#include <vector>

#include "svg/document.h"

namespace surf2d::svg::detail {

/// The inherited part of the computed style, passed down the tree.
struct Inherited {
  Paint fill = Paint::flat({0, 0, 0});
  Paint stroke;
  double fill_opacity = 1, stroke_opacity = 1, stroke_width = 1;
  FillRule fill_rule = FillRule::NonZero;
  bool visible = true;
  Color3 color{0, 0, 0};
};

/// The computed style of one element.
struct Computed {
  Inherited inherited;
  double opacity = 1;  ///< own (not inherited)
  bool display = true;
};

/// The cascaded declarations of `e` (property -> value): presentation
/// attributes < sheet < style attribute, !important last. Throws ParseError
/// for a malformed style attribute.
std::map<std::string, std::string> cascade(const Document& doc, const Element& e);
/// Throws ParseError "SOURCE:LINE: <tag id=..> ATTRIBUTE: MESSAGE".
[[noreturn]] void fail(const Document& doc, const Element& e, const std::string& attribute, const std::string& message);

struct Reader {
  Document& doc;
  const ReadOptions& options;
  std::map<std::string, const Element*, std::less<>> ids;
  /// The nearest viewport's size in user units (percentages of lengths) and
  /// its normalised diagonal sqrt((w^2 + h^2) / 2).
  double viewport_width = 100, viewport_height = 100, viewport_diagonal = 100;

  [[noreturn]] void fail(const Element& e, const std::string& attribute, const std::string& message) const;
  void warn(const Element& e, const std::string& message, int use_line = 0);

  std::map<std::string, std::string> cascade(const Element& e) const { return detail::cascade(doc, e); }
  /// Computes the style of `e` under `parent`; warns about unsupported
  /// properties; throws ParseError for malformed values.
  Computed compute(const Element& e, const Inherited& parent, int use_line);
  /// Resolves Url paints (gradients -> first stop with a warning, mesh
  /// gradients kept) and currentColor.
  void resolve_paint(Paint& p, const Element& e, const char* property, const Color3& color, int use_line);
};

/// Fills doc.page, sizes, shapes, groups, style_sheet and warnings from
/// doc.root.
void read_document(Document& doc, const ReadOptions& options);

}  // namespace surf2d::svg::detail
