#pragma once
// A mesh file together with its edits. The native format (*.json) carries the
// edits as its top-level "edits" key (edits_json.h); OBJ/PLY/OFF cannot carry
// edits: reading them gives no edits, and writing edits to them is refused.
#include <filesystem>
#include <string_view>

#include "core/errors.h"
#include "edits/edits.h"
#include "halfedge/io.h"
#include "halfedge/mesh.h"

namespace surf2d {

struct MeshWithEdits {
  Mesh mesh;
  Edits edits;
};

/// read_mesh() (validated) plus the file's "edits". Errors in the edits throw
/// ParseError naming the file, the line and the element; the JSON limits
/// (depth, repeated keys, numbers) are core/json_read.h's. If validation renumbered the
/// vertices (unused vertices dropped) while the file has edits, throws
/// InputError (the edits' targets would be wrong). Warnings go to *warnings.
MeshWithEdits read_mesh_with_edits(const std::filesystem::path& path, Warnings* warnings = nullptr);

/// read_mesh_with_edits() from the file's contents; `name` is used in messages.
MeshWithEdits parse_mesh_with_edits(std::string_view text, FileFormat format, const std::string& name,
                                    Warnings* warnings = nullptr);

/// Writes the mesh and its edits atomically (temp file + rename). Non-empty
/// edits need a *.json target: otherwise throws ArgumentError naming the path.
void write_mesh_with_edits(const Mesh& mesh, const Edits& edits, const std::filesystem::path& path);

/// The bytes write_mesh_with_edits() writes for a *.json file.
std::string format_mesh_with_edits(const Mesh& mesh, const Edits& edits);

}  // namespace surf2d
