#include "strokes/strokes.h"

#include <algorithm>
#include <chrono>

#include "core/errors.h"
#include "cornsweet/fit.h"
#include "strokes/incremental.h"

namespace surf2d::strokes {

namespace cs = cornsweet;

std::vector<std::pair<Vec2, Vec2>> barrier_segments(const std::vector<std::uint8_t>& m, int W, int H) {
  std::vector<std::pair<Vec2, Vec2>> segs;
  if (m.empty() || W < 1 || H < 1) return segs;
  if (m.size() != std::size_t(W) * H) throw ArgumentError("strokes: barrier_segments: the mask is not of the photo's size");
  // no barrier pixel (the usual case): no segment, without the scans
  if (std::find_if(m.begin(), m.begin() + std::size_t(W) * H, [](std::uint8_t v) { return v != 0; }) ==
      m.begin() + std::size_t(W) * H)
    return segs;
  auto on = [&](int x, int y) { return m[std::size_t(y) * W + x] != 0; };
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
  // vertical pixel edges at x = col between columns col - 1 and col: the runs
  // down each column, found row by row (in memory order), then listed column
  // by column from the top
  struct Run {
    int col, y0, y1;
  };
  std::vector<Run> runs;
  std::vector<int> open(std::size_t(W), -1);  // per column: the row its run started on (-1: none)
  for (int y = 0; y <= H; ++y)
    for (int col = 1; col < W; ++col) {
      const bool edge = y < H && on(col - 1, y) != on(col, y);
      int& start = open[std::size_t(col)];
      if (edge && start < 0) start = y;
      if (!edge && start >= 0) {
        runs.push_back({col, start, y});
        start = -1;
      }
    }
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.col != b.col ? a.col < b.col : a.y0 < b.y0; });
  for (const Run& r : runs) segs.push_back({{double(r.col), double(r.y0)}, {double(r.col), double(r.y1)}});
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
