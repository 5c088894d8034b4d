#pragma once
// The colour slopes at the corners of an SVG 2 mesh gradient of type
// "bicubic", as Inkscape 1.2 renders it (its SPMeshNodeArray::bicubic(), read
// for the rule only): along each row and each column of the corner grid,
// per sRGB channel and per unit of length between the corners,
//  - inside: the mean of the two one-sided slopes, each taken over the
//    distance between the corners; zero where the corner is a strict local
//    minimum or maximum of the channel; otherwise limited to three times
//    either one-sided slope (no overshoot);
//  - at the two ends: the slope of the parabola through the end, its
//    neighbour and the neighbour's slope, 2 (c1 - c0) / d - s1;
//  - zero across coincident corners; zero twist (no cross derivative).
// A patch's colour is then the bicubic Hermite interpolant of its corner
// colours with these slopes times the lengths of the patch sides they run
// along (Inkscape draws it as 8 x 8 bilinear sub-patches of those values,
// clamped to [0, 1]).
#include <array>
#include <vector>

#include "core/types.h"

namespace surf2d {

struct BicubicSlopes {
  int columns = 0;  ///< corners per row (patch columns + 1)
  /// Per corner (row-major): d colour / d length along its row (u, towards
  /// the next column) and along its column (v, towards the next row).
  std::vector<std::array<double, 3>> u, v;
  double along_u(int i, int j, int ch) const { return u[static_cast<size_t>(i) * columns + j][ch]; }
  double along_v(int i, int j, int ch) const { return v[static_cast<size_t>(i) * columns + j][ch]; }
};

/// The slopes of the (rows + 1) x (columns + 1) corner grid whose positions
/// and sRGB colours are given row-major. O(corners).
BicubicSlopes bicubic_slopes(int rows, int columns, const std::vector<Vec2>& points, const std::vector<Color3>& colors);

}  // namespace surf2d
