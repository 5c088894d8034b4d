#pragma once
// CSS colours and SVG paints. Colours are sRGB-encoded in [0,1] (what SVG
// means by a colour; core/color.h converts to linear sRGB and CIELAB).
#include <optional>
#include <string>
#include <string_view>

#include "core/types.h"

namespace surf2d::svg {

struct Rgba {
  Color3 rgb{0, 0, 0};  ///< sRGB-encoded, [0,1]
  float alpha = 1;      ///< [0,1]
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

/// Parses a CSS colour (case-insensitive, surrounding blanks allowed):
/// #rgb, #rgba, #rrggbb, #rrggbbaa; rgb()/rgba() with numbers (0-255) or
/// percentages, comma or space separated, alpha as a number or percentage
/// (after a comma or '/'); hsl()/hsla() (hue in degrees, or with deg, rad,
/// grad, turn); the 148 named colours of CSS Color 4; "transparent". Channel
/// values out of range are clamped, as CSS does. An SVG 1.1 ICC suffix
/// ("#f00 icc-color(...)") is ignored. nullopt for anything else (including
/// "none", "currentColor" and url(), which are paints, not colours).
std::optional<Rgba> parse_color(std::string_view text);

/// The named colour (case-insensitive), without alpha. nullopt if unknown.
std::optional<Color3> named_color(std::string_view name);
/// Number of named colours known (148).
int named_color_count();

/// A fill or stroke paint.
struct Paint {
  enum class Kind {
    None,          ///< "none"
    Color,         ///< a flat colour (`color`, `alpha`)
    CurrentColor,  ///< "currentColor" (the reader resolves it to Color)
    Url,           ///< "url(#id)" — a paint server (gradient, pattern, mesh gradient)
  };
  Kind kind = Kind::None;
  Color3 color{0, 0, 0};
  float alpha = 1;       ///< the colour's own alpha (rgba(), #rrggbbaa)
  std::string url;       ///< Url: the referenced id without '#'
  /// Url: the fallback after the url ("url(#g) red" or "url(#g) none");
  /// nullopt when none was given.
  std::optional<Rgba> fallback;
  bool fallback_none = false;  ///< the fallback was "none"
  /// Url, after document reading: the tag of the referenced element
  /// ("meshgradient"); empty from parse_paint().
  std::string server;

  static Paint none() { return {}; }
  static Paint flat(Color3 c, float a = 1) {
    Paint p;
    p.kind = Kind::Color;
    p.color = c;
    p.alpha = a;
    return p;
  }
  friend bool operator==(const Paint&, const Paint&) = default;
};

/// Parses a paint: "none", "currentColor", a colour (parse_color) or
/// "url(#id)" / "url('#id')" with an optional fallback colour or "none".
/// nullopt for anything else.
std::optional<Paint> parse_paint(std::string_view text);

}  // namespace surf2d::svg
