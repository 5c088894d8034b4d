// The drawing format's JSON reading and writing helpers (drawing_json.h) and
// parse_drawing().
#include "offset/drawing_json.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "core/color.h"
#include "core/format.h"
#include "core/json_read.h"
#include "svg/color.h"

namespace surf2d::offset::json_io {

std::string format_number(double v) { return surf2d::format_number(v, 10); }

std::string format_point(Vec2 p) {
  std::string s = "(";  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "(" + std::string
  s += format_number(p.x);
  s += ", ";
  s += format_number(p.y);
  s += ")";
  return s;
}

std::string read_text_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path.string() + ": is a directory, expected a drawing");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError(path.string() + ": read failed");
  std::string text = ss.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw ParseError(path.string(), 0, "empty file");
  return text;
}

namespace {

std::string fmt(double v) { return format_number(v); }

std::string key_list(const std::vector<std::string>& keys) {
  std::string list;
  for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
  return list;
}

}  // namespace

void JsonReader::fail(const std::string& path, const std::string& message) const {
  throw ParseError(source_, text_.empty() ? 0 : surf2d::line_of_json_path(text_, path), path + ": " + message);
}

double JsonReader::number(const json& j, const std::string& path) const {
  if (j.is_string() && (j.get<std::string>() == "inf" || j.get<std::string>() == "infinity"))
    return std::numeric_limits<double>::infinity();
  if (!j.is_number()) fail(path, "expected a number, got " + std::string(j.type_name()));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "must be finite");
  return v;
}

double JsonReader::finite(const json& j, const std::string& path) const {
  const double v = number(j, path);
  if (!std::isfinite(v)) fail(path, "must be finite (\"inf\" is only allowed for extents)");
  return v;
}

bool JsonReader::boolean(const json& j, const std::string& path) const {
  if (!j.is_boolean()) fail(path, "expected true or false, got " + std::string(j.type_name()));
  return j.get<bool>();
}

std::string JsonReader::string(const json& j, const std::string& path) const {
  if (!j.is_string()) fail(path, "expected a string, got " + std::string(j.type_name()));
  return j.get<std::string>();
}

Vec2 JsonReader::point(const json& j, const std::string& path) const {
  if (!j.is_array() || j.size() != 2) fail(path, "expected [x, y]");
  return {finite(j[0], path + "[0]"), finite(j[1], path + "[1]")};
}

Color3 JsonReader::color(const json& j, const std::string& path) const {
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    const auto c = svg::parse_color(s);
    if (!c) fail(path, "'" + s + "' is not a colour; use \"#rrggbb\", \"rgb(r, g, b)\", a CSS colour name or [r, g, b]");
    if (c->alpha != 1) fail(path, "'" + s + "' has an alpha; colours here are opaque (use \"opacity\" where allowed)");
    return c->rgb;
  }
  if (!j.is_array() || j.size() != 3) fail(path, "expected a colour: \"#rrggbb\", a CSS colour name or [r, g, b]");
  Color3 c;
  for (int k = 0; k < 3; ++k) {
    const double v = finite(j[k], path + "[" + std::to_string(k) + "]");
    if (v < 0 || v > 1) fail(path + "[" + std::to_string(k) + "]", "must be in [0, 1], got " + fmt(v));
    c[k] = static_cast<float>(v);
  }
  return c;
}

void JsonReader::allowed(const json& obj, const std::string& path, std::initializer_list<const char*> keys) const {
  std::vector<std::string> v;
  for (const char* k : keys) v.emplace_back(k);
  allowed(obj, path, v);
}

void JsonReader::allowed(const json& obj, const std::string& path, const std::vector<std::string>& keys) const {
  for (auto it = obj.begin(); it != obj.end(); ++it)
    if (std::find(keys.begin(), keys.end(), it.key()) == keys.end())
      fail(json_member_path(path, it.key()), "unknown key (allowed here: " + key_list(keys) + ")");
}

void JsonReader::attributes(const json& obj, const std::string& path, SideAttributes& a) const {
  if (obj.contains("extent")) a.extent = number(obj["extent"], path + ".extent");
  if (obj.contains("height")) a.height = finite(obj["height"], path + ".height");
  if (obj.contains("alpha2")) a.alpha2 = finite(obj["alpha2"], path + ".alpha2");
  if (obj.contains("beta2")) a.beta2 = finite(obj["beta2"], path + ".beta2");
  if (obj.contains("alpha3")) a.alpha3 = finite(obj["alpha3"], path + ".alpha3");
  if (obj.contains("beta3")) a.beta3 = finite(obj["beta3"], path + ".beta3");
  if (obj.contains("weight")) a.weight = finite(obj["weight"], path + ".weight");
  if (obj.contains("color")) a.color = color(obj["color"], path + ".color");
}

