#pragma once
// SVG/CSS lengths: a number with an optional unit. Absolute units use CSS's
// 96 px per inch; em and ex are taken as 16 px and 8 px (the reader has no
// fonts); percentages are resolved against a reference length the caller
// gives (viewport width, height, or their normalised diagonal).
#include <optional>
#include <string>
#include <string_view>

namespace surf2d::svg {

struct Length {
  enum class Unit { None, Px, In, Cm, Mm, Q, Pt, Pc, Em, Ex, Percent };
  double value = 0;
  Unit unit = Unit::None;

  /// In user units (px), percentages relative to `percent_of`.
  double to_user(double percent_of = 0) const;
  bool is_percent() const { return unit == Unit::Percent; }
};

/// Parses "12", "12.5px", "3mm", "50%", ... (units case-insensitive,
/// surrounding blanks allowed). nullopt for anything else ("12 px", "abc",
/// non-finite numbers).
std::optional<Length> parse_length(std::string_view text);

/// The unit's name as written ("", "px", "mm", "%").
std::string unit_name(Length::Unit u);

}  // namespace surf2d::svg
