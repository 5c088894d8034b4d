#pragma once
// Colour spaces. Files carry sRGB-encoded colours in [0,1]; interpolation runs
// in a working space chosen per mesh: CIELAB (D65, the dissertation's default),
// sRGB-encoded (interpolating the stored numbers directly) or linear sRGB.
#include <optional>
#include <string>
#include <string_view>

#include "core/types.h"

namespace surf2d {

enum class ColorSpace { Lab, SRGB, Linear };

/// "lab", "srgb", "linear".
std::string to_string(ColorSpace s);
/// Parses "lab" | "srgb" | "linear" (case-insensitive); nullopt otherwise.
std::optional<ColorSpace> parse_color_space(std::string_view s);

/// sRGB transfer function per channel (IEC 61966-2-1), double precision.
double srgb_to_linear(double c);
double linear_to_srgb(double c);

/// CIELAB (D65 white, L in [0,100]) <-> linear sRGB, in double precision.
std::array<double, 3> linear_to_lab(const std::array<double, 3>& rgb);
std::array<double, 3> lab_to_linear(const std::array<double, 3>& lab);

/// sRGB-encoded colour -> working space, and back. Round trip is exact to
/// ~1e-12 for in-gamut colours. The inverse does not clamp.
std::array<double, 3> srgb_to_working(const Color3& srgb, ColorSpace space);
std::array<double, 3> working_to_srgb(const std::array<double, 3>& c, ColorSpace space);

/// "#rrggbb" (or "#rgb") -> sRGB in [0,1]; nullopt when malformed.
std::optional<Color3> parse_hex_color(std::string_view s);
/// sRGB in [0,1] -> "#rrggbb" (rounded, clamped).
std::string to_hex_color(const Color3& c);

}  // namespace surf2d
