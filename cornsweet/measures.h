#pragma once
// What a run did to the image (for every method): clipping, contrast across
// the edges, halo beyond the profiles' reach; and scan-line plots of input
// and output luminance like the dissertation's Figs 7.9, 7.10 and 7.14.
#include <string>
#include <vector>

#include "cornsweet/apply.h"
#include "cornsweet/colour.h"
#include "cornsweet/fit.h"
#include "photo/photo.h"

namespace surf2d::cornsweet {

struct Measures {
  /// Pixels the method clipped: a colour channel at code 0 or the top code in
  /// the output that was not at that end in the input.
  long long clipped_pixels = 0;
  double clipped = 0;        ///< ... as a fraction of all pixels
  double input_at_ends = 0;  ///< fraction of input pixels with a channel at code 0 or the top code
  /// Contrast across the edges: over every control point of every curve,
  /// sum |L_out(+d) - L_out(-d)| / sum |L_in(+d) - L_in(-d)| at d pixels
  /// along the normal (L = log10(1 + Y)). 1: unchanged.
  double contrast_gain = 1;
  /// Mean |L_out - L_in| over the pixels farther than `reach` from every edge
  /// (where a profile of that extent has ended), and the share of such pixels.
  double halo = 0, halo_region = 0;
  double mean_change = 0;  ///< mean |L_out - L_in| over all pixels
};

/// `sides` gives each pixel's distance to the nearest edge (side_map()).
Measures measure(const photo::Photo& input, const LinearImage& in, const photo::Photo& output,
                 const std::vector<FittedCurve>& curves, const SideMap& sides, double reach, double d = 3);

/// The luminance Y (0..100) along row `index` (or column, `row` false).
std::vector<double> scanline(const Plane& Y, bool row, int index);

struct PlotSeries {
  std::string name, colour;
  std::vector<double> values;
};
/// An SVG line plot (Y 0..100 against the pixel position), one polyline per
/// series, with axes, ticks and a legend.
std::string scanline_svg(const std::vector<PlotSeries>& series, const std::string& title, const std::string& axis);

}  // namespace surf2d::cornsweet
