// Reading the control meshes `surf2d offset` writes (control_mesh.h): the
// JSON "surf2d-control-meshes" format, its OBJ (one `o` group per mesh) and
// its ascii PLY (vertex x y z [weight], face vertex_indices [mesh]).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/json_read.h"
#include "core/utf8.h"
#include "halfedge/detail/text_scan.h"
#include "offset/control_mesh.h"

namespace surf2d::offset {
namespace {

using nlohmann::json;

bool starts_with(std::string_view text, std::string_view prefix) {
  return text.size() >= prefix.size() && text.compare(0, prefix.size(), prefix) == 0;
}

/// The checks every mesh gets, whichever format it came from.
void finish_mesh(ControlMesh& cm, const std::string& file, long line) {
  const int n = cm.mesh.num_vertices();
  if (cm.weights.empty()) cm.weights.assign(n, 1.0);
  if (static_cast<int>(cm.heights.size()) != n || static_cast<int>(cm.weights.size()) != n)
    throw ParseError(file, line, "mesh \"" + cm.name + "\": " + std::to_string(n) + " vertices but " +
                                     std::to_string(cm.weights.size()) + " weights");
  if (cm.mesh.num_faces() == 0) throw ParseError(file, line, "mesh \"" + cm.name + "\" has no faces");
}

std::vector<ControlMesh> read_json(std::string_view text, const std::string& file) {
  const json root = parse_json_text(text, file);
  auto fail = [&](const std::string& where, const std::string& what) {
    throw ParseError(file, where.empty() ? 0 : line_of_json_path(text, where), (where.empty() ? "" : where + ": ") + what);
  };
  if (!root.is_object() || !root.contains("format") || root["format"] != "surf2d-control-meshes")
    fail("", "expected a JSON object with \"format\": \"surf2d-control-meshes\"");
  for (auto it = root.begin(); it != root.end(); ++it)
    if (it.key() != "format" && it.key() != "version" && it.key() != "meshes")
      fail(json_member_path("", it.key()), "unknown key \"" + it.key() + "\" (allowed: \"format\", \"version\", \"meshes\")");
  if (!root.contains("version") || !root["version"].is_number_integer() || root["version"].get<long long>() != 1)
    fail("version", "expected \"version\": 1 (this surf2d reads version 1 of surf2d-control-meshes)");
  if (!root.contains("meshes") || !root["meshes"].is_array()) fail("meshes", "expected an array of meshes");
  std::vector<ControlMesh> out;
  const json& meshes = root["meshes"];
  for (size_t k = 0; k < meshes.size(); ++k) {
    const std::string at = "meshes[" + std::to_string(k) + "]";
    const json& m = meshes[k];
    if (!m.is_object()) fail(at, "expected an object");
    for (auto it = m.begin(); it != m.end(); ++it) {
      static const char* const allowed[] = {"name", "curve", "side", "rows", "vertices", "weights", "faces"};
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok)
        fail(json_member_path(at, it.key()), "unknown key \"" + it.key() +
                                      "\" (allowed: name, curve, side, rows, vertices, weights, faces)");
    }
    ControlMesh cm;
    if (m.contains("name") && !m["name"].is_string()) fail(at + ".name", "expected a string");
    cm.name = m.contains("name") ? m["name"].get<std::string>() : "mesh" + std::to_string(k);
    if (m.contains("curve")) {
      if (!m["curve"].is_number_integer()) fail(at + ".curve", "expected an integer");
      cm.curve = static_cast<int>(std::clamp<long long>(m["curve"].get<long long>(), -1, 1 << 30));
    }
    if (m.contains("side")) {
      const json& s = m["side"];
      if (s == "left") cm.side = 0;
      else if (s == "right") cm.side = 1;
      else if (s == "both") cm.side = 2;
      else fail(at + ".side", "expected \"left\", \"right\" or \"both\"");
    }
    if (m.contains("rows")) {
      if (!m["rows"].is_number_integer() || (m["rows"] != 3 && m["rows"] != 4)) fail(at + ".rows", "expected 3 or 4");
      cm.rows = m["rows"].get<int>();
    }
    if (!m.contains("vertices") || !m["vertices"].is_array()) fail(at + ".vertices", "expected an array of [x, y, z]");
    const json& vs = m["vertices"];
    if (vs.size() > static_cast<size_t>(detail::kMaxElements)) fail(at + ".vertices", detail::too_many_vertices());
    for (size_t i = 0; i < vs.size(); ++i) {
      const std::string vat = at + ".vertices[" + std::to_string(i) + "]";
      const json& v = vs[i];
      if (!v.is_array() || v.size() != 3) fail(vat, "expected [x, y, z]");
      double c[3];
      for (int d = 0; d < 3; ++d) {
        if (!v[d].is_number() || !std::isfinite(v[d].get<double>())) fail(vat, "expected three finite numbers");
        c[d] = v[d].get<double>();
      }
      cm.mesh.add_vertex({c[0], c[1]}, Color3{0.5f, 0.5f, 0.5f});
      cm.heights.push_back(c[2]);
    }
    if (m.contains("weights")) {
      const json& ws = m["weights"];
      if (!ws.is_array() || ws.size() != vs.size())
        fail(at + ".weights", "expected one weight per vertex (" + std::to_string(vs.size()) + ")");
      for (size_t i = 0; i < ws.size(); ++i) {
        if (!ws[i].is_number() || !std::isfinite(ws[i].get<double>()) || ws[i].get<double>() <= 0)
          fail(at + ".weights[" + std::to_string(i) + "]", "expected a positive finite number");
        cm.weights.push_back(ws[i].get<double>());
      }
    }
    if (!m.contains("faces") || !m["faces"].is_array()) fail(at + ".faces", "expected an array of faces");
    const json& fs = m["faces"];
    for (size_t f = 0; f < fs.size(); ++f) {
      const std::string fat = at + ".faces[" + std::to_string(f) + "]";
      if (!fs[f].is_array() || fs[f].size() < 3) fail(fat, "expected a list of at least 3 vertex indices");
      std::vector<int> face;
      for (const json& i : fs[f]) {
        if (!i.is_number_integer() || i.get<long long>() < 0 || i.get<long long>() >= static_cast<long long>(vs.size()))
          fail(fat, "vertex index " + i.dump() + " out of range (the mesh has " + std::to_string(vs.size()) +
                        " vertices, 0-based)");
        face.push_back(i.get<int>());
      }
      cm.mesh.add_face(std::span<const int>(face.data(), face.size()));
    }
    finish_mesh(cm, file, line_of_json_path(text, at));
    out.push_back(std::move(cm));
  }
  if (out.empty()) fail("meshes", "no meshes");
  return out;
}

std::vector<ControlMesh> read_obj(std::string_view text, const std::string& file) {
  std::vector<ControlMesh> out;
  std::vector<long> first_line;
  int base = 0;  // global index (0-based) of the current mesh's first vertex
  detail::LineReader lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const long ln = lines.line_number();
    const auto tok = detail::split_tokens(line);
    if (tok.empty() || tok[0].front() == '#') continue;
    auto fail = [&](const std::string& what) -> void { throw ParseError(file, ln, what); };
    if (tok[0] == "o" || tok[0] == "g") {
      if (!out.empty()) base += out.back().mesh.num_vertices();
      out.emplace_back();
      if (tok.size() > 1 && !valid_utf8(tok[1]))
        fail("the mesh name " + quoted_text(tok[1], 40, QuoteBytes::Ascii) +
             " is not UTF-8 text; rename the 'o' group (names are written to JSON, which needs UTF-8)");
      out.back().name = tok.size() > 1 ? std::string(tok[1]) : "mesh" + std::to_string(out.size() - 1);
      first_line.push_back(ln);
    } else if (tok[0] == "v") {
      if (out.empty()) fail("a vertex before the first 'o NAME' line (surf2d offset writes one o group per mesh)");
      if (tok.size() != 4) fail("expected 'v x y z' (z = height)");
      double c[3];
      for (int d = 0; d < 3; ++d) {
        const auto v = detail::parse_double(tok[d + 1]);
        if (!v) fail("'" + std::string(tok[d + 1]) + "' is not a finite number");
        c[d] = *v;
      }
      if (out.back().mesh.num_faces() > 0) fail("a vertex after the faces of mesh \"" + out.back().name + "\"");
      out.back().mesh.add_vertex({c[0], c[1]}, Color3{0.5f, 0.5f, 0.5f});
      out.back().heights.push_back(c[2]);
    } else if (tok[0] == "f") {
      if (out.empty()) fail("a face before the first 'o NAME' line");
      ControlMesh& cm = out.back();
      if (tok.size() < 4) fail("a face needs at least 3 vertices");
      std::vector<int> face;
      for (size_t i = 1; i < tok.size(); ++i) {
        const auto idx = detail::parse_integer(tok[i].substr(0, tok[i].find('/')));
        const int n = cm.mesh.num_vertices();
        if (!idx || *idx <= base || *idx > base + n)
          fail("vertex " + std::string(tok[i]) + " is not one of mesh \"" + cm.name + "\"'s vertices (" +
               std::to_string(base + 1) + ".." + std::to_string(base + n) + ", numbered from 1 over the file)");
        face.push_back(static_cast<int>(*idx - 1 - base));
      }
      cm.mesh.add_face(std::span<const int>(face.data(), face.size()));
    } else {
      fail("unexpected '" + std::string(tok[0]) + "' line in a surf2d control-mesh OBJ (o, v x y z, f)");
    }
  }
  for (size_t k = 0; k < out.size(); ++k) finish_mesh(out[k], file, first_line[k]);
  if (out.empty()) throw ParseError(file, 0, "no meshes ('o NAME' groups)");
  return out;
}

