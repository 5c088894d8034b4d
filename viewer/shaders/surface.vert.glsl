#version 330 core
// The refined surface: mesh position (relative to the origin) -> clip space; working-space colour through.
// (u_view: x0, y0, x1, y1 relative to the origin.)
#include "view.glsl"
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec3 a_col;
out vec3 v_col;
void main() {
  gl_Position = view_to_clip(a_pos);
  v_col = a_col;
}
