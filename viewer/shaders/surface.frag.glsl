#version 330 core
// The surface colour: working space (Lab, sRGB or linear) -> sRGB per
// fragment, as the CPU rasteriser does. working_to_srgb() and its constants
// are inserted after the #version line when the program is linked
// (with_color_glsl() of core/color_glsl.h): they are not retyped here.
in vec3 v_col;
uniform int u_space;      // 0 lab, 1 srgb, 2 linear (ColorSpace)
out vec4 o_col;
void main() { o_col = vec4(working_to_srgb(v_col, u_space), 1.0); }
