#pragma once
// The binary data of a tensor-product patch mesh (PDF ShadingType 7, the same
// layout PostScript's shfill reads): per patch an 8-bit flag, control points
// with BitsPerCoordinate bits per coordinate (mapped through the Decode
// ranges), corner colours with BitsPerComponent bits per channel.
//
// Coordinates live on one global grid (origin, power-of-two step): every
// point is rounded to the grid once, and each shading ("chunk") encodes the
// grid codes relative to its own window, so a point shared by two chunks
// decodes to exactly the same coordinates in both (the window origins are
// grid points, and the step is a power of two, so viewers' decoding
// arithmetic is exact). With 16-bit codes per window the file is a third
// smaller than with 24-bit codes over the page, at finer precision.
//
// Patches are written in the orientation they have (PDF p_ij = our point
// (r = i, c = j), corner colours in corner order), as Cairo writes them. On
// request (share_edges) a patch that shares an edge with the one before it
// (the same bits in its four points and two colours) is written with flag
// 1, 2 or 3 and only 12 points and 2 colours, re-oriented (one of the eight
// symmetries of its control net, which leave the surface and the bilinear
// colours unchanged) so that the shared edge comes first: a sixth smaller,
// but viewers that fill subdivided patches with one corner's colour
// (poppler) then band in directions that alternate from patch to patch,
// which shows as faint lines along the patch edges in steep gradients.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/types.h"
#include "interchange/vector_surface.h"

namespace surf2d {

/// The global coordinate grid: x = x0 + code * step (likewise y).
struct CoordinateGrid {
  double x0 = 0, y0 = 0;
  double step = 1;  ///< a power of two
  long long code_x(double x) const { return static_cast<long long>(std::floor((x - x0) / step + 0.5)); }
  long long code_y(double y) const { return static_cast<long long>(std::floor((y - y0) / step + 0.5)); }
  double at_x(long long c) const { return x0 + static_cast<double>(c) * step; }
  double at_y(long long c) const { return y0 + static_cast<double>(c) * step; }
};

/// A grid for `bounds` with at least 2^precision_bits steps across its
/// larger side (the step is the power of two just below extent / 2^bits).
CoordinateGrid make_grid(const Box2& bounds, int precision_bits = 20);

/// One shading's encoding: patches [first, last) with codes relative to
/// (ox, oy), each below 2^coord_bits.
struct PatchChunk {
  long long first = 0, last = 0;
  long long ox = 0, oy = 0;
  int coord_bits = 16;
  int color_bits = 16;
  /// The Decode ranges [xmin xmax ymin ymax] for this chunk on `grid`.
  std::array<double, 4> decode(const CoordinateGrid& grid) const;
};

/// Cuts patches [0, size) into consecutive chunks whose codes fit in
/// coord_bits (and at most max_patches each). O(patches).
std::vector<PatchChunk> make_chunks(const TensorPatches& patches, const CoordinateGrid& grid, int coord_bits,
                                    int color_bits, long long max_patches);

/// Encodes one chunk (its first patch always with flag 0). O(patches).
/// Counts the patches that used an edge-sharing flag in *shared.
std::string encode_patch_stream(const TensorPatches& patches, const CoordinateGrid& grid, const PatchChunk& chunk,
                                bool share_edges = false, long long* shared = nullptr);

/// Formats a number for PDF / PostScript: fixed point, no exponent, at most
/// `decimals` decimals, trailing zeros removed ("-0" as "0").
std::string pdf_number(double x, int decimals = 6);

/// Decimals that print every grid coordinate exactly (a multiple of 2^-k has k).
int grid_decimals(const CoordinateGrid& grid);

}  // namespace surf2d
