#include "strokes/incremental.h"

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>

#include "cornsweet/fit.h"

namespace surf2d::strokes {

namespace cs = cornsweet;

namespace detail {

Stages stage_options(const Options& o) {
  Stages st;
  st.so = o.cornsweet.surface;
  st.ao = o.cornsweet.apply;
  if (o.channel == Channel::Chroma || o.channel == Channel::Saturation) {
    // the channel's bounded gain keeps its range; luminance headroom is not its limit
    st.so.avoid_clipping = false;
    st.ao.guard = false;
  }
  return st;
}

void mesh_stage(Result& res, const cs::Plane& sign_plane, const Stages& st, int W, int H) {
  cs::Result& r = res.r;
  cs::StageClock laps(&r.times.cpu);
  const cs::Signs signs = cs::decide_signs(r.curves.curves, sign_plane, st.so);
  r.drawing = cs::make_drawing(r.curves.curves, signs, W, H, st.so);
  r.drawing.mask_segments = barrier_segments(res.barrier, W, H);
  r.times.signs = laps.lap(5);
  r.meshes = cs::control_meshes(r.drawing, st.so);
  r.times.solution1 = laps.lap(6);
}

void surface_stage(Result& res, const photo::Photo& input, const cs::Headroom& room, const cs::SideMap& sides,
                   const Stages& st, const StrokeSet* set, const Options& o, PipelineUpdate* update) {
  cs::Result& r = res.r;
  const int W = input.width, H = input.height;
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point a) { return std::chrono::duration<double, std::milli>(Clock::now() - a).count(); };
  cs::StageClock laps(&r.times.cpu);
  auto t = Clock::now();
  r.surfaces = cs::make_surfaces(r.meshes, r.texture, room, st.so);
  r.times.heights = laps.lap(7);
  const cs::SurfaceMesh mesh = cs::tessellate(r.surfaces);
  r.times.tessellate = laps.lap(8);
  if (update) update->surfaces_ms = ms(t), t = Clock::now();
  r.depth = cs::render_depth(mesh, W, H, o.cornsweet.threads);
  r.times.render = laps.lap(9);
  if (update) update->render_ms = ms(t), t = Clock::now();
  r.stats = cs::finish_depth(r.depth, sides, r.surfaces, r.edges, room, st.ao);
  // the barrier strokes' own pixels are walls: nothing changes on them
  res.barrier_zeroed = 0;
  for (std::size_t i = 0; i < res.barrier.size(); ++i)
    if (res.barrier[i] && r.depth.D.v[i] != 0) r.depth.D.v[i] = 0, ++res.barrier_zeroed;
  r.times.finish = laps.lap(10);
  if (update) update->finish_ms = ms(t), t = Clock::now();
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
  if (update) update->output_ms = ms(t);
}

void empty_depth(cs::Result& r, int W, int H) {
  r.depth.D = cs::Plane(W, H);
  r.depth.coverage = cs::Plane(W, H);
  r.depth.owner.assign(std::size_t(W) * H, -1);
  r.surfaces.clear();
  r.stats = {};
}

}  // namespace detail

struct Pipeline::Snap {
  Role role = Role::Edge;
  std::vector<std::int32_t> pixels;
  SnappedStroke snapped;
  bool used = false;
};

struct Pipeline::Keys {
  bool valid = false;
  // chains: the snapped entries of the edge strokes, by stroke number
  std::vector<std::pair<std::size_t, const SnappedStroke*>> chains;
  // texture strokes: pixels and strength, in order
  std::vector<std::vector<std::int32_t>> texture_pixels;
  std::vector<double> texture_strength;
  std::vector<std::vector<std::int32_t>> barrier_pixels;
  cs::SurfaceOptions so;
  cs::ApplyOptions ao;
  std::vector<Color3> colors;  // edge strokes' halo colours (rgb channel)
  bool have_meshes = false;
  bool texture_valid = false;  // r.texture is that of texture_pixels / texture_strength
  Warnings edge_warnings;
  cs::SideMap sides;
};

