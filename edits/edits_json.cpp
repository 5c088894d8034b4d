#include "edits/edits_json.h"

#include <cmath>
#include <initializer_list>
#include <sstream>

#include "core/errors.h"
#include "core/json_read.h"
#include "halfedge/json_keys.h"

namespace surf2d {
namespace {

using nlohmann::json;

struct Reader {
  const std::string& file;
  std::string_view text;  // the whole file, for line numbers; may be empty

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw ParseError(file, text.empty() ? 0 : line_of_json_path(text, where), where + ": " + what);
  }
  void keys(const json& obj, const std::string& where, std::initializer_list<const char*> allowed) const {
    if (!obj.is_object()) fail(where, "expected an object, found " + std::string(obj.type_name()));
    if (const std::string* key = unknown_json_key(obj, allowed))
      fail(json_member_path(where, *key), unknown_json_key_message(*key, allowed));
  }
  double number(const json& j, const std::string& where) const {
    if (!j.is_number()) fail(where, "expected a number, found " + std::string(j.type_name()));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(where, "number out of range");
    return v;
  }
  int index(const json& j, const std::string& where) const {
    if (!j.is_number_integer())
      fail(where, "expected a non-negative integer, found " + (j.is_number() ? j.dump() : std::string(j.type_name())));
    if (j.is_number_unsigned() ? j.get<std::uint64_t>() > 0x7fffffffULL
                               : (j.get<long long>() < 0 || j.get<long long>() > 0x7fffffffLL))
      fail(where, "index " + j.dump() + " out of range (must be 0 .. 2^31-1)");
    return static_cast<int>(j.get<long long>());
  }
  double bounded(const json& j, const std::string& where, double limit, const char* what) const {
    const double v = number(j, where);
    if (std::fabs(v) > limit)
      fail(where, std::string(what) + " " + j.dump() + " is absurd (its magnitude must be at most " +
                      (std::ostringstream() << limit).str() + ")");
    return v;
  }
  std::array<double, 3> triple(const json& j, const std::string& where) const {
    if (!j.is_array() || j.size() != 3) fail(where, "expected an array of three numbers");
    return {number(j[0], where + "[0]"), number(j[1], where + "[1]"), number(j[2], where + "[2]")};
  }
  Color3 color(const json& j, const std::string& where) const {
    if (j.is_string()) {
      auto c = parse_hex_color(j.get<std::string>());
      if (!c) fail(where, "malformed colour \"" + j.get<std::string>() + "\" (use \"#rrggbb\" or [r, g, b] in [0,1])");
      return *c;
    }
    const auto t = triple(j, where);
    Color3 c{};
    for (int i = 0; i < 3; ++i) {
      if (t[i] < 0 || t[i] > 1) fail(where, "colour component " + json(t[i]).dump() + " outside [0, 1]");
      c[i] = static_cast<float>(t[i]);
      if (static_cast<double>(c[i]) != t[i] && std::abs(static_cast<double>(c[i]) - t[i]) > 1e-6)
        fail(where, "colour component " + json(t[i]).dump() + " is not representable");
    }
    return c;
  }
};

bool is_byte_value(float c) {
  const long k = std::lround(static_cast<double>(c) * 255);
  return k >= 0 && k <= 255 && static_cast<float>(k / 255.0) == c && !(c == 0 && std::signbit(c));
}

json color_json(const Color3& c) {
  if (is_byte_value(c[0]) && is_byte_value(c[1]) && is_byte_value(c[2])) return to_hex_color(c);
  return json::array({static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])});
}

json record_json(int level, int vertex, const VertexEdit& e) {
  json r = json::object();
  r["level"] = level;
  r["vertex"] = vertex;
  if (e.has_move()) r["move"] = json::array({e.move.x, e.move.y});
  if (e.color_mode == ColorEditMode::Offset)
    r["color_offset"] = json::array({e.color_offset[0], e.color_offset[1], e.color_offset[2]});
  if (e.color_mode == ColorEditMode::Pin) r["pin"] = color_json(e.pin);
  return r;
}

// nlohmann orders object keys alphabetically; records are written by hand so
// that "level" and "vertex" come first.
std::string record_text(int level, int vertex, const VertexEdit& e) {
  std::string s = "{\"level\": " + std::to_string(level) + ", \"vertex\": " + std::to_string(vertex);
  if (e.has_move()) s += ", \"move\": [" + json(e.move.x).dump() + ", " + json(e.move.y).dump() + "]";
  if (e.color_mode == ColorEditMode::Offset)
    s += ", \"color_offset\": [" + json(e.color_offset[0]).dump() + ", " + json(e.color_offset[1]).dump() + ", " +
         json(e.color_offset[2]).dump() + "]";
  if (e.color_mode == ColorEditMode::Pin) {
    const json c = color_json(e.pin);
    s += ", \"pin\": " + (c.is_string() ? c.dump() : "[" + json(c[0]).dump() + ", " + json(c[1]).dump() + ", " +
                                                         json(c[2]).dump() + "]");
  }
  return s + "}";
}

}  // namespace

