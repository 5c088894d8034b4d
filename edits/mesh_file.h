#pragma once
// A mesh file together with its edits. The native format (*.json) carries the
// edits as its top-level "edits" key (edits_json.h); OBJ/PLY/OFF cannot carry
// edits: reading them gives no edits, and writing edits to them is refused.
#include <filesystem>

#include "core/errors.h"
#include "edits/edits.h"
#include "halfedge/mesh.h"

namespace surf2d {

struct MeshWithEdits {
  Mesh mesh;
  Edits edits;
};

/// Throws ParseError naming `file` and the JSON path ("edits.vertices[0].level:
/// duplicate key ...") when an object of `json_text` repeats a key (JSON
/// readers keep one value silently). Syntax errors are left to the real
/// parser. O(text). read_mesh_with_edits() applies it to every JSON file.
void check_duplicate_keys(const std::string& json_text, const std::string& file);

/// read_mesh() (validated) plus the file's "edits". Errors in the edits throw
/// ParseError naming the file and the element. If validation renumbered the
/// vertices (unused vertices dropped) while the file has edits, throws
/// InputError (the edits' targets would be wrong). Warnings go to *warnings.
MeshWithEdits read_mesh_with_edits(const std::filesystem::path& path, Warnings* warnings = nullptr);

/// Writes the mesh and its edits atomically (temp file + rename). Non-empty
/// edits need a *.json target: otherwise throws ArgumentError naming the path.
void write_mesh_with_edits(const Mesh& mesh, const Edits& edits, const std::filesystem::path& path);

/// The bytes write_mesh_with_edits() writes for a *.json file.
std::string format_mesh_with_edits(const Mesh& mesh, const Edits& edits);

}  // namespace surf2d
