#pragma once
// Colour differences in CIELAB (D65, halfedge/colour.h's Lab): CIE76 (the
// Euclidean distance) and CIEDE2000 (Sharma, Wu & Dalal 2005, with
// kL = kC = kH = 1). Kept in a file of its own so that it moves to core/'s
// colour module as it is.
#include <array>

namespace surf2d {

using Lab = std::array<double, 3>;

/// Euclidean distance in Lab. O(1).
double delta_e76(const Lab& a, const Lab& b);

/// CIEDE2000 colour difference. Symmetric; 0 for equal colours. O(1).
/// Evaluated with hue unit vectors (one atan2, no cos of angles).
double delta_e2000(const Lab& a, const Lab& b);
/// The same, written as the formulas are printed (angles in degrees);
/// slower, for tests.
double delta_e2000_reference(const Lab& a, const Lab& b);

/// delta_e2000 < kDeltaE2000Over76 * delta_e76 for every pair of colours
/// (the weights S_L, S_C, S_H are >= 1, |R_T| < 2 and a' stretches a by at
/// most 1.5, so dE00^2 < dL^2 + 4.5 |d(a,b)|^2). Lets callers skip the
/// expensive formula when the cheap one is small enough.
inline constexpr double kDeltaE2000Over76 = 2.1214;

/// sRGB-encoded colour (clamped to [0,1]) -> Lab. The sRGB decoding uses a
/// table (linear values within 3e-8, i.e. < 1e-4 in CIEDE2000).
Lab srgb_to_lab(const std::array<double, 3>& srgb);

/// Linear sRGB -> sRGB encoding, as core/color.h's linear_to_srgb but
/// without std::pow in (kSrgbEncodeThreshold, 1]: c = m 2^e, c^(1/2.4) =
/// m^(1/2.4) 2^(e/2.4), m^(1/2.4) by cubic Hermite interpolation on 512
/// intervals of [0.5, 1) (within 1e-13 of linear_to_srgb; tested). Values
/// outside that range go to linear_to_srgb. O(1).
double linear_to_srgb_fast(double c);

}  // namespace surf2d
