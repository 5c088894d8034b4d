#pragma once
// The one library of test meshes, used by every test suite and the
// benchmarks (surf2d_test_meshes, tests/meshes/CMakeLists.txt). Control
// meshes (halfedge Mesh) here; refined meshes for the rasteriser in
// refined.h; scaled and translated copies in transform.h.
//
// Random meshes take a std::mt19937 (tests); the benchmark meshes use their
// own splitmix64 so they are the same with every standard library.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "halfedge/mesh.h"

namespace surf2d::test {

/// nx x ny quads of side h, vertex (i, j) at index j * (nx + 1) + i, colours
/// from colour(i, j).
template <class ColourFn>
Mesh grid(int nx, int ny, ColourFn colour, double h = 1.0) {
  Mesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.add_vertex({i * h, j * h}, colour(i, j));
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) m.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return m;
}

/// A uniformly random colour.
Color3 random_colour(std::mt19937& rng);

/// A disc of 12 vertices and 6 faces: three quads, a pentagon, two triangles,
/// counter-clockwise. Colours mix exact byte values and arbitrary floats.
Mesh irregular_disc();

/// nx x ny grid of unit quads (optionally split into triangles at random),
/// jittered, with vertices, faces and face start corners shuffled.
Mesh shuffled_grid(std::mt19937& rng, int nx, int ny, bool split, bool clockwise);

/// Jittered grid with random triangles, hexagons, octagons and holes and
/// random directional weights. Colours: random, or one of `palette` when
/// non-empty. Validated; returns an empty mesh when the random choices gave
/// an invalid one (e.g. a bow-tie).
Mesh random_grid_mesh(std::mt19937& rng, int nx, int ny, const std::vector<Color3>& palette = {});

/// A fan of 6..20 ring vertices around a centre, consecutive triangles merged
/// into polygons of 3..9 sides; the ring may be closed (interior centre of
/// valence up to 20) or open (boundary centre). Random weights. Validated;
/// empty when invalid.
Mesh random_fan_mesh(std::mt19937& rng, const std::vector<Color3>& palette = {});

/// Every fifth edge (in face order) gets a crease: infinitely sharp, 1.5 or
/// 0.5 in turn.
void add_creases(Mesh& mesh);

/// nx x ny jittered quads with random colours and weights, one pair of
/// triangles at the (nx-1, 0) cell (extraordinary vertices); with `creases`
/// a sharp column and a semi-sharp row (sharpness 1.5 and 0.5) of interior
/// edges. Validated.
Mesh creased_grid(int nx, int ny, unsigned seed, bool creases);

// ---- benchmark meshes (splitmix64: the same with every standard library) ----

/// nx x ny quads over [0,width] x [0,height]; every vertex jittered by up to
/// +-0.2 cell in x and y (uniform, seeded); smooth colour field plus noise.
Mesh jittered_grid(int nx, int ny, double width, double height, std::uint64_t seed);

/// n x n quads over [0,size]^2: straight border, interior vertices jittered
/// by up to +-0.2 cell, a smooth colour field without noise (the viewer's
/// frame benchmark).
Mesh smooth_grid(int n, double size, std::uint64_t seed);

/// An irregular mesh on an n x n cell grid over [0,width]^2: about 8% of the
/// cells split into two triangles, about 8% merged with their right neighbour
/// into hexagons and 6% into a pentagon + triangle, and a central 4x4 block
/// replaced by a fan of 16 triangles around one valence-16 vertex. Jittered
/// and coloured like jittered_grid.
Mesh irregular_mesh(int n, double width, std::uint64_t seed);

/// Counts faces by size: "3-gons:300 4-gons:9500 6-gons:160" style summary.
std::string face_size_summary(const Mesh& m);

}  // namespace surf2d::test
