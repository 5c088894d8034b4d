#version 330 core
// The Cornsweet mode's photograph (texel row 0 is the photo's top row).
uniform sampler2D u_photo;
in vec2 v_uv;
out vec4 o_col;
void main() { o_col = texture(u_photo, v_uv); }
