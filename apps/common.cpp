#include "apps/common.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "apps/diagnostics.h"
#include "halfedge/errors.h"
#include "halfedge/io.h"
#ifdef SURF2D_HAVE_INTERCHANGE
#include "interchange/layers.h"
#include "interchange/svg_import.h"
#endif

namespace surf2d::app {

std::optional<double> parse_finite(const std::string& text) {
  size_t used = 0;
  double d = 0;
  try {
    d = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  while (used < text.size() && std::isspace(static_cast<unsigned char>(text[used]))) ++used;
  if (used == 0 || used != text.size() || !std::isfinite(d)) return std::nullopt;
  return d;
}

std::vector<double> parse_numbers(const std::string& text, size_t count, const std::string& option,
                                  const std::string& shape) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::optional<double> d = parse_finite(item);
    if (!d) throw ArgumentError(option + ": '" + item + "' is not a finite number (expected " + shape + ")");
    v.push_back(*d);
  }
  if (v.size() != count) throw ArgumentError(option + ": expected " + shape + ", got '" + text + "'");
  return v;
}

void check_output_path(const std::string& path, const std::string& option) {
  const std::string what = option + " " + path;
  if (path.empty()) throw IoError(option + ": the output file name is empty");
  const std::filesystem::path p(path);
  if (!p.has_filename())
    throw IoError(what + ": names a directory, not a file; give a file name");
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  struct stat st{};
  if (::stat(dir.c_str(), &st) != 0)
    throw IoError(what + ": the directory '" + dir.string() + "' does not exist; create it first");
  if (!S_ISDIR(st.st_mode)) throw IoError(what + ": '" + dir.string() + "' is not a directory");
  if ((st.st_mode & 0222) == 0 || ::access(dir.c_str(), W_OK | X_OK) != 0)
    throw IoError(what + ": the directory '" + dir.string() +
                  "' is not writable; write to another directory or change its permissions");
  if (::stat(p.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw IoError(what + ": is a directory; give a file name");
    if ((st.st_mode & 0222) == 0 || ::access(p.c_str(), W_OK) != 0)
      throw IoError(what + ": the existing file is read-only and is left untouched; write elsewhere or "
                    "make it writable");
  }
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec))
    return std::filesystem::equivalent(a, b, ec);
  const auto ca = std::filesystem::weakly_canonical(a, ec);
  if (ec) return a == b;
  const auto cb = std::filesystem::weakly_canonical(b, ec);
  if (ec) return a == b;
  return ca == cb;
}

MeshWithEdits load_mesh_with_edits(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw IoError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec))
    throw IoError(path + ": is a directory, expected a mesh file");
  Warnings warnings;
#ifdef SURF2D_HAVE_INTERCHANGE
  // The research tools' OFF / OBJ dialects are recognised by content; an SVG
  // gives its mesh gradient (one: commands that take one mesh need one).
  if (is_svg_path(path)) {
    SvgMeshImport imp = read_svg_meshes(path);
    warn_all(imp.warnings);
    if (imp.meshes.size() != 1)
      throw InputError(path + ": has " + std::to_string(imp.meshes.size()) +
                       " mesh gradients; this command takes one mesh (surf2d render draws them all; surf2d convert "
                       "IN.svg OUT writes one file per mesh)");
    warn(path + ": " + imp.meshes[0].shape + " clips the mesh to its outline; the mesh alone is used here");
    MeshWithEdits file{std::move(imp.meshes[0].mesh), std::move(imp.meshes[0].edits)};
    return file;
  }
  MeshWithEdits file = read_any_mesh(path, &warnings);
  warn_all(warnings);
  return file;
#else
  MeshWithEdits file = read_mesh_with_edits(path, &warnings);
  warn_all(warnings, path);
  return file;
#endif
}

Mesh load_mesh(const std::string& path, const std::string& command) {
  MeshWithEdits file = load_mesh_with_edits(path);
  if (!file.edits.empty())
    warn(path + ": " + command + " works on the control mesh; its " + std::to_string(file.edits.size()) +
         " multi-resolution edit(s) are ignored");
  return std::move(file.mesh);
}

}  // namespace surf2d::app