const std::vector<std::string>& attribute_keys() {
  static const std::vector<std::string> keys = {"extent", "height", "alpha2", "beta2",
                                                "alpha3", "beta3",  "weight", "color"};
  return keys;
}

void check_attributes(const SideAttributes& a, const std::string& path, const std::string& source) {
  auto bad = [&](const std::string& key, const std::string& what, double v) {
    throw InputError(source + ": " + path + "." + key + ": " + what + ", got " + fmt(v));
  };
  if (std::isnan(a.extent) || a.extent < 0) bad("extent", "must be >= 0", a.extent);
  if (!std::isfinite(a.height)) bad("height", "must be finite", a.height);
  const std::pair<const char*, double> fractions[] = {
      {"alpha2", a.alpha2}, {"beta2", a.beta2}, {"alpha3", a.alpha3}, {"beta3", a.beta3}};
  for (auto [k, v] : fractions)
    if (!(v >= 0 && v <= 1)) bad(k, "must be in [0, 1]", v);
  if (!(a.weight > 0) || !std::isfinite(a.weight)) bad("weight", "must be > 0", a.weight);
  for (int k = 0; k < 3; ++k)
    if (!(a.color[k] >= 0 && a.color[k] <= 1)) bad("color", "components must be in [0, 1]", a.color[k]);
}

Composition parse_composition(const JsonReader& r, const json& j, const std::string& path) {
  const std::string s = r.string(j, path);
  if (s == "luminance") return Composition::Luminance;
  if (s == "rgb") return Composition::Rgb;
  r.fail(path, "expected \"luminance\" (add S to CIELAB L) or \"rgb\" (blend towards the curve's colour), got \"" +
                   s + "\"");
}

const char* to_string(Composition c) { return c == Composition::Rgb ? "rgb" : "luminance"; }

const std::vector<std::string>& curve_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k = {"name", "closed", "kind", "ends", "left", "right", "points", "composition"};
    for (const auto& a : attribute_keys()) k.push_back(a);
    return k;
  }();
  return keys;
}

