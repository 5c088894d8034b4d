#include "core/file_kind.h"

#include <algorithm>
#include <cctype>

#include "core/errors.h"
#include "core/json_read.h"

namespace surf2d {
namespace {

bool starts_with(std::string_view text, std::string_view prefix) {
  return text.size() >= prefix.size() && text.compare(0, prefix.size(), prefix) == 0;
}

std::string_view skip_space(std::string_view text) {
  size_t i = 0;
  if (starts_with(text, "\xEF\xBB\xBF")) i = 3;  // UTF-8 byte order mark
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  return text.substr(i);
}

/// The header of a PLY file (up to end_header, at most 64 KiB).
std::string_view ply_header(std::string_view text) {
  const size_t end = text.substr(0, 65536).find("end_header");
  return text.substr(0, end == std::string_view::npos ? std::min<size_t>(text.size(), 65536) : end);
}

FileKind json_kind(std::string_view text) {
  nlohmann::json root;
  try {
    root = parse_json_text(text, "");
  } catch (const std::exception&) {
    return FileKind::Unknown;
  }
  if (root.is_object()) {
    if (root.contains("format") && root["format"].is_string()) {
      const std::string format = root["format"].get<std::string>();
      if (format == "surf2d-gradient-mesh") return FileKind::GradientMesh;
      if (format == "surf2d-control-meshes") return FileKind::ControlMeshes;
      if (starts_with(format, "surf2d-")) return FileKind::OtherSurf2d;
      return FileKind::Unknown;
    }
    if (root.contains("curves") && root["curves"].is_array()) return FileKind::Drawing;
    return FileKind::Unknown;
  }
  if (root.is_array() && !root.empty() && root[0].is_object() && root[0].contains("action"))
    return FileKind::ViewerScript;
  if (root.is_array() && !root.empty() && root[0].is_array() && !root[0].empty() && root[0][0].is_array())
    return FileKind::Drawing;  // the short form: a list of curves, each a list of points
  return FileKind::Unknown;
}

/// `file` as a shell word (quoted when it holds anything but safe characters).
std::string shell_word(const std::string& file) {
  const bool safe = !file.empty() && std::all_of(file.begin(), file.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("/._-+,=:@%").find(c) != std::string_view::npos;
  });
  if (safe) return file;
  std::string out = "'";
  for (char c : file) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

FileKind detect_file_kind(std::string_view text) {
  if (starts_with(text, "\x89PNG\r\n\x1a\n")) return FileKind::Png;
  if (starts_with(text, "\xFF\xD8\xFF")) return FileKind::Jpeg;
  if (starts_with(text, "%PDF-")) return FileKind::Pdf;
  if (starts_with(text, "ply") && ply_header(text).find("comment surf2d control meshes") != std::string_view::npos)
    return FileKind::ControlMeshes;
  const std::string_view body = skip_space(text);
  if (starts_with(body, "# surf2d control meshes")) return FileKind::ControlMeshes;  // OBJ from `surf2d offset`
  if (starts_with(body, "{") || starts_with(body, "[")) return json_kind(body);
  if (starts_with(body, "<") && body.substr(0, 4096).find("<svg") != std::string_view::npos) return FileKind::Svg;
  return FileKind::Unknown;
}

std::string describe_file_kind(FileKind kind) {
  switch (kind) {
    case FileKind::GradientMesh: return "a surf2d gradient mesh";
    case FileKind::ControlMeshes:
      return "a surf2d control-mesh file (meshes with heights and no colours, written by `surf2d offset`)";
    case FileKind::Drawing: return "a surf2d drawing (curves for `surf2d offset`, docs/drawing.md)";
    case FileKind::ViewerScript: return "a surf2d viewer script (a list of actions, docs/edits.md)";
    case FileKind::OtherSurf2d: return "a surf2d file of a kind this version does not know (see its \"format\")";
    case FileKind::Png: return "a PNG image";
    case FileKind::Jpeg: return "a JPEG image";
    case FileKind::Svg: return "an SVG file";
    case FileKind::Pdf: return "a PDF file";
    case FileKind::Unknown: break;
  }
  return "a file of unknown kind";
}

std::string commands_for_file_kind(FileKind kind, const std::string& file) {
  const std::string f = shell_word(file);
  switch (kind) {
    case FileKind::GradientMesh:
      return "`surf2d render " + f + " -o OUT.png`, `surf2d view " + f + "`, `surf2d check " + f +
             "`, refine, edit and convert take it";
    case FileKind::ControlMeshes:
      return "`surf2d render " + f + " -o OUT.png` and `surf2d view " + f + "` draw its meshes coloured by height";
    case FileKind::Drawing:
      return "`surf2d offset " + f + " -o meshes.gmesh.json` makes control meshes from it";
    case FileKind::ViewerScript: return "run it with `surf2d view MESH --script " + f + "`";
    case FileKind::OtherSurf2d: return "a newer surf2d may read it";
    case FileKind::Png:
    case FileKind::Jpeg: return "surf2d writes images (`surf2d render`) but does not read them as meshes";
    case FileKind::Svg:
    case FileKind::Pdf: return "surf2d does not read this format as a mesh";
    case FileKind::Unknown: break;
  }
  return {};
}

std::string wrong_kind_message(const std::string& file, FileKind kind, const std::string& expected) {
  if (kind == FileKind::Unknown) return {};
  return file + " is " + describe_file_kind(kind) + ", not " + expected + "; " + commands_for_file_kind(kind, file);
}

}  // namespace surf2d
