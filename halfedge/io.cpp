#include "halfedge/io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/enum_names.h"
#include "halfedge/detail/io_formats.h"
#include "halfedge/detail/text_scan.h"
#include "halfedge/validate.h"

namespace surf2d {

FileFormat format_from_path(const std::filesystem::path& path) {
  const std::string ext = ascii_lower(path.extension().string());
  if (ext == ".json") return FileFormat::Json;
  if (ext == ".obj") return FileFormat::Obj;
  if (ext == ".ply") return FileFormat::Ply;
  if (ext == ".off") return FileFormat::Off;
  throw ArgumentError("'" + path.string() +
                      "': unknown mesh file type; use *.gmesh.json (native), *.json, *.obj, *.ply or *.off");
}

Mesh parse_mesh_string(std::string_view contents, FileFormat format, const std::string& name, Warnings* warnings) {
  if (contents.substr(0, 3) == "\xEF\xBB\xBF") contents.remove_prefix(3);  // UTF-8 byte order mark
  if (detail::is_blank(contents)) throw ParseError(name, 0, "the file is empty");
  Mesh mesh;
  switch (format) {
    case FileFormat::Json: mesh = detail::parse_json(contents, name, warnings); break;
    case FileFormat::Obj: mesh = detail::parse_obj(contents, name, warnings); break;
    case FileFormat::Ply: mesh = detail::parse_ply(contents, name, warnings); break;
    case FileFormat::Off: mesh = detail::parse_off(contents, name, warnings); break;
  }
  if (mesh.num_faces() == 0) throw ParseError(name, 0, "the file has no faces; a gradient mesh needs at least one face");
  return mesh;
}

Mesh parse_mesh_json(const nlohmann::json& root, std::string_view text, const std::string& name, Warnings* warnings) {
  Mesh mesh = detail::mesh_from_json(root, text, name, warnings);
  if (mesh.num_faces() == 0) throw ParseError(name, 0, "the file has no faces; a gradient mesh needs at least one face");
  return mesh;
}

Mesh parse_mesh(const std::filesystem::path& path, Warnings* warnings) {
  const FileFormat format = format_from_path(path);
  const std::string bytes = detail::read_file_bytes(path);
  return parse_mesh_string(bytes, format, path.string(), warnings);
}

Mesh read_mesh(const std::filesystem::path& path, Warnings* warnings) {
  Mesh mesh = parse_mesh(path, warnings);
  validate(mesh, path.string(), warnings, format_from_path(path) == FileFormat::Obj ? 1 : 0);  // (OBJ numbers from 1)
  return mesh;
}

std::string format_mesh(const Mesh& mesh, FileFormat format, const WriteOptions& options) {
  if (mesh.colors.size() != mesh.positions.size())
    throw ArgumentError("format_mesh: " + std::to_string(mesh.positions.size()) + " positions but " +
                        std::to_string(mesh.colors.size()) + " colours");
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Vec2 p = mesh.positions[v];
    const Color3& c = mesh.colors[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
      throw ArgumentError("format_mesh: vertex " + std::to_string(v) + " has a non-finite coordinate or colour");
  }
  for (const auto& [key, d] : mesh.weights)
    if (!std::isfinite(d))
      throw ArgumentError("format_mesh: weight of halfedge (" + std::to_string(key.first) + " -> " +
                          std::to_string(key.second) + ") is not finite");
  for (const auto& [key, sh] : mesh.sharpness)
    if (std::isnan(sh) || sh == -INFINITY)
      throw ArgumentError("format_mesh: sharpness of edge (" + std::to_string(key.first) + ", " +
                          std::to_string(key.second) + ") is not a number >= 0 or inf");
  for (const auto& [v, sh] : mesh.corners)
    if (std::isnan(sh) || sh < 0)
      throw ArgumentError("format_mesh: corner sharpness of vertex " + std::to_string(v) +
                          " is not a number >= 0 or inf");
  for (size_t k = 0; k < mesh.corner_colors.colors.size(); ++k) {
    const Color3& c = mesh.corner_colors.colors[k];
    if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
      throw ArgumentError("format_mesh: corner colour " + std::to_string(k) + " is not finite");
  }
  std::ostringstream out;
  switch (format) {
    case FileFormat::Json: detail::write_json(mesh, out); break;
    case FileFormat::Obj: detail::write_obj(mesh, out); break;
    case FileFormat::Ply: detail::write_ply(mesh, out, options.ply_binary); break;
    case FileFormat::Off: detail::write_off(mesh, out); break;
  }
  return std::move(out).str();
}

void write_mesh(const Mesh& mesh, const std::filesystem::path& path, const WriteOptions& options) {
  const std::string bytes = format_mesh(mesh, format_from_path(path), options);
  write_bytes_atomic(path, bytes);
}

}  // namespace surf2d