std::vector<ControlMesh> read_ply(std::string_view text, const std::string& file) {
  detail::LineReader lines(text);
  std::string_view line;
  long nv = -1, nf = -1;
  std::vector<std::string> vprops;
  std::vector<std::string> fprops;  // after the index list
  std::string element;
  bool ascii = false, list_seen = false;
  while (true) {
    if (!lines.next(line)) throw ParseError(file, lines.line_number(), "the header has no end_header");
    const long ln = lines.line_number();
    const auto tok = detail::split_tokens(line);
    if (tok.empty()) continue;
    if (tok[0] == "end_header") break;
    if (tok[0] == "format") {
      ascii = tok.size() > 1 && tok[1] == "ascii";
      if (!ascii) throw ParseError(file, ln, "only ascii PLY control meshes are read (surf2d offset writes ascii)");
    } else if (tok[0] == "element" && tok.size() == 3) {
      element = std::string(tok[1]);
      const auto n = detail::parse_integer(tok[2]);
      if (!n || *n < 0 || *n > detail::kMaxElements) throw ParseError(file, ln, "bad element count");
      if (element == "vertex") nv = static_cast<long>(*n);
      else if (element == "face") nf = static_cast<long>(*n);
      else throw ParseError(file, ln, "unexpected element '" + element + "' (vertex and face only)");
    } else if (tok[0] == "property") {
      if (element == "vertex") {
        if (tok.size() != 3) throw ParseError(file, ln, "expected 'property TYPE NAME'");
        vprops.emplace_back(tok[2]);
      } else if (element == "face") {
        if (tok.size() == 5 && tok[1] == "list") {
          if (tok[4] != "vertex_indices" && tok[4] != "vertex_index")
            throw ParseError(file, ln, "expected the list vertex_indices");
          if (list_seen || !fprops.empty()) throw ParseError(file, ln, "the face's list must come first");
          list_seen = true;
        } else if (tok.size() == 3) {
          fprops.emplace_back(tok[2]);
        } else {
          throw ParseError(file, ln, "expected 'property TYPE NAME'");
        }
      }
    }
  }
  if (!ascii || nv < 0 || nf < 0 || !list_seen)
    throw ParseError(file, 0, "expected an ascii PLY with elements vertex and face (vertex_indices)");
  int ix = -1, iy = -1, iz = -1, iw = -1, imesh = -1;
  for (size_t i = 0; i < vprops.size(); ++i) {
    if (vprops[i] == "x") ix = static_cast<int>(i);
    if (vprops[i] == "y") iy = static_cast<int>(i);
    if (vprops[i] == "z") iz = static_cast<int>(i);
    if (vprops[i] == "weight") iw = static_cast<int>(i);
  }
  for (size_t i = 0; i < fprops.size(); ++i)
    if (fprops[i] == "mesh") imesh = static_cast<int>(i);
  if (ix < 0 || iy < 0 || iz < 0) throw ParseError(file, 0, "the vertex element needs properties x, y and z (height)");
  struct V { double x, y, z, w; };
  std::vector<V> verts;
  verts.reserve(static_cast<size_t>(std::min<long>(nv, 1 << 20)));
  while (static_cast<long>(verts.size()) < nv) {
    if (!lines.next(line)) throw ParseError(file, lines.line_number(), "the file ends before its " + std::to_string(nv) + " vertices");
    const auto tok = detail::split_tokens(line);
    if (tok.empty()) continue;
    if (tok.size() != vprops.size())
      throw ParseError(file, lines.line_number(), "expected " + std::to_string(vprops.size()) + " values per vertex");
    std::vector<double> v;
    for (auto t : tok) {
      const auto d = detail::parse_double(t);
      if (!d) throw ParseError(file, lines.line_number(), "'" + std::string(t) + "' is not a finite number");
      v.push_back(*d);
    }
    if (iw >= 0 && !(v[iw] > 0))  // the JSON reader's rule: a rational weight is positive
      throw ParseError(file, lines.line_number(),
                       "weight '" + std::string(tok[iw]) + "' must be a positive number (1 is polynomial)");
    verts.push_back({v[ix], v[iy], v[iz], iw >= 0 ? v[iw] : 1.0});
  }
  // Faces: each joins mesh `mesh` (0 when absent); vertices are renumbered per mesh.
  std::map<long long, ControlMesh> meshes;
  std::map<long long, std::map<int, int>> local;
  std::map<long long, long> first_line;
  long read = 0;
  while (read < nf) {
    if (!lines.next(line)) throw ParseError(file, lines.line_number(), "the file ends before its " + std::to_string(nf) + " faces");
    const long ln = lines.line_number();
    const auto tok = detail::split_tokens(line);
    if (tok.empty()) continue;
    const auto count = detail::parse_integer(tok[0]);
    if (!count || *count < 3 || static_cast<long long>(tok.size()) != 1 + *count + static_cast<long long>(fprops.size()))
      throw ParseError(file, ln, "expected 'N i1 .. iN' (N >= 3) then " + std::to_string(fprops.size()) + " value(s)");
    long long m = 0;
    if (imesh >= 0) {
      const auto mi = detail::parse_integer(tok[1 + *count + imesh]);
      if (!mi || *mi < 0 || *mi > (1 << 30)) throw ParseError(file, ln, "bad mesh index");
      m = *mi;
    }
    ControlMesh& cm = meshes[m];
    if (!first_line.count(m)) first_line[m] = ln;
    std::vector<int> face;
    for (long long i = 0; i < *count; ++i) {
      const auto idx = detail::parse_integer(tok[1 + i]);
      if (!idx || *idx < 0 || *idx >= nv)
        throw ParseError(file, ln, "vertex index " + std::string(tok[1 + i]) + " out of range (0.." +
                                       std::to_string(nv - 1) + ")");
      auto [it, added] = local[m].emplace(static_cast<int>(*idx), cm.mesh.num_vertices());
      if (added) {
        const V& v = verts[*idx];
        cm.mesh.add_vertex({v.x, v.y}, Color3{0.5f, 0.5f, 0.5f});
        cm.heights.push_back(v.z);
        cm.weights.push_back(v.w);
      }
      face.push_back(it->second);
    }
    cm.mesh.add_face(std::span<const int>(face.data(), face.size()));
    ++read;
  }
  std::vector<ControlMesh> out;
  for (auto& [m, cm] : meshes) {
    cm.name = "mesh" + std::to_string(m);
    finish_mesh(cm, file, first_line[m]);
    out.push_back(std::move(cm));
  }
  if (out.empty()) throw ParseError(file, 0, "no faces");
  return out;
}

}  // namespace

