// Native format: surf2d-gradient-mesh JSON (docs/format.md).
#include <cctype>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/json_read.h"
#include "halfedge/detail/io_formats.h"
#include "halfedge/detail/text_scan.h"
#include "halfedge/json_keys.h"

namespace surf2d::detail {
namespace {

using nlohmann::json;

constexpr const char* kFormatName = "surf2d-gradient-mesh";
constexpr int kVersion = 1;

// A JSON path such as "vertices[12].xy[0]", formatted only when an error is reported.
struct Path {
  const char* a = "";
  long i = -1;
  const char* b = "";
  long j = -1;
  std::string str() const {
    std::string s = a;
    if (i >= 0) s.append("[").append(std::to_string(i)).append("]");
    if (*b) s.append(".").append(b);
    if (j >= 0) s.append("[").append(std::to_string(j)).append("]");
    return s;
  }
};

struct Reader {
  const std::string& file;
  std::string_view text;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw ParseError(file, where.empty() ? 0 : line_of_json_path(text, where), (where.empty() ? "" : where + ": ") + what);
  }
  [[noreturn]] void fail(const Path& where, const std::string& what) const { fail(where.str(), what); }

  void keys(const json& obj, const Path& where, std::initializer_list<const char*> allowed) const {
    if (const std::string* key = unknown_json_key(obj, allowed)) {
      const std::string w = where.str();
      fail(w.empty() ? *key : w + "." + *key,
           unknown_json_key_message(*key, allowed) + "; a newer surf2d may write keys this version does not know");
    }
  }

  double number(const json& j, const Path& where) const {
    if (!j.is_number()) fail(where, "expected a number, found " + std::string(j.type_name()));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(where, "number out of range");
    return v;
  }

  int index(const json& j, const Path& where, int count, const char* what) const {
    if (!j.is_number_integer()) fail(where, std::string("expected an integer ") + what + " index, found " +
                                                (j.is_number() ? j.dump() : std::string(j.type_name())));
    const long long v = j.is_number_unsigned() ? static_cast<long long>(std::min<std::uint64_t>(j.get<std::uint64_t>(), 1ULL << 62))
                                               : j.get<long long>();
    if (v < 0 || v >= count)
      fail(where, std::string(what) + " index " + std::to_string(v) + " out of range (the file has " +
                      std::to_string(count) + " vertices, valid 0.." + std::to_string(count - 1) + ")");
    return static_cast<int>(v);
  }

  /// A crease or corner sharpness: a number >= 0 or "inf".
  double sharpness(const json& j, const Path& where, const char* what) const {
    if (j.is_string()) {
      if (j.get<std::string>() != "inf")
        fail(where, std::string("expected a ") + what + " sharpness (a number >= 0 or \"inf\"), found \"" +
                        j.get<std::string>() + "\"");
      return kInfiniteSharpness;
    }
    if (!j.is_number())
      fail(where, std::string("expected a ") + what + " sharpness (a number >= 0 or \"inf\"), found " + j.type_name());
    const double v = number(j, where);
    if (v < 0)
      fail(where, std::string(what) + " sharpness " + j.dump() + " is negative; use 0 (smooth), a positive number "
                  "(semi-sharp: kept for that many levels) or \"inf\" (sharp)");
    return v;
  }

  const json& array(const json& j, const Path& where) const {
    if (!j.is_array()) fail(where, "expected an array, found " + std::string(j.type_name()));
    return j;
  }
};

}  // namespace

Mesh parse_json(std::string_view text, const std::string& file, Warnings* warnings) {
  return mesh_from_json(parse_json_text(text, file), text, file, warnings);
}

