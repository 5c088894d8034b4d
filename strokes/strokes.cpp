#include "strokes/strokes.h"

#include <algorithm>
#include <chrono>

#include "cornsweet/fit.h"
#include "strokes/incremental.h"

namespace surf2d::strokes {

namespace cs = cornsweet;

std::vector<std::pair<Vec2, Vec2>> barrier_segments(const std::vector<std::uint8_t>& m, int W, int H) {
  std::vector<std::pair<Vec2, Vec2>> segs;
  auto on = [&](int x, int y) { return x >= 0 && y >= 0 && x < W && y < H && m[std::size_t(y) * W + x] != 0; };
  // horizontal pixel edges at y = row between rows row - 1 and row
  for (int row = 1; row < H; ++row) {
    int start = -1;
    for (int x = 0; x <= W; ++x) {
      const bool edge = x < W && on(x, row - 1) != on(x, row);
      if (edge && start < 0) start = x;
      if (!edge && start >= 0) {
        segs.push_back({{double(start), double(row)}, {double(x), double(row)}});
        start = -1;
      }
    }
  }
  for (int col = 1; col < W; ++col) {
    int start = -1;
    for (int y = 0; y <= H; ++y) {
      const bool edge = y < H && on(col - 1, y) != on(col, y);
      if (edge && start < 0) start = y;
      if (!edge && start >= 0) {
        segs.push_back({{double(col), double(start)}, {double(col), double(y)}});
        start = -1;
      }
    }
  }
  return segs;
}


Result enhance(const photo::Photo& original, const StrokeSet& set, const Options& o) {
  if (set.width != original.width || set.height != original.height)
    throw InputError(set.source + ": the strokes are for a " + std::to_string(set.width) + " x " +
                     std::to_string(set.height) + " photo, " + original.source + " is " +
                     std::to_string(original.width) + " x " + std::to_string(original.height));
  // the pipeline of the viewer (incremental.h), run once; the edge field only
  // where the edge strokes are
  Pipeline pipeline(original, o, edge_stroke_box(set));
  pipeline.run(set);
  return pipeline.take();
}

Result enhance_detected(const photo::Photo& original, const Options& o) {
  Result res;
  cs::Result& r = res.r;
  const int W = original.width, H = original.height;
  photo::Photo input = original;
  if (o.channel == Channel::Grey) input = grey_photo(original, cs::linearize(original));
  if ((o.channel == Channel::Chroma || o.channel == Channel::Saturation) && input.color_channels() != 3)
    throw InputError(input.source + ": the photo is grey: it has no " + channel_name(o.channel) +
                     " to enhance; use --channel luminance (or grey)");
  // the detector, linking and fitting of chapter 7 (its pipeline with no height)
  cs::Options detect = o.cornsweet;
  detect.surface.lambda = 0;
  r = cs::enhance(input, detect);
  r.warnings.clear();
  res.barrier.assign(std::size_t(W) * H, 0);
  r.output = input;
  if (r.curves.curves.empty() || o.cornsweet.surface.lambda == 0) {
    detail::empty_depth(r, W, H);
    if (r.curves.curves.empty()) r.warnings.push_back("no edges to enhance: the output equals the input");
    return res;
  }
  const detail::Stages st = detail::stage_options(o);
  {
    cs::StageClock laps(&r.times.cpu);
    if (st.so.use_textureness) r.texture = cs::textureness(r.image.L, o.cornsweet.texture, o.cornsweet.threads);
    r.times.textureness = laps.lap(4);
  }
  detail::mesh_stage(res, channel_plane(input, r.image, o.channel), st, W, H);
  for (const auto& w : r.meshes.warnings) r.warnings.push_back("control meshes: " + w);
  const cs::Headroom room = cs::headroom(r.image, st.so.image_range);
  const cs::SideMap sides = cs::side_map(r.curves.curves, r.network, W, H, o.cornsweet.threads);
  detail::surface_stage(res, input, room, sides, st, nullptr, o);
  return res;
}

}  // namespace surf2d::strokes
