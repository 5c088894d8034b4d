#pragma once
// Pieces shared by several subcommands: loading a mesh with diagnostics, and
// the refinement options (--levels, --scheme, --space, ...).
#include <optional>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/errors.h"
#include "core/file_kind.h"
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

/// A file of another kind than the command reads (core/file_kind.h): the
/// message names the kind and the command that takes it. Bad input (exit 1).
class WrongKindError : public InputError {
 public:
  WrongKindError(const std::string& message, FileKind kind) : InputError(message), kind(kind) {}
  FileKind kind;
};

/// When `text` (the file `path`, which a reader refused) is a file of another
/// kind than `expected_kind` (`expected`: "a gradient mesh"), throws WrongKindError saying
/// which kind and which command takes it; otherwise returns.
void throw_if_other_kind(std::string_view text, const std::string& path, FileKind expected_kind,
                         const std::string& expected);

/// The mesh and its multi-resolution edits (docs/edits.md), with warnings
/// printed to stderr (prefixed by the file name). A missing file is bad input:
/// throws IoError naming it. Reading is guarded (memory_guard.h): the text,
/// its parse and the mesh must fit the memory limit. A file of another kind
/// (a drawing, `surf2d offset`'s control meshes, a PNG, a PDF) throws
/// WrongKindError. Besides the native formats it reads the other tools'
/// dialects (interchange/layers.h: the Lieng et al. 2017 OFF, FASH OBJ) and
/// an SVG with one shape filled with a mesh gradient; *page (when given)
/// receives an SVG's page, or the page a native file keeps (edits/mesh_file.h):
/// the default view and size. The result's `page` is the same.
using SourcePage = MeshPage;
MeshWithEdits load_mesh_with_edits(const std::string& path, std::optional<SourcePage>* page = nullptr);
/// True when `path` is an SVG (by its name; "-": by the content of standard
/// input), which `surf2d render` draws as layers clipped by their shapes.
/// False without the interchange module.
bool is_svg_input(const std::string& path);
#ifdef SURF2D_HAVE_INTERCHANGE
}  // namespace surf2d::app
namespace surf2d {
struct LayeredPicture;
}
namespace surf2d::app {
/// The inputs of a layered picture (interchange/layers.h), in order: an SVG
/// (by name, or "-" holding one) gives one layer per mesh gradient, clipped
/// by its shape; any other input one layer, loaded as load_mesh_with_edits()
/// does. Control meshes (drawn coloured by height) are refused among several.
LayeredPicture load_layers(const std::vector<std::string>& inputs);
#endif
/// --y-up (set by cli.cpp for the commands that read meshes): the file's y
/// axis points up, as in Blender, MeshLab and most 3D tools; reading mirrors
/// y (y -> -y) so that the picture is upright in surf2d's y-down view.
bool& y_up_option();

/// --corners ANGLE (set by cli.cpp for the commands that read meshes): after
/// reading, every boundary vertex of valence 2 or of an angle below ANGLE
/// degrees gets an infinite corner sharpness (halfedge/corners.h).
std::optional<double>& corners_option();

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

/// "-": standard input (for reading) or output (for writing), in pipelines.
inline bool is_stdio(const std::string& path) { return path == "-"; }
/// The name messages give "-": "<stdin>" (and any other path unchanged).
inline std::string input_name(const std::string& path) { return is_stdio(path) ? "<stdin>" : path; }
/// True when a text read from standard input is XML (an SVG drawing): its
/// first character after white space and a byte-order mark is '<'.
inline bool text_looks_like_xml(std::string_view text) {
  const size_t at = text.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  return at != std::string_view::npos && text[at] == '<';
}
/// Writes `bytes` to standard output (binary, flushed); IoError when it fails
/// (a closed pipe).
void write_stdout(std::string_view bytes);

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

/// Adds --levels, --scheme, --space, --interpolate-positions, --threads to
/// `sub` (and --limit when `with_limit`). Value checks are CLI11 validators, so bad
/// values are usage errors (exit 2).
void add_refine_options(CLI::App& sub, RefineArgs& args, bool with_limit);

/// Adds --threads,-j (0: all cores, 1: serial, K: K threads) to `sub`.
void add_threads_option(CLI::App& sub, int& threads);

/// The RefineOptions for `args`; applies --space to `mesh`.
RefineOptions refine_options(const RefineArgs& args, Mesh& mesh);

}  // namespace surf2d::app
