#pragma once
// Private: factorised ternary face points of large faces (issue 10), shared
// by ternary_rules.cpp, refiner.cpp, refiner_apply.cpp and refiner_local.cpp;
// kept out of the public headers (stencils.h, ternary_rules.h, refiner.h).
//
// A face point of an n-gon reads the face's centroid, so written as a dense
// row it has n entries and the face n^2. For a face with more than
// kDenseFacePointLimit corners, build_ternary_tables() instead writes each
// face point as its local terms (V, E1, E2: three entries) plus one entry of
// weight bw.c on the *extended source* V + f, the centroid of level-0 face f
// (V = level-0 vertex count). Every consumer of the position table of the
// ternary step goes through centroid_sources() (evaluation, local updates)
// or extends num_sources to V + F (the transpose); faces of up to
// kDenseFacePointLimit corners keep today's dense rows, bit for bit.
#include <vector>

#include "subdivide/level.h"
#include "subdivide/ternary_rules.h"

namespace surf2d::detail {

inline constexpr int kDenseFacePointLimit = 64;

/// True when a face of n corners gets factorised face points.
inline bool is_factorised_face(int n) { return n > kDenseFacePointLimit; }

/// Appends the dense row of the face point of corner i of face f (n entries:
/// bw.c / n on every corner plus the local terms), as every face of up to
/// kDenseFacePointLimit corners has it. O(n).
void add_dense_face_point(StencilTable& table, const Level& level0, int f, int i, const BilinearWeights& bw);

/// True when some face of `level0` is factorised. O(faces).
bool has_factorised_faces(const Level& level0);

/// The extended sources of a factorised table: rows 0..V-1 copy `src`
/// (stride `ss`, `width` values each), row V + f is the centroid of face f
/// (the sum of its vertices in face order, divided by n) for factorised
/// faces and 0 otherwise. Packed with stride `width`. O((V + F) * width +
/// corners of the factorised faces * width).
std::vector<double> centroid_sources(const Level& level0, const double* src, int ss, int width);

}  // namespace surf2d::detail
