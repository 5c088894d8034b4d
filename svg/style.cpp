// The CSS cascade and computed styles of the document reader.
#include <algorithm>
#include <cmath>

#include "core/color.h"
#include "svg/detail/reader.h"
#include "svg/detail/scan.h"
#include "svg/errors.h"
#include "svg/length.h"

namespace surf2d::svg {

double Style::fill_alpha() const {
  return fill.kind == Paint::Kind::None ? 0.0 : fill.alpha * fill_opacity * opacity;
}
double Style::stroke_alpha() const {
  return stroke.kind == Paint::Kind::None ? 0.0 : stroke.alpha * stroke_opacity * opacity;
}

namespace detail {
namespace {

/// Properties read from presentation attributes (SVG 2 §6.6 subset that
/// matters for geometry and paint, plus those we warn about).
constexpr const char* kProperties[] = {
    "fill", "fill-opacity", "fill-rule", "stroke", "stroke-width", "stroke-opacity", "opacity", "display",
    "visibility", "color", "filter", "clip-path", "mask", "marker", "marker-start", "marker-mid", "marker-end",
    "mix-blend-mode", "stop-color", "stop-opacity", "stroke-dasharray", "stroke-linecap", "stroke-linejoin",
    "stroke-miterlimit", "stroke-dashoffset", "clip-rule", "paint-order", "vector-effect"};

bool is_property(std::string_view name) {
  return std::find(std::begin(kProperties), std::end(kProperties), name) != std::end(kProperties);
}

double parse_opacity(const std::string& v, bool* ok) {
  const auto l = parse_length(v);
  *ok = l && (l->unit == Length::Unit::None || l->unit == Length::Unit::Percent);
  if (!*ok) return 1;
  return std::clamp(l->unit == Length::Unit::Percent ? l->value / 100 : l->value, 0.0, 1.0);
}

}  // namespace

void fail(const Document& doc, const Element& e, const std::string& attribute, const std::string& message) {
  throw ParseError(doc.source, e.line, e.label() + (attribute.empty() ? "" : " " + attribute) + ": " + message);
}

void Reader::fail(const Element& e, const std::string& attribute, const std::string& message) const {
  detail::fail(doc, e, attribute, message);
}

void Reader::warn(const Element& e, const std::string& message, int use_line) {
  std::string where = doc.source + ":" + std::to_string(e.line) + ": " + e.label();
  if (use_line > 0) where += " (drawn by the <use> at line " + std::to_string(use_line) + ")";
  doc.warnings.push_back(printable(where + ": " + message));
}

std::map<std::string, std::string> cascade(const Document& doc, const Element& e) {
  std::map<std::string, std::string> out;
  for (const auto& a : e.attributes)
    if (is_property(a.name)) out[a.name] = std::string(trim(a.value));
  const std::string* cls = e.attribute("class");
  const std::string id = e.id();
  std::vector<Declaration> inline_decls;
  if (const std::string* style = e.attribute("style")) {
    try {
      inline_decls = parse_declarations(*style);
    } catch (const SyntaxError& err) {
      fail(doc, e, "style", err.what());
    }
  }
  for (const Declaration* d : doc.style_sheet.match(e.tag, id, cls ? *cls : "", false)) out[d->property] = d->value;
  for (const auto& d : inline_decls)
    if (!d.important) out[d.property] = d.value;
  for (const Declaration* d : doc.style_sheet.match(e.tag, id, cls ? *cls : "", true)) out[d->property] = d->value;
  for (const auto& d : inline_decls)
    if (d.important) out[d.property] = d.value;
  return out;
}

void Reader::resolve_paint(Paint& p, const Element& e, const char* property, const Color3& color, int use_line) {
  if (p.kind == Paint::Kind::CurrentColor) {
    p = Paint::flat(color);
    return;
  }
  if (p.kind != Paint::Kind::Url) return;
  const auto it = ids.find(p.url);
  auto fallback = [&](const std::string& why) {
    Paint q = Paint::none();
    std::string used = "none";
    if (p.fallback) {
      q = Paint::flat(p.fallback->rgb, p.fallback->alpha);
      used = "its fallback colour";
    }
    warn(e, std::string(property) + " url(#" + p.url + ") " + why + "; using " + used, use_line);
    p = q;
  };
  if (it == ids.end()) return fallback("refers to no element");
  const Element& server = *it->second;
  p.server = server.tag;
  if (server.tag == "meshgradient") return;  // kept for mesh-gradient readers
  if (server.tag == "linearGradient" || server.tag == "radialGradient") {
    // Inkscape keeps the stops in one gradient and refers to it from others.
    const Element* g = &server;
    for (int hop = 0; hop < 16 && g; ++hop) {
      for (const Element& stop : g->children) {
        if (stop.tag != "stop") continue;
        const auto decl = cascade(stop);
        Rgba c{{0, 0, 0}, 1};
        if (auto sc = decl.find("stop-color"); sc != decl.end()) {
          const auto parsed = parse_color(sc->second);
          if (!parsed) fail(stop, "stop-color", quoted_text(sc->second) + " is not a colour");
          c = *parsed;
        }
        if (auto so = decl.find("stop-opacity"); so != decl.end()) {
          bool ok = false;
          c.alpha *= static_cast<float>(parse_opacity(so->second, &ok));
          if (!ok) fail(stop, "stop-opacity", quoted_text(so->second) + " is not a number or percentage");
        }
        warn(e, std::string(property) + " url(#" + p.url + ") is a <" + server.tag +
                    ">: gradients are not supported (only flat fills); using its first stop colour " +
                    to_hex_color(c.rgb),
             use_line);
        p = Paint::flat(c.rgb, c.alpha);
        return;
      }
      const std::string* href = g->attribute("href");
      if (!href) href = g->attribute("xlink:href");
      if (!href || href->size() < 2 || (*href)[0] != '#') break;
      const auto next = ids.find(std::string_view(*href).substr(1));
      g = next == ids.end() ? nullptr : next->second;
    }
    return fallback("is a <" + server.tag + "> without stops (gradients are not supported)");
  }
  return fallback("is a <" + server.tag + ">, which is not supported as a paint");
}

Computed Reader::compute(const Element& e, const Inherited& parent, int use_line) {
  Computed c;
  c.inherited = parent;
  Inherited& in = c.inherited;
  const auto decl = cascade(e);
  auto value_of = [&](const char* name) -> const std::string* {
    const auto it = decl.find(name);
    if (it == decl.end()) return nullptr;
    const std::string low = lower(it->second);
    if (low == "inherit" || low == "unset") return nullptr;  // keep the parent's (all ours inherit or default)
    return &it->second;
  };
  auto paint = [&](const char* name, Paint& target) {
    if (const std::string* v = value_of(name)) {
      if (lower(*v) == "initial") {
        target = std::string(name) == "fill" ? Paint::flat({0, 0, 0}) : Paint::none();
        return;
      }
      const auto p = parse_paint(*v);
      if (!p)
        fail(e, name,
             quoted_text(*v) + " is not a paint; use none, currentColor, a CSS colour (#rrggbb, rgb(), a colour name) "
                        "or url(#id)");
      target = *p;
    }
  };
  auto opacity = [&](const char* name, double& target) {
    if (const std::string* v = value_of(name)) {
      bool ok = false;
      target = parse_opacity(*v, &ok);
      if (!ok) fail(e, name, quoted_text(*v) + " is not a number in [0, 1] or a percentage");
    }
  };
  if (const std::string* v = value_of("color")) {
    const auto col = parse_color(*v);
    if (!col) fail(e, "color", quoted_text(*v) + " is not a colour");
    in.color = col->rgb;
  }
  paint("fill", in.fill);
  paint("stroke", in.stroke);
  opacity("fill-opacity", in.fill_opacity);
  opacity("stroke-opacity", in.stroke_opacity);
  if (const std::string* v = value_of("stroke-width")) {
    const auto l = parse_length(*v);
    if (!l || l->value < 0) fail(e, "stroke-width", quoted_text(*v) + " is not a length >= 0");
    in.stroke_width = l->to_user(viewport_diagonal);  // %: of the normalised viewport diagonal
  }
  if (const std::string* v = value_of("fill-rule")) {
    const std::string low = lower(*v);
    if (low == "nonzero") in.fill_rule = FillRule::NonZero;
    else if (low == "evenodd") in.fill_rule = FillRule::EvenOdd;
    else fail(e, "fill-rule", quoted_text(*v) + " is not nonzero or evenodd");
  }
  if (const std::string* v = value_of("visibility")) {
    const std::string low = lower(*v);
    if (low == "visible") in.visible = true;
    else if (low == "hidden" || low == "collapse") in.visible = false;
    else fail(e, "visibility", quoted_text(*v) + " is not visible, hidden or collapse");
  }
  opacity("opacity", c.opacity);
  if (const std::string* v = value_of("display")) c.display = lower(*v) != "none";
  // Features that change the picture but are not supported: say so.
  for (const char* name : {"filter", "clip-path", "mask", "marker", "marker-start", "marker-mid", "marker-end"}) {
    if (const std::string* v = value_of(name); v && lower(*v) != "none")
      warn(e, std::string(name) + " " + quoted_text(*v) + " is not supported; ignored", use_line);
  }
  const bool group = e.tag == "g" || e.tag == "a" || e.tag == "svg" || e.tag == "switch" || e.tag == "use" ||
                     e.tag == "symbol";
  if (const std::string* v = value_of("mix-blend-mode"); v && lower(*v) != "normal" && !group)
    warn(e, "mix-blend-mode " + quoted_text(*v) + " is not supported on shapes; drawn as normal", use_line);
  if (const std::string* style = e.attribute("style"))
    for (const auto& d : parse_declarations(*style))
      if (d.property == "transform")
        warn(e, "the CSS transform property in style is not supported; ignored (use the transform attribute)",
             use_line);
  return c;
}

}  // namespace detail
}  // namespace surf2d::svg
