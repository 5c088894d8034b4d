#pragma once
// Cornsweet surfaces in other channels than luminance (dissertation §8.2.1,
// Fig. 8.4). The surfaces give D, a log10 gain per pixel; each channel
// applies it in its own terms, keeping what it does not own exactly and
// staying inside its range without clipping:
//
//   luminance   Y of xyY: (1 + Y) 10^D - 1, chromaticity kept (chapter 7).
//   grey        the photo turned grey (its luminance) first, then luminance;
//               the output is a grey picture.
//   rgb         the luminance factor k = Y_o / Y applied per linear channel
//               as k^w_c, w = the edge's halo colour (sRGB-encoded values as
//               weights in [0, 1]; white: luminance exactly). As k^w lies
//               between 1 and k, a channel never passes where the luminance
//               mode's clipping avoidance keeps the brightest one: nothing
//               clips.
//   chroma      CIELAB chroma C* at fixed L* and hue h: the chroma relative to
//               the largest in-gamut chroma at that L* and h, c = C*/C*max, is
//               mapped to g c / (1 + (g - 1) c), g = 10^D (for small c the gain
//               g itself; never beyond the gamut, never below 0).
//   saturation  HSV saturation S at fixed hue and value, mapped the same way
//               (each channel moves towards or away from V along its own
//               line, so hue and value stay exactly).
//
// Pixels with D == 0 keep their samples bit for bit; alpha is never touched.
// The sign of each surface (which side gains) is decided on the channel's
// own plane (channel_plane()): the more colourful side gains chroma.
#include <optional>
#include <string>
#include <vector>

#include "cornsweet/color.h"
#include "cornsweet/raster.h"
#include "core/types.h"
#include "photo/photo.h"

namespace surf2d::strokes {

enum class Channel { Luminance, Grey, Rgb, Chroma, Saturation };
const char* channel_name(Channel c);
std::optional<Channel> parse_channel(const std::string& s);

/// The plane the surfaces' signs are decided on: log10(1 + Y) for
/// luminance, grey and rgb; C* for chroma; HSV S for saturation.
cornsweet::Plane channel_plane(const photo::Photo& photo, const cornsweet::LinearImage& lin, Channel c);

/// The photo turned grey: one channel (two with alpha), the sRGB encoding of
/// its luminance; 8 or 16 bits as the input.
photo::Photo grey_photo(const photo::Photo& photo, const cornsweet::LinearImage& lin);

/// Applies D in channel `c`. `weights` (rgb only; may be null: white) is the
/// halo colour per pixel. Throws InputError for chroma or saturation on a
/// grey photo.
photo::Photo apply_channel(const photo::Photo& input, const cornsweet::LinearImage& lin, const cornsweet::Plane& D,
                           Channel c, const std::vector<Color3>* weights = nullptr);

/// apply_channel() of the pixels [x0, x1) x [y0, y1) only, into `out` (a
/// photo of the input's size and layout: an earlier result of
/// apply_channel()), with the samples apply_channel() gives there
/// (`weights`, when given, covers the whole photo). For local updates
/// (strokes/incremental.h).
void apply_channel_rect(const photo::Photo& input, const cornsweet::LinearImage& lin, const cornsweet::Plane& D,
                        Channel c, const std::vector<Color3>* weights, int x0, int y0, int x1, int y1,
                        photo::Photo& out);

/// The largest CIELAB chroma in the sRGB gamut at lightness L and hue angle h
/// (radians), to 1e-3. O(log).
double max_chroma(double L, double h);

/// g c / (1 + (g - 1) c) for c in [0, 1], g > 0: the bounded gain.
inline double bounded_gain(double c, double g) { return g * c / (1 + (g - 1) * c); }

}  // namespace surf2d::strokes
