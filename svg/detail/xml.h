#pragma once
// Internal: XML text -> Element tree (pugixml stays in xml.cpp).
#include <string>
#include <string_view>

#include "svg/document.h"

namespace surf2d::svg::detail {

/// Parses `text` into its document element. Throws ParseError naming
/// `source` and the line for XML that is not well-formed, nesting deeper
/// than `max_depth`, or a document without elements.
Element parse_xml(std::string_view text, const std::string& source, int max_depth);

}  // namespace surf2d::svg::detail
