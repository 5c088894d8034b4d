#pragma once
// Pieces shared by several subcommands: loading a mesh with diagnostics, and
// the refinement options (--levels, --scheme, --space, ...).
#include <optional>
#include <string>
#include <vector>

#include "core/color.h"
#include "edits/mesh_file.h"
#include "halfedge/mesh.h"
#include "subdivide/refine.h"

namespace CLI {
class App;
}

namespace surf2d::app {

/// The deepest refinement level any command refines to (--levels, --level).
inline constexpr int kMaxLevels = 12;

/// The bytes of an input file, after the checks every command makes: it
/// exists, is not a directory, is at most kMaxInputFileBytes, and its text
/// fits the memory limit (memory_guard.h). `what` names the expected kind
/// ("a mesh file").
std::string read_input_file(const std::string& path, const std::string& what);

/// The mesh and its multi-resolution edits (docs/edits.md), with warnings
/// printed to stderr (prefixed by the file name). A missing file is bad input:
/// throws IoError naming it. Reading is guarded (memory_guard.h): the text,
/// its parse and the mesh must fit the memory limit.
/// An SVG input (one shape filled with a mesh gradient) gives its mesh, and
/// *page (when given) receives the SVG's page: the default view and size.
struct SourcePage {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< the viewBox, document units (y down)
  double width_px = 0, height_px = 0;     ///< the page size in CSS px
};
MeshWithEdits load_mesh_with_edits(const std::string& path, std::optional<SourcePage>* page = nullptr);
/// load_mesh_with_edits() for commands that work on the control mesh only:
/// a file's edits are reported as ignored (warning), never silently.
Mesh load_mesh(const std::string& path, const std::string& command);

/// What a file in OBJ, PLY or OFF cannot store of `file` ("3 directional
/// weights, 2 crease sharpnesses and 4 multi-resolution edits"), empty when
/// nothing would be lost.
std::string lost_in_conversion(const MeshWithEdits& file);

/// Checks, before any work, that `path` can be written by an atomic save
/// (temporary file in the same directory + rename): its directory exists, is
/// a directory and is writable, and `path` is not a directory and, when it
/// exists, not read-only (no write permission, or no write bit at all, even
/// for root: a read-only file is never replaced). Throws IoError (exit 1)
/// naming `option`, the path and what to do.
void check_output_path(const std::string& path, const std::string& option);

/// True when `a` and `b` name the same file (also through "./", "..", links).
bool same_file(const std::string& a, const std::string& b);

/// `text` as a finite double (leading and trailing white space allowed, no
/// other trailing characters); nullopt for anything else (NaN, inf, "1x").
std::optional<double> parse_finite(const std::string& text);

/// "a,b,c" -> exactly `count` finite numbers; ArgumentError (usage, exit 2)
/// naming `option` and the expected `shape` (e.g. "dx,dy") otherwise.
std::vector<double> parse_numbers(const std::string& text, size_t count, const std::string& option,
                                  const std::string& shape);

/// Refinement options as given on the command line.
struct RefineArgs {
  int levels = 3;     ///< < 0: automatic (render only)
  std::string scheme = "ternary";
  std::string space;  ///< empty: the mesh's own working space
  bool interpolate_positions = false;
  bool limit = false;
  int threads = 0;    ///< 0: all cores; 1: serial
};

/// Adds --levels, --scheme, --space, --interpolate-positions to `sub`
/// (and --limit when `with_limit`). Value checks are CLI11 validators, so bad
/// values are usage errors (exit 2).
void add_refine_options(CLI::App& sub, RefineArgs& args, bool with_limit);

/// The RefineOptions for `args`; applies --space to `mesh`.
RefineOptions refine_options(const RefineArgs& args, Mesh& mesh);

}  // namespace surf2d::app