Mesh mesh_from_json(const json& root, std::string_view text, const std::string& file, Warnings*) {
  // (const operator[] needs an existing key: every access follows a contains() test)
  const Reader r{file, text};
  if (!root.is_object()) r.fail("", "expected a JSON object with \"format\": \"" + std::string(kFormatName) + "\"");
  // The format first: a file of another kind must not be reported as one with unknown keys.
  if (root.contains("format") && root["format"].is_string() && root["format"].get<std::string>() != kFormatName)
    r.fail("format", "this is a \"" + root["format"].get<std::string>() + "\" file, not a \"" + kFormatName +
                         "\" (a surf2d gradient mesh)");
  if (!root.contains("format") || !root["format"].is_string())
    r.fail("format", std::string("expected \"format\": \"") + kFormatName + "\" (is this a surf2d gradient mesh?)");
  r.keys(root, Path{}, {"format", "version", "color_space", "vertices", "faces", "weights", "sharpness", "corners",
                    "comment"});
  if (!root.contains("version") || !root["version"].is_number_integer())
    r.fail("version", "expected an integer \"version\" (this reader supports version " + std::to_string(kVersion) + ")");
  const long long version = root["version"].get<long long>();
  if (version > kVersion)
    r.fail("version", "the file has format version " + std::to_string(version) + " but this surf2d reads only up to version " +
                          std::to_string(kVersion) + "; upgrade surf2d");
  if (version < 1) r.fail("version", "invalid version " + std::to_string(version) + " (versions start at 1)");

  Mesh mesh;
  if (root.contains("color_space")) {
    const json& cs = root["color_space"];
    if (!cs.is_string()) r.fail("color_space", "expected \"lab\", \"srgb\" or \"linear\"");
    const auto space = parse_color_space(cs.get<std::string>());
    if (!space) r.fail("color_space", "unknown colour space \"" + cs.get<std::string>() + "\" (use \"lab\", \"srgb\" or \"linear\")");
    mesh.space = *space;
  }
  if (root.contains("comment") && !root["comment"].is_string()) r.fail("comment", "expected a string");

  if (!root.contains("vertices")) r.fail("", "missing \"vertices\"");
  const json& verts = r.array(root["vertices"], Path{"vertices"});
  if (verts.size() > static_cast<size_t>(kMaxElements)) r.fail("vertices", too_many_vertices());
  mesh.positions.reserve(verts.size());
  mesh.colors.reserve(verts.size());
  for (size_t i = 0; i < verts.size(); ++i) {
    const long li = static_cast<long>(i);
    const Path where{"vertices", li};
    const json& v = verts[i];
    if (!v.is_object()) r.fail(where, "expected an object {\"xy\": [x, y], \"rgb\": \"#rrggbb\"}");
    r.keys(v, where, {"xy", "rgb"});
    if (!v.contains("xy")) r.fail(where, "missing \"xy\"");
    const json& xy = r.array(v["xy"], Path{"vertices", li, "xy"});
    if (xy.size() != 2) r.fail(Path{"vertices", li, "xy"}, "expected [x, y], found " + std::to_string(xy.size()) + " values");
    const Vec2 p{r.number(xy[0], Path{"vertices", li, "xy", 0}), r.number(xy[1], Path{"vertices", li, "xy", 1})};
    if (!v.contains("rgb")) r.fail(where, "missing \"rgb\" (\"#rrggbb\" or [r, g, b] in 0..1)");
    const json& rgb = v["rgb"];
    Color3 c{};
    if (rgb.is_string()) {
      const auto hex = parse_hex_color(rgb.get<std::string>());
      if (!hex) r.fail(Path{"vertices", li, "rgb"}, "malformed colour \"" + rgb.get<std::string>() + "\" (use \"#rrggbb\" or \"#rgb\")");
      c = *hex;
    } else if (rgb.is_array()) {
      if (rgb.size() != 3) r.fail(Path{"vertices", li, "rgb"}, "expected [r, g, b], found " + std::to_string(rgb.size()) + " values");
      for (int k = 0; k < 3; ++k)
        c[k] = static_cast<float>(r.number(rgb[k], Path{"vertices", li, "rgb", k}));
    } else {
      r.fail(Path{"vertices", li, "rgb"}, "expected \"#rrggbb\" or [r, g, b], found " + std::string(rgb.type_name()));
    }
    mesh.add_vertex(p, c);
  }
  const int nv = mesh.num_vertices();

  if (!root.contains("faces")) r.fail("", "missing \"faces\"");
  const json& faces = r.array(root["faces"], Path{"faces"});
  for (size_t f = 0; f < faces.size(); ++f) {
    const long lf = static_cast<long>(f);
    const json& face = r.array(faces[f], Path{"faces", lf});
    if (face.size() > static_cast<size_t>(kMaxFaceSize))
      r.fail(Path{"faces", lf}, face_too_large(lf, static_cast<long long>(face.size())));
    if (mesh.face_vertices.size() + face.size() > static_cast<size_t>(kMaxElements)) r.fail(Path{"faces", lf}, too_many_corners());
    for (size_t k = 0; k < face.size(); ++k)
      mesh.face_vertices.push_back(r.index(face[k], Path{"faces", lf, "", static_cast<long>(k)}, nv, "vertex"));
    mesh.face_offsets.push_back(static_cast<int>(mesh.face_vertices.size()));
  }

  // Each element of the optional array root[name]: an object (of the form
  // `shape`) with only the keys `allowed`, handed to f(object, index, path).
  auto each_object = [&](const char* name, const char* shape, std::initializer_list<const char*> allowed,
                         const auto& f) {
    if (!root.contains(name)) return;
    const json& list = r.array(root[name], Path{name});
    for (size_t i = 0; i < list.size(); ++i) {
      const long li = static_cast<long>(i);
      const Path where{name, li};
      const json& o = list[i];
      if (!o.is_object()) r.fail(where, std::string("expected ") + shape);
      r.keys(o, where, allowed);
      f(o, li, where);
    }
  };
  each_object("weights", "{\"from\": a, \"to\": b, \"d\": value}", {"from", "to", "d"},
              [&](const json& w, long li, const Path& where) {
    for (const char* k : {"from", "to", "d"})
      if (!w.contains(k)) r.fail(where, std::string("missing \"") + k + "\"");
    const int a = r.index(w["from"], Path{"weights", li, "from"}, nv, "vertex");
    const int b = r.index(w["to"], Path{"weights", li, "to"}, nv, "vertex");
    const double d = r.number(w["d"], Path{"weights", li, "d"});
    if (!mesh.weights.emplace(std::pair{a, b}, d).second)
      r.fail(where, "duplicate weight for halfedge " + std::to_string(a) + " -> " + std::to_string(b));
  });
  each_object("sharpness", "{\"edge\": [a, b], \"s\": value or \"inf\"}", {"edge", "s"},
              [&](const json& s, long li, const Path& where) {
    if (!s.contains("edge") || !s.contains("s")) r.fail(where, "needs \"edge\" and \"s\"");
    const json& e = r.array(s["edge"], Path{"sharpness", li, "edge"});
    if (e.size() != 2) r.fail(Path{"sharpness", li, "edge"}, "expected [a, b]");
    const int a = r.index(e[0], Path{"sharpness", li, "edge", 0}, nv, "vertex");
    const int b = r.index(e[1], Path{"sharpness", li, "edge", 1}, nv, "vertex");
    const double value = r.sharpness(s["s"], Path{"sharpness", li, "s"}, "crease");
    const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
    if (!mesh.sharpness.emplace(key, value).second)
      r.fail(where, "duplicate sharpness for edge (" + std::to_string(key.first) + ", " + std::to_string(key.second) + ")");
  });
  each_object("corners", "{\"vertex\": v, \"s\": value or \"inf\"}", {"vertex", "s"},
              [&](const json& c, long li, const Path& where) {
    if (!c.contains("vertex") || !c.contains("s")) r.fail(where, "needs \"vertex\" and \"s\"");
    const int v = r.index(c["vertex"], Path{"corners", li, "vertex"}, nv, "vertex");
    const double value = r.sharpness(c["s"], Path{"corners", li, "s"}, "corner");
    if (!mesh.corners.emplace(v, value).second)
      r.fail(where, "duplicate corner sharpness for vertex " + std::to_string(v) + " (give each vertex once)");
  });
  return mesh;
}

