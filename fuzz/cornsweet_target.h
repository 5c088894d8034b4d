#pragma once
// The body shared by the Cornsweet harnesses (fuzz_edge_image, fuzz_svg_edges):
// the whole pipeline of cornsweet/ (linking, fitting, Solution 1 meshes,
// NURBS surfaces, D, the application) run on a small photo with edges from
// the fuzzed file, and what must hold for any edges: no exception (the edges
// were read; everything after them is the pipeline's job), an output of the
// input's layout with samples in [0, 1] and the alpha channel untouched.
#include <cmath>
#include <exception>
#include <string>

#include "cornsweet/cornsweet.h"
#include "fuzz/harness.h"
#include "photo/photo.h"

namespace surf2d::fuzz {

/// An RGB test photo: a bright disc on a dark-to-mid ramp (edges the
/// fuzzed ones may or may not follow).
inline photo::Photo cornsweet_test_photo(int w, int h) {
  photo::Photo p = photo::make_photo(w, h, 3, 8);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double dx = x - 0.5 * w, dy = y - 0.5 * h;
      const bool disc = dx * dx + dy * dy < 0.1 * w * h;
      float* px = p.pixel(x, y);
      for (int c = 0; c < 3; ++c) px[c] = static_cast<float>(disc ? 0.85 - 0.1 * c : 0.1 + 0.4 * x / w);
    }
  return p;
}

inline void run_cornsweet(const photo::Photo& p, const cornsweet::UserEdges& edges) {
  cornsweet::Options o;
  o.surface.lambda = 2;
  o.edges.min_length = 6;  // small test images: keep short chains, so that fitting and Solution 1 run
  cornsweet::Result r;
  try {
    r = cornsweet::enhance(p, o, edges);
  } catch (const std::exception& e) {
    finding(std::string("cornsweet::enhance threw on readable edges: ") + e.what());
  }
  const photo::Photo& q = r.output;
  expect(q.width == p.width && q.height == p.height && q.channels == p.channels && q.bit_depth == p.bit_depth,
         "the output's layout differs from the input's");
  expect(q.samples.size() == p.samples.size(), "the output has the wrong number of samples");
  bool in_range = true, alpha_kept = true;
  for (std::size_t i = 0; i < q.samples.size(); ++i) {
    in_range = in_range && std::isfinite(q.samples[i]) && q.samples[i] >= 0 && q.samples[i] <= 1;
    if (p.has_alpha() && i % p.channels == std::size_t(p.channels - 1))
      alpha_kept = alpha_kept && q.samples[i] == p.samples[i];
  }
  expect(in_range, "an output sample outside [0, 1]");
  expect(alpha_kept, "the alpha channel changed");
  for (const std::string& w : r.warnings) check_message(w, "");
}

}  // namespace surf2d::fuzz
