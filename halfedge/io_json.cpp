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
      fail(json_member_path(w, *key),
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

  /// "#rrggbb", "#rgb" or [r, g, b] at `where` (array elements at where.j = 0..2).
  Color3 color(const json& rgb, Path where) const {
    Color3 c{};
    if (rgb.is_string()) {
      const auto hex = parse_hex_color(rgb.get<std::string>());
      if (!hex) fail(where, "malformed colour \"" + rgb.get<std::string>() + "\" (use \"#rrggbb\" or \"#rgb\")");
      c = *hex;
    } else if (rgb.is_array()) {
      if (rgb.size() != 3) fail(where, "expected [r, g, b], found " + std::to_string(rgb.size()) + " values");
      for (int k = 0; k < 3; ++k) {
        where.j = k;
        c[k] = static_cast<float>(number(rgb[k], where));
      }
    } else {
      fail(where, "expected \"#rrggbb\" or [r, g, b], found " + std::string(rgb.type_name()));
    }
    return c;
  }

  const json& array(const json& j, const Path& where) const {
    if (!j.is_array()) fail(where, "expected an array, found " + std::string(j.type_name()));
    return j;
  }
};

// "corner_colors": {"interpolation": NAME, "colors": [COLOUR...], "corners":
// [{"face": f, "vertex": v, "color": k}...]} (docs/format.md). Checks what the
// file alone decides (shapes, indices within the table and the vertex count,
// a face index >= 0, duplicates); validate() checks that each (face, vertex) is
// a corner of the mesh.
void read_corner_colors(const Reader& r, const json& cc, Mesh& mesh) {
  const Path where{"corner_colors"};
  if (!cc.is_object())
    r.fail(where, "expected an object {\"interpolation\": \"corners_plus1\", \"colors\": [...], \"corners\": "
                  "[{\"face\": f, \"vertex\": v, \"color\": k}, ...]}, found " + std::string(cc.type_name()));
  r.keys(cc, where, {"interpolation", "colors", "corners"});
  CornerColors& out = mesh.corner_colors;
  if (cc.contains("interpolation")) {
    const json& m = cc["interpolation"];
    const auto mode = m.is_string() ? parse_fvar_interpolation(m.get<std::string>()) : std::nullopt;
    if (!mode)
      r.fail(Path{"corner_colors", -1, "interpolation"},
             "expected one of " + fvar_interpolation_names() + " (OpenSubdiv's face-varying linear interpolation), found " +
                 (m.is_string() ? "\"" + m.get<std::string>() + "\"" : std::string(m.type_name())));
    out.interpolation = *mode;
  }
  if (!cc.contains("colors")) r.fail(where, "missing \"colors\" (the table the corners index: [\"#rrggbb\", ...])");
  if (!cc.contains("corners")) r.fail(where, "missing \"corners\" ([{\"face\": f, \"vertex\": v, \"color\": k}, ...])");
  const json& colors = r.array(cc["colors"], Path{"corner_colors", -1, "colors"});
  if (colors.size() > static_cast<size_t>(kMaxElements)) r.fail(Path{"corner_colors", -1, "colors"}, "too many colours");
  for (size_t k = 0; k < colors.size(); ++k)
    out.colors.push_back(r.color(colors[k], Path{"corner_colors.colors", static_cast<long>(k)}));
  const json& corners = r.array(cc["corners"], Path{"corner_colors", -1, "corners"});
  if (corners.size() > mesh.face_vertices.size())
    r.fail(Path{"corner_colors", -1, "corners"}, "lists " + std::to_string(corners.size()) +
                                                      " corners but the mesh has only " +
                                                      std::to_string(mesh.face_vertices.size()));
  const int nv = mesh.num_vertices(), nc = static_cast<int>(out.colors.size());
  for (size_t i = 0; i < corners.size(); ++i) {
    const long li = static_cast<long>(i);
    const Path at{"corner_colors.corners", li};
    const json& c = corners[i];
    if (!c.is_object()) r.fail(at, "expected {\"face\": f, \"vertex\": v, \"color\": k}");
    r.keys(c, at, {"face", "vertex", "color"});
    for (const char* k : {"face", "vertex", "color"})
      if (!c.contains(k)) r.fail(at, std::string("missing \"") + k + "\"");
    const json& fj = c["face"];
    if (!fj.is_number_integer() || (!fj.is_number_unsigned() && fj.get<long long>() < 0) ||
        (fj.is_number_unsigned() ? fj.get<std::uint64_t>() : static_cast<std::uint64_t>(fj.get<long long>())) >=
            static_cast<std::uint64_t>(mesh.num_faces()))
      r.fail(Path{"corner_colors.corners", li, "face"},
             "expected a face index 0.." + std::to_string(mesh.num_faces() - 1) + " (the file has " +
                 std::to_string(mesh.num_faces()) + " faces), found " + fj.dump());
    const int f = static_cast<int>(fj.get<long long>());
    const int v = r.index(c["vertex"], Path{"corner_colors.corners", li, "vertex"}, nv, "vertex");
    const json& kj = c["color"];
    if (nc == 0) r.fail(Path{"corner_colors.corners", li, "color"}, "the \"colors\" table is empty; add the colour first");
    if (!kj.is_number_integer() || (!kj.is_number_unsigned() && kj.get<long long>() < 0) ||
        (kj.is_number_unsigned() ? kj.get<std::uint64_t>() : static_cast<std::uint64_t>(kj.get<long long>())) >=
            static_cast<std::uint64_t>(nc))
      r.fail(Path{"corner_colors.corners", li, "color"},
             "expected an index into \"colors\" (0.." + std::to_string(nc - 1) + "), found " + kj.dump());
    if (!out.corners.emplace(std::pair{f, v}, static_cast<int>(kj.get<long long>())).second)
      r.fail(at, "duplicate corner (face " + std::to_string(f) + ", vertex " + std::to_string(v) + ") (give each corner once)");
  }
}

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
                    "corner_colors", "comment"});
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
    mesh.add_vertex(p, r.color(v["rgb"], Path{"vertices", li, "rgb"}));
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
  if (root.contains("corner_colors")) read_corner_colors(r, root["corner_colors"], mesh);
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
  if (!mesh.corner_colors.empty() || !mesh.corner_colors.colors.empty()) {
    const CornerColors& cc = mesh.corner_colors;
    out << ",\n  \"corner_colors\": {\n    \"interpolation\": \"" << to_string(cc.interpolation) << "\",\n    \"colors\": [";
    for (size_t k = 0; k < cc.colors.size(); ++k) {
      out << (k ? ", " : "");
      put_color(out, cc.colors[k]);
    }
    out << "],\n    \"corners\": [";
    bool first = true;
    for (const auto& [key, k] : cc.corners) {
      out << (first ? "\n" : ",\n") << "      {\"face\": " << key.first << ", \"vertex\": " << key.second
          << ", \"color\": " << k << "}";
      first = false;
    }
    out << (first ? "]" : "\n    ]") << "\n  }";
  }
  out << "\n}\n";
}

}  // namespace surf2d::detail
