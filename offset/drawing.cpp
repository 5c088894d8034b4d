#include "offset/drawing.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/json_read.h"
#include "offset/geometry.h"

namespace surf2d::offset {

using nlohmann::json;

std::string DrawingCurve::label(int index) const {
  std::string s = "curves[" + std::to_string(index) + "]";
  if (!name.empty()) s += " '" + name + "'";
  return s;
}

namespace {

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}
std::string fmt(Vec2 p) {
  std::string s = "(";  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "(" + std::string
  s += fmt(p.x);
  s += ", ";
  s += fmt(p.y);
  s += ")";
  return s;
}

struct Reader {
  std::string source;
  std::string_view text;  // for line numbers

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw ParseError(source, surf2d::line_of_json_path(text, path), path + ": " + message);
  }
  double number(const json& j, const std::string& path) const {
    if (j.is_string() && (j.get<std::string>() == "inf" || j.get<std::string>() == "infinity"))
      return std::numeric_limits<double>::infinity();
    if (!j.is_number()) fail(path, "expected a number, got " + std::string(j.type_name()));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "must be finite");
    return v;
  }
  double finite(const json& j, const std::string& path) const {
    const double v = number(j, path);
    if (!std::isfinite(v)) fail(path, "must be finite (\"inf\" is only allowed for extents)");
    return v;
  }
  bool boolean(const json& j, const std::string& path) const {
    if (!j.is_boolean()) fail(path, "expected true or false, got " + std::string(j.type_name()));
    return j.get<bool>();
  }
  std::string string(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, "expected a string, got " + std::string(j.type_name()));
    return j.get<std::string>();
  }
  Vec2 point(const json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 2) fail(path, "expected [x, y]");
    return {finite(j[0], path + "[0]"), finite(j[1], path + "[1]")};
  }
  void allowed(const json& obj, const std::string& path, std::initializer_list<const char*> keys) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool ok = false;
      for (const char* k : keys) ok = ok || it.key() == k;
      if (!ok) {
        std::string list;
        for (const char* k : keys) list += std::string(list.empty() ? "" : ", ") + k;
        fail(path + "." + it.key(), "unknown key (allowed here: " + list + ")");
      }
    }
  }
  /// Applies the attribute keys present in `obj` to `a`.
  void attributes(const json& obj, const std::string& path, SideAttributes& a) const {
    if (obj.contains("extent")) a.extent = number(obj["extent"], path + ".extent");
    if (obj.contains("height")) a.height = finite(obj["height"], path + ".height");
    if (obj.contains("alpha2")) a.alpha2 = finite(obj["alpha2"], path + ".alpha2");
    if (obj.contains("beta2")) a.beta2 = finite(obj["beta2"], path + ".beta2");
    if (obj.contains("alpha3")) a.alpha3 = finite(obj["alpha3"], path + ".alpha3");
    if (obj.contains("beta3")) a.beta3 = finite(obj["beta3"], path + ".beta3");
    if (obj.contains("weight")) a.weight = finite(obj["weight"], path + ".weight");
  }
};

constexpr std::initializer_list<const char*> kAttributeKeys = {"extent", "height", "alpha2", "beta2",
                                                                "alpha3", "beta3", "weight"};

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
}

