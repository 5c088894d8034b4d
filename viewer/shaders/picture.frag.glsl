#version 330 core
// The shading mode's picture, 1:1 with the framebuffer (texel row 0 is the
// top row of the picture; GL's row 0 is the bottom). Straight alpha (blended).
uniform sampler2D u_picture;
uniform int u_height;
out vec4 o_col;
void main() {
  ivec2 t = ivec2(int(gl_FragCoord.x), u_height - 1 - int(gl_FragCoord.y));
  o_col = texelFetch(u_picture, t, 0);
}
