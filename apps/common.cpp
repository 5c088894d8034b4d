#include "apps/common.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "apps/diagnostics.h"
#include "apps/memory_guard.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/json_read.h"
#include "halfedge/corners.h"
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

void write_stdout(std::string_view bytes) {
  std::cout.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  std::cout.flush();
  if (!std::cout) throw IoError("cannot write to standard output (a closed pipe?)");
}

void check_output_path(const std::string& path, const std::string& option) {
  if (is_stdio(path)) return;  // standard output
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
  if (is_stdio(a) || is_stdio(b)) return false;  // (standard input and output are never the same file)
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
  if (!mesh.corners.empty()) items.push_back(count(mesh.corners.size(), "corner sharpness", "corner sharpnesses"));
  if (mesh.has_corner_colors())
    items.push_back(count(mesh.corner_colors.corners.size(), "corner colour (a colour seam)", "corner colours (colour seams)"));
  if (mesh.space != ColorSpace::Lab) items.push_back("working colour space '" + to_string(mesh.space) + "'");
  if (!file.edits.empty()) items.push_back(count(file.edits.vertices.size(), "multi-resolution edit", "multi-resolution edits"));
  std::string text;
  for (size_t i = 0; i < items.size(); ++i)
    text += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
  return text;
}

namespace {

/// All of standard input, at most kMaxInputFileBytes; read once (a second
/// reader, e.g. render's control-mesh path after the mesh reader refused the
/// text, gets the same bytes).
std::string read_stdin(const std::string& what) {
  static std::optional<std::string> cache;
  if (cache) return *cache;
  std::string text;
  char buffer[1 << 16];
  while (std::cin.read(buffer, sizeof buffer) || std::cin.gcount() > 0) {
    text.append(buffer, static_cast<size_t>(std::cin.gcount()));
    if (static_cast<double>(text.size()) > kMaxInputFileBytes)
      throw InputError("<stdin>: more than " + format_bytes(kMaxInputFileBytes) + "; surf2d reads at most that");
  }
  if (std::cin.bad()) throw IoError("<stdin>: read error (expected " + what + ")");
  cache = text;
  return text;
}

}  // namespace

std::string read_input_file(const std::string& path, const std::string& what) {
  if (is_stdio(path)) return read_stdin(what);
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

void throw_if_other_kind(std::string_view text, const std::string& path, FileKind expected_kind,
                         const std::string& expected) {
  const FileKind kind = detect_file_kind(text);
  if (kind == FileKind::Unknown || kind == expected_kind) return;
  if (expected_kind == FileKind::GradientMesh && is_gradient_mesh_kind(kind)) return;  // a dialect surf2d reads
  throw WrongKindError(wrong_kind_message(path, kind, expected), kind);
}

/// The format of a mesh given on standard input, from its first bytes.
FileFormat sniff_mesh_format(std::string_view text) {
  size_t i = 0;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  const std::string_view body = text.substr(i);
  if (body.rfind("{", 0) == 0) return FileFormat::Json;
  if (text.rfind("ply", 0) == 0) return FileFormat::Ply;
  if (body.rfind("OFF", 0) == 0 || body.rfind("COFF", 0) == 0 || body.rfind("off", 0) == 0) return FileFormat::Off;
  return FileFormat::Obj;
}

namespace {

#ifdef SURF2D_HAVE_INTERCHANGE
/// An SVG's mesh gradients (`text` read from `name`), guarded; a file without
/// any is named as the SVG drawing it is (WrongKindError).
SvgMeshImport import_svg_text(const std::string& text, const std::string& name) {
  MemoryEstimate e;
  e.add("the program", baseline_bytes()).add("the file's text and its XML tree", 12.0 * static_cast<double>(text.size()));
  guard_memory(e, "reading " + name);
  try {
    return import_svg_meshes(svg::parse_svg(text, name));
  } catch (const InputError&) {
    if (detect_file_kind(text) == FileKind::Svg)  // no <meshgradient> at all: a drawing or a picture
      throw WrongKindError(wrong_kind_message(name, FileKind::Svg, "a gradient mesh"), FileKind::Svg);
    throw;
  }
}
#endif

void mirror_y_if_asked(MeshWithEdits& file, const std::string& name) {
  if (!y_up_option()) return;
  if (!file.edits.empty())
    throw ArgumentError("--y-up: " + name + " has multi-resolution edits, which are not mirrored; use --y-up with "
                        "meshes without edits (surf2d's own files are y-down already)");
  for (Vec2& p : file.mesh.positions) p.y = -p.y;
  if (file.page) *file.page = MeshPage{file.page->x0, -file.page->y1, file.page->x1, -file.page->y0,
                                       file.page->width_px, file.page->height_px};  // (the page mirrored with it)
}

void mark_corners_if_asked(Mesh& mesh) {
  if (corners_option()) mark_boundary_corners(mesh, *corners_option());
}

}  // namespace

bool is_svg_input(const std::string& path) {
#ifdef SURF2D_HAVE_INTERCHANGE
  if (is_stdio(path)) {
    const FileKind kind = detect_file_kind(read_input_file(path, "a mesh"));
    return kind == FileKind::Svg || kind == FileKind::SvgMeshGradient;
  }
  return is_svg_path(path);
#else
  (void)path;
  return false;
#endif
}

MeshWithEdits load_mesh_with_edits(const std::string& path, std::optional<SourcePage>* page) {
  if (page) page->reset();
  const std::string name = input_name(path);
  std::optional<std::string> text;  // read early when the content decides the format
  FileFormat format = FileFormat::Json;
  bool svg = false;
  if (is_stdio(path)) {  // a pipeline: the format from the content
    text = read_input_file(path, "a mesh");
    const FileKind kind = detect_file_kind(*text);
    svg = kind == FileKind::Svg || kind == FileKind::SvgMeshGradient;
    format = sniff_mesh_format(*text);
  } else if (is_svg_input(path)) {
    svg = true;
  } else {
    try {
      format = format_from_path(path);
    } catch (const ArgumentError&) {
      // An unknown extension: say what the file is when it is something we
      // know, and read an SVG with mesh gradients whatever its name.
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec)) throw;
      text = read_input_file(path, "a mesh file");
#ifdef SURF2D_HAVE_INTERCHANGE
      svg = detect_file_kind(*text) == FileKind::SvgMeshGradient;
#endif
      if (!svg) {
        throw_if_other_kind(*text, path, FileKind::GradientMesh, "a gradient mesh");
        throw;
      }
    }
  }
