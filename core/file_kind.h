#pragma once
// Which kind of file a text is, recognised from its content, so that a command
// given a file of another kind says what the file is and which command takes
// it (instead of a reader's complaint about a key or a missing colour).
// Recognised: surf2d's own files (gradient meshes, control meshes written by
// `surf2d offset`, drawings, viewer scripts) and images and vector files
// other programs write (PNG, JPEG, SVG with or without mesh gradients, PDF,
// PostScript), and the research tools' mesh dialects that surf2d reads
// (interchange/: the Lieng et al. 2017 OFF, the FASH OBJ). Cost: O(text) (a
// JSON text is parsed); it never throws. Used on the error path of the
// readers, and by the mesh loaders to choose a dialect.
#include <cstddef>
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
  Svg,              ///< an SVG file without a <meshgradient> (a drawing for `surf2d shade`, a picture)
  SvgMeshGradient,  ///< an SVG file with SVG 2 / Inkscape mesh gradients (interchange/svg_import.h)
  Pdf,
  PostScript,       ///< PS or EPS ("%!PS")
  LiengOff,         ///< the OFF dialect of the Lieng et al. 2017 tool (interchange/lieng_off.h)
  FashObj,          ///< the OBJ dialect of the FASH tool (interchange/fash_obj.h)
};

/// The kind of `text` (the whole file).
FileKind detect_file_kind(std::string_view text);

/// True for a gradient mesh surf2d reads as one (its own format, the research
/// tools' dialects, an SVG with mesh gradients): the reader's own message is
/// then the best one when it refuses the file.
bool is_gradient_mesh_kind(FileKind kind);

/// The Lieng et al. 2017 tool's OFF dialect: "OFF", then "nv nf mode" (mode 0
/// Lab or 1 RGB), then vertex lines "x y z c1 c2 c3 k n_1..n_k ..." whose
/// token count fits one of its versions 1-3. Looks at the first 64 KiB.
bool is_lieng_off_text(std::string_view text);
/// The version (1-3) of the Lieng tool's vertex line with `rest` tokens after
/// its `valence` neighbour ids; 0 when none explains them.
int lieng_off_vertex_version(size_t rest, size_t valence);

/// The FASH tool's OBJ dialect: `ve` / `ce` edit lines, or only `v` lines
/// with two coordinates and `f` lines (and comments). Looks at the first
/// 100 000 lines.
bool is_fash_obj_text(std::string_view text);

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
