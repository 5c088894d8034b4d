#version 330 core
// Overlay markers: position -> clip space, size in pixels, RGBA through.
#include "view.glsl"
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_col;
layout(location = 2) in float a_size;
out vec4 v_col;
void main() {
  gl_Position = view_to_clip(a_pos);
  gl_PointSize = a_size;
  v_col = a_col;
}