Pipeline::Pipeline(const photo::Photo& input, const Options& options, const Box2& field_box)
    : original_(input), options_(options), field_box_(field_box), keys_(std::make_unique<Keys>()) {
  photo_stages();
}

Pipeline::~Pipeline() = default;

void Pipeline::photo_stages() {
  const Options& o = options_;
  input_ = original_;
  if (o.channel == Channel::Grey) input_ = grey_photo(original_, cs::linearize(original_));
  if ((o.channel == Channel::Chroma || o.channel == Channel::Saturation) && input_.color_channels() != 3)
    throw InputError(input_.source + ": the photo is grey: it has no " + channel_name(o.channel) +
                     " to enhance; use --channel luminance (or grey)");
  result_ = Result{};
  cs::Result& r = result_.r;
  cs::StageClock laps(&r.times.cpu);
  r.image = cs::linearize(input_);
  r.times.linearize = laps.lap(0);
  field_ = edge_field(r.image, field_box_);
  r.times.edges = laps.lap(1);
  raw_texture_ = cs::textureness_raw(r.image.L, o.cornsweet.texture, o.cornsweet.threads);
  texture_scale_ = cs::texture_scale(raw_texture_, o.cornsweet.texture);
  r.times.textureness = laps.lap(4);
  room_ = cs::headroom(r.image, o.cornsweet.surface.image_range);
  sign_plane_ = channel_plane(input_, r.image, o.channel);
  r.times.signs = laps.lap(5);
  snaps_.clear();
  *keys_ = Keys{};
}

void Pipeline::set_options(const Options& o) {
  if ((o.channel == Channel::Chroma || o.channel == Channel::Saturation) && original_.color_channels() != 3)
    throw InputError(original_.source + ": the photo is grey: it has no " + channel_name(o.channel) +
                     " to enhance; use --channel luminance (or grey)");
  const Options old = options_;
  options_ = o;
  const cs::TextureOptions &a = old.cornsweet.texture, &b = o.cornsweet.texture;
  const bool texture_changed = a.sigma_s != b.sigma_s || a.sigma_r != b.sigma_r || a.low != b.low ||
                               a.high != b.high || a.quantile_low != b.quantile_low ||
                               a.quantile_high != b.quantile_high;
  if (old.channel != o.channel || texture_changed ||
      old.cornsweet.surface.image_range != o.cornsweet.surface.image_range) {
    photo_stages();
    return;
  }
  const EdgeStrokeOptions &e = old.edges, &f = o.edges;
  if (e.iterations != f.iterations || e.min_contrast != f.min_contrast || e.contrast_reach != f.contrast_reach ||
      e.smoothness != f.smoothness)
    snaps_.clear(), keys_->valid = false;
  const cs::FitOptions &g = old.cornsweet.fit, &h = o.cornsweet.fit;
  if (e.junction_distance != f.junction_distance || g.curvature != h.curvature || g.displacement != h.displacement ||
      g.min_spacing != h.min_spacing || g.max_spacing != h.max_spacing || g.corner_tolerance != h.corner_tolerance ||
      g.smoothing != h.smoothing || g.adjust_iterations != h.adjust_iterations)
    keys_->valid = false;
}

const SnappedStroke& Pipeline::snapped(const Stroke& s, bool* fresh) {
  for (Snap& e : snaps_)
    if (e.role == s.role && e.pixels == s.pixels) {
      e.used = true;
      *fresh = false;
      return e.snapped;
    }
  Snap e;
  e.role = s.role;
  e.pixels = s.pixels;
  e.snapped = snap_edge_stroke(s, input_.width, input_.height, field_, options_.edges);
  e.used = true;
  snaps_.push_back(std::move(e));
  *fresh = true;
  return snaps_.back().snapped;
}

