#include "core/color_glsl.h"

#include <cstdio>

#include "core/color.h"
#include "core/color_constants.h"

namespace surf2d {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(v)));
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

std::string color_glsl() {
  using namespace color;
  static_assert(static_cast<int>(ColorSpace::Lab) == 0 && static_cast<int>(ColorSpace::SRGB) == 1 &&
                static_cast<int>(ColorSpace::Linear) == 2);
  // XYZ -> linear sRGB with the white point folded in; GLSL's mat3 is column major.
  std::string m = "mat3(";
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row)
      m += num(kXyzToLinear.m[row][col] * kWhite[col]) + (col == 2 && row == 2 ? ")" : ", ");
  std::string s;
  s += "const float kSrgbEncodeThreshold = " + num(kSrgbEncodeThreshold) + ";\n";
  s += "const float kSrgbSlope = " + num(kSrgbSlope) + ";\n";
  s += "const float kSrgbScale = " + num(kSrgbScale) + ";\n";
  s += "const float kSrgbOffset = " + num(kSrgbOffset) + ";\n";
  s += "const float kSrgbInvGamma = " + num(1.0 / kSrgbGamma) + ";\n";
  s += "const float kLabDelta = " + num(kLabDelta) + ";\n";
  s += "const float kLabLinearSlope = " + num(3 * kLabDelta * kLabDelta) + ";\n";
  s += "const float kLabLinearOffset = " + num(kLabLinearOffset) + ";\n";
  s += "const float kLabLOffset = " + num(kLabLOffset) + ";\n";
  s += "const float kLabLScale = " + num(kLabLScale) + ";\n";
  s += "const float kLabAScale = " + num(kLabAScale) + ";\n";
  s += "const float kLabBScale = " + num(kLabBScale) + ";\n";
  s += "const mat3 kLabToLinear = " + m + ";\n";
  s += R"(float lab_finv(float t) {
  return t > kLabDelta ? t * t * t : kLabLinearSlope * (t - kLabLinearOffset);
}
float srgb_encode(float c) {
  c = clamp(c, 0.0, 1.0);
  return c <= kSrgbEncodeThreshold ? c * kSrgbSlope : kSrgbScale * pow(c, kSrgbInvGamma) - kSrgbOffset;
}
vec3 lab_to_linear(vec3 lab) {
  float fy = (lab.x + kLabLOffset) / kLabLScale;
  float fx = fy + lab.y / kLabAScale;
  float fz = fy - lab.z / kLabBScale;
  return kLabToLinear * vec3(lab_finv(fx), lab_finv(fy), lab_finv(fz));
}
vec3 working_to_srgb(vec3 c, int space) {
  if (space == 1) return clamp(c, 0.0, 1.0);
  vec3 lin = space == 0 ? lab_to_linear(c) : c;
  return clamp(vec3(srgb_encode(lin.r), srgb_encode(lin.g), srgb_encode(lin.b)), 0.0, 1.0);
}
)";
  return s;
}

std::string with_color_glsl(std::string_view shader) {
  const size_t eol = shader.find('\n');
  const size_t cut = eol == std::string_view::npos ? shader.size() : eol + 1;
  std::string out(shader.substr(0, cut));
  if (eol == std::string_view::npos) out += '\n';
  out += color_glsl();
  out += shader.substr(cut);
  return out;
}

}  // namespace surf2d
