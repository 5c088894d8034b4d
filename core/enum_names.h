#pragma once
// Names of enum values for to_string() / parse_*(): one table per enum,
// canonical name first for each value (later entries are accepted aliases).
#include <algorithm>
#include <cctype>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace surf2d {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

/// ASCII lower case of s.
inline std::string ascii_lower(std::string_view s) {
  std::string t(s);
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return t;
}

/// The first name listed for v (the table's first name if v is not listed). O(N).
template <class E, std::size_t N>
std::string_view enum_name(const EnumName<E> (&table)[N], E v) {
  for (const auto& e : table)
    if (e.value == v) return e.name;
  return table[0].name;
}

/// The value named s (ASCII case-insensitive when ignore_case); nullopt when none is. O(N).
template <class E, std::size_t N>
std::optional<E> parse_enum_name(const EnumName<E> (&table)[N], std::string_view s, bool ignore_case) {
  const std::string t = ignore_case ? ascii_lower(s) : std::string(s);
  for (const auto& e : table)
    if (e.name == t) return e.value;
  return std::nullopt;
}

}  // namespace surf2d
