// XML reading through pugixml, namespaces and line numbers; Element helpers.
#include <algorithm>
#include <pugixml.hpp>
#include <utility>
#include <vector>

#include "svg/detail/xml.h"

#include "core/errors.h"

namespace surf2d::svg {

const std::string* find_attribute(const std::vector<Attribute>& attributes, std::string_view name) {
  for (const auto& a : attributes)
    if (a.name == name) return &a.value;
  return nullptr;
}

std::string Element::id() const {
  const std::string* v = attribute("id");
  return v ? *v : std::string();
}

std::string Element::label() const {
  const std::string i = id();
  // (printable: a tag or an id may hold control characters)
  return printable(i.empty() ? "<" + tag + ">" : "<" + tag + " id=\"" + i + "\">");
}

std::vector<const Element*> Element::find_all(std::string_view t) const {
  std::vector<const Element*> out;
  std::vector<const Element*> stack{this};
  while (!stack.empty()) {
    const Element* e = stack.back();
    stack.pop_back();
    if (e->tag == t && e->svg) out.push_back(e);
    for (auto it = e->children.rbegin(); it != e->children.rend(); ++it) stack.push_back(&*it);
  }
  return out;
}

namespace detail {
namespace {

constexpr const char* kSvgNamespace = "http://www.w3.org/2000/svg";

struct Converter {
  const std::string& source;
  int max_depth;
  const char* base = nullptr;
  std::vector<std::size_t> newlines;  // offsets of '\n'
  // Namespace scopes: (prefix, uri); "" is the default namespace.
  std::vector<std::pair<std::string, std::string>> scope;

  int line_of(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    return static_cast<int>(std::upper_bound(newlines.begin(), newlines.end(), static_cast<std::size_t>(offset)) -
                            newlines.begin()) +
           1;
  }

  const std::string* uri_of(const std::string& prefix) const {
    for (auto it = scope.rbegin(); it != scope.rend(); ++it)
      if (it->first == prefix) return &it->second;
    return nullptr;
  }

  void convert(const pugi::xml_node& node, Element& out, int depth) {
    if (depth > max_depth)
      throw ParseError(source, line_of(node.offset_debug()),
                       "elements nested deeper than " + std::to_string(max_depth) + " levels; refused");
    const std::size_t mark = scope.size();
    for (const pugi::xml_attribute& a : node.attributes()) {
      const std::string name = a.name();
      if (name == "xmlns") scope.emplace_back("", a.value());
      else if (name.rfind("xmlns:", 0) == 0) scope.emplace_back(name.substr(6), a.value());
      out.attributes.push_back({name, a.value()});
    }
    const std::string qname = node.name();
    const auto colon = qname.find(':');
    const std::string prefix = colon == std::string::npos ? "" : qname.substr(0, colon);
    const std::string* uri = uri_of(prefix);
    if (colon == std::string::npos) {
      // No prefix: SVG unless a default namespace other than SVG is declared
      // (hand-written files often omit xmlns).
      out.svg = uri == nullptr || uri->empty() || *uri == kSvgNamespace;
      out.tag = qname;
    } else if (uri && *uri == kSvgNamespace) {
      out.svg = true;
      out.tag = qname.substr(colon + 1);
    } else {
      out.svg = false;
      out.tag = qname;
    }
    out.line = line_of(node.offset_debug());
    for (const pugi::xml_node& child : node.children()) {
      switch (child.type()) {
        case pugi::node_element: {
          out.children.emplace_back();
          convert(child, out.children.back(), depth + 1);
          break;
        }
        case pugi::node_pcdata:
        case pugi::node_cdata:
          out.text += child.value();
          break;
        default:
          break;
      }
    }
    scope.resize(mark);
  }
};

}  // namespace

Element parse_xml(std::string_view text, const std::string& source, int max_depth) {
  Converter conv{source, max_depth, nullptr, {}, {}};
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') conv.newlines.push_back(i);
  pugi::xml_document doc;
  // parse_default: CDATA, entity and character references, attribute
  // white-space normalisation, end-of-line normalisation. No DOCTYPE
  // processing: internal entity declarations are not expanded.
  const pugi::xml_parse_result r = doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_auto);
  if (!r) {
    const int line = conv.line_of(r.offset);
    std::size_t line_start = 0;
    if (line > 1) line_start = conv.newlines[line - 2] + 1;
    const long column = static_cast<long>(r.offset) - static_cast<long>(line_start) + 1;
    throw ParseError(source, line,
                     std::string("not well-formed XML: ") + r.description() + " (column " + std::to_string(column) +
                         ")");
  }
  const pugi::xml_node root = doc.document_element();
  if (!root) throw ParseError(source, 0, "no XML element in the file; is this an SVG document?");
  Element out;
  conv.convert(root, out, 0);
  return out;
}

}  // namespace detail
}  // namespace surf2d::svg
