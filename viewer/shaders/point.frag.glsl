#version 330 core
// Overlay markers: round, with a dark outline so that they stay visible on any colour.
in vec4 v_col;
out vec4 o_col;
void main() {
  vec2 d = gl_PointCoord * 2.0 - 1.0;
  float r = dot(d, d);
  if (r > 1.0) discard;
  // a dark outline so markers stay visible on any colour
  o_col = r > 0.55 ? vec4(0.05, 0.05, 0.05, v_col.a) : v_col;
}
