#pragma once
// The OFF dialect of the Lieng et al. 2017 gradient-mesh tool (repository
// johnksv/GradientMeshImproved, Source/GradientMeshImproved/subdivMesh/
// subdMeshFormat.txt):
//
//   OFF
//   nv nf mode                       mode 0: CIELAB colours, 1: RGB
//   x y z c1 c2 c3 k n_1..n_k  DATA   one line per vertex
//   n i_1 .. i_n                      faces, 0-based, any size
//
// DATA by parser version (detected per file from the token counts):
//   3: k constraint vectors "gx gy" (one per neighbour, in neighbour order),
//      k integers (per-neighbour sharpness, 0 in the tool's files), a flag
//      (1: two more numbers, a display position, follow);
//   2: k weights in [0, 1], k zeros, a 0;
//   1: k weights (the tool's 3D setting).
// No comments (the tool's parser does not skip them); z is 1 in its files
// (2D positions are x and y).
//
// Mapping (docs/interchange.md): a version-3 constraint vector of vertex V
// towards neighbour N is where that tool puts the ternary edge point next to
// V: V + g. Our weight d_VN is the component of g along the edge,
// 2 g.(N - V) / |N - V|^2 (clamped to [0, 2]); the rest, and the face points
// the tool builds from the vectors' directions, become level-1 position
// edits, so the level-1 control net equals the tool's. Version-2 weights w
// put the edge point at w / 2 along the edge: d = w. Sharpness: an edge with
// a non-zero value at either end becomes an infinitely sharp crease (warned,
// as the tool's files carry zeros). Colours: mode 0 is L a b (D65), converted
// to sRGB, and the working space is CIELAB; mode 1 is sRGB in [0, 1] (or
// 0..255, detected) with the sRGB working space.
#include <filesystem>
#include <string>
#include <string_view>

#include "edits/mesh_file.h"
#include "core/errors.h"

namespace surf2d {

/// True when the text looks like this dialect: an OFF header, a counts line
/// "nv nf mode" and a first vertex line of 8 or more tokens whose seventh is
/// a valence k with a token count that one of the versions explains.
bool is_lieng_off(std::string_view text);

/// Parses the dialect (strict: FILE:LINE and what is wrong). Neighbour lists
/// must match the faces (each neighbour an edge of the mesh). Warnings for
/// what is approximated or ignored are appended to *warnings. The mesh is
/// validated. Throws ParseError / InputError.
MeshWithEdits parse_lieng_off(std::string_view text, const std::string& name, Warnings* warnings = nullptr);
MeshWithEdits read_lieng_off(const std::filesystem::path& path, Warnings* warnings = nullptr);

}  // namespace surf2d
