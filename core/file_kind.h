#pragma once
// Which kind of file a text is, recognised from its content, so that a command
// given a file of another kind says what the file is and which command takes
// it (instead of a reader's complaint about a key or a missing colour).
// Recognised: surf2d's own files (gradient meshes, control meshes written by
// `surf2d offset`, drawings, viewer scripts) and images and vector files
// other programs write (PNG, JPEG, SVG, PDF). Cost: O(text) (a JSON text is
// parsed); it never throws. Used on the error path of the readers only.
#include <string>
#include <string_view>

namespace surf2d {

enum class FileKind {
  Unknown,        ///< none of the below (or a malformed file of one of them)
  GradientMesh,   ///< "format": "surf2d-gradient-mesh" (docs/format.md)
  ControlMeshes,  ///< `surf2d offset` output: "format": "surf2d-control-meshes",
                  ///< or OBJ / PLY whose header says "surf2d control meshes"
  Drawing,        ///< curves for `surf2d offset` (docs/drawing.md): an object with "curves"
  ViewerScript,   ///< a JSON array of {"action": ...} objects (docs/edits.md)
  OtherSurf2d,    ///< "format": "surf2d-..." of a kind this version does not know
  Png,
  Jpeg,
  Svg,
  Pdf,
};

/// The kind of `text` (the whole file).
FileKind detect_file_kind(std::string_view text);

/// "a surf2d control-mesh file (meshes with heights, written by `surf2d offset`)".
std::string describe_file_kind(FileKind kind);

/// What to do with a file of `kind`: "`surf2d render FILE -o OUT.png` and
/// `surf2d view FILE` draw it coloured by height". `file` is put into the
/// command lines shown.
std::string commands_for_file_kind(FileKind kind, const std::string& file);

/// "FILE is a surf2d drawing (...), not EXPECTED; `surf2d offset FILE -o
/// meshes.gmesh.json` makes control meshes from it"; `expected` is e.g.
/// "a gradient mesh". Empty when `kind` is Unknown (the reader's own message
/// is then the best one).
std::string wrong_kind_message(const std::string& file, FileKind kind, const std::string& expected);

}  // namespace surf2d