DrawingCurve parse_curve(const JsonReader& r, const json& jc, const std::string& path, const SideAttributes& base,
                         Composition composition) {
  DrawingCurve dc;
  dc.composition[0] = dc.composition[1] = composition;
  SideAttributes side_base[2] = {base, base};
  const json* points = nullptr;
  if (jc.is_array()) {
    points = &jc;
  } else if (jc.is_object()) {
    r.allowed(jc, path, curve_keys());
    if (jc.contains("name")) dc.name = r.string(jc["name"], path + ".name");
    if (jc.contains("closed")) dc.curve.closed = r.boolean(jc["closed"], path + ".closed");
    if (jc.contains("kind")) {
      const std::string k = r.string(jc["kind"], path + ".kind");
      if (k == "boundary") dc.kind = CurveKind::Boundary;
      else if (k == "slope") dc.kind = CurveKind::Slope;
      else r.fail(path + ".kind", "expected \"boundary\" or \"slope\", got \"" + k + "\"");
    }
    if (jc.contains("ends")) {
      const std::string k = r.string(jc["ends"], path + ".ends");
      if (k == "fade") dc.ends = EndStyle::Fade;
      else if (k == "sharp") dc.ends = EndStyle::Sharp;
      else r.fail(path + ".ends", "expected \"fade\" or \"sharp\", got \"" + k + "\"");
    }
    if (jc.contains("composition"))
      dc.composition[0] = dc.composition[1] = parse_composition(r, jc["composition"], path + ".composition");
    for (int s = 0; s < 2; ++s) {
      r.attributes(jc, path, side_base[s]);
      const char* key = s == 0 ? "left" : "right";
      if (!jc.contains(key)) continue;
      const json& js = jc[key];
      const std::string sp = path + "." + key;
      if (!js.is_object()) r.fail(sp, "expected an object");
      std::vector<std::string> side_keys = {"enabled", "composition"};
      for (const auto& k : attribute_keys()) side_keys.push_back(k);
      r.allowed(js, sp, side_keys);
      if (js.contains("enabled")) dc.enabled[s] = r.boolean(js["enabled"], sp + ".enabled");
      if (js.contains("composition")) dc.composition[s] = parse_composition(r, js["composition"], sp + ".composition");
      r.attributes(js, sp, side_base[s]);
    }
    if (!jc.contains("points")) r.fail(path, "missing \"points\"");
    points = &jc["points"];
  } else {
    r.fail(path, "expected a curve object or a list of points");
  }
  const std::string pp = path + ".points";
  if (!points->is_array()) r.fail(pp, "expected a list of control points");
  const int n = static_cast<int>(points->size());
  if (n < (dc.curve.closed ? 3 : 2))
    r.fail(pp, std::string("a ") + (dc.curve.closed ? "closed curve needs at least 3" : "curve needs at least 2") +
                   " control points, got " + std::to_string(n));
  std::vector<std::string> point_keys = {"x", "y", "corner", "left", "right"};
  for (const auto& k : attribute_keys()) point_keys.push_back(k);
  for (int i = 0; i < n; ++i) {
    const json& jp = (*points)[i];
    const std::string ip = pp + "[" + std::to_string(i) + "]";
    SideAttributes a[2] = {side_base[0], side_base[1]};
    bool corner = false;
    Vec2 q;
    if (jp.is_array()) {
      if (jp.size() != 2 && jp.size() != 4)
        r.fail(ip, "expected [x, y] or [x, y, extent, height], got " + std::to_string(jp.size()) + " numbers");
      q = {r.finite(jp[0], ip + "[0]"), r.finite(jp[1], ip + "[1]")};
      if (jp.size() == 4) {
        const double e = r.number(jp[2], ip + "[2]"), h = r.finite(jp[3], ip + "[3]");
        for (auto& s : a) {
          s.extent = e;
          s.height = h;
        }
      }
    } else if (jp.is_object()) {
      r.allowed(jp, ip, point_keys);
      if (!jp.contains("x") || !jp.contains("y")) r.fail(ip, "needs \"x\" and \"y\"");
      q = {r.finite(jp["x"], ip + ".x"), r.finite(jp["y"], ip + ".y")};
      if (jp.contains("corner")) corner = r.boolean(jp["corner"], ip + ".corner");
      for (int s = 0; s < 2; ++s) {
        r.attributes(jp, ip, a[s]);
        const char* key = s == 0 ? "left" : "right";
        if (!jp.contains(key)) continue;
        const json& js = jp[key];
        if (!js.is_object()) r.fail(ip + "." + key, "expected an object");
        r.allowed(js, ip + "." + key, attribute_keys());
        r.attributes(js, ip + "." + key, a[s]);
      }
    } else {
      r.fail(ip, "expected [x, y], [x, y, extent, height] or an object");
    }
    dc.curve.points.push_back(q);
    dc.curve.corner.push_back(corner);
    for (int s = 0; s < 2; ++s) {
      check_attributes(a[s], ip + "." + side_name(static_cast<Side>(s)), r.source());
      dc.attributes[s].push_back(a[s]);
    }
  }
  if (!dc.curve.closed && n > 0) {
    dc.curve.corner.front() = false;  // end points are always piece boundaries
    dc.curve.corner.back() = false;
  }
  for (int i = 0; i + 1 < n + (dc.curve.closed ? 1 : 0); ++i) {
    if (dc.curve.points[i] == dc.curve.points[(i + 1) % n]) {
      r.fail(pp + "[" + std::to_string((i + 1) % n) + "]",
             "coincides with the previous control point " + format_point(dc.curve.points[i]) + "; remove one of them");
    }
  }
  return dc;
}

