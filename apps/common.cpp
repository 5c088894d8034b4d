#include "apps/common.h"

#include <filesystem>

#include "apps/diagnostics.h"
#include "halfedge/errors.h"
#include "halfedge/io.h"

namespace surf2d::app {

MeshWithEdits load_mesh_with_edits(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw IoError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec))
    throw IoError(path + ": is a directory, expected a mesh file");
  Warnings warnings;
  MeshWithEdits file = read_mesh_with_edits(path, &warnings);
  warn_all(warnings, path);
  return file;
}

Mesh load_mesh(const std::string& path, const std::string& command) {
  MeshWithEdits file = load_mesh_with_edits(path);
  if (!file.edits.empty())
    warn(path + ": " + command + " works on the control mesh; its " + std::to_string(file.edits.size()) +
         " multi-resolution edit(s) are ignored");
  return std::move(file.mesh);
}

}  // namespace surf2d::app
