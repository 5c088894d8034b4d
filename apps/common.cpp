#include "apps/common.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "apps/diagnostics.h"
#include "apps/memory_guard.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/json_read.h"
#include "halfedge/detail/text_scan.h"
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

std::string lost_in_conversion(const MeshWithEdits& file) {
  std::vector<std::string> items;
  const Mesh& mesh = file.mesh;
  auto count = [](size_t n, const std::string& one, const std::string& many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
  };
  if (!mesh.weights.empty()) items.push_back(count(mesh.weights.size(), "directional weight", "directional weights"));
  if (!mesh.sharpness.empty()) items.push_back(count(mesh.sharpness.size(), "crease sharpness", "crease sharpnesses"));
  if (mesh.space != ColorSpace::Lab) items.push_back("working colour space '" + to_string(mesh.space) + "'");
  if (!file.edits.empty()) items.push_back(count(file.edits.vertices.size(), "multi-resolution edit", "multi-resolution edits"));
  std::string text;
  for (size_t i = 0; i < items.size(); ++i)
    text += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
  return text;
}

std::string read_input_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw IoError(path + ": is a directory, expected " + what);
  const double size = static_cast<double>(std::filesystem::file_size(path, ec));
  if (!ec && size > kMaxInputFileBytes)
    throw InputError(path + ": the file is " + format_bytes(size) + "; surf2d reads files of at most " +
                     format_bytes(kMaxInputFileBytes) + " (split it into several files)");
  if (!ec) {
    MemoryEstimate e;
    e.add("the program", baseline_bytes()).add("the file's text", size);
    guard_memory(e, "opening " + path);
  }
  if (const auto backup = interrupted_in_place_write(path))
    throw InputError(path + ": its last save was cut short while surf2d rewrote it in place (it has other hard "
                     "links), so it may be incomplete; its previous version is in " + backup->string() +
                     ": move that back over it (mv), or delete the backup if the file is fine");
  return detail::read_file_bytes(path);
}

MeshWithEdits load_mesh_with_edits(const std::string& path, std::optional<SourcePage>* page) {
  if (page) page->reset();
#ifdef SURF2D_HAVE_INTERCHANGE
  // An SVG gives its mesh gradient (one: commands that take one mesh need one).
  if (is_svg_path(path)) {
    const std::string svg_text = read_input_file(path, "an SVG file");
    MemoryEstimate e;
    e.add("the program", baseline_bytes()).add("the file's text and its XML tree", 12.0 * static_cast<double>(svg_text.size()));
    guard_memory(e, "reading " + path);
    SvgMeshImport imp = import_svg_meshes(svg::parse_svg(svg_text, path));
    warn_all(imp.warnings);
    if (imp.meshes.size() != 1)
      throw InputError(path + ": has " + std::to_string(imp.meshes.size()) +
                       " shapes filled with mesh gradients; this command takes one mesh (surf2d render draws "
                       "them all)");
    warn(path + ": " + imp.meshes[0].shape + " clips the mesh to its outline; the mesh alone is used here");
    if (page && imp.page.x1 > imp.page.x0 && imp.page.y1 > imp.page.y0)
      *page = SourcePage{imp.page.x0, imp.page.y0, imp.page.x1, imp.page.y1, imp.width, imp.height};
    return MeshWithEdits{std::move(imp.meshes[0].mesh), std::move(imp.meshes[0].edits)};
  }
#endif
  const FileFormat format = format_from_path(path);
  const std::string text = read_input_file(path, "a mesh file");
  MemoryEstimate e;
  e.add("the program", baseline_bytes()).add("the file's text", static_cast<double>(text.size()));
  if (format == FileFormat::Json) {
    const double dom = json_dom_bytes(text);
    e.add("its JSON parse", dom).add("the mesh", 0.2 * dom);
  } else {
    e.add("its parse and the mesh", read_mesh_bytes(path, static_cast<double>(text.size())));
  }
  guard_memory(e, "reading " + path);
  Warnings warnings;
#ifdef SURF2D_HAVE_INTERCHANGE
  // The research tools' OFF / OBJ dialects are recognised by content; their
  // readers name the file (and line) in each warning themselves.
  MeshDialect dialect = MeshDialect::Native;
  MeshWithEdits file = parse_any_mesh(text, format, path, &warnings, &dialect);
  warn_all(warnings, dialect == MeshDialect::Native ? path : std::string());
#else
  MeshWithEdits file = parse_mesh_with_edits(text, format, path, &warnings);
  warn_all(warnings, path);
#endif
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
