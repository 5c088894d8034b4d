#pragma once
// The body shared by the stroke-set harnesses (fuzz_stroke_svg,
// fuzz_stroke_picture): a stroke set that was read runs the whole pipeline
// of strokes/ (skeletons, snapping, junctions, fitting, barriers, texture,
// Solution 1, surfaces, D, the channel) on a small test photo, and what must
// hold for any strokes: no exception, an output of the input's layout with
// samples in [0, 1], and the samples unchanged on barrier pixels.
#include <cmath>
#include <exception>
#include <string>

#include "fuzz/cornsweet_target.h"
#include "fuzz/harness.h"
#include "strokes/strokes.h"

namespace surf2d::fuzz {

inline void check_stroke_set(const strokes::StrokeSet& set, int w, int h) {
  expect(set.width == w && set.height == h && !set.strokes.empty(), "an empty or mis-sized stroke set");
  for (const auto& s : set.strokes) {
    expect(!s.pixels.empty(), "a stroke without pixels");
    for (std::int32_t p : s.pixels) expect(p >= 0 && p < w * h, "a stroke pixel off the photo");
    expect(s.x0 >= 0 && s.y0 >= 0 && s.x1 <= w && s.y1 <= h && s.x0 < s.x1 && s.y0 < s.y1, "a bad stroke box");
    expect(s.strength >= -1 && s.strength <= 1, "a texture strength outside [-1, 1]");
  }
  for (const auto& m : set.warnings) check_message(m, "");
}

inline void run_strokes(const photo::Photo& p, const strokes::StrokeSet& set, unsigned char selector) {
  strokes::Options o;
  o.cornsweet.surface.lambda = 2;
  const strokes::Channel channels[] = {strokes::Channel::Luminance, strokes::Channel::Rgb, strokes::Channel::Chroma,
                                       strokes::Channel::Saturation, strokes::Channel::Grey};
  o.channel = channels[selector % 5];
  strokes::Result r;
  try {
    r = strokes::enhance(p, set, o);
  } catch (const std::exception& e) {
    finding(std::string("strokes::enhance threw on a stroke set that was read: ") + e.what());
  }
  const photo::Photo& q = r.r.output;
  const int channels_out = o.channel == strokes::Channel::Grey ? (p.has_alpha() ? 2 : 1) : p.channels;
  expect(q.width == p.width && q.height == p.height && q.channels == channels_out, "the output's layout is wrong");
  for (float v : q.samples) expect(std::isfinite(v) && v >= 0 && v <= 1, "an output sample outside [0, 1]");
  if (o.channel != strokes::Channel::Grey)
    for (std::size_t i = 0; i < r.barrier.size(); ++i)
      if (r.barrier[i])
        for (int c = 0; c < p.channels; ++c)
          expect(q.samples[i * p.channels + c] == p.samples[i * p.channels + c], "a barrier pixel changed");
  for (const std::string& w : r.r.warnings) check_message(w, "");
}

}  // namespace surf2d::fuzz
