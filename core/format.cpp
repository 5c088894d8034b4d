#include "core/format.h"

#include <sstream>

namespace surf2d {

std::string format_number(double v, int digits) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

}  // namespace surf2d
