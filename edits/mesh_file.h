#pragma once
// A mesh file together with its edits. The native format (*.json) carries the
// edits as its top-level "edits" key (edits_json.h); OBJ/PLY/OFF cannot carry
// edits: reading them gives no edits, and writing edits to them is refused.
// The native format also keeps the page a mesh came from (an SVG's), as
// "page"; the other formats have no page.
#include <filesystem>
#include <optional>
#include <string_view>

#include "core/errors.h"
#include "edits/edits.h"
#include "halfedge/io.h"
#include "halfedge/mesh.h"

namespace surf2d {

/// The page a mesh came from: an SVG's viewBox (document units, y down, the
/// mesh's coordinates) and its size in CSS px. Commands use it as the default
/// view and size (render, convert to PDF/PS/SVG), as they do for the SVG
/// itself. Native JSON: "page": {"view": [x0, y0, x1, y1], "width": W,
/// "height": H} (docs/format.md).
struct MeshPage {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< the viewBox: x0 < x1, y0 < y1
  double width_px = 0, height_px = 0;     ///< the page size in CSS px, in (0, kMaxPagePixels]
};
/// The largest page side a native file may give, in CSS px (the PNG writer's
/// limit, 2^20).
inline constexpr double kMaxPagePixels = 1 << 20;

struct MeshWithEdits {
  Mesh mesh;
  Edits edits;
  std::optional<MeshPage> page = std::nullopt;  ///< where the mesh came from; none for most meshes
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
/// A page is written to *.json targets only (OBJ/PLY/OFF have none: it is
/// dropped there, as the view of a picture is).
void write_mesh_with_edits(const Mesh& mesh, const Edits& edits, const std::filesystem::path& path,
                           const std::optional<MeshPage>& page = std::nullopt);

/// The bytes write_mesh_with_edits() writes for a *.json file.
std::string format_mesh_with_edits(const Mesh& mesh, const Edits& edits,
                                   const std::optional<MeshPage>& page = std::nullopt);

}  // namespace surf2d
