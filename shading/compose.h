#pragma once
// Composition (§5.3.2). Per pixel of a layer, with I its flat image
// (sRGB-encoded, straight alpha) and the surfaces' contributions summed by
// coverage:
//   luminance: R_L = I_L + S_L in CIELAB (Eq. 5.2), a and b from I;
//   rgb:       R = S I_C + (1 - S) I (Eq. 5.3) on sRGB-encoded values, from
//              the sums of coverage * S and coverage * S * C;
// both where a pixel has both kinds (luminance first). The layer keeps I's
// alpha (times its opacity) and is blended onto the layers below with the
// W3C compositing model on sRGB-encoded values: Cs' = (1 - ab) Cs + ab B(Cb, Cs),
// then source-over; B(a, b) = b (normal), a b (multiply), 1 - (1 - a)(1 - b)
// (screen). Out-of-gamut results are clamped per channel.
#include <array>

#include "shading/drawing.h"

namespace surf2d::shading {

/// Eq. 5.2 on one sRGB colour: L + s (not clamped to [0, 100]: clipping
/// avoidance keeps it there), back to sRGB clamped to [0, 1].
std::array<float, 3> add_luminance(const std::array<float, 3>& srgb, double s);
/// The same from the colour's CIELAB values (the fast path: I's CIELAB is
/// computed once per flat image); sRGB encoding by a 4096-entry table in
/// sqrt(linear) with linear interpolation (within 1e-7 of the formula).
std::array<float, 3> add_luminance_lab(const std::array<float, 3>& lab, double s);
/// add_luminance_lab() of n pixels, bit for bit: out[3k..3k+2] of lab[3k..3k+2]
/// and s[k] (the same double operations in the same order, two pixels per
/// SSE2 step). Cost: O(n), about 2.5x faster than n calls.
void add_luminance_lab_n(const float* lab, const float* s, float* out, int n);
/// A colour's CIELAB terms for add_luminance_terms_n(): its L, a and b, and
/// a / 500 and b / 200 in double as lab_to_linear() computes them (once per
/// colour instead of once per pixel).
struct LabTerms {
  std::array<float, 3> lab{};
  double L = 0, fa = 0, fb = 0;
};
LabTerms lab_terms(const std::array<float, 3>& lab);
/// add_luminance_lab(terms[ids[k]].lab, s[k]) of n pixels into out[3k..3k+2],
/// bit for bit (add_luminance_lab_n()'s operations without the two divisions
/// by 500 and 200 per pixel, which the terms hold). Cost: O(n).
/// (Four pixels per AVX2 step where the CPU has it, else two per SSE2 step:
/// the same bits.)
void add_luminance_terms_n(const LabTerms* terms, const int* ids, const float* s, float* out, int n);
namespace detail {
/// add_luminance_terms_n() without the AVX2 steps (for tests).
void add_luminance_terms_n_sse2(const LabTerms* terms, const int* ids, const float* s, float* out, int n);
}  // namespace detail
/// sRGB-encoded -> CIELAB (core/color.h).
std::array<float, 3> srgb_to_lab(const std::array<float, 3>& srgb);
/// The CIELAB L of an sRGB colour.
double luminance_of(const Color3& srgb);

/// Eq. 5.3 with the coverage-weighted sums: R = sc + (1 - s) I.
std::array<float, 3> blend_rgb(const std::array<float, 3>& srgb, double s, const std::array<double, 3>& sc);

/// The separable blend function B(cb, cs).
float blend_channel(Blend mode, float cb, float cs);

/// Composites a layer pixel (straight sRGB `src`, alpha `as`) onto the
/// backdrop `dst` (straight RGBA, updated in place).
void composite(float* dst_rgba, const std::array<float, 3>& src, float as, Blend mode);

}  // namespace surf2d::shading
