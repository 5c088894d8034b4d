#version 330 core
// The surface colour: working space (Lab, sRGB or linear) -> sRGB per fragment, as the CPU rasteriser does.
in vec3 v_col;
uniform int u_space;      // 0 lab, 1 srgb, 2 linear
uniform mat3 u_xyz_to_rgb;
uniform vec3 u_white;
out vec4 o_col;
float finv(float t) {
  const float d = 6.0 / 29.0;
  return t > d ? t * t * t : 3.0 * d * d * (t - 4.0 / 29.0);
}
float encode(float c) {
  c = clamp(c, 0.0, 1.0);
  return c <= 0.04045 / 12.92 ? c * 12.92 : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}
void main() {
  vec3 s;
  if (u_space == 1) {
    s = v_col;
  } else {
    vec3 lin = v_col;
    if (u_space == 0) {
      float fy = (v_col.x + 16.0) / 116.0;
      float fx = fy + v_col.y / 500.0;
      float fz = fy - v_col.z / 200.0;
      vec3 xyz = u_white * vec3(finv(fx), finv(fy), finv(fz));
      lin = u_xyz_to_rgb * xyz;
    }
    s = vec3(encode(lin.r), encode(lin.g), encode(lin.b));
  }
  o_col = vec4(clamp(s, 0.0, 1.0), 1.0);
}
