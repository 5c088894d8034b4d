#include "strokes/strokes.h"

#include <algorithm>
#include <chrono>

#include "cornsweet/fit.h"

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


namespace {

/// The pipeline with the edges of `set` (null: the automatic detector's,
/// and no barrier or texture strokes).
Result run(const photo::Photo& original, const StrokeSet* set, const Options& o) {
  Result res;
  cs::Result& r = res.r;
  const int W = original.width, H = original.height;
  photo::Photo input = original;
  if (o.channel == Channel::Grey) input = grey_photo(original, cs::linearize(original));
  if ((o.channel == Channel::Chroma || o.channel == Channel::Saturation) && input.color_channels() != 3)
    throw InputError(input.source + ": the photo is grey: it has no " + channel_name(o.channel) +
                     " to enhance; use --channel luminance (or grey)");
  if (set) {
    cs::StageClock laps(&r.times.cpu);
    r.image = cs::linearize(input);
    r.times.linearize = laps.lap(0);
    // edge strokes -> chains
    const EdgeField field = edge_field(r.image, edge_stroke_box(*set));
    EdgeStrokeResult es = edge_network(*set, field, o.edges);
    for (auto& w : es.warnings) r.warnings.push_back(std::move(w));
    r.network = std::move(es.network);
    res.chain_stroke = std::move(es.chain_stroke);
    res.skeletons = std::move(es.skeletons);
    r.edges = cs::rasterize_chains(r.network);
    r.times.edges = laps.lap(1);
    r.curves = cs::fit_network(r.network, o.cornsweet.fit, o.cornsweet.threads);
    r.times.fit = laps.lap(3);
    res.barrier = role_mask(*set, Role::Barrier);
  } else {
    // the detector, linking and fitting of chapter 7 (its pipeline with no height)
    cs::Options detect = o.cornsweet;
    detect.surface.lambda = 0;
    r = cs::enhance(input, detect);
    r.warnings.clear();
    res.barrier.assign(std::size_t(W) * H, 0);
  }
  cs::StageClock laps(&r.times.cpu);
  r.output = input;
  if (r.curves.curves.empty() || o.cornsweet.surface.lambda == 0) {
    r.depth.D = cs::Plane(W, H);
    r.depth.coverage = cs::Plane(W, H);
    r.depth.owner.assign(std::size_t(W) * H, -1);
    if (r.curves.curves.empty())
      r.warnings.push_back(set ? "no edge stroke found an edge: the output equals the input"
                               : "no edges to enhance: the output equals the input");
    return res;
  }
  cs::SurfaceOptions so = o.cornsweet.surface;
  cs::ApplyOptions ao = o.cornsweet.apply;
  if (o.channel == Channel::Chroma || o.channel == Channel::Saturation) {
    // the channel's bounded gain keeps its range; luminance headroom is not its limit
    so.avoid_clipping = false;
    ao.guard = false;
  }
  // textureness, with the texture strokes added before its scaling
  if (so.use_textureness) {
    const cs::TextureOptions& to = o.cornsweet.texture;
    r.texture = cs::textureness_raw(r.image.L, to, o.cornsweet.threads);
    const cs::TextureScale scale = cs::texture_scale(r.texture, to);
    static const std::vector<Stroke> kNone;
    for (const Stroke& s : set ? set->strokes : kNone)
      if (s.role == Role::Texture)
        for (std::int32_t p : s.pixels) {
          // from the end of the scale's range the stroke moves towards, so
          // that strength +-1 reaches the top / bottom exactly
          float& t = r.texture.v[static_cast<std::size_t>(p)];
          t = (s.strength > 0 ? std::max(t, scale.low) : std::min(t, scale.low + scale.span)) +
              static_cast<float>(s.strength) * scale.span;
        }
    cs::scale_textureness(r.texture, scale, to, o.cornsweet.threads);
  }
  r.times.textureness = laps.lap(4);
  const cs::Plane sign_plane = channel_plane(input, r.image, o.channel);
  const cs::Signs signs = cs::decide_signs(r.curves.curves, sign_plane, so);
  r.drawing = cs::make_drawing(r.curves.curves, signs, W, H, so);
  r.drawing.mask_segments = barrier_segments(res.barrier, W, H);
  r.times.signs = laps.lap(5);
  r.meshes = cs::control_meshes(r.drawing, so);
  for (const auto& w : r.meshes.warnings) r.warnings.push_back("control meshes: " + w);
  r.times.solution1 = laps.lap(6);
  const cs::Headroom room = cs::headroom(r.image, so.image_range);
  r.surfaces = cs::make_surfaces(r.meshes, r.texture, room, so);
  r.times.heights = laps.lap(7);
  const cs::SurfaceMesh mesh = cs::tessellate(r.surfaces);
  r.times.tessellate = laps.lap(8);
  r.depth = cs::render_depth(mesh, W, H, o.cornsweet.threads);
  r.times.render = laps.lap(9);
  const cs::SideMap sides = cs::side_map(r.curves.curves, r.network, W, H, o.cornsweet.threads);
  r.stats = cs::finish_depth(r.depth, sides, r.surfaces, r.edges, room, ao);
  // the barrier strokes' own pixels are walls: nothing changes on them
  for (std::size_t i = 0; i < res.barrier.size(); ++i)
    if (res.barrier[i] && r.depth.D.v[i] != 0) r.depth.D.v[i] = 0, ++res.barrier_zeroed;
  r.times.finish = laps.lap(10);
  std::vector<Color3> weights;
  if (o.channel == Channel::Rgb) {
    // the halo colour of the nearest edge's stroke
    weights.assign(std::size_t(W) * H, Color3{1, 1, 1});
    for (std::size_t i = 0; i < weights.size(); ++i) {
      const int c = sides.curve[i];
      if (c < 0 || c >= static_cast<int>(r.curves.curves.size())) continue;
      const int chain = r.curves.curves[static_cast<std::size_t>(c)].chain;
      if (chain < 0 || chain >= static_cast<int>(res.chain_stroke.size())) continue;
      const int s = res.chain_stroke[static_cast<std::size_t>(chain)];
      if (set && s >= 0 && s < static_cast<int>(set->strokes.size()))
        weights[i] = set->strokes[static_cast<std::size_t>(s)].color;
    }
  }
  r.output = apply_channel(input, r.image, r.depth.D, o.channel, o.channel == Channel::Rgb ? &weights : nullptr);
  r.times.output = laps.lap(11);
  return res;
}

}  // namespace

Result enhance(const photo::Photo& original, const StrokeSet& set, const Options& o) {
  if (set.width != original.width || set.height != original.height)
    throw InputError(set.source + ": the strokes are for a " + std::to_string(set.width) + " x " +
                     std::to_string(set.height) + " photo, " + original.source + " is " +
                     std::to_string(original.width) + " x " + std::to_string(original.height));
  return run(original, &set, o);
}

Result enhance_detected(const photo::Photo& input, const Options& o) { return run(input, nullptr, o); }

}  // namespace surf2d::strokes
