#include "apps/common.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "apps/diagnostics.h"
#include "halfedge/errors.h"
#include "halfedge/io.h"

namespace surf2d::app {

std::vector<double> parse_numbers(const std::string& text, size_t count, const std::string& option,
                                  const std::string& shape) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    size_t used = 0;
    double d = 0;
    try {
      d = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (used == 0 || used != item.size() || !std::isfinite(d))
      throw ArgumentError(option + ": '" + item + "' is not a finite number (expected " + shape + ")");
    v.push_back(d);
  }
  if (v.size() != count) throw ArgumentError(option + ": expected " + shape + ", got '" + text + "'");
  return v;
}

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