const Result& Pipeline::run(const StrokeSet& set) {
  try {
    return run_stages(set);
  } catch (...) {
    // a stage failed half-way: nothing kept past the snapping can be trusted
    *keys_ = Keys{};
    throw;
  }
}

const Result& Pipeline::run_stages(const StrokeSet& set) {
  const int W = input_.width, H = input_.height;
  if (set.width != W || set.height != H)
    throw InputError(set.source + ": the strokes are for a " + std::to_string(set.width) + " x " +
                     std::to_string(set.height) + " photo, " + original_.source + " is " +
                     std::to_string(original_.width) + " x " + std::to_string(original_.height));
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point a) { return std::chrono::duration<double, std::milli>(Clock::now() - a).count(); };
  const auto t_start = Clock::now();
  update_ = {};
  Result& res = result_;
  cs::Result& r = res.r;
  Keys& k = *keys_;
  const Options& o = options_;
  const detail::Stages st = detail::stage_options(o);

  // per edge stroke: the kept snapping or a new one
  auto t = Clock::now();
  for (Snap& e : snaps_) e.used = false;
  std::vector<const SnappedStroke*> chains(set.strokes.size(), nullptr);
  // the key of the chains: the edge strokes' numbers and snapped entries
  // (other strokes before or between them only shift the numbers)
  std::vector<std::pair<std::size_t, const SnappedStroke*>> chain_key;
  for (std::size_t i = 0; i < set.strokes.size(); ++i) {
    if (set.strokes[i].role != Role::Edge) continue;
    bool fresh = false;
    chains[i] = &snapped(set.strokes[i], &fresh);
    chain_key.push_back({i, chains[i]});
    (fresh ? update_.strokes_snapped : update_.strokes_kept) += 1;
  }
  snaps_.remove_if([](const Snap& e) { return !e.used; });
  update_.snap_ms = ms(t);

  // the network, the curves, the edge mask, the side map
  t = Clock::now();
  bool chains_changed = !k.valid || chain_key != k.chains;
  if (chains_changed) {
    cs::StageClock laps(&r.times.cpu);
    EdgeStrokeResult es = join_edge_strokes(set, chains, o.edges);
    k.edge_warnings = std::move(es.warnings);
    r.network = std::move(es.network);
    res.chain_stroke = std::move(es.chain_stroke);
    res.skeletons = std::move(es.skeletons);
    r.edges = cs::rasterize_chains(r.network);
    r.times.edges = laps.lap(1);
    r.curves = cs::fit_network(r.network, o.cornsweet.fit, o.cornsweet.threads);
    r.times.fit = laps.lap(3);
    k.sides = {};  // computed when the surfaces are applied
    k.chains = std::move(chain_key);
    update_.chains = true;
  }
  // one entry per stroke (strokes of other roles appended since keep the edges' numbers)
  res.skeletons.resize(set.strokes.size());
  update_.chains_ms = ms(t);

  // barrier strokes
  std::vector<std::vector<std::int32_t>> barrier_pixels;
  for (const Stroke& s : set.strokes)
    if (s.role == Role::Barrier) barrier_pixels.push_back(s.pixels);
  const bool barrier_changed = !k.valid || barrier_pixels != k.barrier_pixels;
  if (barrier_changed) {
    res.barrier = role_mask(set, Role::Barrier);
    k.barrier_pixels = std::move(barrier_pixels);
  }

  // texture strokes
  std::vector<std::vector<std::int32_t>> texture_pixels;
  std::vector<double> texture_strength;
  for (const Stroke& s : set.strokes)
    if (s.role == Role::Texture) texture_pixels.push_back(s.pixels), texture_strength.push_back(s.strength);
  const bool texture_changed = !k.valid || texture_pixels != k.texture_pixels ||
                               texture_strength != k.texture_strength ||
                               !k.texture_valid || k.so.use_textureness != st.so.use_textureness;

  std::vector<Color3> colors;
  for (const Stroke& s : set.strokes) colors.push_back(s.color);
  const cs::SurfaceOptions& a = k.so;
  const cs::SurfaceOptions& b = st.so;
  const bool mesh_options_changed = a.extent != b.extent || a.threshold_extent != b.threshold_extent ||
                                    a.weight != b.weight || a.sign_band != b.sign_band;
  const bool surface_options_changed = mesh_options_changed || a.lambda != b.lambda ||
                                       a.threshold_height != b.threshold_height ||
                                       a.neighbourhood != b.neighbourhood || a.avoid_clipping != b.avoid_clipping ||
                                       a.use_textureness != b.use_textureness;
  const cs::ApplyOptions &p = k.ao, &q = st.ao;
  const bool apply_changed = p.zero_wrong_side != q.zero_wrong_side || p.fill != q.fill ||
                             p.fill_radius != q.fill_radius || p.antialias != q.antialias ||
                             p.aa_sigma != q.aa_sigma || p.guard != q.guard;
  const bool colors_changed = o.channel == Channel::Rgb && colors != k.colors;
  const bool anything = !k.valid || chains_changed || barrier_changed || texture_changed ||
                        surface_options_changed || apply_changed || colors_changed;
  k.valid = true;
  k.colors = std::move(colors);
  k.ao = st.ao;
  update_.changed = anything;
  if (!anything) {
    update_.total_ms = ms(t_start);
    return res;
  }

  r.warnings = k.edge_warnings;
  r.output = input_;
  const bool no_curves = r.curves.curves.empty();
  if (no_curves || o.cornsweet.surface.lambda == 0) {
    detail::empty_depth(r, W, H);
    k.have_meshes = false;
    k.so = st.so;
    if (no_curves) r.warnings.push_back("no edge stroke found an edge: the output equals the input");
    update_.total_ms = ms(t_start);
    return res;
  }

  // textureness, with the texture strokes added before its scaling
  t = Clock::now();
  if (texture_changed) {
    cs::StageClock laps(&r.times.cpu);
    if (st.so.use_textureness) {
      const cs::TextureOptions& to = o.cornsweet.texture;
      r.texture = raw_texture_;
      const cs::TextureScale& scale = texture_scale_;
      for (const Stroke& s : set.strokes)
        if (s.role == Role::Texture)
          for (std::int32_t px : s.pixels) {
            // from the end of the scale's range the stroke moves towards, so
            // that strength +-1 reaches the top / bottom exactly
            float& v = r.texture.v[static_cast<std::size_t>(px)];
            v = (s.strength > 0 ? std::max(v, scale.low) : std::min(v, scale.low + scale.span)) +
                static_cast<float>(s.strength) * scale.span;
          }
      cs::scale_textureness(r.texture, scale, to, o.cornsweet.threads);
    } else {
      r.texture = cs::Plane();
    }
    k.texture_pixels = std::move(texture_pixels);
    k.texture_strength = std::move(texture_strength);
    k.texture_valid = true;
    r.times.textureness = laps.lap(4);
    update_.texture = true;
  }
  update_.texture_ms = ms(t);

  // signs, drawing, Solution 1
  t = Clock::now();
  if (!k.have_meshes || chains_changed || barrier_changed || mesh_options_changed) {
    detail::mesh_stage(res, sign_plane_, st, W, H);
    k.have_meshes = true;
    update_.meshes = true;
  }
  for (const auto& w : r.meshes.warnings) r.warnings.push_back("control meshes: " + w);
  update_.meshes_ms = ms(t);
  k.so = st.so;

  t = Clock::now();
  if (k.sides.curve.empty()) k.sides = cs::side_map(r.curves.curves, r.network, W, H, o.cornsweet.threads);
  update_.sides_ms = ms(t);
  detail::surface_stage(res, input_, room_, k.sides, st, &set, o, &update_);
  update_.total_ms = ms(t_start);
  return res;
}

}  // namespace surf2d::strokes
