#pragma once
// The binary data of a tensor-product patch mesh (PDF ShadingType 7, the same
// layout PostScript's shfill reads): per patch an 8-bit flag, control points
// with BitsPerCoordinate bits per coordinate (mapped through the Decode
// ranges), corner colours with BitsPerComponent bits per channel.
//
// A patch that shares an edge with the one before it (the same bits in its
// four points and two colours) is written with flag 1, 2 or 3 and only 12
// points and 2 colours; the writer re-orients the patch (one of the eight
// symmetries of its control net, which leave the surface and the bilinear
// colours unchanged) so that the shared edge comes first. Shared points are
// quantised from the same doubles, so they stay bit-identical in the file.
#include <string>

#include "halfedge/types.h"
#include "interchange/vector_surface.h"

namespace surf2d {

struct PatchStreamFormat {
  Box2 decode;           ///< coordinate range (the Decode array), non-empty
  int coord_bits = 24;   ///< 8, 16, 24 or 32
  int colour_bits = 16;  ///< 8 or 16
};

/// The Decode box for `bounds`: grown by a tiny margin so that no point maps
/// onto the extreme codes, never of zero size.
Box2 decode_box(const Box2& bounds);

/// Encodes patches [first, last) (first patch always with flag 0).
/// O(patches). Counts how many used an edge-sharing flag in *shared.
std::string encode_patch_stream(const TensorPatches& patches, long long first, long long last,
                                const PatchStreamFormat& format, long long* shared = nullptr);

/// The coordinate a quantised code decodes to (what viewers see).
double decoded_coordinate(double x, double lo, double hi, int bits);

/// Formats a number for PDF / PostScript: fixed point, no exponent, at most
/// `decimals` decimals, trailing zeros removed ("-0" as "0").
std::string pdf_number(double x, int decimals = 6);

}  // namespace surf2d
