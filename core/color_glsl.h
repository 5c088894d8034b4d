#pragma once
// The colour conversions of core/color.h as GLSL source, printed from
// core/color_constants.h at run time (so a shader never retypes a constant).
// The text defines, for #version 330 shaders:
//   float srgb_encode(float linear)   clamp to [0,1], then the sRGB transfer;
//   vec3  lab_to_linear(vec3 lab)     CIELAB -> linear sRGB (D65, as core);
//   vec3  working_to_srgb(vec3 c, int space)   space: 0 lab, 1 srgb, 2 linear
//                                     (ColorSpace's order), clamped to [0,1].
// Constants are printed with 9 significant digits, which round-trips the
// float a shader would have received as a uniform.
#include <string>
#include <string_view>

namespace surf2d {

/// The GLSL functions above (no #version line).
std::string color_glsl();

/// `shader` with color_glsl() inserted after its first line (the #version
/// directive, which must come first in GLSL).
std::string with_color_glsl(std::string_view shader);

}  // namespace surf2d
