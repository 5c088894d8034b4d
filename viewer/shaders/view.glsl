// Included by the vertex shaders that draw in mesh coordinates (a line
// `#include "view.glsl"`, replaced by embed_shaders.cmake): the view
// rectangle u_view (x0, y0, x1, y1; y down) and a point of it in clip space.
uniform vec4 u_view;
vec4 view_to_clip(vec2 p) {
  vec2 t = (p - u_view.xy) / (u_view.zw - u_view.xy);
  return vec4(2.0 * t.x - 1.0, 1.0 - 2.0 * t.y, 0.0, 1.0);
}
