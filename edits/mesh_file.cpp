#include "edits/mesh_file.h"

#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/json_read.h"
#include "edits/edits_json.h"
#include "halfedge/detail/text_scan.h"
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

std::string format_mesh_with_edits(const Mesh& mesh, const Edits& edits) {
  std::string text = format_mesh(mesh, FileFormat::Json);
  if (edits.empty()) return text;
  const std::string tail = "\n}\n";
  if (text.size() < tail.size() || text.compare(text.size() - tail.size(), tail.size(), tail) != 0)
    throw Error("format_mesh_with_edits: unexpected end of the native JSON text");
  text.resize(text.size() - tail.size());
  text += ",\n  \"edits\": " + format_edits_json(edits) + tail;
  return text;
}

void write_mesh_with_edits(const Mesh& mesh, const Edits& edits, const std::filesystem::path& path) {
  const FileFormat format = format_from_path(path);
  if (format != FileFormat::Json) {
    if (!edits.empty())
      throw ArgumentError("'" + path.string() + "': only the native *.gmesh.json format can store the " +
                          std::to_string(edits.size()) + " multi-resolution edits; save as *.gmesh.json");
    write_mesh(mesh, path);
    return;
  }
  write_bytes_atomic(path, format_mesh_with_edits(mesh, edits));
}

}  // namespace surf2d
