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

// printable() and quoted_text() (core/errors.h) write what a value echoes.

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
