#pragma once
// A small level cut out of a bigger one: chosen faces plus rings of their
// neighbours, for local refinement (sample_limit(), tessellate_limit()).
#include <vector>

#include "subdivide/level.h"

namespace surf2d::detail {

/// Adds to `faces` every face sharing a vertex with them, `rings` times, then
/// sorts them (ascending, unique). O(faces in the result * valence).
void grow_face_rings(const Level& level, std::vector<int>& faces, int rings);

/// The level made of `faces` (sorted, unique) of `level` (with adjacency):
/// vertices renumbered in order of first use (verts[new] = old), adjacency
/// built, interior edges and vertices keeping their sharpness; edges on the cut-out's own
/// boundary are boundary edges (infinitely sharp), which is wrong but only
/// for faces next to the cut. Face i of the result is faces[i].
/// O(corners * valence).
Level extract_faces(const Level& level, const std::vector<int>& faces, std::vector<int>& verts);

}  // namespace surf2d::detail
