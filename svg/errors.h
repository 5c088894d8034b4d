#pragma once
// The one exception the value parsers of svg/ throw (path data, transforms,
// colours, lengths, style declarations). They do not know which file or
// element a value came from; the document reader (svg/document.h) catches it
// and throws a ParseError naming the file, the line, the element and the
// attribute, followed by this message.
#include <cstddef>
#include <string>

#include "core/errors.h"

namespace surf2d::svg {

/// s with control characters (echoed from a file) written as \xNN, as
/// ParseError writes them: a message never carries them to a terminal.
inline std::string printable(std::string s) {
  std::string out;
  out.reserve(s.size());
  static const char hex[] = "0123456789abcdef";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\n' && c != '\t') || u == 0x7f) {
      out.append("\\x").push_back(hex[u >> 4]);
      out.push_back(hex[u & 15]);
    } else {
      out.push_back(c);
    }
  }
  return out;
}

/// A malformed attribute value. `position()` is the character offset in the
/// value where reading failed (also part of what()).
class SyntaxError : public InputError {
 public:
  SyntaxError(const std::string& message, std::size_t position)
      : InputError(printable(message)), position_(position) {}
  std::size_t position() const { return position_; }

 private:
  std::size_t position_;
};

}  // namespace surf2d::svg
