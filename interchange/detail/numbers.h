#pragma once
// The readers' strict number syntax (halfedge/detail/text_scan.h) in the
// form the dialect parsers use: true and the value, or false.
#include <string_view>

#include "halfedge/detail/text_scan.h"

namespace surf2d::detail {

inline bool to_double(std::string_view t, double& v) {
  const auto d = parse_double(t);
  if (d) v = *d;
  return d.has_value();
}

inline bool to_int(std::string_view t, long long& v) {
  const auto i = parse_integer(t);
  if (i) v = *i;
  return i.has_value();
}

}  // namespace surf2d::detail