DrawingCurve parse_curve(const Reader& r, const json& jc, const std::string& path, const SideAttributes& base) {
  DrawingCurve dc;
  SideAttributes side_base[2] = {base, base};
  const json* points = nullptr;
  if (jc.is_array()) {
    points = &jc;
  } else if (jc.is_object()) {
    r.allowed(jc, path, {"name", "closed", "kind", "ends", "left", "right", "points", "extent", "height", "alpha2",
                         "beta2", "alpha3", "beta3", "weight"});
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
    for (int s = 0; s < 2; ++s) {
      r.attributes(jc, path, side_base[s]);
      const char* key = s == 0 ? "left" : "right";
      if (!jc.contains(key)) continue;
      const json& js = jc[key];
      const std::string sp = path + "." + key;
      if (!js.is_object()) r.fail(sp, "expected an object");
      r.allowed(js, sp, {"enabled", "extent", "height", "alpha2", "beta2", "alpha3", "beta3", "weight"});
      if (js.contains("enabled")) dc.enabled[s] = r.boolean(js["enabled"], sp + ".enabled");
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
        for (auto& s : a) { s.extent = e; s.height = h; }
      }
    } else if (jp.is_object()) {
      r.allowed(jp, ip, {"x", "y", "corner", "left", "right", "extent", "height", "alpha2", "beta2", "alpha3",
                         "beta3", "weight"});
      if (!jp.contains("x") || !jp.contains("y")) r.fail(ip, "needs \"x\" and \"y\"");
      q = {r.finite(jp["x"], ip + ".x"), r.finite(jp["y"], ip + ".y")};
      if (jp.contains("corner")) corner = r.boolean(jp["corner"], ip + ".corner");
      for (int s = 0; s < 2; ++s) {
        r.attributes(jp, ip, a[s]);
        const char* key = s == 0 ? "left" : "right";
        if (!jp.contains(key)) continue;
        const json& js = jp[key];
        if (!js.is_object()) r.fail(ip + "." + key, "expected an object");
        r.allowed(js, ip + "." + key, kAttributeKeys);
        r.attributes(js, ip + "." + key, a[s]);
      }
    } else {
      r.fail(ip, "expected [x, y], [x, y, extent, height] or an object");
    }
    dc.curve.points.push_back(q);
    dc.curve.corner.push_back(corner);
    for (int s = 0; s < 2; ++s) {
      check_attributes(a[s], ip + "." + side_name(static_cast<Side>(s)), r.source);
      dc.attributes[s].push_back(a[s]);
    }
  }
  if (!dc.curve.closed && n > 0) {
    dc.curve.corner.front() = false;  // end points are always piece boundaries
    dc.curve.corner.back() = false;
  }
  for (int i = 0; i + 1 < n + (dc.curve.closed ? 1 : 0); ++i) {
    if (dc.curve.points[i] == dc.curve.points[(i + 1) % n])
      r.fail(pp + "[" + std::to_string((i + 1) % n) + "]",
             "coincides with the previous control point " + fmt(dc.curve.points[i]) + "; remove one of them");
  }
  return dc;
}

constexpr double kMaxMaskPixels = 16777216;  // 2^24

