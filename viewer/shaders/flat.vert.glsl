#version 330 core
// Overlay lines and triangles: position -> clip space, RGBA through.
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_col;
uniform vec4 u_view;
out vec4 v_col;
void main() {
  vec2 t = (a_pos - u_view.xy) / (u_view.zw - u_view.xy);
  gl_Position = vec4(2.0 * t.x - 1.0, 1.0 - 2.0 * t.y, 0.0, 1.0);
  v_col = a_col;
}