json edits_to_json(const Edits& edits) {
  json vertices = json::array();
  for (const auto& [key, e] : edits.vertices) vertices.push_back(record_json(key.first, key.second, e));
  return json{{"scheme", to_string(edits.scheme)}, {"color_space", to_string(edits.space)}, {"vertices", vertices}};
}

std::string format_edits_json(const Edits& edits) {
  std::ostringstream out;
  out << "{\n    \"scheme\": \"" << to_string(edits.scheme) << "\",\n    \"color_space\": \"" << to_string(edits.space)
      << "\",\n    \"vertices\": [";
  bool first = true;
  for (const auto& [key, e] : edits.vertices) {
    out << (first ? "\n" : ",\n") << "      " << record_text(key.first, key.second, e);
    first = false;
  }
  out << (first ? "]" : "\n    ]") << "\n  }";
  return out.str();
}

Edits edits_from_json(const json& j, const std::string& file, std::string_view text) {
  Reader r{file, text};
  const std::string root = "edits";
  r.keys(j, root, {"scheme", "color_space", "vertices"});
  Edits edits;
  // An enum value given by name: `parse` of the string, else an error naming the choices.
  auto named = [&](const char* key, auto parse, const char* what, const char* choices) {
    const json& s = j[key];
    decltype(parse(std::string_view{})) value;
    if (s.is_string()) value = parse(s.get<std::string>());
    if (!value) r.fail(root + "." + key, std::string("unknown ") + what + " " + s.dump() + " (use " + choices + ")");
    return *value;
  };
  if (j.contains("scheme"))
    edits.scheme = named("scheme", parse_scheme, "scheme", "\"ternary\", \"binary\" or \"catmull-clark\"");
  if (j.contains("color_space"))
    edits.space = named("color_space", parse_color_space, "colour space", "\"lab\", \"srgb\" or \"linear\"");
  if (!j.contains("vertices")) return edits;
  const json& list = j["vertices"];
  if (!list.is_array()) r.fail(root + ".vertices", "expected an array, found " + std::string(list.type_name()));
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = root + ".vertices[" + std::to_string(i) + "]";
    const json& v = list[i];
    r.keys(v, where, {"level", "vertex", "move", "color_offset", "pin"});
    if (!v.contains("level")) r.fail(where, "missing \"level\"");
    if (!v.contains("vertex")) r.fail(where, "missing \"vertex\"");
    const int level = r.index(v["level"], where + ".level");
    const int vertex = r.index(v["vertex"], where + ".vertex");
    VertexEdit e;
    if (v.contains("move")) {
      const json& m = v["move"];
      if (!m.is_array() || m.size() != 2) r.fail(where + ".move", "expected [dx, dy]");
      e.move = {r.bounded(m[0], where + ".move[0]", kMaxEditMove, "move"),
                r.bounded(m[1], where + ".move[1]", kMaxEditMove, "move")};
    }
    if (v.contains("color_offset") && v.contains("pin"))
      r.fail(where, "has both \"color_offset\" and \"pin\"; a vertex's colour is either offset or pinned");
    if (v.contains("color_offset")) {
      e.color_mode = ColorEditMode::Offset;
      const json& c = v["color_offset"];
      if (!c.is_array() || c.size() != 3) r.fail(where + ".color_offset", "expected an array of three numbers");
      for (int k = 0; k < 3; ++k)
        e.color_offset[k] = r.bounded(c[k], where + ".color_offset[" + std::to_string(k) + "]",
                                      kMaxEditColorOffset, "colour offset");
    }
    if (v.contains("pin")) {
      e.color_mode = ColorEditMode::Pin;
      e.pin = r.color(v["pin"], where + ".pin");
    }
    if (edits.vertices.count({level, vertex}))
      r.fail(where, "a second edit of level " + std::to_string(level) + " vertex " + std::to_string(vertex) +
                        " (merge them into one record)");
    if (e.empty()) continue;  // a record that changes nothing
    edits.vertices[{level, vertex}] = e;
  }
  return edits;
}

}  // namespace surf2d
