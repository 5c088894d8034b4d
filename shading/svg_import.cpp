#include "shading/svg_import.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "offset/drawing_json.h"
#include "offset/geometry.h"
#include "shading/fit.h"
#include "shading/regions.h"

namespace surf2d::shading {

using offset::json_io::json;

namespace {

enum class Role { Region, Curve, Both, Ignore };

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

Vec2 end_tangent(const svg::Cubic& c) {
  if (!(c.p3 == c.p2)) return c.p3 - c.p2;
  if (!(c.p3 == c.p1)) return c.p3 - c.p1;
  return c.p3 - c.p0;
}
Vec2 start_tangent(const svg::Cubic& c) {
  if (!(c.p1 == c.p0)) return c.p1 - c.p0;
  if (!(c.p2 == c.p0)) return c.p2 - c.p0;
  return c.p3 - c.p0;
}

double turn_degrees(Vec2 a, Vec2 b) {
  const double na = norm(a), nb = norm(b);
  if (na == 0 || nb == 0) return 0;
  return std::acos(std::clamp(dot(a, b) / (na * nb), -1.0, 1.0)) * 180 / 3.14159265358979323846;
}

/// One imported curve: control points with corner tags.
struct Fitted {
  std::vector<Vec2> points;
  std::vector<bool> corner;
  bool closed = false;
  double error = 0;
  bool converged = true;
};

/// Fits a subpath: split at C0 joints (corners), each piece fitted with fixed
/// ends; a closed subpath without corners is fitted periodically.
Fitted fit_subpath(svg::Subpath sp, bool closed, const SvgImportOptions& o, const FitOptions& fo) {
  Fitted out;
  out.closed = closed;
  // Drop zero-length segments (they carry no tangent).
  std::erase_if(sp.segments, [](const svg::Cubic& c) {
    return c.p0 == c.p1 && c.p1 == c.p2 && c.p2 == c.p3;
  });
  if (sp.segments.empty()) return out;
  if (closed && !(sp.segments.back().p3 == sp.segments.front().p0))
    sp.segments.push_back(svg::line_cubic(sp.segments.back().p3, sp.segments.front().p0, svg::SegmentSource::Close));
  const int n = static_cast<int>(sp.segments.size());
  // Joint k is between segment k-1 and k (closed: joint 0 between the last and the first).
  std::vector<int> corners;
  for (int k = closed ? 0 : 1; k < n; ++k) {
    const svg::Cubic& a = sp.segments[(k + n - 1) % n];
    const svg::Cubic& b = sp.segments[k];
    if (turn_degrees(end_tangent(a), start_tangent(b)) > o.corner_degrees) corners.push_back(k);
  }
  auto add_piece = [&](int from, int count, bool periodic) {
    std::vector<svg::Cubic> piece;
    for (int k = 0; k < count; ++k) piece.push_back(sp.segments[(from + k) % n]);
    const FitResult r = fit_subdivision_curve(piece, periodic, fo);
    out.error = std::max(out.error, r.error);
    out.converged = out.converged && r.converged;
    if (periodic) {
      out.points = r.points;
      out.corner.assign(r.points.size(), false);
      return;
    }
    // All but the last point (the next piece's first); the first is a corner
    // (or the curve's start).
    for (size_t i = 0; i + 1 < r.points.size(); ++i) {
      out.points.push_back(r.points[i]);
      out.corner.push_back(i == 0);
    }
  };
  if (closed && corners.empty()) {
    add_piece(0, n, true);
    return out;
  }
  if (closed) {
    for (size_t c = 0; c < corners.size(); ++c) {
      const int from = corners[c], to = corners[(c + 1) % corners.size()];
      add_piece(from, ((to - from) + n - 1) % n + 1, false);
    }
  } else {
    std::vector<int> cuts = {0};
    cuts.insert(cuts.end(), corners.begin(), corners.end());
    cuts.push_back(n);
    for (size_t c = 0; c + 1 < cuts.size(); ++c) add_piece(cuts[c], cuts[c + 1] - cuts[c], false);
    out.points.push_back(sp.segments.back().p3);
    out.corner.push_back(false);
    out.corner.front() = false;  // the ends are fixed anyway
  }
  return out;
}

std::string element_label(const svg::Shape& s) { return s.label(); }

/// Outermost enclosing Inkscape layer of a shape, or -1.
int layer_of(const svg::Document& doc, const svg::Shape& s) {
  int found = -1;
  for (int g = s.group; g >= 0; g = doc.groups[g].parent)
    if (doc.groups[g].layer) found = g;
  return found;
}

/// A group's opacity times its ancestors'.
double cumulative_opacity(const svg::Document& doc, int g) {
  double o = 1;
  for (; g >= 0; g = doc.groups[g].parent) o *= doc.groups[g].opacity;
  return o;
}

std::string where(const svg::Document& doc, int line, const std::string& label) {
  return doc.source + ":" + std::to_string(line) + ": " + label;
}

/// Layer settings from a layer group: mix-blend-mode and data-surf2d.
void layer_settings(const svg::Document& doc, int g, Layer& layer, offset::SideAttributes& base,
                    offset::Composition& composition) {
  const svg::Group& grp = doc.groups[g];
  layer.name = !grp.label.empty() ? grp.label : grp.id;
  layer.opacity = grp.opacity;
  const std::string label = where(doc, grp.line, "<" + grp.tag + (grp.id.empty() ? "" : " id=\"" + grp.id + "\"") + ">");
  if (grp.mix_blend_mode == "multiply") layer.blend = Blend::Multiply;
  else if (grp.mix_blend_mode == "screen") layer.blend = Blend::Screen;
  else if (grp.mix_blend_mode != "normal")
    throw InputError(label + ": mix-blend-mode '" + grp.mix_blend_mode +
                     "': shading layers blend normal, multiply or screen; change the layer's blend mode");
  if (const std::string* v = svg::find_attribute(grp.attributes, "data-surf2d")) {
    const offset::json_io::JsonReader r{label + ": data-surf2d"};
    json j;
    try {
      j = offset::json_io::parse_json(*v, label + ": data-surf2d");
    } catch (const ParseError& e) {
      throw InputError(label + ": data-surf2d is not valid JSON (" + e.what() + ")");
    }
    if (!j.is_object()) r.fail("$", "expected a JSON object");
    r.allowed(j, "$", {"name", "blend", "opacity", "background", "composition", "defaults"});
    if (j.contains("name")) layer.name = r.string(j["name"], "$.name");
    if (j.contains("blend")) {
      const std::string b = r.string(j["blend"], "$.blend");
      if (b == "normal") layer.blend = Blend::Normal;
      else if (b == "multiply") layer.blend = Blend::Multiply;
      else if (b == "screen") layer.blend = Blend::Screen;
      else r.fail("$.blend", "expected \"normal\", \"multiply\" or \"screen\", got \"" + b + "\"");
    }
    if (j.contains("opacity")) {
      const double o = r.finite(j["opacity"], "$.opacity");
      if (o < 0 || o > 1) r.fail("$.opacity", "must be in [0, 1]");
      layer.opacity = o;
    }
    if (j.contains("background")) {
      if (j["background"].is_string() && j["background"].get<std::string>() == "none") layer.background.reset();
      else layer.background = r.color(j["background"], "$.background");
    }
    if (j.contains("composition")) composition = offset::json_io::parse_composition(r, j["composition"], "$.composition");
    offset::json_io::parse_defaults(r, j, "$", base);
  }
}

}  // namespace

ShadingDrawing from_svg(const svg::Document& doc, const SvgImportOptions& o, Warnings& warnings) {
  ShadingDrawing d;
  d.source = doc.source;
  d.page = doc.page;
  // The domain: the page, grown to hold every shape (Inkscape lets shapes
  // reach beyond the page) with room for the extents.
  Box2 content = doc.page;
  for (const svg::Shape& s : doc.shapes) {
    const Box2 b = svg::bounds(s.path);
    if (!b.empty()) content.add({b.x0, b.y0}), content.add({b.x1, b.y1});
  }
  d.domain = content;
  if (content.x0 < doc.page.x0 || content.y0 < doc.page.y0 || content.x1 > doc.page.x1 || content.y1 > doc.page.y1) {
    const double g = 0.05 * std::hypot(content.x1 - content.x0, content.y1 - content.y0);
    d.domain = {content.x0 - g, content.y0 - g, content.x1 + g, content.y1 + g};
  }
  const double diag = std::hypot(doc.page.x1 - doc.page.x0, doc.page.y1 - doc.page.y0);
  const double px = doc.width > 0 ? (doc.page.x1 - doc.page.x0) / doc.width : 1;
  FitOptions fo;
  fo.tolerance = o.tolerance > 0 ? o.tolerance : 1e-4 * diag;
  fo.chord_tolerance = 0.1 * px;
  fo.levels = 2;
  offset::SideAttributes base0;
  if (o.chapter5_defaults) {
    base0.extent = 0.03 * diag;
    base0.height = 20;
    d.default_extent = base0.extent;
  }
  int strokes = 0;
  std::string stroke_names;
  int current_key = -2;
  offset::SideAttributes base = base0;
  offset::Composition composition = offset::Composition::Luminance;
  for (size_t si = 0; si < doc.shapes.size(); ++si) {
    const svg::Shape& s = doc.shapes[si];
    std::string tag = "<";  // appended piecewise (GCC 12 -Wrestrict false positive)
    tag.append(svg::to_string(s.kind));
    if (!s.id.empty()) tag.append(" id=\"").append(s.id).append("\"");
    tag.append(">");
    const std::string label = where(doc, s.line, tag);
    // Layers: runs of shapes in the same outermost Inkscape layer.
    const int key = layer_of(doc, s);
    if (key != current_key || d.layers.empty()) {
      Layer layer;
      base = base0;
      composition = offset::Composition::Luminance;
      if (d.layers.empty()) layer.background = Color3{1, 1, 1};
      if (key >= 0) layer_settings(doc, key, layer, base, composition);
      layer.curves.domain = d.domain;
      layer.curves.source = doc.source;
      d.layers.push_back(std::move(layer));
      current_key = key;
    }
    Layer& layer = d.layers.back();
    const double layer_opacity = key >= 0 ? cumulative_opacity(doc, key) : 1;
    // Role.
    const std::string* data = s.attribute("data-surf2d");
    const std::string* role_attr = s.attribute("data-surf2d-role");
    const bool filled = s.style.fill.kind == svg::Paint::Kind::Color && s.style.fill_alpha() > 0 && s.style.visible;
    // With data-surf2d a filled shape is a region too, but only through its
    // closed subpaths (an open line keeps SVG's default black fill unnoticed).
    Role role = data ? (filled ? Role::Both : Role::Curve) : (filled ? Role::Region : Role::Ignore);
    const bool explicit_role = role_attr != nullptr;
    if (role_attr) {
      if (*role_attr == "region") role = Role::Region;
      else if (*role_attr == "curve") role = Role::Curve;
      else if (*role_attr == "both") role = Role::Both;
      else if (*role_attr == "ignore") role = Role::Ignore;
      else
        throw InputError(label + ": data-surf2d-role '" + *role_attr + "': expected region, curve, both or ignore");
    }
    if (s.style.fill.kind == svg::Paint::Kind::Url && (role == Role::Region || role == Role::Both || (!data && !role_attr)))
      warnings.push_back(label + ": fill url(#" + s.style.fill.url + ") (a <" + s.style.fill.server +
                         ">) is not a flat colour; the shape is not a region");
    if ((role == Role::Region || role == Role::Both) && !filled) {
      if (role_attr) warnings.push_back(label + ": data-surf2d-role region but no visible flat fill; not a region");
      role = role == Role::Both ? Role::Curve : Role::Ignore;
    }
    if (role == Role::Ignore) continue;
    if (s.style.stroke.kind != svg::Paint::Kind::None && s.style.stroke_alpha() > 0 && s.style.visible) {
      if (strokes < 3) stroke_names += (strokes ? ", " : "") + element_label(s);
      ++strokes;
    }
    const bool is_region = role == Role::Region || role == Role::Both;
    const bool is_curve = role == Role::Curve || role == Role::Both;
    json attrs = json::object();
    if (data) {
      try {
        attrs = offset::json_io::parse_json(*data, label + ": data-surf2d");
      } catch (const ParseError& e) {
        throw InputError(label + ": data-surf2d is not valid JSON; give an object such as "
                                 "{\"extent\": 30, \"height\": -15} (" + std::string(e.what()) + ")");
      }
      if (!attrs.is_object())
        throw InputError(label + ": data-surf2d must be a JSON object with curve keys, e.g. {\"extent\": 30}");
      for (const char* k : {"points", "closed"})
        if (attrs.contains(k))
          throw InputError(label + ": data-surf2d: \"" + k + "\" comes from the SVG geometry; remove it");
    }
    Region region;
    region.name = s.id;
    region.fill = s.style.fill.color;
    region.opacity = std::clamp(s.style.fill_alpha() / (layer_opacity > 0 ? layer_opacity : 1), 0.0, 1.0);
    int subpath_index = 0;
    std::vector<std::pair<double, Loop>> loops;  // signed area, loop
    for (const svg::Subpath& sp : s.path.subpaths) {
      if (sp.segments.empty()) continue;
      // SVG fills open subpaths as if closed: a region closes them, unless
      // the shape is a data-surf2d curve that did not ask to be a region.
      const bool close_open = is_region && (!data || explicit_role);
      const bool closed = sp.closed || close_open;
      const bool region_here = is_region && closed;
      const Fitted f = fit_subpath(sp, closed, o, fo);
      if (f.points.size() < (f.closed ? 3u : 2u)) {
        if (f.closed && f.points.size() == 2) {
          warnings.push_back(label + ": a closed subpath without area (a line); skipped");
        }
        continue;
      }
      if (!f.converged)
        warnings.push_back(label + ": subpath " + std::to_string(subpath_index) + " was fitted within " + fmt(f.error) +
                           " user units (asked " + fmt(fo.tolerance) + ") with " + std::to_string(f.points.size()) +
                           " control points");
      std::vector<Vec2> poly = f.points;
      const double area2 = offset::signed_area2(poly);
      json jc = attrs;
      // "inside" / "outside" of a closed curve: left is inside when the
      // control polygon turns positively (clockwise on a y-down screen).
      for (const char* k : {"inside", "outside"}) {
        if (!jc.contains(k)) continue;
        if (!f.closed) throw InputError(label + ": data-surf2d: \"" + std::string(k) + "\" needs a closed path; use left / right");
        const bool inside_left = area2 > 0;
        const char* side = (std::string(k) == "inside") == inside_left ? "left" : "right";
        if (jc.contains(side))
          throw InputError(label + ": data-surf2d: \"" + std::string(k) + "\" and \"" + side + "\" name the same side");
        jc[side] = jc[k];
        jc.erase(k);
      }
      if (jc.contains("name") && !jc["name"].is_string())
        throw InputError(label + ": data-surf2d: $.name: expected a string, got " + std::string(jc["name"].type_name()));
      std::string name = jc.contains("name") ? jc["name"].get<std::string>()
                         : s.id.empty()       ? svg::to_string(s.kind).append(std::to_string(si))
                                              : s.id;
      if (subpath_index > 0) name.append("#").append(std::to_string(subpath_index));
      jc["name"] = name;
      json pts = json::array();
      for (size_t i = 0; i < f.points.size(); ++i) {
        json p = {{"x", f.points[i].x}, {"y", f.points[i].y}};
        if (f.corner[i]) p["corner"] = true;
        pts.push_back(p);
      }
      jc["points"] = pts;
      jc["closed"] = f.closed;
      if (!is_curve) {
        jc["left"] = {{"enabled", false}};
        jc["right"] = {{"enabled", false}};
      }
      const offset::json_io::JsonReader r{label + ": data-surf2d"};
      try {
        layer.curves.curves.push_back(offset::json_io::parse_curve(r, jc, "$", base, composition));
      } catch (const ParseError& e) {
        throw InputError(e.what());
      }
      layer.roles.push_back(is_curve ? CurveRole::Curve : CurveRole::Outline);
      if (region_here && f.closed)
        loops.push_back({area2, Loop{CurveRef{static_cast<int>(layer.curves.curves.size()) - 1, false}}});
      ++subpath_index;
    }
    if (is_region && !loops.empty()) {
      // Even-odd: the first loop is the boundary, the others holes. Under
      // nonzero, a loop nested in a loop of the same direction is filled,
      // not a hole: say so.
      if (s.style.fill_rule == svg::FillRule::NonZero && loops.size() > 1) {
        for (size_t a = 0; a < loops.size(); ++a)
          for (size_t b = 0; b < loops.size(); ++b) {
            if (a == b || (loops[a].first > 0) != (loops[b].first > 0)) continue;
            const auto& pa = layer.curves.curves[loops[a].second[0].curve].curve.points;
            const auto& pb = layer.curves.curves[loops[b].second[0].curve].curve.points;
            RegionOutline ra;
            ra.loops = {pa};
            for (Vec2 p : pa) ra.box.add(p);
            if (ra.contains(pb.front())) {
              warnings.push_back(label + ": nested subpaths run the same way under fill-rule nonzero; regions fill "
                                         "even-odd, so the inner one is a hole here (reverse it, or use evenodd)");
              a = b = loops.size();
              break;
            }
          }
      }
      region.boundary = loops[0].second;
      for (size_t k = 1; k < loops.size(); ++k) region.holes.push_back(loops[k].second);
      layer.regions.push_back(std::move(region));
    }
  }
  if (strokes > 0)
    warnings.push_back(doc.source + ": " + std::to_string(strokes) + " shape(s) have strokes (" + stroke_names +
                       (strokes > 3 ? ", ..." : "") + "); strokes are not drawn (surf2d shade renders fills and shading)");
  if (d.layers.empty()) {
    Layer layer;
    layer.background = Color3{1, 1, 1};
    layer.curves.domain = d.domain;
    d.layers.push_back(std::move(layer));
  }
  validate(d);
  return d;
}

ShadingDrawing read_svg_drawing(const std::filesystem::path& path, const SvgImportOptions& options, Warnings& warnings) {
  const svg::Document doc = svg::read_svg(path);
  warnings.insert(warnings.end(), doc.warnings.begin(), doc.warnings.end());
  return from_svg(doc, options, warnings);
}

}  // namespace surf2d::shading
