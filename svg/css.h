#pragma once
// The CSS that SVG files carry: `style` attributes (declaration lists) and
// `<style>` sheets with simple selectors, as Illustrator ("<style>.st0{fill:
// #F00}</style>" with class="st0") and Inkscape write them.
//
// Supported selectors: `*`, `tag`, `#id`, `.class` and compounds of them
// (`path.a.b#c`), in comma-separated lists. Rules with combinators
// (descendant, `>`, `+`, `~`), attribute selectors or pseudo-classes, and
// at-rules (@media, @import, @font-face, ...), are skipped with a warning.
// Cascade: presentation attributes < sheet rules (by specificity, then
// order) < the `style` attribute; `!important` declarations beat normal ones
// (sheet rules by specificity, then the style attribute).
#include <string>
#include <string_view>
#include <vector>

#include "core/errors.h"

namespace surf2d::svg {

struct Declaration {
  std::string property;  ///< lower case
  std::string value;     ///< trimmed, without "!important"
  bool important = false;
  friend bool operator==(const Declaration&, const Declaration&) = default;
};

/// Parses a declaration list ("fill:red; stroke : #00f ;"). Empty entries
/// are allowed. Throws SyntaxError for an entry without ':' or with an empty
/// property name or value.
std::vector<Declaration> parse_declarations(std::string_view text);

struct Selector {
  std::string tag;  ///< empty or "*": any element
  std::string id;
  std::vector<std::string> classes;
  /// CSS specificity packed as ids * 10000 + classes * 100 + tags.
  int specificity() const;
  bool matches(std::string_view tag, std::string_view id, std::string_view class_attribute) const;
};

struct Rule {
  Selector selector;
  std::vector<Declaration> declarations;
  int order = 0;  ///< position in the sheet(s)
};

class StyleSheet {
 public:
  /// Appends the rules of `css`. Unsupported selectors and at-rules are
  /// skipped with a warning (prefixed by `where`, e.g. "d.svg:4: <style>");
  /// malformed text (an unterminated block or comment, a declaration without
  /// ':') throws SyntaxError.
  void add(std::string_view css, const std::string& where, Warnings& warnings);
  bool empty() const { return rules_.empty(); }
  const std::vector<Rule>& rules() const { return rules_; }
  /// The declarations of every rule matching the element, in cascade order
  /// for normal declarations (lowest priority first). `important` selects the
  /// !important ones instead.
  std::vector<const Declaration*> match(std::string_view tag, std::string_view id, std::string_view class_attribute,
                                        bool important) const;

 private:
  std::vector<Rule> rules_;
};

}  // namespace surf2d::svg
