#version 330 core
// The Cornsweet mode's photograph: a quad over the photo's pixel rectangle
// [0, W] x [0, H], mapped through the view (x0, y0, x1, y1; y down).
uniform vec4 u_view;
uniform vec2 u_size;
out vec2 v_uv;
void main() {
  vec2 corner = vec2(gl_VertexID == 1 || gl_VertexID == 2 || gl_VertexID == 4 ? 1.0 : 0.0,
                     gl_VertexID == 2 || gl_VertexID == 4 || gl_VertexID == 5 ? 1.0 : 0.0);
  vec2 p = corner * u_size;
  vec2 ndc = vec2((p.x - u_view.x) / (u_view.z - u_view.x) * 2.0 - 1.0,
                  1.0 - (p.y - u_view.y) / (u_view.w - u_view.y) * 2.0);
  v_uv = corner;
  gl_Position = vec4(ndc, 0.0, 1.0);
}
