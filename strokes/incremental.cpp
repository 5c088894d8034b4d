// strokes::Pipeline (incremental.h): the stroke set's snapped strokes and
// the stages' inputs cached between runs, and which stages a change reaches.
// The stages themselves, and the local per-pixel update of the surface stage,
// are in incremental_stages.cpp.
#include "strokes/incremental.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>

#include "core/geometry.h"
#include "core/parallel.h"

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "cornsweet/fit.h"
#include "strokes/detail/local_state.h"

namespace surf2d::strokes {

namespace cs = cornsweet;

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
  cs::SideMap old_sides;     // the side map before the chains changed (to find where it changed)
  detail::LocalState local;  // the per-pixel stages' state for local updates
  cs::PixelRect changed;     // where the side map, edge image, barriers changed since the last per-pixel run
};

namespace {

// A stage run alongside on the pipeline's threads; never left running (the
// destructor waits, when a stage before the wait threw).
struct SidesTask {
  tbb::task_group group;
  bool running = false;
  void wait() {
    if (!running) return;
    running = false;
    group.wait();  // (rethrows what the task threw)
  }
  ~SidesTask() {
    if (running) try { group.wait(); } catch (...) {}
  }
};

// The box of the pixels where a and b differ (all of them when the sizes differ).
template <class T>
cs::PixelRect differing(const std::vector<T>& a, const std::vector<T>& b, int W, int H) {
  if (a.size() != b.size() || a.size() != std::size_t(W) * H) return {0, 0, W, H};
  cs::PixelRect r{W, H, 0, 0};
  for (int y = 0; y < H; ++y) {
    const T* p = a.data() + std::size_t(y) * W;
    const T* q = b.data() + std::size_t(y) * W;
    if (std::memcmp(p, q, sizeof(T) * W) == 0) continue;
    int x0 = 0, x1 = W - 1;
    while (std::memcmp(p + x0, q + x0, sizeof(T)) == 0) ++x0;
    while (std::memcmp(p + x1, q + x1, sizeof(T)) == 0) --x1;
    r.x0 = std::min(r.x0, x0), r.x1 = std::max(r.x1, x1 + 1), r.y0 = std::min(r.y0, y), r.y1 = std::max(r.y1, y + 1);
  }
  return r.empty() ? cs::PixelRect{} : r;
}

}  // namespace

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
  // the kept curves' chains, to renumber them (an earlier stroke gone or split)
  std::vector<cs::Chain> old_chains;
  if (chains_changed)
    for (const auto& fc : r.curves.curves)
      old_chains.push_back(fc.chain >= 0 && fc.chain < static_cast<int>(r.network.chains.size())
                               ? r.network.chains[static_cast<std::size_t>(fc.chain)]
                               : cs::Chain{});
  if (chains_changed) {
    cs::StageClock laps(&r.times.cpu);
    EdgeStrokeResult es = join_edge_strokes(set, chains, o.edges);
    k.edge_warnings = std::move(es.warnings);
    r.network = std::move(es.network);
    res.chain_stroke = std::move(es.chain_stroke);
    res.skeletons = std::move(es.skeletons);
    cs::Mask old_edges = std::move(r.edges);
    r.edges = cs::rasterize_chains(r.network);
    if (k.local.valid) k.changed = k.changed.joined(differing(old_edges.v, r.edges.v, W, H));
    r.times.edges = laps.lap(1);
    r.curves = cs::fit_network(r.network, o.cornsweet.fit, o.cornsweet.threads);
    r.times.fit = laps.lap(3);
    if (!k.sides.curve.empty()) k.old_sides = std::move(k.sides);
    k.sides = {};  // computed when the surfaces are applied
    k.chains = std::move(chain_key);
    update_.chains = true;
    // old curve -> the new curve with the same chain (the side map and the
    // surfaces read a curve through its chain's points)
    k.local.curve_map.assign(old_chains.size(), -1);
    std::vector<std::uint8_t> used(r.curves.curves.size(), 0);
    for (std::size_t a = 0; a < old_chains.size(); ++a)
      for (std::size_t b = 0; b < r.curves.curves.size(); ++b) {
        const int ch = r.curves.curves[b].chain;
        if (used[b] || ch < 0 || ch >= static_cast<int>(r.network.chains.size())) continue;
        const cs::Chain& x = r.network.chains[static_cast<std::size_t>(ch)];
        if (x.closed == old_chains[a].closed && x.points.size() == old_chains[a].points.size() &&
            std::equal(x.points.begin(), x.points.end(), old_chains[a].points.begin(),
                       [](Vec2 p, Vec2 q) { return p.x == q.x && p.y == q.y; })) {
          k.local.curve_map[a] = static_cast<int>(b), used[b] = 1;
          break;
        }
      }
  } else {
    k.local.curve_map.resize(r.curves.curves.size());
    for (std::size_t c = 0; c < r.curves.curves.size(); ++c) k.local.curve_map[c] = static_cast<int>(c);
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
    std::vector<std::uint8_t> old_barrier = std::move(res.barrier);
    res.barrier = role_mask(set, Role::Barrier);
    if (k.local.valid) k.changed = k.changed.joined(differing(old_barrier, res.barrier, W, H));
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
                                    a.weight != b.weight || a.sign_band != b.sign_band ||
                                    a.border_margin != b.border_margin;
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
  // the finish or the halo colours changed: every pixel may change
  if (apply_changed || colors_changed) k.local.valid = false;
  k.valid = true;
  k.colors = std::move(colors);
  k.ao = st.ao;
  update_.changed = anything;
  if (!anything) {
    update_.total_ms = ms(t_start);
    return res;
  }

  r.warnings = k.edge_warnings;
  const bool no_curves = r.curves.curves.empty();
  if (no_curves || o.cornsweet.surface.lambda == 0) {
    r.output = input_;
    k.local.valid = false;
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

  // The side map (a labelled EDT of every curve over the whole photo) reads
  // only the curves and chains: it runs alongside Solution 1, the surfaces
  // and D, and the finish waits for it (surface_stage's sides_ready). With
  // one thread, in turn.
  const bool local_valid = k.local.valid;  // (surface_stage may clear it meanwhile)
  SidesTask sides_task;
  auto side_stage = [&] {
    const auto t0 = Clock::now();
    k.sides = cs::side_map(r.curves.curves, r.network, W, H, o.cornsweet.threads);
    if (local_valid) {
      // the old side map in this run's curve numbers
      cs::SideMap& a = k.old_sides;
      const std::vector<int>& map = k.local.curve_map;
      for (int& c : a.curve)  // (a curve that is gone: -2, which no pixel has now)
        if (c >= 0) c = c < static_cast<int>(map.size()) && map[static_cast<std::size_t>(c)] >= 0 ? map[static_cast<std::size_t>(c)] : -2;
      k.changed = k.changed.joined(differing(a.curve, k.sides.curve, W, H))
                      .joined(differing(a.side, k.sides.side, W, H))
                      .joined(differing(a.distance.v, k.sides.distance.v, W, H));
    }
    k.old_sides = {};
    update_.sides_ms = ms(t0);
  };
  if (k.sides.curve.empty()) {
    const int threads = o.cornsweet.threads == 0 ? tbb::this_task_arena::max_concurrency()
                                                 : capped_threads(o.cornsweet.threads);
    if (threads > 1) {
      sides_task.group.run(side_stage);
      sides_task.running = true;
      update_.sides_alongside = true;
    } else {
      side_stage();
    }
  }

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

  detail::surface_stage(res, input_, room_, k.sides, st, &set, o, &update_, &k.local, k.changed,
                        [&] { sides_task.wait(); });
  sides_task.wait();
  k.changed = {};
  update_.total_ms = ms(t_start);
  return res;
}

}  // namespace surf2d::strokes
