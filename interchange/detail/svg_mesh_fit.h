#pragma once
// Internal (not installed): what the SVG mesh-gradient import (svg_import.cpp)
// hands to its fitting steps (svg_import_fit.cpp): the patch sides with their
// handles, and the patch grid the level-1 edits are fitted to.
#include <cstddef>
#include <utility>
#include <vector>

#include "interchange/svg_import.h"

namespace surf2d::detail::svg_import {

struct Side {
  int a = -1, b = -1;  // corner nodes (grid indices)
  Vec2 h1, h2;         // handles near a and near b
  int r = 0, c = 0, s = 0;  // the patch and which of its sides
};

/// The patch grid of one mesh gradient: (3R+1) x (3C+1) Bezier control
/// points (document units), the merged corner of each grid corner, the mesh
/// vertex of each merged corner (-1: unused) and the patch of each face.
struct PatchGrid {
  int R = 0, C = 0, NC = 0;
  const std::vector<Vec2>* node = nullptr;
  const std::vector<int>* corner_id = nullptr;
  const std::vector<int>* remap = nullptr;
  const std::vector<std::pair<int, int>>* face_patch = nullptr;
  bool bicubic = false;
  Vec2 node_at(int i, int j) const { return (*node)[static_cast<std::size_t>(i) * NC + j]; }
};

/// Level-1 edits of im.edits that put the ternary points onto the Bezier
/// control points (and, with options.fit_colors, the patch colours there).
void fit_handles(ImportedMesh& im, const std::vector<Side>& sides, const PatchGrid& grid,
                 const SvgMeshOptions& options, double tol);
/// Offsets on the corners that restore their limit colours after fit_handles' colour offsets.
void restore_corner_colors(ImportedMesh& im);
/// The largest distance of a boundary side's cubic from the limit boundary.
double side_error(const ImportedMesh& im, const std::vector<Side>& sides, double extent, double tol);

}  // namespace surf2d::detail::svg_import
