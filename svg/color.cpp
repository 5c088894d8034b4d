#include "svg/color.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "svg/detail/scan.h"

namespace surf2d::svg {
namespace {

struct Named {
  const char* name;
  unsigned rgb;
};
// CSS Color Module Level 4, §6.1 (sorted by name for binary search).
constexpr Named kNamed[] = {
    {"aliceblue", 0xf0f8ff}, {"antiquewhite", 0xfaebd7}, {"aqua", 0x00ffff}, {"aquamarine", 0x7fffd4},
    {"azure", 0xf0ffff}, {"beige", 0xf5f5dc}, {"bisque", 0xffe4c4}, {"black", 0x000000},
    {"blanchedalmond", 0xffebcd}, {"blue", 0x0000ff}, {"blueviolet", 0x8a2be2}, {"brown", 0xa52a2a},
    {"burlywood", 0xdeb887}, {"cadetblue", 0x5f9ea0}, {"chartreuse", 0x7fff00}, {"chocolate", 0xd2691e},
    {"coral", 0xff7f50}, {"cornflowerblue", 0x6495ed}, {"cornsilk", 0xfff8dc}, {"crimson", 0xdc143c},
    {"cyan", 0x00ffff}, {"darkblue", 0x00008b}, {"darkcyan", 0x008b8b}, {"darkgoldenrod", 0xb8860b},
    {"darkgray", 0xa9a9a9}, {"darkgreen", 0x006400}, {"darkgrey", 0xa9a9a9}, {"darkkhaki", 0xbdb76b},
    {"darkmagenta", 0x8b008b}, {"darkolivegreen", 0x556b2f}, {"darkorange", 0xff8c00}, {"darkorchid", 0x9932cc},
    {"darkred", 0x8b0000}, {"darksalmon", 0xe9967a}, {"darkseagreen", 0x8fbc8f}, {"darkslateblue", 0x483d8b},
    {"darkslategray", 0x2f4f4f}, {"darkslategrey", 0x2f4f4f}, {"darkturquoise", 0x00ced1},
    {"darkviolet", 0x9400d3}, {"deeppink", 0xff1493}, {"deepskyblue", 0x00bfff}, {"dimgray", 0x696969},
    {"dimgrey", 0x696969}, {"dodgerblue", 0x1e90ff}, {"firebrick", 0xb22222}, {"floralwhite", 0xfffaf0},
    {"forestgreen", 0x228b22}, {"fuchsia", 0xff00ff}, {"gainsboro", 0xdcdcdc}, {"ghostwhite", 0xf8f8ff},
    {"gold", 0xffd700}, {"goldenrod", 0xdaa520}, {"gray", 0x808080}, {"green", 0x008000},
    {"greenyellow", 0xadff2f}, {"grey", 0x808080}, {"honeydew", 0xf0fff0}, {"hotpink", 0xff69b4},
    {"indianred", 0xcd5c5c}, {"indigo", 0x4b0082}, {"ivory", 0xfffff0}, {"khaki", 0xf0e68c},
    {"lavender", 0xe6e6fa}, {"lavenderblush", 0xfff0f5}, {"lawngreen", 0x7cfc00}, {"lemonchiffon", 0xfffacd},
    {"lightblue", 0xadd8e6}, {"lightcoral", 0xf08080}, {"lightcyan", 0xe0ffff},
    {"lightgoldenrodyellow", 0xfafad2}, {"lightgray", 0xd3d3d3}, {"lightgreen", 0x90ee90},
    {"lightgrey", 0xd3d3d3}, {"lightpink", 0xffb6c1}, {"lightsalmon", 0xffa07a}, {"lightseagreen", 0x20b2aa},
    {"lightskyblue", 0x87cefa}, {"lightslategray", 0x778899}, {"lightslategrey", 0x778899},
    {"lightsteelblue", 0xb0c4de}, {"lightyellow", 0xffffe0}, {"lime", 0x00ff00}, {"limegreen", 0x32cd32},
    {"linen", 0xfaf0e6}, {"magenta", 0xff00ff}, {"maroon", 0x800000}, {"mediumaquamarine", 0x66cdaa},
    {"mediumblue", 0x0000cd}, {"mediumorchid", 0xba55d3}, {"mediumpurple", 0x9370db},
    {"mediumseagreen", 0x3cb371}, {"mediumslateblue", 0x7b68ee}, {"mediumspringgreen", 0x00fa9a},
    {"mediumturquoise", 0x48d1cc}, {"mediumvioletred", 0xc71585}, {"midnightblue", 0x191970},
    {"mintcream", 0xf5fffa}, {"mistyrose", 0xffe4e1}, {"moccasin", 0xffe4b5}, {"navajowhite", 0xffdead},
    {"navy", 0x000080}, {"oldlace", 0xfdf5e6}, {"olive", 0x808000}, {"olivedrab", 0x6b8e23},
    {"orange", 0xffa500}, {"orangered", 0xff4500}, {"orchid", 0xda70d6}, {"palegoldenrod", 0xeee8aa},
    {"palegreen", 0x98fb98}, {"paleturquoise", 0xafeeee}, {"palevioletred", 0xdb7093}, {"papayawhip", 0xffefd5},
    {"peachpuff", 0xffdab9}, {"peru", 0xcd853f}, {"pink", 0xffc0cb}, {"plum", 0xdda0dd},
    {"powderblue", 0xb0e0e6}, {"purple", 0x800080}, {"rebeccapurple", 0x663399}, {"red", 0xff0000},
    {"rosybrown", 0xbc8f8f}, {"royalblue", 0x4169e1}, {"saddlebrown", 0x8b4513}, {"salmon", 0xfa8072},
    {"sandybrown", 0xf4a460}, {"seagreen", 0x2e8b57}, {"seashell", 0xfff5ee}, {"sienna", 0xa0522d},
    {"silver", 0xc0c0c0}, {"skyblue", 0x87ceeb}, {"slateblue", 0x6a5acd}, {"slategray", 0x708090},
    {"slategrey", 0x708090}, {"snow", 0xfffafa}, {"springgreen", 0x00ff7f}, {"steelblue", 0x4682b4},
    {"tan", 0xd2b48c}, {"teal", 0x008080}, {"thistle", 0xd8bfd8}, {"tomato", 0xff6347},
    {"turquoise", 0x40e0d0}, {"violet", 0xee82ee}, {"wheat", 0xf5deb3}, {"white", 0xffffff},
    {"whitesmoke", 0xf5f5f5}, {"yellow", 0xffff00}, {"yellowgreen", 0x9acd32},
};

Color3 from_hex(unsigned v) {
  return {static_cast<float>((v >> 16) & 255) / 255.0f, static_cast<float>((v >> 8) & 255) / 255.0f,
          static_cast<float>(v & 255) / 255.0f};
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::optional<Rgba> parse_hash(std::string_view s) {
  // s without '#'
  if (s.size() != 3 && s.size() != 4 && s.size() != 6 && s.size() != 8) return std::nullopt;
  int d[8];
  for (std::size_t k = 0; k < s.size(); ++k)
    if ((d[k] = hex_digit(s[k])) < 0) return std::nullopt;
  auto byte = [&](int k) { return s.size() <= 4 ? d[k] * 17 : d[2 * k] * 16 + d[2 * k + 1]; };
  Rgba c;
  for (int k = 0; k < 3; ++k) c.rgb[k] = static_cast<float>(byte(k)) / 255.0f;
  if (s.size() == 4 || s.size() == 8) c.alpha = static_cast<float>(byte(3)) / 255.0f;
  return c;
}

float clamp01(double v) { return static_cast<float>(std::clamp(v, 0.0, 1.0)); }

/// Arguments of a functional colour: numbers with an optional unit suffix
/// ('%' or a letter unit), separated by commas, blanks or '/'.
struct Arg {
  double value = 0;
  std::string unit;  ///< "", "%", "deg", ...
};
std::optional<std::vector<Arg>> function_args(std::string_view inner, bool* slash) {
  detail::Scanner sc{inner};
  std::vector<Arg> args;
  *slash = false;
  try {
    while (!sc.at_end()) {
      if (!args.empty()) {
        sc.skip_space();
        if (sc.peek() == '/') {
          if (*slash) return std::nullopt;
          *slash = true;
          ++sc.i;
        } else {
          sc.skip_separator();
        }
      }
      auto v = sc.number();
      if (!v) return std::nullopt;
      Arg a;
      a.value = *v;
      while (sc.i < inner.size() && (inner[sc.i] == '%' || (inner[sc.i] >= 'a' && inner[sc.i] <= 'z')))
        a.unit.push_back(inner[sc.i++]);
      args.push_back(a);
    }
  } catch (const SyntaxError&) {
    return std::nullopt;
  }
  return args;
}

std::optional<float> alpha_of(const Arg& a) {
  if (a.unit == "%") return clamp01(a.value / 100);
  if (a.unit.empty()) return clamp01(a.value);
  return std::nullopt;
}

double hue_channel(double p, double q, double t) {
  if (t < 0) t += 1;
  if (t > 1) t -= 1;
  if (t < 1.0 / 6) return p + (q - p) * 6 * t;
  if (t < 0.5) return q;
  if (t < 2.0 / 3) return p + (q - p) * (2.0 / 3 - t) * 6;
  return p;
}

std::optional<Rgba> parse_function(const std::string& name, std::string_view inner) {
  bool slash = false;
  const auto args = function_args(inner, &slash);
  if (!args || (args->size() != 3 && args->size() != 4)) return std::nullopt;
  if (slash && args->size() != 4) return std::nullopt;
  Rgba c;
  if (args->size() == 4) {
    const auto a = alpha_of((*args)[3]);
    if (!a) return std::nullopt;
    c.alpha = *a;
  }
  if (name == "rgb" || name == "rgba") {
    for (int k = 0; k < 3; ++k) {
      const Arg& a = (*args)[k];
      if (a.unit == "%") c.rgb[k] = clamp01(a.value / 100);
      else if (a.unit.empty()) c.rgb[k] = clamp01(a.value / 255);
      else return std::nullopt;
    }
    return c;
  }
  // hsl / hsla
  const Arg& h = (*args)[0];
  double hue = h.value;
  if (h.unit == "rad") hue = h.value * 180 / std::numbers::pi;
  else if (h.unit == "grad") hue = h.value * 0.9;
  else if (h.unit == "turn") hue = h.value * 360;
  else if (!h.unit.empty() && h.unit != "deg") return std::nullopt;
  double sl[2];
  for (int k = 0; k < 2; ++k) {
    const Arg& a = (*args)[k + 1];
    if (a.unit != "%" && !a.unit.empty()) return std::nullopt;
    sl[k] = std::clamp(a.value / 100, 0.0, 1.0);
  }
  hue = std::fmod(hue, 360.0);
  if (hue < 0) hue += 360;
  const double t = hue / 360, s = sl[0], l = sl[1];
  const double q = l < 0.5 ? l * (1 + s) : l + s - l * s, p = 2 * l - q;
  c.rgb = {clamp01(hue_channel(p, q, t + 1.0 / 3)), clamp01(hue_channel(p, q, t)),
           clamp01(hue_channel(p, q, t - 1.0 / 3))};
  return c;
}

}  // namespace

int named_color_count() { return static_cast<int>(std::size(kNamed)); }

std::optional<Color3> named_color(std::string_view name) {
  const std::string key = detail::lower(name);
  const auto it = std::lower_bound(std::begin(kNamed), std::end(kNamed), key,
                                   [](const Named& n, const std::string& k) { return k.compare(n.name) > 0; });
  if (it == std::end(kNamed) || key != it->name) return std::nullopt;
  return from_hex(it->rgb);
}

std::optional<Rgba> parse_color(std::string_view text) {
  std::string_view s = detail::trim(text);
  // SVG 1.1: <color> [<icccolor>]; the ICC part is ignored.
  if (const auto icc = detail::lower(s).find("icc-color("); icc != std::string::npos && icc > 0)
    s = detail::trim(s.substr(0, icc));
  if (s.empty()) return std::nullopt;
  if (s[0] == '#') return parse_hash(s.substr(1));
  const std::string low = detail::lower(s);
  if (low == "transparent") return Rgba{{0, 0, 0}, 0};
  const auto open = low.find('(');
  if (open != std::string::npos) {
    if (low.back() != ')') return std::nullopt;
    const std::string name(detail::trim(std::string_view(low).substr(0, open)));
    if (name != "rgb" && name != "rgba" && name != "hsl" && name != "hsla") return std::nullopt;
    return parse_function(name, std::string_view(low).substr(open + 1, low.size() - open - 2));
  }
  if (auto c = named_color(low)) return Rgba{*c, 1};
  return std::nullopt;
}

std::optional<Paint> parse_paint(std::string_view text) {
  const std::string_view s = detail::trim(text);
  const std::string low = detail::lower(s);
  if (low == "none") return Paint::none();
  if (low == "currentcolor") {
    Paint p;
    p.kind = Paint::Kind::CurrentColor;
    return p;
  }
  if (low.rfind("url(", 0) == 0) {
    const auto close = s.find(')');
    if (close == std::string_view::npos) return std::nullopt;
    std::string_view ref = detail::trim(s.substr(4, close - 4));
    if (ref.size() >= 2 && (ref.front() == '\'' || ref.front() == '"') && ref.back() == ref.front())
      ref = ref.substr(1, ref.size() - 2);
    if (ref.empty() || ref.front() != '#' || ref.size() < 2) return std::nullopt;
    Paint p;
    p.kind = Paint::Kind::Url;
    p.url = std::string(ref.substr(1));
    const std::string_view rest = detail::trim(s.substr(close + 1));
    if (!rest.empty()) {
      if (detail::lower(rest) == "none") {
        p.fallback_none = true;
      } else {
        auto fb = parse_color(rest);
        if (!fb) return std::nullopt;
        p.fallback = fb;
      }
    }
    return p;
  }
  if (auto c = parse_color(s)) return Paint::flat(c->rgb, c->alpha);
  return std::nullopt;
}

}  // namespace surf2d::svg
