#include "edits/mesh_file.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/json_read.h"
#include "edits/edits_json.h"
#include "halfedge/detail/text_scan.h"
#include "halfedge/json_keys.h"
#include "halfedge/io.h"
#include "halfedge/validate.h"

namespace surf2d {
namespace {

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(path.string() + ": read error");
  return bytes;
}

[[noreturn]] void page_fail(const std::string& name, std::string_view text, const std::string& where,
                            const std::string& what) {
  throw ParseError(name, line_of_json_path(text, where), where + ": " + what +
                                                             " (\"page\": {\"view\": [x0, y0, x1, y1], \"width\": W, "
                                                             "\"height\": H}, the page the mesh came from; or remove it)");
}

double page_number(const nlohmann::json& j, const std::string& name, std::string_view text, const std::string& where) {
  if (!j.is_number()) page_fail(name, text, where, "expected a number, found " + std::string(j.type_name()));
  const double v = j.get<double>();
  if (!std::isfinite(v)) page_fail(name, text, where, "number out of range");
  return v;
}

MeshPage page_from_json(const nlohmann::json& j, const std::string& name, std::string_view text) {
  if (!j.is_object()) page_fail(name, text, "page", "expected an object, found " + std::string(j.type_name()));
  if (const std::string* key = unknown_json_key(j, {"view", "width", "height"}))
    page_fail(name, text, json_member_path("page", *key), unknown_json_key_message(*key, {"view", "width", "height"}));
  for (const char* key : {"view", "width", "height"})
    if (!j.contains(key)) page_fail(name, text, "page", std::string("missing \"") + key + "\"");
  const nlohmann::json& view = j["view"];
  if (!view.is_array() || view.size() != 4)
    page_fail(name, text, "page.view",
              "expected 4 numbers [x0, y0, x1, y1], found " +
                  (view.is_array() ? std::to_string(view.size()) + " elements" : std::string(view.type_name())));
  MeshPage p;
  double* corner[4] = {&p.x0, &p.y0, &p.x1, &p.y1};
  for (int i = 0; i < 4; ++i) *corner[i] = page_number(view[i], name, text, "page.view[" + std::to_string(i) + "]");
  if (!(p.x1 > p.x0) || !(p.y1 > p.y0) || !std::isfinite(p.x1 - p.x0) || !std::isfinite(p.y1 - p.y0))
    page_fail(name, text, "page.view", "the rectangle is empty or too large (x1 > x0 and y1 > y0 are needed)");
  p.width_px = page_number(j["width"], name, text, "page.width");
  p.height_px = page_number(j["height"], name, text, "page.height");
  for (const auto& [value, key] : {std::pair{p.width_px, "page.width"}, std::pair{p.height_px, "page.height"}})
    if (!(value > 0) || value > kMaxPagePixels)
      page_fail(name, text, key, "the page size must be in (0, 2^20] CSS px, not " + detail::format_double(value));
  return p;
}

std::string page_json(const MeshPage& p) {
  const auto num = [](double v) { return detail::format_double(v); };
  return "{\"view\": [" + num(p.x0) + ", " + num(p.y0) + ", " + num(p.x1) + ", " + num(p.y1) +
         "], \"width\": " + num(p.width_px) + ", \"height\": " + num(p.height_px) + "}";
}

}  // namespace

MeshWithEdits parse_mesh_with_edits(std::string_view text, FileFormat format, const std::string& name,
                                    Warnings* warnings) {
  if (format != FileFormat::Json) {
    MeshWithEdits out{parse_mesh_string(text, format, name, warnings), Edits{}};
    validate(out.mesh, name, warnings, format == FileFormat::Obj ? 1 : 0);  // (OBJ numbers from 1)
    return out;
  }
  if (detail::is_blank(text)) throw ParseError(name, 0, "the file is empty");
  // One parse (depth, duplicate-key and number limits: core/json_read.h).
  MeshWithEdits out;
  {
    nlohmann::json root = parse_json_text(text, name);
    if (root.is_object() && root.contains("edits")) {
      out.edits = edits_from_json(root["edits"], name, text);
      root.erase("edits");  // halfedge's reader rejects keys it does not know
    }
    if (root.is_object() && root.contains("page")) {
      out.page = page_from_json(root["page"], name, text);
      root.erase("page");
    }
    out.mesh = parse_mesh_json(root, text, name, warnings);
  }  // the DOM is freed before validation
  const int before = out.mesh.num_vertices();
  validate(out.mesh, name, warnings);
  if (out.mesh.num_vertices() != before && !out.edits.empty())
    throw InputError(name + ": validation removed " + std::to_string(before - out.mesh.num_vertices()) +
                     " unused vertices, which renumbers the vertices the file's " + std::to_string(out.edits.size()) +
                     " edits refer to; remove the unused vertices and their edits by hand");
  return out;
}

MeshWithEdits read_mesh_with_edits(const std::filesystem::path& path, Warnings* warnings) {
  const FileFormat format = format_from_path(path);
  if (format != FileFormat::Json) return {read_mesh(path, warnings), Edits{}};
  return parse_mesh_with_edits(read_bytes(path), format, path.string(), warnings);
}

std::string format_mesh_with_edits(const Mesh& mesh, const Edits& edits, const std::optional<MeshPage>& page) {
  std::string text = format_mesh(mesh, FileFormat::Json);
  if (edits.empty() && !page) return text;
  const std::string tail = "\n}\n";
  if (text.size() < tail.size() || text.compare(text.size() - tail.size(), tail.size(), tail) != 0)
    throw Error("format_mesh_with_edits: unexpected end of the native JSON text");
  text.resize(text.size() - tail.size());
  if (page) text += ",\n  \"page\": " + page_json(*page);
  if (!edits.empty()) text += ",\n  \"edits\": " + format_edits_json(edits);
  return text + tail;
}

void write_mesh_with_edits(const Mesh& mesh, const Edits& edits, const std::filesystem::path& path,
                           const std::optional<MeshPage>& page) {
  const FileFormat format = format_from_path(path);
  if (format != FileFormat::Json) {
    if (!edits.empty())
      throw ArgumentError("'" + path.string() + "': only the native *.gmesh.json format can store the " +
                          std::to_string(edits.size()) + " multi-resolution edits; save as *.gmesh.json");
    write_mesh(mesh, path);
    return;
  }
  write_bytes_atomic(path, format_mesh_with_edits(mesh, edits, page));
}

}  // namespace surf2d