/// Boundary edges of the set pixels of a raster mask.
std::vector<std::pair<Vec2, Vec2>> mask_to_segments(const Reader& r, const json& jm, const std::string& path) {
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

Drawing parse_drawing(const std::string& text, const std::string& source) {
  Reader r{source, text};
  // depth, repeated keys, numbers and syntax: core/json_read.h
  json j = surf2d::parse_json_text(text, source);
  Drawing d;
  d.source = source;
  const json* curves = nullptr;
  SideAttributes base;
  if (j.is_array()) {
    curves = &j;
  } else if (j.is_object()) {
    r.allowed(j, "$", {"version", "profile", "domain", "defaults", "barriers", "barrier_mask", "curves"});
    if (j.contains("version") && !(j["version"].is_number_integer() && j["version"].get<int>() == 1))
      r.fail("$.version", "only version 1 is supported");
    if (j.contains("profile")) {
      const std::string p = r.string(j["profile"], "$.profile");
      if (p == "shading") d.profile = Profile::Shading;
      else if (p == "cornsweet") d.profile = Profile::Cornsweet;
      else r.fail("$.profile", "expected \"shading\" (4 rows) or \"cornsweet\" (3 rows), got \"" + p + "\"");
    }
    if (j.contains("domain")) {
      const json& jd = j["domain"];
      if (!jd.is_array() || jd.size() != 4) r.fail("$.domain", "expected [x0, y0, x1, y1]");
      d.domain = {r.finite(jd[0], "$.domain[0]"), r.finite(jd[1], "$.domain[1]"), r.finite(jd[2], "$.domain[2]"),
                  r.finite(jd[3], "$.domain[3]")};
      if (!(d.domain.x0 < d.domain.x1 && d.domain.y0 < d.domain.y1))
        r.fail("$.domain", "needs x0 < x1 and y0 < y1");
    }
    if (j.contains("defaults")) {
      if (!j["defaults"].is_object()) r.fail("$.defaults", "expected an object");
      r.allowed(j["defaults"], "$.defaults", kAttributeKeys);
      r.attributes(j["defaults"], "$.defaults", base);
    }
    if (j.contains("barriers")) {
      const json& jb = j["barriers"];
      if (!jb.is_array()) r.fail("$.barriers", "expected a list of polylines");
      for (size_t b = 0; b < jb.size(); ++b) {
        const std::string bp = "$.barriers[" + std::to_string(b) + "]";
        if (!jb[b].is_array() || jb[b].size() < 2) r.fail(bp, "expected a polyline of at least 2 points");
        std::vector<Vec2> line;
        for (size_t i = 0; i < jb[b].size(); ++i) line.push_back(r.point(jb[b][i], bp + "[" + std::to_string(i) + "]"));
        d.barriers.push_back(std::move(line));
      }
    }
    if (j.contains("barrier_mask")) d.mask_segments = mask_to_segments(r, j["barrier_mask"], "$.barrier_mask");
    if (!j.contains("curves")) r.fail("$", "missing \"curves\" (the drawing is empty)");
    curves = &j["curves"];
  } else {
    r.fail("$", "expected an object with \"curves\" or a list of curves");
  }
  if (!curves->is_array()) r.fail("$.curves", "expected a list of curves");
  if (curves->empty()) r.fail("$.curves", "the drawing is empty: give at least one curve");
  for (size_t c = 0; c < curves->size(); ++c)
    d.curves.push_back(parse_curve(r, (*curves)[c], "$.curves[" + std::to_string(c) + "]", base));
  validate_drawing(d);
  return d;
}

Drawing read_drawing(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError(path.string() + ": read failed");
  const std::string text = ss.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw ParseError(path.string(), 0, "empty file");
  return parse_drawing(text, path.string());
}

std::string drawing_to_json(const Drawing& d) {
  json j;
  j["version"] = 1;
  j["profile"] = d.profile == Profile::Shading ? "shading" : "cornsweet";
  if (!d.domain.empty()) j["domain"] = {d.domain.x0, d.domain.y0, d.domain.x1, d.domain.y1};
  if (!d.barriers.empty() || !d.mask_segments.empty()) {
    json jb = json::array();
    for (const auto& line : d.barriers) {
      json jl = json::array();
      for (Vec2 p : line) jl.push_back({p.x, p.y});
      jb.push_back(jl);
    }
    // a raster mask is written as its boundary edges (2-point barriers)
    for (const auto& [a, b] : d.mask_segments) jb.push_back(json::array({{a.x, a.y}, {b.x, b.y}}));
    j["barriers"] = jb;
  }
  json jcs = json::array();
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
    return o;
  };
  for (const DrawingCurve& c : d.curves) {
    json jc;
    if (!c.name.empty()) jc["name"] = c.name;
    jc["closed"] = c.curve.closed;
    jc["kind"] = c.kind == CurveKind::Boundary ? "boundary" : "slope";
    jc["ends"] = c.ends == EndStyle::Fade ? "fade" : "sharp";
    jc["left"] = {{"enabled", c.enabled[0]}};
    jc["right"] = {{"enabled", c.enabled[1]}};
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
    jcs.push_back(jc);
  }
  j["curves"] = jcs;
  return j.dump(1) + "\n";
}

void write_drawing(const Drawing& drawing, const std::filesystem::path& path) {
  const std::string text = drawing_to_json(drawing);
  write_bytes_atomic(path, text);
}

namespace {

/// Sort-and-sweep over segment bounding boxes; calls f(i, j) for each pair
/// whose boxes overlap.
template <class F>
void sweep_pairs(const std::vector<Segment>& segs, F&& f) {
  std::vector<int> order(segs.size());
  for (size_t i = 0; i < segs.size(); ++i) order[i] = static_cast<int>(i);
  auto x0 = [&](int i) { return std::min(segs[i].a.x, segs[i].b.x); };
  auto x1 = [&](int i) { return std::max(segs[i].a.x, segs[i].b.x); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return x0(a) < x0(b); });
  std::vector<int> active;
  for (int i : order) {
    const double xi = x0(i);
    active.erase(std::remove_if(active.begin(), active.end(), [&](int k) { return x1(k) < xi; }), active.end());
    const double y0 = std::min(segs[i].a.y, segs[i].b.y), y1 = std::max(segs[i].a.y, segs[i].b.y);
    for (int k : active) {
      const double ky0 = std::min(segs[k].a.y, segs[k].b.y), ky1 = std::max(segs[k].a.y, segs[k].b.y);
      if (ky1 < y0 || ky0 > y1) continue;
      if (!f(std::min(i, k), std::max(i, k))) return;
    }
    active.push_back(i);
  }
}

