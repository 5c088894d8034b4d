#pragma once
// The OBJ dialect of the FASH tool (Zhou et al. 2022, repository
// junzhoupro/fashsubdivisiongradientmeshes, MeshTool/persistence.cpp):
//
//   v x y                                  2D vertices
//   f i j k ...                            1-based, any polygon size
//   ve level vertex halfedge val1 val2 boundary   a position edit
//   ce level halfedge r g b                a colour edit (floats in [0, 1])
//
// Colours live on halfedges (face corners) and default to white. Level 0 of
// the edits is the mesh after the tool's ternary step (our level 1), level L
// is L Catmull-Clark steps later (our level L + 1); vertex and halfedge
// indices are the tool's own numbering at that level, which this reader
// rebuilds (the tool documents it in tools/subdivision.cpp: halfedges of
// faces first, in face and corner order, then boundary halfedges; 9 children
// per halfedge in the ternary step, 4 in a Catmull-Clark step, and so on) to
// find the vertex and face each index means in ours.
//
// Mapping: `ve` offsets become our position edits at that level (the
// offset val1 (e1 - v) + val2 (e2 - v) along the halfedge and the previous
// one, or the tool's angle-and-length form on the boundary, evaluated on our
// geometry at that level, which the same rules make equal to the tool's).
// `ce` becomes a pin of the halfedge's vertex at that level (the tool also
// colours the vertex's one-ring). Where the tool gives the corners of one
// vertex different colours (a colour discontinuity), surf2d colours the
// vertex once: the line is reported and the first colour kept. The working
// space is sRGB (the tool interpolates the stored RGB values).
#include <filesystem>
#include <string>
#include <string_view>

#include "edits/mesh_file.h"
#include "core/errors.h"

namespace surf2d {

/// True when the text looks like this dialect: `ve` or `ce` lines, or
/// vertex lines of exactly two coordinates (and no other OBJ statements
/// than v, f and comments).
bool is_fash_obj(std::string_view text);

/// Parses the dialect (FILE:LINE for malformed lines; edits that do not map
/// onto ours are appended to *warnings per line, or thrown as InputError
/// when warnings is null). The mesh is validated.
MeshWithEdits parse_fash_obj(std::string_view text, const std::string& name, Warnings* warnings = nullptr);
MeshWithEdits read_fash_obj(const std::filesystem::path& path, Warnings* warnings = nullptr);

}  // namespace surf2d