std::vector<ControlMesh> parse_control_meshes(std::string_view text, const std::string& name) {
  size_t i = 0;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  if (starts_with(text, "ply")) return read_ply(text, name);
  if (i < text.size() && text[i] == '{') return read_json(text, name);
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) throw ParseError(name, 0, "empty file");
  return read_obj(text, name);
}

}  // namespace surf2d::offset

namespace surf2d::offset {

HeightMesh height_mesh(const std::vector<ControlMesh>& meshes) {
  HeightMesh out;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const ControlMesh& cm : meshes)
    for (double z : cm.heights) {
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
  if (!(lo <= hi)) lo = 0, hi = 1;
  if (!(hi > lo)) hi = lo + 1;
  out.lo = lo;
  out.hi = hi;
  out.mesh.space = ColorSpace::Linear;
  for (const ControlMesh& cm : meshes) {
    const int base = out.mesh.num_vertices();
    for (int v = 0; v < cm.mesh.num_vertices(); ++v) {
      double t = (cm.heights[v] - lo) / (hi - lo);
      t = t >= 0 ? std::min(t, 1.0) : 0.0;  // (NaN when the range overflows: 0)
      const auto g = static_cast<float>(linear_to_srgb(t));
      out.mesh.add_vertex(cm.mesh.positions[v], Color3{g, g, g});
    }
    for (int f = 0; f < cm.mesh.num_faces(); ++f) {
      std::vector<int> face;
      for (int v : cm.mesh.face(f)) face.push_back(v + base);
      out.mesh.add_face(std::span<const int>(face.data(), face.size()));
    }
  }
  return out;
}

Color3 height_color(double t) {
  // viridis at t = 0, 1/8, ..., 1 (sRGB, 0..255)
  static constexpr unsigned char ramp[9][3] = {{68, 1, 84},    {72, 40, 120},  {62, 73, 137},
                                               {49, 104, 142}, {38, 130, 142}, {31, 158, 137},
                                               {53, 183, 121}, {110, 206, 88}, {253, 231, 37}};
  if (!(t > 0)) t = 0;  // also NaN
  if (t > 1) t = 1;
  const double x = t * 8;
  const int i = std::min(7, static_cast<int>(x));
  const double f = x - i;
  float c[3];
  for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(((1 - f) * ramp[i][k] + f * ramp[i + 1][k]) / 255.0);
  return {c[0], c[1], c[2]};
}

}  // namespace surf2d::offset