/// A touch at a point that is an end point of both segments, exactly
/// coincident, is fine between consecutive segments of one curve and, at a
/// junction, at a piece end (open-curve end point or tagged corner) of both.
struct TouchRules {
  std::vector<int> last_index;   ///< per curve: largest segment index
  std::vector<bool> closed;
  std::vector<std::set<std::pair<double, double>>> ends;  ///< per curve: piece-end points
};

bool allowed_touch(const Segment& s, const Segment& t, Vec2 p, const TouchRules& r) {
  if (!((p == s.a || p == s.b) && (p == t.a || p == t.b))) return false;
  if (s.curve == t.curve) {
    const int d = std::abs(s.index - t.index);
    if (d == 1) return true;
    if (r.closed[s.curve] && d == r.last_index[s.curve]) return true;
  }
  const std::pair<double, double> key{p.x, p.y};
  return r.ends[s.curve].count(key) && r.ends[t.curve].count(key) && s.curve != t.curve;
}

void crossings_of(const std::vector<Segment>& segs, const TouchRules& rules, bool polygon, int limit,
                  std::vector<Crossing>& out) {
  sweep_pairs(segs, [&](int i, int k) {
    const Segment &s = segs[i], &t = segs[k];
    Vec2 w;
    const SegmentContact c = segment_contact(s.a, s.b, t.a, t.b, &w);
    if (c == SegmentContact::None) return true;
    if (c == SegmentContact::Touch && allowed_touch(s, t, w, rules)) return true;
    out.push_back({std::min(s.curve, t.curve), std::max(s.curve, t.curve), w, polygon});
    return static_cast<int>(out.size()) < limit;
  });
}

}  // namespace

std::vector<Crossing> find_crossings(const Drawing& drawing, int limit) {
  std::vector<Segment> curve_segs, poly_segs;
  const int nc = static_cast<int>(drawing.curves.size());
  TouchRules sampled, polys;
  for (TouchRules* r : {&sampled, &polys}) {
    r->last_index.assign(nc, 0);
    r->closed.assign(nc, false);
    r->ends.resize(nc);
  }
  for (int c = 0; c < nc; ++c) {
    const Curve& cv = drawing.curves[c].curve;
    auto s = sample(cv, c, 8);
    auto p = control_polygon(cv, c);
    sampled.last_index[c] = static_cast<int>(s.size()) - 1;
    polys.last_index[c] = static_cast<int>(p.size()) - 1;
    sampled.closed[c] = polys.closed[c] = cv.closed;
    const int n = static_cast<int>(cv.points.size());
    for (int i = 0; i < n; ++i)
      if (cv.corner[i] || (!cv.closed && (i == 0 || i == n - 1))) {
        sampled.ends[c].insert({cv.points[i].x, cv.points[i].y});
        polys.ends[c].insert({cv.points[i].x, cv.points[i].y});
      }
    curve_segs.insert(curve_segs.end(), s.begin(), s.end());
    poly_segs.insert(poly_segs.end(), p.begin(), p.end());
  }
  std::vector<Crossing> out;
  crossings_of(curve_segs, sampled, false, limit, out);
  if (static_cast<int>(out.size()) < limit) crossings_of(poly_segs, polys, true, limit, out);
  return out;
}