namespace {

constexpr double kMaxMaskPixels = 16777216;  // 2^24

/// Boundary edges of the set pixels of a raster mask.
std::vector<std::pair<Vec2, Vec2>> mask_to_segments(const JsonReader& r, const json& jm, const std::string& path) {
  if (!jm.is_object()) r.fail(path, "expected an object {origin, pixel_size, rows}");
  r.allowed(jm, path, {"origin", "pixel_size", "rows"});
  const Vec2 o = jm.contains("origin") ? r.point(jm["origin"], path + ".origin") : Vec2{};
  const double s = jm.contains("pixel_size") ? r.finite(jm["pixel_size"], path + ".pixel_size") : 1.0;
  if (!(s > 0)) r.fail(path + ".pixel_size", "must be > 0");
  if (!jm.contains("rows") || !jm["rows"].is_array()) r.fail(path + ".rows", "expected a list of strings");
  std::vector<std::string> rows;
  const json& jr = jm["rows"];
  if (!jr.empty() && jr[0].is_string()) {
    // bound the work before converting (every set pixel may give 4 segments)
    const double pixels = static_cast<double>(jr.size()) * static_cast<double>(jr[0].get_ref<const std::string&>().size());
    if (pixels > kMaxMaskPixels)
      r.fail(path + ".rows", std::to_string(jr.size()) + " rows of " + std::to_string(jr[0].get_ref<const std::string&>().size()) +
                                 " pixels are too many (at most " + std::to_string(static_cast<long>(kMaxMaskPixels)) +
                                 "); use a coarser mask (larger pixel_size) or barrier polylines");
  }
  for (size_t i = 0; i < jr.size(); ++i) {
    rows.push_back(r.string(jr[i], path + ".rows[" + std::to_string(i) + "]"));
    if (rows.back().size() != rows.front().size())
      r.fail(path + ".rows[" + std::to_string(i) + "]", "has " + std::to_string(rows.back().size()) + " pixels, rows[0] has " +
                                                            std::to_string(rows.front().size()) +
                                                            "; all rows must have the same length");
    for (char c : rows.back())
      if (c != '.' && c != '#' && c != '0' && c != '1')
        r.fail(path + ".rows[" + std::to_string(i) + "]", "use '#' or '1' for barrier pixels, '.' or '0' otherwise");
  }
  auto set = [&](int c, int row) {
    return row >= 0 && row < static_cast<int>(rows.size()) && c >= 0 && c < static_cast<int>(rows[row].size()) &&
           (rows[row][c] == '#' || rows[row][c] == '1');
  };
  std::vector<std::pair<Vec2, Vec2>> segs;
  for (int row = 0; row < static_cast<int>(rows.size()); ++row)
    for (int c = 0; c < static_cast<int>(rows[row].size()); ++c) {
      if (!set(c, row)) continue;
      const Vec2 p00{o.x + c * s, o.y + row * s}, p10{o.x + (c + 1) * s, o.y + row * s};
      const Vec2 p01{o.x + c * s, o.y + (row + 1) * s}, p11{o.x + (c + 1) * s, o.y + (row + 1) * s};
      if (!set(c, row - 1)) segs.push_back({p00, p10});
      if (!set(c, row + 1)) segs.push_back({p01, p11});
      if (!set(c - 1, row)) segs.push_back({p00, p01});
      if (!set(c + 1, row)) segs.push_back({p10, p11});
    }
  return segs;
}

}  // namespace

json parse_json(const std::string& text, const std::string& source) {
  // depth, repeated keys, numbers and syntax: core/json_read.h
  return surf2d::parse_json_text(text, source);
}

void parse_domain(const JsonReader& r, const json& j, const std::string& path, Drawing& d) {
  if (!j.contains("domain")) return;
  const json& jd = j["domain"];
  const std::string p = path + ".domain";
  if (!jd.is_array() || jd.size() != 4) r.fail(p, "expected [x0, y0, x1, y1]");
  d.domain = {r.finite(jd[0], p + "[0]"), r.finite(jd[1], p + "[1]"), r.finite(jd[2], p + "[2]"),
              r.finite(jd[3], p + "[3]")};
  if (!(d.domain.x0 < d.domain.x1 && d.domain.y0 < d.domain.y1)) r.fail(p, "needs x0 < x1 and y0 < y1");
}

void parse_defaults(const JsonReader& r, const json& j, const std::string& path, SideAttributes& base) {
  if (!j.contains("defaults")) return;
  const std::string p = path + ".defaults";
  if (!j["defaults"].is_object()) r.fail(p, "expected an object");
  r.allowed(j["defaults"], p, attribute_keys());
  r.attributes(j["defaults"], p, base);
}

void parse_barriers(const JsonReader& r, const json& j, const std::string& path, Drawing& d) {
  if (j.contains("barriers")) {
    const json& jb = j["barriers"];
    if (!jb.is_array()) r.fail(path + ".barriers", "expected a list of polylines");
    for (size_t b = 0; b < jb.size(); ++b) {
      const std::string bp = path + ".barriers[" + std::to_string(b) + "]";
      if (!jb[b].is_array() || jb[b].size() < 2) r.fail(bp, "expected a polyline of at least 2 points");
      std::vector<Vec2> line;
      for (size_t i = 0; i < jb[b].size(); ++i) line.push_back(r.point(jb[b][i], bp + "[" + std::to_string(i) + "]"));
      d.barriers.push_back(std::move(line));
    }
  }
  if (j.contains("barrier_mask")) d.mask_segments = mask_to_segments(r, j["barrier_mask"], path + ".barrier_mask");
}

