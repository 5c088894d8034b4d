#include "core/file_kind.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <vector>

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

/// The white-space separated tokens of `line`.
std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const size_t j = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > j) out.push_back(line.substr(j, i - j));
  }
  return out;
}

bool whole_integer(std::string_view t, long long& v) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return ec == std::errc() && end == t.data() + t.size() && !t.empty();
}

/// A case-insensitive search for `needle` (lower case) in `text`.
bool contains_nocase(std::string_view text, std::string_view needle) {
  const auto it = std::search(text.begin(), text.end(), needle.begin(), needle.end(), [](char a, char b) {
    return std::tolower(static_cast<unsigned char>(a)) == b;
  });
  return it != text.end();
}

}  // namespace

int lieng_off_vertex_version(size_t rest, size_t k) {
  if (k == 0) return 0;
  if (rest == 3 * k + 1 || rest == 3 * k + 3) return 3;
  if (rest == 2 * k + 1) return 2;
  if (rest == k) return 1;
  return 0;
}

bool is_lieng_off_text(std::string_view text) {
  text = text.substr(0, std::min<size_t>(text.size(), 1 << 16));
  std::vector<std::vector<std::string_view>> lines;  // the first three non-empty lines
  size_t pos = 0;
  while (pos < text.size() && lines.size() < 3) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    auto t = tokens(text.substr(pos, end - pos));
    if (!t.empty()) lines.push_back(std::move(t));
    pos = end + 1;
  }
  if (lines.size() < 3) return false;
  const std::string_view h = lines[0][0];
  if (h != "OFF" && h != "off" && h != "Off") return false;
  if (lines[0].size() != 1 || lines[1].size() != 3) return false;
  long long mode = 0;
  if (!whole_integer(lines[1][2], mode) || (mode != 0 && mode != 1)) return false;
  const auto& v = lines[2];
  if (v.size() < 8) return false;
  long long k = 0;
  if (!whole_integer(v[6], k) || k < 0 || static_cast<size_t>(7 + k) > v.size()) return false;
  return k == 0 ? v.size() == 8 || v.size() == 10 : lieng_off_vertex_version(v.size() - 7 - static_cast<size_t>(k), static_cast<size_t>(k)) != 0;
}

bool is_fash_obj_text(std::string_view text) {
  bool any_v = false, all_2d = true;
  size_t pos = 0;
  int seen = 0;
  while (pos < text.size() && seen < 100000) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    const auto t = tokens(text.substr(pos, end - pos));
    pos = end + 1;
    ++seen;
    if (t.empty() || t[0][0] == '#') continue;
    if (t[0] == "ve" || t[0] == "ce") return true;
    if (t[0] == "v") {
      any_v = true;
      all_2d = all_2d && t.size() == 3;
    } else if (t[0] != "f") {
      return false;
    }
  }
  return any_v && all_2d;
}

bool is_gradient_mesh_kind(FileKind kind) {
  return kind == FileKind::GradientMesh || kind == FileKind::SvgMeshGradient || kind == FileKind::LiengOff ||
         kind == FileKind::FashObj;
}

FileKind detect_file_kind(std::string_view text) {
  if (starts_with(text, "\x89PNG\r\n\x1a\n")) return FileKind::Png;
  if (starts_with(text, "\xFF\xD8\xFF")) return FileKind::Jpeg;
  if (starts_with(text, "%PDF-")) return FileKind::Pdf;
  if (starts_with(text, "%!PS") || starts_with(text, "\xC5\xD0\xD3\xC6")) return FileKind::PostScript;  // (DOS EPS)
  if (starts_with(text, "ply") && ply_header(text).find("comment surf2d control meshes") != std::string_view::npos)
    return FileKind::ControlMeshes;
  const std::string_view body = skip_space(text);
  if (starts_with(body, "# surf2d control meshes")) return FileKind::ControlMeshes;  // OBJ from `surf2d offset`
  if (starts_with(body, "{") || starts_with(body, "[")) return json_kind(body);
  if (starts_with(body, "<") && body.substr(0, 4096).find("<svg") != std::string_view::npos)
    return contains_nocase(body, "<meshgradient") ? FileKind::SvgMeshGradient : FileKind::Svg;
  if (is_lieng_off_text(text)) return FileKind::LiengOff;
  if (is_fash_obj_text(text)) return FileKind::FashObj;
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
    case FileKind::Svg: return "an SVG file without mesh gradients";
    case FileKind::SvgMeshGradient: return "an SVG file with mesh gradients";
    case FileKind::Pdf: return "a PDF file";
    case FileKind::PostScript: return "a PostScript file";
    case FileKind::LiengOff: return "a gradient mesh in the OFF dialect of the Lieng et al. 2017 tool";
    case FileKind::FashObj: return "a gradient mesh in the OBJ dialect of the FASH tool";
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
      return "`surf2d shade " + f + " -o OUT.png` draws an SVG drawing's shading curves (docs/shading.md); "
             "surf2d reads gradient meshes from SVG mesh gradients (<meshgradient>, docs/interchange.md)";
    case FileKind::SvgMeshGradient:
    case FileKind::LiengOff:
    case FileKind::FashObj:
      return "`surf2d render " + f + " -o OUT.png` draws it, and `surf2d convert " + f +
             " OUT.gmesh.json` makes a surf2d gradient mesh of it (docs/interchange.md)";
    case FileKind::Pdf:
    case FileKind::PostScript:
      return "surf2d writes PDF and PostScript (`surf2d convert MESH OUT.pdf`) but does not read them; use the "
             "mesh the file was made from";
    case FileKind::Unknown: break;
  }
  return {};
}

std::string wrong_kind_message(const std::string& file, FileKind kind, const std::string& expected) {
  if (kind == FileKind::Unknown) return {};
  return file + " is " + describe_file_kind(kind) + ", not " + expected + "; " + commands_for_file_kind(kind, file);
}

}  // namespace surf2d