namespace {

/// The numeric range the construction's tolerances handle (docs/drawing.md,
/// "Numeric range"): coordinates up to kMaxCoordinate in magnitude, a drawing
/// (and domain) at least kMinSize across, a domain at most kMaxDomainRatio
/// times the curves' size, coordinates at most kMaxOffsetRatio times the
/// working scale away from the origin (else rounding swallows the geometry),
/// and consecutive control points at least kMinSpacing times the scale apart.
constexpr double kMaxCoordinate = 1e15;
constexpr double kMinSize = 1e-9;  // the tolerances are relative; this keeps squared lengths normal
constexpr double kMaxDomainRatio = 1e6;
constexpr double kMaxOffsetRatio = 1e6;
constexpr double kMinSpacing = 1e-8;

double diagonal(const Box2& b) { return std::hypot(b.x1 - b.x0, b.y1 - b.y0); }

void check_scale(const Drawing& drawing) {
  const std::string& src = drawing.source;
  auto point_path = [](size_t c, size_t i) {
    return "$.curves[" + std::to_string(c) + "].points[" + std::to_string(i) + "]";
  };
  Box2 box;
  double far = 0;  // largest coordinate magnitude
  for (size_t c = 0; c < drawing.curves.size(); ++c)
    for (size_t i = 0; i < drawing.curves[c].curve.points.size(); ++i) {
      const Vec2 q = drawing.curves[c].curve.points[i];
      if (std::abs(q.x) > kMaxCoordinate || std::abs(q.y) > kMaxCoordinate)
        throw InputError(src + ": " + point_path(c, i) + ": " + fmt(q) + " is too far from the origin (|x|, |y| must be <= " +
                         fmt(kMaxCoordinate) + "); translate or scale the drawing");
      box.add(q);
      far = std::max({far, std::abs(q.x), std::abs(q.y)});
    }
  for (size_t b = 0; b < drawing.barriers.size(); ++b)
    for (size_t i = 0; i < drawing.barriers[b].size(); ++i) {
      const Vec2 q = drawing.barriers[b][i];
      if (std::abs(q.x) > kMaxCoordinate || std::abs(q.y) > kMaxCoordinate)
        throw InputError(src + ": $.barriers[" + std::to_string(b) + "][" + std::to_string(i) + "]: " + fmt(q) +
                         " is too far from the origin (|x|, |y| must be <= " + fmt(kMaxCoordinate) + ")");
    }
  for (const auto& [a, b] : drawing.mask_segments)
    for (Vec2 q : {a, b})
      if (std::abs(q.x) > kMaxCoordinate || std::abs(q.y) > kMaxCoordinate)
        throw InputError(src + ": $.barrier_mask: pixel corner " + fmt(q) + " is too far from the origin (|x|, |y| must be <= " +
                         fmt(kMaxCoordinate) + "); check origin and pixel_size");
  const double size = diagonal(box);
  if (!(size >= kMinSize))
    throw InputError(src + ": $.curves: the control points span only " + fmt(size) + " (bounding-box diagonal); at least " +
                     fmt(kMinSize) + " is needed for the tolerances: scale the drawing up");
  double scale = size;
  if (!drawing.domain.empty()) {
    const Box2& d = drawing.domain;
    const std::string dom = "[" + fmt(d.x0) + ", " + fmt(d.y0) + ", " + fmt(d.x1) + ", " + fmt(d.y1) + "]";
    for (double v : {d.x0, d.y0, d.x1, d.y1})
      if (std::abs(v) > kMaxCoordinate)
        throw InputError(src + ": $.domain: " + dom + " reaches too far from the origin (|x|, |y| must be <= " +
                         fmt(kMaxCoordinate) + ")");
    const double dd = diagonal(d);
    if (!(dd >= kMinSize))
      throw InputError(src + ": $.domain: " + dom + " is only " + fmt(dd) + " across; at least " + fmt(kMinSize) +
                       " is needed for the tolerances: scale the drawing up");
    if (dd > kMaxDomainRatio * size)
      throw InputError(src + ": $.domain: " + dom + " is " + fmt(dd / size) + " times the size of the curves (at most " +
                       fmt(kMaxDomainRatio) + " is supported); give a smaller domain or omit it");
    scale = std::max(scale, dd);
    far = std::max({far, std::abs(d.x0), std::abs(d.y0), std::abs(d.x1), std::abs(d.y1)});
  }
  if (far > kMaxOffsetRatio * scale)
    throw InputError(src + ": $.curves: the drawing is " + fmt(size) + " across but lies " + fmt(far) +
                     " from the origin; rounding would swallow its geometry: translate it nearer the origin");
  for (size_t c = 0; c < drawing.curves.size(); ++c) {
    const Curve& cv = drawing.curves[c].curve;
    const size_t n = cv.points.size();
    for (size_t i = 0; i + 1 < n + (cv.closed ? 1 : 0); ++i) {
      const size_t k = (i + 1) % n;
      const double gap = norm(cv.points[k] - cv.points[i]);
      if (gap < kMinSpacing * scale)
        throw InputError(src + ": " + point_path(c, k) + ": lies only " + fmt(gap) + " from the previous control point " +
                         fmt(cv.points[i]) + " (at least " + fmt(kMinSpacing) + " x the drawing's size " + fmt(scale) +
                         " is needed); merge or move the points");
    }
  }
}

}  // namespace

