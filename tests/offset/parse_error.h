#pragma once
// Shared by the offset tests: the InputError message of parsing a drawing.
#include <gtest/gtest.h>

#include <string>

#include "core/errors.h"
#include "offset/drawing.h"

namespace surf2d::offset::test {

/// The InputError message of parse_drawing(text, "d.json"); adds a test
/// failure (and returns "") when it parses or throws another type.
inline std::string input_error(const std::string& text) {
  try {
    parse_drawing(text, "d.json");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << text.substr(0, 200);
  return "";
}

}  // namespace surf2d::offset::test