namespace {

bool is_byte_value(float c) {
  const long k = std::lround(static_cast<double>(c) * 255);
  return k >= 0 && k <= 255 && static_cast<float>(k / 255.0) == c && !(c == 0 && std::signbit(c));
}

void put_color(std::ostream& out, const Color3& c) {
  if (is_byte_value(c[0]) && is_byte_value(c[1]) && is_byte_value(c[2]))
    out << '"' << to_hex_color(c) << '"';
  else
    out << '[' << format_float(c[0]) << ", " << format_float(c[1]) << ", " << format_float(c[2]) << ']';
}

std::string double_text(double v) {
  if (std::isinf(v)) return v > 0 ? "\"inf\"" : "\"-inf\"";
  return format_double(v);
}

}  // namespace

void write_json(const Mesh& mesh, std::ostream& out) {
  out << "{\n  \"format\": \"" << kFormatName << "\",\n  \"version\": " << kVersion << ",\n  \"color_space\": \""
      << to_string(mesh.space) << "\",\n  \"vertices\": [";
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    out << (v ? ",\n" : "\n") << "    {\"xy\": [" << format_double(mesh.positions[v].x) << ", "
        << format_double(mesh.positions[v].y) << "], \"rgb\": ";
    put_color(out, mesh.colors[v]);
    out << "}";
  }
  out << "\n  ],\n  \"faces\": [";
  for (int f = 0; f < mesh.num_faces(); ++f) {
    out << (f ? ",\n" : "\n") << "    [";
    const auto face = mesh.face(f);
    for (size_t k = 0; k < face.size(); ++k) out << (k ? ", " : "") << face[k];
    out << "]";
  }
  out << "\n  ]";
  // An optional list (per halfedge, edge or vertex): `"name": [` and one item per line.
  auto element_list = [&](const char* name, const auto& values, const auto& item) {
    if (values.empty()) return;
    out << ",\n  \"" << name << "\": [";
    bool first = true;
    for (const auto& [key, v] : values) {
      out << (first ? "\n" : ",\n") << "    ";
      item(key, v);
      first = false;
    }
    out << "\n  ]";
  };
  element_list("weights", mesh.weights, [&](const auto& key, double d) {
    out << "{\"from\": " << key.first << ", \"to\": " << key.second << ", \"d\": " << double_text(d) << "}";
  });
  element_list("sharpness", mesh.sharpness, [&](const auto& key, double sharpness) {
    out << "{\"edge\": [" << key.first << ", " << key.second << "], \"s\": " << double_text(sharpness) << "}";
  });
  element_list("corners", mesh.corners, [&](int vertex, double sharpness) {
    out << "{\"vertex\": " << vertex << ", \"s\": " << double_text(sharpness) << "}";
  });
  out << "\n}\n";
}

}  // namespace surf2d::detail