#ifdef SURF2D_HAVE_INTERCHANGE
  if (svg) {
    // An SVG gives its mesh gradient (one: commands that take one mesh need one).
    if (!text) text = read_input_file(path, "an SVG file");
    SvgMeshImport imp = import_svg_text(*text, name);
    warn_all(imp.warnings);
    if (imp.meshes.size() != 1)
      throw InputError(name + ": has " + std::to_string(imp.meshes.size()) +
                       " shapes filled with mesh gradients; this command takes one mesh (surf2d render draws "
                       "them all)");
    warn(name + ": " + imp.meshes[0].shape + " clips the mesh to its outline; the mesh alone is used here");
    MeshWithEdits file{std::move(imp.meshes[0].mesh), std::move(imp.meshes[0].edits)};
    if (imp.page.x1 > imp.page.x0 && imp.page.y1 > imp.page.y0 && imp.width > 0 && imp.height > 0)
      file.page = MeshPage{imp.page.x0, imp.page.y0, imp.page.x1, imp.page.y1, imp.width, imp.height};
    mirror_y_if_asked(file, name);
    mark_corners_if_asked(file.mesh);
    if (page) *page = file.page;
    return file;
  }
#endif
  if (!text) {
    text = read_input_file(path, "a mesh file");
    MemoryEstimate e;
    e.add("the program", baseline_bytes()).add("the file's text", static_cast<double>(text->size()));
    if (format == FileFormat::Json) {
      const double dom = json_dom_bytes(*text);
      e.add("its JSON parse", dom).add("the mesh", 0.2 * dom);
    } else {
      e.add("its parse and the mesh", read_mesh_bytes(path, static_cast<double>(text->size())));
    }
    guard_memory(e, "reading " + path);
  }
  Warnings warnings;
  MeshWithEdits file;
  try {
#ifdef SURF2D_HAVE_INTERCHANGE
    // The research tools' OFF / OBJ dialects are recognised by content; their
    // readers name the file (and line) in each warning themselves.
    MeshDialect dialect = MeshDialect::Native;
    file = parse_any_mesh(*text, format, name, &warnings, &dialect);
    warn_all(warnings, dialect == MeshDialect::Native ? name : std::string());
#else
    file = parse_mesh_with_edits(*text, format, name, &warnings);
    warn_all(warnings, name);
#endif
  } catch (const InputError&) {
    throw_if_other_kind(*text, name, FileKind::GradientMesh, "a gradient mesh");
    throw;
  }
  mirror_y_if_asked(file, name);
  mark_corners_if_asked(file.mesh);
  if (page) *page = file.page;
  return file;
}

#ifdef SURF2D_HAVE_INTERCHANGE
LayeredPicture load_layers(const std::vector<std::string>& inputs) {
  if (std::count_if(inputs.begin(), inputs.end(), [](const std::string& in) { return is_stdio(in); }) > 1)
    throw ArgumentError("input: '-' (standard input) can be given once");
  LayeredPicture picture;
  for (const std::string& in : inputs) {
    const std::string name = input_name(in);
    if (is_svg_input(in)) {
      SvgMeshImport imp = import_svg_text(read_input_file(in, "an SVG file"), name);
      warn_all(imp.warnings);
      add_svg_layers(picture, std::move(imp), name);
      continue;
    }
    Layer layer;
    layer.name = name;
    try {
      layer.file = load_mesh_with_edits(in);
    } catch (const WrongKindError& e) {
      if (e.kind != FileKind::ControlMeshes || inputs.size() == 1) throw;
      throw WrongKindError(name + " is " + describe_file_kind(e.kind) + ", drawn alone (coloured by height), "
                           "not as a layer: `surf2d render " + name + " -o OUT.png`", e.kind);
    }
    picture.layers.push_back(std::move(layer));
  }
  for (Layer& layer : picture.layers) mark_corners_if_asked(layer.file.mesh);  // (the SVG layers too; idempotent)
  return picture;
}
#endif

std::optional<double>& corners_option() {
  static std::optional<double> angle;
  return angle;
}

bool& y_up_option() {
  static bool y_up = false;
  return y_up;
}

Mesh load_mesh(const std::string& path, const std::string& command) {
  MeshWithEdits file = load_mesh_with_edits(path);
  if (!file.edits.empty())
    warn(path + ": " + command + " works on the control mesh; its " + std::to_string(file.edits.size()) +
         " multi-resolution edit(s) are ignored");
  return std::move(file.mesh);
}

}  // namespace surf2d::app
