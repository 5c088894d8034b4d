#pragma once
// The photograph as the Cornsweet pipeline sees it (§7.3): linear RGB and the
// luminance Y of xyY (0..100), its log-domain L = log10(1 + Y), and CIELAB
// lightness L* for the edge detector. The samples are taken as sRGB-encoded
// (an ICC profile, when the file has one, is carried to the output untouched;
// luminance is then computed with the sRGB primaries and transfer function,
// which is what the profile's output will be compared against too).
//
// Changing Y while keeping the chromaticity xy fixed multiplies X, Y and Z by
// the same factor k = Y_o / Y, and so the linear RGB values too: the output
// of §7.3.4 ("back to RGB from xyY with the new Y") is exactly k * RGB_linear
// for Y > 0. apply_log_gain() computes it that way.
#include <vector>

#include "core/color_constants.h"
#include "cornsweet/raster.h"
#include "photo/photo.h"

namespace surf2d::cornsweet {

/// Luminance weights of linear sRGB (the Y row of the sRGB -> XYZ matrix, D65;
/// core/color_constants.h).
inline constexpr double kLumaR = color::kLinearToXyz.m[1][0], kLumaG = color::kLinearToXyz.m[1][1],
                        kLumaB = color::kLinearToXyz.m[1][2];

struct LinearImage {
  int width = 0, height = 0;
  bool grey = false;
  std::vector<float> rgb;  ///< linear RGB, 3 per pixel (grey: R = G = B)
  Plane Y;                 ///< luminance, 0..100
  Plane L;                 ///< log10(1 + Y), 0..log10(101)
  Plane lstar;             ///< CIELAB L*, 0..100
  /// Highest luminance each pixel can reach at its chromaticity without a
  /// channel reaching the top code (Y / max(R, G, B) with a half-code margin).
  Plane y_cap;
  /// Lowest luminance each pixel can fall to without a non-zero channel being
  /// written as code 0 (the same half-code margin at the bottom).
  Plane y_floor;
  float y_min = 0, y_max = 0;  ///< the image's luminance range
};

/// Decodes the colour channels of an (upright) photo. Alpha is ignored.
/// O(pixels), parallel.
LinearImage linearize(const photo::Photo& photo, int threads = 0);

/// CIELAB a* and b* (D65) of the image, for the edge detector. O(pixels).
void lab_opponents(const LinearImage& image, Plane& a, Plane& b, int threads = 0);

/// The output of §7.3.4: Y_o = 10^(D + log10(Y + 1)) - 1 with chromaticity
/// kept; D is in log10 units per pixel. Pixels with D == 0 keep their
/// samples bit for bit; alpha is never touched. Y = 0 pixels become grey of
/// luminance Y_o. O(pixels), parallel. (`threads` of these three: core/parallel.h;
/// the same samples for any.)
photo::Photo apply_log_gain(const photo::Photo& input, const LinearImage& lin, const Plane& D, int threads = 0);
/// apply_log_gain() into `io`, which holds the input's samples (e.g. a copy
/// of it): the same samples as apply_log_gain() gives, without a second copy.
void apply_log_gain_in_place(photo::Photo& io, const LinearImage& lin, const Plane& D, int threads = 0);
/// apply_log_gain() of the pixels [x0, x1) x [y0, y1) only, into `out` (a
/// photo of the input's size and layout, e.g. an earlier result): the same
/// samples there as apply_log_gain() gives.
void apply_log_gain_rect(const photo::Photo& input, const LinearImage& lin, const Plane& D, int x0, int y0, int x1,
                         int y1, photo::Photo& out, int threads = 0);

/// sRGB transfer function (encoded -> linear) and its inverse on floats,
/// table-driven (exact codes for decoding; interpolated to < 1e-7 for
/// encoding).
float srgb_decode(float v);
float srgb_encode(float linear);

}  // namespace surf2d::cornsweet