void validate_drawing(const Drawing& drawing) {
  const std::string& src = drawing.source;
  if (drawing.curves.empty()) throw InputError(src + ": the drawing is empty: give at least one curve");
  for (size_t c = 0; c < drawing.curves.size(); ++c) {
    const DrawingCurve& dc = drawing.curves[c];
    const std::string cp = "$.curves[" + std::to_string(c) + "]";
    const size_t n = dc.curve.points.size();
    if (n < (dc.curve.closed ? 3u : 2u))
      throw InputError(src + ": " + cp + ": too few control points (" + std::to_string(n) + ")");
    if (dc.curve.corner.size() != n || dc.attributes[0].size() != n || dc.attributes[1].size() != n)
      throw InputError(src + ": " + cp + ": corner tags / attributes do not match the " + std::to_string(n) +
                       " control points");
    for (size_t i = 0; i < n; ++i) {
      const Vec2 q = dc.curve.points[i];
      if (!std::isfinite(q.x) || !std::isfinite(q.y))
        throw InputError(src + ": " + cp + ".points[" + std::to_string(i) + "]: coordinates must be finite");
      for (int s = 0; s < 2; ++s)
        check_attributes(dc.attributes[s][i], cp + ".points[" + std::to_string(i) + "]." + side_name(Side(s)), src);
    }
  }
  check_scale(drawing);
  if (!drawing.domain.empty())
    for (size_t c = 0; c < drawing.curves.size(); ++c)
      for (size_t i = 0; i < drawing.curves[c].curve.points.size(); ++i) {
        const Vec2 q = drawing.curves[c].curve.points[i];
        const Box2& b = drawing.domain;
        if (q.x < b.x0 || q.x > b.x1 || q.y < b.y0 || q.y > b.y1)
          throw InputError(src + ": $.curves[" + std::to_string(c) + "].points[" + std::to_string(i) + "]: " +
                           fmt(q) + " lies outside the domain [" + fmt(b.x0) + ", " + fmt(b.y0) + ", " + fmt(b.x1) +
                           ", " + fmt(b.y1) + "]; enlarge \"domain\" or move the point");
      }
  const std::vector<Crossing> xs = find_crossings(drawing, 4);
  if (!xs.empty()) {
    std::string msg = src + ": ";
    std::vector<std::string> seen;  // one crossing can be found on several segment pairs
    for (size_t k = 0; k < xs.size(); ++k) {
      const Crossing& x = xs[k];
      const std::string a = drawing.curves[x.curve_a].label(x.curve_a);
      const std::string what = x.control_polygon ? "the control polygon of " : "";
      // a T-junction: an open curve's end point on the other curve, away from
      // its end points and corners
      auto open_end = [&](int c) {
        const Curve& cv = drawing.curves[c].curve;
        if (cv.closed) return false;
        const double tol = 1e-9 * (1 + std::abs(x.point.x) + std::abs(x.point.y));
        return norm(cv.points.front() - x.point) <= tol || norm(cv.points.back() - x.point) <= tol;
      };
      std::string item;
      if (x.curve_a == x.curve_b) {
        item = what + a + " crosses or touches itself at " + fmt(x.point);
      } else if (open_end(x.curve_a) != open_end(x.curve_b)) {
        const int end = open_end(x.curve_a) ? x.curve_a : x.curve_b, other = end == x.curve_a ? x.curve_b : x.curve_a;
        // (the same for the curve and its control polygon: reported once)
        const std::string b = drawing.curves[other].label(other);
        item = "the end point " + fmt(x.point) + " of " + drawing.curves[end].label(end) + " lies on " + b +
               " (a T-junction, not supported: give " + b + " a control point at " + fmt(x.point) +
               " tagged as a corner, so that the curves meet at a shared corner, or move the end point off it)";
      } else {
        item = what + a + " and " + what + drawing.curves[x.curve_b].label(x.curve_b) + " cross at " + fmt(x.point);
      }
      if (std::find(seen.begin(), seen.end(), item) != seen.end()) continue;
      msg += (seen.empty() ? "" : "; ") + item;
      seen.push_back(item);
    }
    msg += ". Curves may meet only at shared end points or corners (junctions); split crossing curves at the "
           "crossing (both must have a control point there, tagged as a corner or as an end point).";
    throw InputError(msg);
  }
}

}  // namespace surf2d::offset
