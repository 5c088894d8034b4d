#include "apps/common.h"

#include <filesystem>

#include "apps/diagnostics.h"
#include "halfedge/errors.h"
#include "halfedge/io.h"

namespace surf2d::app {

Mesh load_mesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw IoError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec))
    throw IoError(path + ": is a directory, expected a mesh file");
  Warnings warnings;
  Mesh mesh = read_mesh(path, &warnings);
  warn_all(warnings, path);
  return mesh;
}

}  // namespace surf2d::app
