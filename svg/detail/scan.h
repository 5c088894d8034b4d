#pragma once
// Internal: a scanner over an attribute value for the SVG micro-syntaxes
// (numbers, comma-whitespace separators, flags). Numbers follow the SVG/CSS
// grammar ([+-]? (digits ('.' digits?)? | '.' digits) ([eE][+-]? digits)?),
// so "1.5.5" is 1.5 then .5 and "-1-2" is -1 then -2; they are parsed
// locale-independently with std::from_chars and must be finite.
#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "svg/errors.h"

namespace surf2d::svg::detail {

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f'; }
inline bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// The value shortened for messages (at most ~40 characters), to be shown
/// in single quotes: control characters, \\ and ' written as \\xNN.
inline std::string excerpt(std::string_view s, std::size_t at) {
  const std::size_t from = at > 12 ? at - 12 : 0;
  std::string out = from > 0 ? "..." : "";
  static const char* hex = "0123456789abcdef";
  for (const char ch : s.substr(from, 40)) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f || ch == '\\' || ch == '\'') {  // \xNN: control characters never raw, and the
                                                         // quoted excerpt ends where it seems to
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  if (from + 40 < s.size()) out += "...";
  return out;
}

struct Scanner {
  std::string_view s;
  std::size_t i = 0;

  void skip_space() {
    while (i < s.size() && is_space(s[i])) ++i;
  }
  /// Skips white space, at most one comma, and white space.
  void skip_separator() {
    skip_space();
    if (i < s.size() && s[i] == ',') {
      ++i;
      skip_space();
    }
  }
  bool at_end() {
    skip_space();
    return i >= s.size();
  }
  char peek() const { return i < s.size() ? s[i] : '\0'; }

  /// Length of the number starting at `at` (0 if none).
  std::size_t number_length(std::size_t at) const {
    std::size_t j = at;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    std::size_t digits = 0;
    while (j < s.size() && is_digit(s[j])) ++j, ++digits;
    if (j < s.size() && s[j] == '.') {
      std::size_t k = j + 1, frac = 0;
      while (k < s.size() && is_digit(s[k])) ++k, ++frac;
      if (digits + frac == 0) return 0;
      j = k;
    } else if (digits == 0) {
      return 0;
    }
    if (j < s.size() && (s[j] == 'e' || s[j] == 'E')) {
      std::size_t k = j + 1;
      if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
      if (k < s.size() && is_digit(s[k])) {
        while (k < s.size() && is_digit(s[k])) ++k;
        j = k;
      }
    }
    return j - at;
  }

  /// A number at the current position (after white space), or nullopt
  /// without consuming anything. Throws SyntaxError for a number that does not
  /// fit a double (e.g. 1e999).
  std::optional<double> number() {
    skip_space();
    const std::size_t n = number_length(i);
    if (n == 0) return std::nullopt;
    std::size_t from = i;
    if (s[from] == '+') ++from;
    double v = 0;
    const auto r = std::from_chars(s.data() + from, s.data() + i + n, v);
    if (r.ec != std::errc() || !std::isfinite(v))
      throw SyntaxError("number " + quoted_text(std::string(s.substr(i, n))) + " at character " + std::to_string(i + 1) +
                            " is out of range",
                        i);
    i += n;
    return v;
  }

  /// A number that must be there; `what` describes it for the message.
  double expect_number(const std::string& what) {
    if (auto v = number()) return *v;
    throw SyntaxError("expected " + what + " at character " + std::to_string(i + 1) + " in '" + excerpt(s, i) + "'",
                      i);
  }

  /// An arc flag: the single character '0' or '1' (no separator needed after it).
  bool expect_flag(const std::string& what) {
    skip_space();
    if (i < s.size() && (s[i] == '0' || s[i] == '1')) return s[i++] == '1';
    throw SyntaxError("expected " + what + " (0 or 1) at character " + std::to_string(i + 1) + " in '" +
                          excerpt(s, i) + "'",
                      i);
  }
};

/// ASCII lower case.
inline std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

/// White space trimmed from both ends.
inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

}  // namespace surf2d::svg::detail
