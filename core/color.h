#pragma once
// Colour spaces, in double precision. Files carry sRGB-encoded colours in
// [0,1]; interpolation runs in a working space chosen per mesh: CIELAB (D65,
// the dissertation's default), sRGB-encoded (interpolating the stored numbers
// directly) or linear sRGB. CIE XYZ and xyY (chromaticity and luminance Y,
// which chapter 7's Cornsweet profiles modulate) are reached through linear
// sRGB. The defining constants are in core/color_constants.h; the float path
// of the rasteriser is core/srgb_encoder.h and the viewer's shader code is
// core/color_glsl.h, both built from the same constants. Every function here
// is O(1) and does not clamp unless it says so.
#include <array>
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

using Color3d = std::array<double, 3>;

/// sRGB transfer function per channel (IEC 61966-2-1).
double srgb_to_linear(double c);
double linear_to_srgb(double c);

/// Linear sRGB <-> CIE XYZ (D65; Y is the relative luminance, white has Y = 1).
Color3d linear_to_xyz(const Color3d& rgb);
Color3d xyz_to_linear(const Color3d& xyz);
/// Relative luminance Y of a linear sRGB colour (linear_to_xyz(rgb)[1]).
double luminance(const Color3d& rgb);

/// CIELAB's companding function: f(t) = t^(1/3) above (6/29)^3, else
/// t / (3 (6/29)^2) + 4/29 (L* = 116 f(Y / Yn) - 16).
double lab_f(double t);

/// CIE XYZ <-> CIELAB (white = XYZ of linear (1, 1, 1); L in [0,100]).
Color3d xyz_to_lab(const Color3d& xyz);
Color3d lab_to_xyz(const Color3d& lab);
/// CIELAB <-> linear sRGB (through XYZ).
Color3d linear_to_lab(const Color3d& rgb);
Color3d lab_to_linear(const Color3d& lab);

/// CIE XYZ <-> xyY: chromaticity x = X / (X+Y+Z), y = Y / (X+Y+Z) and
/// luminance Y. Black (X+Y+Z = 0) gets the white point's chromaticity; xyY
/// with y = 0 maps to black.
Color3d xyz_to_xyy(const Color3d& xyz);
Color3d xyy_to_xyz(const Color3d& xyy);

/// sRGB-encoded colour -> working space, and back. Round trip is exact to
/// ~1e-12 for in-gamut colours. The inverse does not clamp.
Color3d srgb_to_working(const Color3& srgb, ColorSpace space);
Color3d working_to_srgb(const Color3d& c, ColorSpace space);

/// "#rrggbb" (or "#rgb") -> sRGB in [0,1]; nullopt when malformed.
std::optional<Color3> parse_hex_color(std::string_view s);
/// sRGB in [0,1] -> "#rrggbb" (rounded, clamped).
std::string to_hex_color(const Color3& c);

}  // namespace surf2d