json curve_to_json(const DrawingCurve& c) {
  auto attr = [](const SideAttributes& a) {
    json o;
    if (std::isinf(a.extent)) o["extent"] = "inf";
    else o["extent"] = a.extent;
    o["height"] = a.height;
    o["alpha2"] = a.alpha2;
    o["beta2"] = a.beta2;
    o["alpha3"] = a.alpha3;
    o["beta3"] = a.beta3;
    o["weight"] = a.weight;
    if (a.color != Color3{0, 0, 0}) o["color"] = to_hex_color(a.color);
    return o;
  };
  json jc;
  if (!c.name.empty()) jc["name"] = c.name;
  jc["closed"] = c.curve.closed;
  jc["kind"] = c.kind == CurveKind::Boundary ? "boundary" : "slope";
  jc["ends"] = c.ends == EndStyle::Fade ? "fade" : "sharp";
  jc["left"] = {{"enabled", c.enabled[0]}};
  jc["right"] = {{"enabled", c.enabled[1]}};
  for (int s = 0; s < 2; ++s)
    if (c.composition[s] != Composition::Luminance) jc[s == 0 ? "left" : "right"]["composition"] = to_string(c.composition[s]);
  json jp = json::array();
  for (size_t i = 0; i < c.curve.points.size(); ++i) {
    json p;
    p["x"] = c.curve.points[i].x;
    p["y"] = c.curve.points[i].y;
    if (c.curve.corner[i]) p["corner"] = true;
    p["left"] = attr(c.attributes[0][i]);
    p["right"] = attr(c.attributes[1][i]);
    jp.push_back(p);
  }
  jc["points"] = jp;
  return jc;
}

json barriers_to_json(const Drawing& d) {
  json jb = json::array();
  for (const auto& line : d.barriers) {
    json jl = json::array();
    for (Vec2 p : line) jl.push_back({p.x, p.y});
    jb.push_back(jl);
  }
  // a raster mask is written as its boundary edges (2-point barriers)
  for (const auto& [a, b] : d.mask_segments) jb.push_back(json::array({{a.x, a.y}, {b.x, b.y}}));
  return jb;
}

}  // namespace surf2d::offset::json_io

namespace surf2d::offset {

using json_io::json;

Drawing parse_drawing(const std::string& text, const std::string& source) {
  const json_io::JsonReader r{source, text};
  const json j = json_io::parse_json(text, source);
  Drawing d;
  d.source = source;
  const json* curves = nullptr;
  SideAttributes base;
  Composition composition = Composition::Luminance;
  if (j.is_array()) {
    curves = &j;
  } else if (j.is_object()) {
    for (const char* k : {"layers", "regions", "background"})
      if (j.contains(k))
        r.fail(std::string("$.") + k,
               "belongs to shading drawings (docs/drawing.md, \"Shading\"), which surf2d shade reads; surf2d offset "
               "meshes the curves of one layer");
    r.allowed(j, "$", {"version", "profile", "domain", "defaults", "barriers", "barrier_mask", "curves", "composition"});
    if (j.contains("version") && !(j["version"].is_number_integer() && j["version"].get<int>() == 1))
      r.fail("$.version", "only version 1 is supported");
    if (j.contains("profile")) {
      const std::string p = r.string(j["profile"], "$.profile");
      if (p == "shading") d.profile = Profile::Shading;
      else if (p == "cornsweet") d.profile = Profile::Cornsweet;
      else r.fail("$.profile", "expected \"shading\" (4 rows) or \"cornsweet\" (3 rows), got \"" + p + "\"");
    }
    json_io::parse_domain(r, j, "$", d);
    json_io::parse_defaults(r, j, "$", base);
    json_io::parse_barriers(r, j, "$", d);
    if (j.contains("composition")) composition = json_io::parse_composition(r, j["composition"], "$.composition");
    if (!j.contains("curves")) r.fail("$", "missing \"curves\" (the drawing is empty)");
    curves = &j["curves"];
  } else {
    r.fail("$", "expected an object with \"curves\" or a list of curves");
  }
  if (!curves->is_array()) r.fail("$.curves", "expected a list of curves");
  if (curves->empty()) r.fail("$.curves", "the drawing is empty: give at least one curve");
  for (size_t c = 0; c < curves->size(); ++c)
    d.curves.push_back(json_io::parse_curve(r, (*curves)[c], "$.curves[" + std::to_string(c) + "]", base, composition));
  validate_drawing(d);
  return d;
}

}  // namespace surf2d::offset
