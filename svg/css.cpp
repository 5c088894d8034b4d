#include "svg/css.h"

#include <algorithm>

#include "svg/detail/scan.h"
#include "svg/errors.h"

namespace surf2d::svg {
namespace {

/// Splits at `sep` outside parentheses and quotes.
std::vector<std::pair<std::size_t, std::string_view>> split_top(std::string_view s, char sep) {
  std::vector<std::pair<std::size_t, std::string_view>> out;
  int depth = 0;
  char quote = 0;
  std::size_t from = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '(') {
      ++depth;
    } else if (c == ')') {
      depth = std::max(0, depth - 1);
    } else if (c == sep && depth == 0) {
      out.emplace_back(from, s.substr(from, i - from));
      from = i + 1;
    }
  }
  out.emplace_back(from, s.substr(from));
  return out;
}

bool ident_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' ||
         static_cast<unsigned char>(c) >= 0x80;
}

/// A compound selector, or false when it uses anything unsupported.
bool parse_selector(std::string_view text, Selector& sel) {
  const std::string_view t = detail::trim(text);
  if (t.empty()) return false;
  std::size_t i = 0;
  if (t[0] == '*') {
    sel.tag = "*";
    i = 1;
  } else {
    while (i < t.size() && ident_char(t[i])) ++i;
    sel.tag = std::string(t.substr(0, i));
  }
  while (i < t.size()) {
    const char kind = t[i];
    if (kind != '#' && kind != '.') return false;
    const std::size_t from = ++i;
    while (i < t.size() && ident_char(t[i])) ++i;
    if (i == from) return false;
    const std::string name(t.substr(from, i - from));
    if (kind == '#') {
      if (!sel.id.empty()) return false;
      sel.id = name;
    } else {
      sel.classes.push_back(name);
    }
  }
  return true;
}

bool has_class(std::string_view list, std::string_view cls) {
  std::size_t i = 0;
  while (i < list.size()) {
    while (i < list.size() && detail::is_space(list[i])) ++i;
    const std::size_t from = i;
    while (i < list.size() && !detail::is_space(list[i])) ++i;
    if (i > from && list.substr(from, i - from) == cls) return true;
  }
  return false;
}

}  // namespace

std::vector<Declaration> parse_declarations(std::string_view text) {
  std::vector<Declaration> out;
  for (const auto& [at, part] : split_top(text, ';')) {
    const std::string_view item = detail::trim(part);
    if (item.empty()) continue;
    const auto colon = item.find(':');
    if (colon == std::string_view::npos)
      throw SyntaxError(quoted_text(std::string(item)) + " (at character " + std::to_string(at + 1) +
                            ") is not a declaration 'property: value'",
                        at);
    Declaration d;
    d.property = detail::lower(detail::trim(item.substr(0, colon)));
    std::string_view value = detail::trim(item.substr(colon + 1));
    const auto bang = value.rfind('!');
    if (bang != std::string_view::npos && detail::lower(detail::trim(value.substr(bang + 1))) == "important") {
      d.important = true;
      value = detail::trim(value.substr(0, bang));
    }
    d.value = std::string(value);
    if (d.property.empty() || d.value.empty())
      throw SyntaxError(quoted_text(std::string(item)) + " (at character " + std::to_string(at + 1) +
                            ") has an empty " + (d.property.empty() ? "property name" : "value"),
                        at);
    out.push_back(std::move(d));
  }
  return out;
}

int Selector::specificity() const {
  return (id.empty() ? 0 : 10000) + static_cast<int>(classes.size()) * 100 + (tag.empty() || tag == "*" ? 0 : 1);
}

bool Selector::matches(std::string_view t, std::string_view i, std::string_view class_attribute) const {
  if (!tag.empty() && tag != "*" && tag != t) return false;
  if (!id.empty() && id != i) return false;
  for (const auto& c : classes)
    if (!has_class(class_attribute, c)) return false;
  return true;
}

void StyleSheet::add(std::string_view css_in, const std::string& where, Warnings& warnings) {
  // Remove comments and the HTML comment tokens CSS tolerates.
  std::string css;
  css.reserve(css_in.size());
  for (std::size_t i = 0; i < css_in.size();) {
    if (css_in.compare(i, 2, "/*") == 0) {
      const auto end = css_in.find("*/", i + 2);
      if (end == std::string_view::npos) throw SyntaxError("unterminated comment '/*' in the style sheet", i);
      css.push_back(' ');
      i = end + 2;
    } else if (css_in.compare(i, 4, "<!--") == 0) {
      i += 4;
    } else if (css_in.compare(i, 3, "-->") == 0) {
      i += 3;
    } else {
      css.push_back(css_in[i++]);
    }
  }
  std::size_t i = 0;
  const std::size_t n = css.size();
  auto skip_block = [&](std::size_t open) {  // returns the index after the matching '}'
    int depth = 0;
    for (std::size_t k = open; k < n; ++k) {
      if (css[k] == '{') ++depth;
      else if (css[k] == '}' && --depth == 0) return k + 1;
    }
    throw SyntaxError("unterminated '{' block in the style sheet", open);
  };
  while (i < n) {
    while (i < n && detail::is_space(css[i])) ++i;
    if (i >= n) break;
    if (css[i] == '@') {
      std::size_t k = i;
      while (k < n && css[k] != ';' && css[k] != '{') ++k;
      const std::string name(detail::trim(std::string_view(css).substr(i, std::min(k, i + 40) - i)));
      warnings.push_back(printable(where + ": CSS at-rule " + quoted_text(name) + " is not supported; its rules are ignored"));
      i = k < n && css[k] == '{' ? skip_block(k) : k + 1;
      continue;
    }
    const auto open = css.find('{', i);
    if (open == std::string::npos)
      throw SyntaxError("style sheet text '" + detail::excerpt(css, i) + "' is not followed by a '{' block", i);
    const auto close = css.find('}', open);
    if (close == std::string::npos) throw SyntaxError("unterminated '{' block in the style sheet", open);
    const std::string_view selectors = std::string_view(css).substr(i, open - i);
    const std::string_view body = std::string_view(css).substr(open + 1, close - open - 1);
    std::vector<Declaration> decls = parse_declarations(body);
    for (const auto& [at, text] : split_top(selectors, ',')) {
      Selector sel;
      if (!parse_selector(text, sel)) {
        warnings.push_back(printable(where + ": CSS selector '" + std::string(detail::trim(text)) +
                           "' is not supported (only tag, #id, .class and their compounds); its rule is ignored"));
        continue;
      }
      rules_.push_back(Rule{sel, decls, static_cast<int>(rules_.size())});
    }
    i = close + 1;
  }
}

std::vector<const Declaration*> StyleSheet::match(std::string_view tag, std::string_view id,
                                                  std::string_view class_attribute, bool important) const {
  std::vector<const Rule*> hits;
  for (const Rule& r : rules_)
    if (r.selector.matches(tag, id, class_attribute)) hits.push_back(&r);
  std::stable_sort(hits.begin(), hits.end(), [](const Rule* a, const Rule* b) {
    const int sa = a->selector.specificity(), sb = b->selector.specificity();
    return sa != sb ? sa < sb : a->order < b->order;
  });
  std::vector<const Declaration*> out;
  for (const Rule* r : hits)
    for (const Declaration& d : r->declarations)
      if (d.important == important) out.push_back(&d);
  return out;
}

}  // namespace surf2d::svg
