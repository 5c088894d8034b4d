// Reading and writing shading drawings (the layered form and the plain
// drawing format with regions).
#include "shading/drawing.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/color.h"
#include "offset/drawing_json.h"

namespace surf2d::shading {

using offset::json_io::json;
using offset::json_io::JsonReader;

const char* to_string(Blend b) {
  switch (b) {
    case Blend::Normal: return "normal";
    case Blend::Multiply: return "multiply";
    case Blend::Screen: return "screen";
  }
  return "normal";
}

std::string Region::label(int index) const {
  std::string s = "regions[" + std::to_string(index) + "]";
  if (!name.empty()) s += " '" + name + "'";
  return s;
}

std::string Layer::label(int index) const {
  std::string s = "layers[" + std::to_string(index) + "]";
  if (!name.empty()) s += " '" + name + "'";
  return s;
}

namespace {

/// Control points of every curve list under `j` (for the §5.4 default
/// extent, before the curves are parsed; malformed parts are skipped, the
/// parser reports them).
void scan_points(const json& curves, Box2& box) {
  if (!curves.is_array()) return;
  for (const json& c : curves) {
    const json* pts = c.is_array() ? &c : (c.is_object() && c.contains("points") ? &c["points"] : nullptr);
    if (!pts || !pts->is_array()) continue;
    for (const json& p : *pts) {
      if (p.is_array() && p.size() >= 2 && p[0].is_number() && p[1].is_number())
        box.add({p[0].get<double>(), p[1].get<double>()});
      else if (p.is_object() && p.contains("x") && p.contains("y") && p["x"].is_number() && p["y"].is_number())
        box.add({p["x"].get<double>(), p["y"].get<double>()});
    }
  }
}

std::optional<Color3> background(const JsonReader& r, const json& j, const std::string& path) {
  if (j.is_string() && j.get<std::string>() == "none") return std::nullopt;
  return r.color(j, path);
}

double fraction(const JsonReader& r, const json& j, const std::string& path) {
  const double v = r.finite(j, path);
  if (v < 0 || v > 1) r.fail(path, "must be in [0, 1], got " + std::to_string(v));
  return v;
}

Blend parse_blend(const JsonReader& r, const json& j, const std::string& path) {
  const std::string s = r.string(j, path);
  if (s == "normal") return Blend::Normal;
  if (s == "multiply") return Blend::Multiply;
  if (s == "screen") return Blend::Screen;
  r.fail(path, "expected \"normal\", \"multiply\" or \"screen\", got \"" + s + "\"");
}

struct RefParse {
  CurveRef ref;
  bool oriented = false;  ///< "reversed" was given
};

RefParse parse_ref(const JsonReader& r, const json& j, const std::string& path, const offset::Drawing& curves) {
  RefParse out;
  const json* c = &j;
  if (j.is_object()) {
    r.allowed(j, path, {"curve", "reversed"});
    if (!j.contains("curve")) r.fail(path, "missing \"curve\" (a curve name or index)");
    c = &j["curve"];
    if (j.contains("reversed")) {
      out.ref.reversed = r.boolean(j["reversed"], path + ".reversed");
      out.oriented = true;
    }
  }
  const int n = static_cast<int>(curves.curves.size());
  if (c->is_number_integer()) {
    const long long k = c->get<long long>();
    if (k < 0 || k >= n)
      r.fail(path, "curve index " + std::to_string(k) + " out of range (the layer has " + std::to_string(n) +
                       " curves)");
    out.ref.curve = static_cast<int>(k);
  } else if (c->is_string()) {
    const std::string name = c->get<std::string>();
    int found = -1;
    for (int k = 0; k < n; ++k)
      if (curves.curves[k].name == name) {
        if (found >= 0) r.fail(path, "two curves of the layer are named '" + name + "'; refer to them by index");
        found = k;
      }
    if (found < 0) r.fail(path, "no curve named '" + name + "' in this layer");
    out.ref.curve = found;
  } else {
    r.fail(path, "expected a curve name, a curve index or {\"curve\": ..., \"reversed\": ...}");
  }
  return out;
}

Vec2 start_of(const offset::Drawing& d, CurveRef c) {
  const auto& p = d.curves[c.curve].curve.points;
  return c.reversed ? p.back() : p.front();
}
Vec2 end_of(const offset::Drawing& d, CurveRef c) {
  const auto& p = d.curves[c.curve].curve.points;
  return c.reversed ? p.front() : p.back();
}

Loop parse_loop(const JsonReader& r, const json& j, const std::string& path, const offset::Drawing& curves) {
  std::vector<RefParse> refs;
  if (j.is_array()) {
    if (j.empty()) r.fail(path, "an empty loop; give a closed curve or open curves that join into a loop");
    for (size_t k = 0; k < j.size(); ++k) refs.push_back(parse_ref(r, j[k], path + "[" + std::to_string(k) + "]", curves));
  } else {
    refs.push_back(parse_ref(r, j, path, curves));
  }
  // Orient the pieces nobody oriented so that each ends where the next starts.
  const int n = static_cast<int>(refs.size());
  if (n > 1) {
    auto ends = [&](int k, bool rev) {
      CurveRef c = refs[k].ref;
      c.reversed = rev;
      return std::pair{start_of(curves, c), end_of(curves, c)};
    };
    if (!refs[0].oriented) {
      const auto [s1, e1] = ends(1, refs[1].ref.reversed);
      const auto [s0, e0] = ends(0, false);
      const bool next_free = !refs[1].oriented;
      const bool keep = e0 == s1 || (next_free && e0 == e1);
      const bool flip = s0 == s1 || (next_free && s0 == e1);
      refs[0].ref.reversed = !keep && flip;
    }
    for (int k = 1; k < n; ++k) {
      if (refs[k].oriented) continue;
      const Vec2 prev = end_of(curves, refs[k - 1].ref);
      CurveRef c = refs[k].ref;
      c.reversed = false;
      if (!(start_of(curves, c) == prev) && end_of(curves, c) == prev) refs[k].ref.reversed = true;
    }
  }
  Loop loop;
  for (const auto& rp : refs) loop.push_back(rp.ref);
  return loop;
}

Region parse_region(const JsonReader& r, const json& j, const std::string& path, const offset::Drawing& curves) {
  if (!j.is_object()) r.fail(path, "expected a region object {\"fill\", \"boundary\", ...}");
  r.allowed(j, path, {"name", "fill", "opacity", "boundary", "holes"});
  Region g;
  if (j.contains("name")) g.name = r.string(j["name"], path + ".name");
  if (!j.contains("fill")) r.fail(path, "missing \"fill\" (the region's colour)");
  g.fill = r.color(j["fill"], path + ".fill");
  if (j.contains("opacity")) g.opacity = fraction(r, j["opacity"], path + ".opacity");
  if (!j.contains("boundary")) r.fail(path, "missing \"boundary\" (a closed curve, or open curves forming a loop)");
  g.boundary = parse_loop(r, j["boundary"], path + ".boundary", curves);
  if (j.contains("holes")) {
    const json& jh = j["holes"];
    if (!jh.is_array()) r.fail(path + ".holes", "expected a list of loops");
    for (size_t k = 0; k < jh.size(); ++k)
      g.holes.push_back(parse_loop(r, jh[k], path + ".holes[" + std::to_string(k) + "]", curves));
  }
  return g;
}

/// The keys a layer (or the plain top level) may carry.
void parse_layer_body(const JsonReader& r, const json& j, const std::string& path, Layer& layer,
                      offset::SideAttributes base, offset::Composition composition, const Box2& domain) {
  offset::json_io::parse_defaults(r, j, path, base);
  if (j.contains("composition"))
    composition = offset::json_io::parse_composition(r, j["composition"], path + ".composition");
  offset::json_io::parse_barriers(r, j, path, layer.curves);
  layer.curves.domain = domain;
  layer.curves.profile = offset::Profile::Shading;
  if (j.contains("curves")) {
    const json& jc = j["curves"];
    if (!jc.is_array()) r.fail(path + ".curves", "expected a list of curves");
    for (size_t c = 0; c < jc.size(); ++c) {
      const std::string cp = path + ".curves[" + std::to_string(c) + "]";
      CurveRole role = CurveRole::Curve;
      json curve = jc[c];
      if (curve.is_object() && curve.contains("role")) {
        const std::string v = r.string(curve["role"], cp + ".role");
        if (v == "outline") role = CurveRole::Outline;
        else if (v != "curve")
          r.fail(cp + ".role", "expected \"curve\" (a shading curve) or \"outline\" (only bounds regions), got \"" + v +
                                   "\"");
        curve.erase("role");
      }
      layer.curves.curves.push_back(offset::json_io::parse_curve(r, curve, cp, base, composition));
      layer.roles.push_back(role);
    }
  }
  if (j.contains("regions")) {
    const json& jr = j["regions"];
    if (!jr.is_array()) r.fail(path + ".regions", "expected a list of regions");
    for (size_t k = 0; k < jr.size(); ++k)
      layer.regions.push_back(parse_region(r, jr[k], path + ".regions[" + std::to_string(k) + "]", layer.curves));
  }
}

}  // namespace

ShadingDrawing parse_drawing(const std::string& text, const std::string& source, const ReadOptions& options) {
  const JsonReader r{source, text};
  const json j = offset::json_io::parse_json(text, source);
  ShadingDrawing d;
  d.source = source;
  offset::SideAttributes base;
  offset::Composition composition = offset::Composition::Luminance;
  // §5.4 defaults: e = 3 % of the image diagonal, h = 20.
  auto apply_defaults = [&](const Box2& box) {
    if (!options.chapter5_defaults) return;
    const double diag = box.empty() ? 0 : std::hypot(box.x1 - box.x0, box.y1 - box.y0);
    base.extent = 0.03 * diag;
    base.height = 20;
    d.default_extent = base.extent;
  };
  if (j.is_array()) {
    Box2 box;
    scan_points(j, box);
    apply_defaults(box);
    Layer layer;
    layer.background = Color3{1, 1, 1};
    json wrapped = json::object();
    wrapped["curves"] = j;
    parse_layer_body(r, wrapped, "$", layer, base, composition, d.domain);
    d.layers.push_back(std::move(layer));
  } else if (j.is_object()) {
    r.allowed(j, "$", {"version", "profile", "domain", "defaults", "composition", "background", "curves", "regions",
                       "barriers", "barrier_mask", "layers"});
    if (j.contains("version") && !(j["version"].is_number_integer() && j["version"].get<int>() == 1))
      r.fail("$.version", "only version 1 is supported");
    if (j.contains("profile") && r.string(j["profile"], "$.profile") != "shading")
      r.fail("$.profile", "shading drawings use the 4-row profile \"shading\" (cornsweet drawings are for Chapter 7)");
    offset::Drawing tmp;
    offset::json_io::parse_domain(r, j, "$", tmp);
    d.domain = tmp.domain;
    Box2 box = d.domain;
    if (box.empty()) {
      if (j.contains("curves")) scan_points(j["curves"], box);
      if (j.contains("layers") && j["layers"].is_array())
        for (const json& l : j["layers"])
          if (l.is_object() && l.contains("curves")) scan_points(l["curves"], box);
    }
    apply_defaults(box);
    if (j.contains("layers")) {
      for (const char* k : {"curves", "regions", "barriers", "barrier_mask", "background"})
        if (j.contains(k))
          r.fail(std::string("$.") + k, std::string("with \"layers\", give ") + k +
                                            " inside a layer (the page colour is layers[0].background)");
      offset::json_io::parse_defaults(r, j, "$", base);
      if (j.contains("composition")) composition = offset::json_io::parse_composition(r, j["composition"], "$.composition");
      const json& jl = j["layers"];
      if (!jl.is_array() || jl.empty()) r.fail("$.layers", "expected a non-empty list of layers");
      for (size_t k = 0; k < jl.size(); ++k) {
        const std::string lp = "$.layers[" + std::to_string(k) + "]";
        const json& jk = jl[k];
        if (!jk.is_object()) r.fail(lp, "expected a layer object");
        r.allowed(jk, lp, {"name", "blend", "opacity", "background", "composition", "defaults", "curves", "regions",
                           "barriers", "barrier_mask"});
        Layer layer;
        if (jk.contains("name")) layer.name = r.string(jk["name"], lp + ".name");
        if (jk.contains("blend")) layer.blend = parse_blend(r, jk["blend"], lp + ".blend");
        if (jk.contains("opacity")) layer.opacity = fraction(r, jk["opacity"], lp + ".opacity");
        if (k == 0) layer.background = Color3{1, 1, 1};
        if (jk.contains("background")) layer.background = background(r, jk["background"], lp + ".background");
        parse_layer_body(r, jk, lp, layer, base, composition, d.domain);
        d.layers.push_back(std::move(layer));
      }
    } else {
      offset::json_io::parse_defaults(r, j, "$", base);
      Layer layer;
      layer.background = Color3{1, 1, 1};
      if (j.contains("background")) layer.background = background(r, j["background"], "$.background");
      json body = j;
      body.erase("defaults");  // applied above
      parse_layer_body(r, body, "$", layer, base, composition, d.domain);
      d.layers.push_back(std::move(layer));
    }
  } else {
    r.fail("$", "expected a drawing object or a list of curves");
  }
  bool any = false;
  for (const Layer& l : d.layers) any = any || !l.curves.curves.empty() || !l.regions.empty() || l.background;
  if (!any) r.fail("$", "the drawing is empty: give curves, regions or a background");
  for (Layer& l : d.layers) l.curves.source = source;
  validate(d);
  return d;
}

ShadingDrawing read_drawing(const std::filesystem::path& path, const ReadOptions& options) {
  return parse_drawing(offset::json_io::read_text_file(path), path.string(), options);
}

std::string to_json(const ShadingDrawing& d) {
  json j;
  j["version"] = 1;
  j["profile"] = "shading";
  if (!d.domain.empty()) j["domain"] = {d.domain.x0, d.domain.y0, d.domain.x1, d.domain.y1};
  json layers = json::array();
  for (const Layer& l : d.layers) {
    json jl;
    if (!l.name.empty()) jl["name"] = l.name;
    jl["blend"] = to_string(l.blend);
    jl["opacity"] = l.opacity;
    jl["background"] = l.background ? json(to_hex_color(*l.background)) : json("none");
    if (!l.curves.barriers.empty() || !l.curves.mask_segments.empty())
      jl["barriers"] = offset::json_io::barriers_to_json(l.curves);
    json curves = json::array();
    for (size_t c = 0; c < l.curves.curves.size(); ++c) {
      json jc = offset::json_io::curve_to_json(l.curves.curves[c]);
      if (c < l.roles.size() && l.roles[c] == CurveRole::Outline) jc["role"] = "outline";
      curves.push_back(jc);
    }
    jl["curves"] = curves;
    json regions = json::array();
    auto loop = [](const Loop& lp) {
      json a = json::array();
      for (const CurveRef& c : lp) a.push_back({{"curve", c.curve}, {"reversed", c.reversed}});
      return a;
    };
    for (const Region& g : l.regions) {
      json jg;
      if (!g.name.empty()) jg["name"] = g.name;
      jg["fill"] = to_hex_color(g.fill);
      jg["opacity"] = g.opacity;
      jg["boundary"] = loop(g.boundary);
      if (!g.holes.empty()) {
        json h = json::array();
        for (const Loop& lp : g.holes) h.push_back(loop(lp));
        jg["holes"] = h;
      }
      regions.push_back(jg);
    }
    jl["regions"] = regions;
    layers.push_back(jl);
  }
  j["layers"] = layers;
  // (names come from SVG ids, which may hold bytes that are not UTF-8: they are
  // written as U+FFFD instead of failing the save; fuzz/regressions/shading_svg/)
  return j.dump(1, ' ', false, json::error_handler_t::replace) + "\n";
}

void write_drawing(const ShadingDrawing& drawing, const std::filesystem::path& path) {
  write_bytes_atomic(path, to_json(drawing));
}

offset::Drawing Layer::meshed(std::vector<int>* mesh_index) const {
  offset::Drawing out;
  out.profile = curves.profile;
  out.domain = curves.domain;
  out.barriers = curves.barriers;
  out.mask_segments = curves.mask_segments;
  out.source = curves.source;
  if (mesh_index) mesh_index->clear();
  for (size_t c = 0; c < curves.curves.size(); ++c) {
    if (c < roles.size() && roles[c] == CurveRole::Outline) continue;
    out.curves.push_back(curves.curves[c]);
    if (mesh_index) mesh_index->push_back(static_cast<int>(c));
  }
  return out;
}

Box2 default_view_box(const ShadingDrawing& d) { return d.page.empty() ? working_domain(d) : d.page; }

Box2 working_domain(const ShadingDrawing& d) {
  if (!d.domain.empty()) return d.domain;
  Box2 box;
  double extent = 0;
  for (const Layer& l : d.layers)
    for (const auto& c : l.curves.curves) {
      for (Vec2 p : c.curve.points) box.add(p);
      for (int s = 0; s < 2; ++s)
        if (c.enabled[s] || c.kind == offset::CurveKind::Slope)
          for (const auto& a : c.attributes[s])
            if (std::isfinite(a.extent)) extent = std::max(extent, a.extent);
    }
  if (box.empty()) return {0, 0, 1, 1};
  const double diag = std::hypot(box.x1 - box.x0, box.y1 - box.y0);
  const double grow = std::max(0.05 * diag, std::min(extent, diag));
  return {box.x0 - grow, box.y0 - grow, box.x1 + grow, box.y1 + grow};
}

}  // namespace surf2d::shading
