#pragma once
// Deterministic benchmark meshes, generated in-process.
#include <cstdint>
#include <string>

#include "halfedge/mesh.h"

namespace surf2d::bench {

/// nx x ny quads over [0,width] x [0,height]; every vertex jittered by up to
/// +-0.2 cell in x and y (uniform, seeded); smooth colour field plus noise.
Mesh jittered_grid(int nx, int ny, double width, double height, std::uint64_t seed);

/// An irregular mesh on an n x n cell grid over [0,width]^2: about 8% of the
/// cells split into two triangles, about 8% merged with their right neighbour
/// into hexagons and 6% into a pentagon + triangle, and a central 4x4 block
/// replaced by a fan of 16 triangles around one valence-16 vertex. Jittered
/// and coloured like jittered_grid.
Mesh irregular_mesh(int n, double width, std::uint64_t seed);

/// Counts faces by size: "q=9500 t=300 p=40 h=160" style summary.
std::string face_size_summary(const Mesh& m);

}  // namespace surf2d::bench
