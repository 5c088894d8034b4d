#version 330 core
// Overlay lines and triangles: position -> clip space, RGBA through.
#include "view.glsl"
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_col;
out vec4 v_col;
void main() {
  gl_Position = view_to_clip(a_pos);
  v_col = a_col;
}
