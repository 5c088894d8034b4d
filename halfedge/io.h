#pragma once
// Reading and writing gradient meshes. Readers are strict: a malformed number,
// an index out of range, NaN or inf, an empty file or a truncated binary PLY
// throws ParseError with FILE:LINE. read_mesh() also validates the mesh.
// Writers are atomic: they write a temporary file beside the target and rename
// it, so a failed save never damages the previous version. The formats, what
// each one carries and how colours are detected: docs/format.md. Round trips
// are exact (positions, colours bit-identical; weights, crease and corner
// sharpness and colour space in the native JSON only).
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "core/errors.h"
#include "halfedge/mesh.h"

namespace surf2d {

enum class FileFormat { Json, Obj, Ply, Off };

/// From the file name: *.json (native, e.g. *.gmesh.json), *.obj, *.ply, *.off.
/// Throws ArgumentError naming the path for anything else.
FileFormat format_from_path(const std::filesystem::path& path);

struct WriteOptions {
  bool ply_binary = false;  ///< PLY: binary_little_endian instead of ascii.
};

/// Parses without validating topology (syntax, numbers, index ranges only).
/// Warnings (e.g. a constant z coordinate that was dropped) are appended to
/// *warnings when given. Throws IoError when the file cannot be read.
Mesh parse_mesh(const std::filesystem::path& path, Warnings* warnings = nullptr);
/// Same, from the file's contents; `name` is used in messages.
Mesh parse_mesh_string(std::string_view contents, FileFormat format, const std::string& name,
                       Warnings* warnings = nullptr);
/// Same, from the parsed JSON document `root` of a native file whose text is
/// `text` (used to give line numbers): for readers whose files carry more than
/// the mesh (edits/mesh_file.h removes its "edits" key first). Parse the text
/// with parse_json_text() (core/json_read.h).
Mesh parse_mesh_json(const nlohmann::json& root, std::string_view text, const std::string& name,
                     Warnings* warnings = nullptr);
/// parse_mesh() then validate(); warnings (e.g. dropped unused vertices) are
/// appended to *warnings when given.
Mesh read_mesh(const std::filesystem::path& path, Warnings* warnings = nullptr);
/// Writes atomically in the format given by the file name. Throws
/// ArgumentError for non-finite positions, colours or weights, NaN sharpness or
/// negative corner sharpness;
/// IoError (naming the path and the reason) when the file cannot be written.
void write_mesh(const Mesh& mesh, const std::filesystem::path& path, const WriteOptions& options = {});
/// The bytes write_mesh() would write.
std::string format_mesh(const Mesh& mesh, FileFormat format, const WriteOptions& options = {});

}  // namespace surf2d
