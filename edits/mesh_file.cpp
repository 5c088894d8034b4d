#include "edits/mesh_file.h"

#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "edits/edits_json.h"
#include "halfedge/atomic_file.h"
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

MeshWithEdits read_mesh_with_edits(const std::filesystem::path& path, Warnings* warnings) {
  const FileFormat format = format_from_path(path);
  if (format != FileFormat::Json) return {read_mesh(path, warnings), Edits{}};
  const std::string bytes = read_bytes(path);
  nlohmann::json root = nlohmann::json::parse(bytes, nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded() || !root.is_object() || !root.contains("edits"))
    return {read_mesh(path, warnings), Edits{}};  // halfedge reports any syntax error itself

  MeshWithEdits out;
  out.edits = edits_from_json(root["edits"], path.string());
  // halfedge's reader rejects unknown keys: hand it the file without "edits".
  root.erase("edits");
  out.mesh = parse_mesh_string(root.dump(), FileFormat::Json, path.string(), warnings);
  const int before = out.mesh.num_vertices();
  validate(out.mesh, path.string(), warnings);
  if (out.mesh.num_vertices() != before && !out.edits.empty())
    throw InputError(path.string() + ": validation removed " + std::to_string(before - out.mesh.num_vertices()) +
                     " unused vertices, which renumbers the vertices the file's " + std::to_string(out.edits.size()) +
                     " edits refer to; remove the unused vertices and their edits by hand");
  return out;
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
