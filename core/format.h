#pragma once
// Numbers in messages and text files, formatted one way: the shortest of
// fixed and scientific notation with `digits` significant digits (what an
// std::ostream with precision(digits) writes). 17 digits round-trip a double.
#include <string>

namespace surf2d {

std::string format_number(double v, int digits = 6);

}  // namespace surf2d
