#include "strokes/incremental.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>

#include "core/geometry.h"
#include "core/parallel.h"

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

struct LocalState {
  bool valid = false;
  cs::DepthImage raw;                          // D, owner, coverage as rendered (before the finish)
  cs::SurfaceMesh mesh;                        // the tessellation rendered
  std::vector<cs::CornsweetSurface> surfaces;  // its surfaces
  std::vector<std::uint8_t> flags;             // per pixel: finish_depth_rect's bits, 8 barrier wall
  long long positive = 0, negative = 0;        // the faces' triangle orientations
  /// The kept surfaces' curve numbers -> this run's (-1: the curve is gone):
  /// curves keep their chain when an earlier stroke goes (Pipeline::run_stages).
  std::vector<int> curve_map;
};

namespace {

// The halo colour of the nearest edge's stroke per pixel (--channel rgb).
std::vector<Color3> halo_weights(const Result& res, const cs::SideMap& sides, const StrokeSet* set, int W, int H) {
  const cs::Result& r = res.r;
  std::vector<Color3> weights(std::size_t(W) * H, Color3{1, 1, 1});
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const int c = sides.curve[i];
    if (c < 0 || c >= static_cast<int>(r.curves.curves.size())) continue;
    const int chain = r.curves.curves[static_cast<std::size_t>(c)].chain;
    if (chain < 0 || chain >= static_cast<int>(res.chain_stroke.size())) continue;
    const int s = res.chain_stroke[static_cast<std::size_t>(chain)];
    if (set && s >= 0 && s < static_cast<int>(set->strokes.size()))
      weights[i] = set->strokes[static_cast<std::size_t>(s)].color;
  }
  return weights;
}

// The barrier strokes' own pixels are walls: nothing changes on them. On
// `rect`; sets flag bit 8 where it zeroed D.
void barrier_walls(Result& res, const cs::PixelRect& rect, int W, std::vector<std::uint8_t>& flags) {
  if (res.barrier.empty()) return;
  for (int y = rect.y0; y < rect.y1; ++y)
    for (int x = rect.x0; x < rect.x1; ++x) {
      const std::size_t i = std::size_t(y) * W + x;
      if (res.barrier[i] && res.r.depth.D.v[i] != 0) res.r.depth.D.v[i] = 0, flags[i] |= 8;
    }
}

std::uint64_t bits(double d) {
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return h * 0xff51afd7ed558ccdULL;
}
// A hash of what same_face() compares.
std::uint64_t face_key(const cs::SurfaceMesh& m, int f) {
  std::uint64_t h = m.face_outline[static_cast<std::size_t>(f)];
  for (int k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k) {
    const int v = m.face_vertices[k];
    h = mix(h, bits(m.positions[v].x));
    h = mix(h, bits(m.positions[v].y));
    h = mix(h, bits(m.values[2 * std::size_t(v)]));
  }
  return h;
}
// Faces with the same corners' positions and D and the same outline bits
// (all that their pixels depend on).
bool same_face(const cs::SurfaceMesh& a, int fa, const cs::SurfaceMesh& b, int fb) {
  const int n = a.face_offsets[fa + 1] - a.face_offsets[fa];
  if (n != b.face_offsets[fb + 1] - b.face_offsets[fb] || a.face_outline[fa] != b.face_outline[fb]) return false;
  for (int k = 0; k < n; ++k) {
    const int u = a.face_vertices[a.face_offsets[fa] + k], v = b.face_vertices[b.face_offsets[fb] + k];
    if (bits(a.positions[u].x) != bits(b.positions[v].x) || bits(a.positions[u].y) != bits(b.positions[v].y) ||
        bits(a.values[2 * std::size_t(u)]) != bits(b.values[2 * std::size_t(v)]))
      return false;
  }
  return true;
}
int surface_of(const cs::SurfaceMesh& m, int f) {
  return static_cast<int>(m.values[2 * std::size_t(m.face_vertices[m.face_offsets[f]]) + 1]);
}

// The rasteriser's orientation vote over the faces' triangles (fans from the
// first corner); false when a face is not a triangle or quad or has a
// non-finite corner (the rasteriser's other cases: no local update then).
bool orientations(const cs::SurfaceMesh& m, long long* positive, long long* negative) {
  *positive = *negative = 0;
  for (int f = 0; f + 1 < static_cast<int>(m.face_offsets.size()); ++f) {
    const int b = m.face_offsets[f], n = m.face_offsets[f + 1] - b;
    if (n != 3 && n != 4) return false;
    for (int k = 0; k < n; ++k) {
      const int v = m.face_vertices[b + k];
      if (!std::isfinite(m.positions[v].x) || !std::isfinite(m.positions[v].y) ||
          !std::isfinite(m.values[2 * std::size_t(v)]) || !std::isfinite(m.values[2 * std::size_t(v) + 1]))
        return false;
    }
    for (int t = 0; t + 2 < n; ++t) {
      const Vec2 p0 = m.positions[m.face_vertices[b]], p1 = m.positions[m.face_vertices[b + t + 1]],
                 p2 = m.positions[m.face_vertices[b + t + 2]];
      const double a2 = cross(p1 - p0, p2 - p0);
      *positive += a2 > 0, *negative += a2 < 0;
    }
  }
  return true;
}

// The (curve, side) pairs of a surface, sorted.
std::vector<std::pair<int, int>> pairs_of(const cs::CornsweetSurface& s) {
  std::vector<std::pair<int, int>> p;
  for (const auto& c : s.columns) p.push_back({c.curve, c.side});
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  return p;
}

// The faces of each surface: [start[s], start[s + 1]) (tessellate() writes
// them surface by surface); false when they are not in that order.
bool surface_faces(const cs::SurfaceMesh& m, std::size_t surfaces, std::vector<int>& start) {
  const int nf = static_cast<int>(m.face_offsets.size()) - 1;
  start.assign(surfaces + 1, nf);
  int prev = -1;
  for (int f = 0; f < nf; ++f) {
    const int s = surface_of(m, f);
    if (s < prev || s < 0 || s >= static_cast<int>(surfaces)) return false;
    for (int k = prev + 1; k <= s; ++k) start[static_cast<std::size_t>(k)] = f;
    prev = s;
  }
  return true;
}

// Faces of `now` matched to faces of `before`: surfaces are paired by their
// (curve, side) pairs (when one surface of each has them), kept in the same
// order; within a pair the common first and last faces are kept, and between
// them the faces matched by content in the same order; the others are
// "changed", as are all faces of unpaired surfaces.
// The bounding box of the changed faces (of both meshes) and the old surface
// -> new surface numbers of the pairs.
struct FaceDiff {
  bool ok = true;
  double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
  std::vector<int> surface_map;  // old surface -> new (-1: not paired)
  bool renumbered = false;
};
FaceDiff diff_faces(const cs::SurfaceMesh& before, const std::vector<cs::CornsweetSurface>& sb,
                    const cs::SurfaceMesh& now, const std::vector<cs::CornsweetSurface>& sn,
                    const std::vector<int>& curve_map) {
  FaceDiff d;
  std::vector<int> fb, fn;
  if (!surface_faces(before, sb.size(), fb) || !surface_faces(now, sn.size(), fn)) return d.ok = false, d;
  // pair the surfaces by their (curve, side) pairs
  std::vector<std::pair<std::vector<std::pair<int, int>>, int>> kb, kn;
  for (std::size_t i = 0; i < sb.size(); ++i) {
    // in this run's curve numbers; a surface of a curve that is gone pairs with nothing
    std::vector<std::pair<int, int>> p = pairs_of(sb[i]);
    bool gone = false;
    for (auto& q : p) {
      const int c = q.first;
      q.first = c >= 0 && c < static_cast<int>(curve_map.size()) ? curve_map[static_cast<std::size_t>(c)] : -1;
      gone |= q.first < 0;
    }
    std::sort(p.begin(), p.end());
    if (!gone) kb.push_back({std::move(p), static_cast<int>(i)});
  }
  for (std::size_t i = 0; i < sn.size(); ++i) kn.push_back({pairs_of(sn[i]), static_cast<int>(i)});
  std::sort(kb.begin(), kb.end()), std::sort(kn.begin(), kn.end());
  d.surface_map.assign(sb.size(), -1);
  for (std::size_t i = 0, j = 0; i < kb.size() && j < kn.size();) {
    if (kb[i].first < kn[j].first) { ++i; continue; }
    if (kn[j].first < kb[i].first) { ++j; continue; }
    const bool unique_b = (i + 1 == kb.size() || kb[i + 1].first != kb[i].first) && (i == 0 || kb[i - 1].first != kb[i].first);
    const bool unique_n = (j + 1 == kn.size() || kn[j + 1].first != kn[j].first) && (j == 0 || kn[j - 1].first != kn[j].first);
    if (unique_b && unique_n) d.surface_map[static_cast<std::size_t>(kb[i].second)] = kn[j].second;
    ++i, ++j;
  }
  // paired surfaces in the same order in both (the rasteriser's overlaps: the later face wins)
  int last = -1;
  for (std::size_t o = 0; o < sb.size(); ++o) {
    const int n = d.surface_map[o];
    if (n < 0) continue;
    if (n <= last) return d.ok = false, d;
    last = n;
    d.renumbered |= n != static_cast<int>(o);
  }
  auto grow = [&](const cs::SurfaceMesh& m, int f0, int f1) {
    for (int f = f0; f < f1; ++f)
      for (int k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k) {
        const Vec2 p = m.positions[m.face_vertices[k]];
        d.x0 = std::min(d.x0, p.x), d.y0 = std::min(d.y0, p.y), d.x1 = std::max(d.x1, p.x), d.y1 = std::max(d.y1, p.y);
      }
  };
  // Between a pair's common head and tail: faces matched by content in the
  // same order (the longest increasing run of matches), the others changed.
  auto middle = [&](int b0, int b1, int n0, int n1) {
    if (b0 >= b1 || n0 >= n1) {
      grow(before, b0, b1);
      grow(now, n0, n1);
      return;
    }
    std::vector<std::pair<std::uint64_t, int>> keys;
    keys.reserve(static_cast<std::size_t>(b1 - b0));
    for (int f = b0; f < b1; ++f) keys.push_back({face_key(before, f), f});
    std::sort(keys.begin(), keys.end());
    std::vector<std::uint8_t> taken(keys.size(), 0);
    // per run of equal keys (at its first entry): its first entry not taken,
    // so that many equal (collapsed) faces are matched in linear time
    std::vector<std::size_t> untaken(keys.size());
    for (std::size_t k = 0; k < keys.size(); ++k) untaken[k] = k;
    std::vector<int> match(static_cast<std::size_t>(n1 - n0), -1);
    for (int f = n0; f < n1; ++f) {
      const std::uint64_t h = face_key(now, f);
      const std::size_t head = static_cast<std::size_t>(
          std::lower_bound(keys.begin(), keys.end(), std::pair<std::uint64_t, int>{h, -1}) - keys.begin());
      if (head == keys.size() || keys[head].first != h) continue;
      std::size_t& first = untaken[head];
      while (first < keys.size() && keys[first].first == h && taken[first]) ++first;
      for (std::size_t k = first; k < keys.size() && keys[k].first == h; ++k)
        if (!taken[k] && same_face(before, keys[k].second, now, f)) {
          taken[k] = 1, match[static_cast<std::size_t>(f - n0)] = keys[k].second;
          break;
        }
    }
    // the longest run of matches in increasing old order (patience sorting)
    std::vector<int> tails, tail_face, prev(match.size(), -1);
    for (std::size_t j = 0; j < match.size(); ++j) {
      if (match[j] < 0) continue;
      const auto pos = static_cast<std::size_t>(std::lower_bound(tails.begin(), tails.end(), match[j]) - tails.begin());
      if (pos == tails.size()) tails.push_back(match[j]), tail_face.push_back(static_cast<int>(j));
      else tails[pos] = match[j], tail_face[pos] = static_cast<int>(j);
      prev[j] = pos > 0 ? tail_face[pos - 1] : -1;
    }
    std::vector<std::uint8_t> kept_new(match.size(), 0), kept_old(static_cast<std::size_t>(b1 - b0), 0);
    for (int j = tail_face.empty() ? -1 : tail_face.back(); j >= 0; j = prev[static_cast<std::size_t>(j)])
      kept_new[static_cast<std::size_t>(j)] = 1, kept_old[static_cast<std::size_t>(match[static_cast<std::size_t>(j)] - b0)] = 1;
    for (int f = n0; f < n1; ++f)
      if (!kept_new[static_cast<std::size_t>(f - n0)]) grow(now, f, f + 1);
    for (int f = b0; f < b1; ++f)
      if (!kept_old[static_cast<std::size_t>(f - b0)]) grow(before, f, f + 1);
  };
  std::vector<std::uint8_t> paired_new(sn.size(), 0);
  for (std::size_t o = 0; o < sb.size(); ++o) {
    const int n = d.surface_map[o];
    const int b0 = fb[o], b1 = fb[o + 1];
    if (n < 0) {
      grow(before, b0, b1);
      continue;
    }
    paired_new[static_cast<std::size_t>(n)] = 1;
    const int n0 = fn[static_cast<std::size_t>(n)], n1 = fn[static_cast<std::size_t>(n) + 1];
    const int common = std::min(b1 - b0, n1 - n0);
    int head = 0, tail = 0;
    while (head < common && same_face(before, b0 + head, now, n0 + head)) ++head;
    while (tail < common - head && same_face(before, b1 - 1 - tail, now, n1 - 1 - tail)) ++tail;
    middle(b0 + head, b1 - tail, n0 + head, n1 - tail);
  }
  for (std::size_t n = 0; n < sn.size(); ++n)
    if (!paired_new[n]) grow(now, fn[n], fn[n + 1]);
  return d;
}

std::vector<std::uint8_t> meshed_sides(const std::vector<cs::CornsweetSurface>& surfaces) {
  std::vector<std::uint8_t> m;
  for (const auto& s : surfaces)
    for (const auto& c : s.columns) {
      const std::size_t k = std::size_t(c.curve) * 2 + c.side;
      if (k >= m.size()) m.resize(k + 1, 0);
      m[k] = 1;
    }
  return m;
}

// The statistics of the whole photo from the per-pixel flags.
void count_flags(const std::vector<std::uint8_t>& flags, Result& res) {
  cs::ApplyStats stats;
  long long walls = 0;
  for (std::uint8_t g : flags) {
    stats.wrong_side += g & 1;
    stats.filled += (g >> 1) & 1;
    stats.guarded += (g >> 2) & 1;
    walls += (g >> 3) & 1;
  }
  res.r.stats = stats;
  res.barrier_zeroed = walls;
}

// The rasteriser's tile side (RasterOptions' default, which render_depth uses).
constexpr int kTile = 64;

// The pixels D can differ on: the changed faces' box grown by a pixel,
// widened to whole tiles and to the right edge.
cs::PixelRect render_window(const FaceDiff& d, int W, int H) {
  if (!(d.x0 <= d.x1) || !(d.y0 <= d.y1)) return {};
  const double bx0 = std::clamp(std::floor(d.x0) - 1, 0.0, double(W)), by0 = std::clamp(std::floor(d.y0) - 1, 0.0, double(H));
  const double by1 = std::clamp(std::ceil(d.y1) + 2, 0.0, double(H)), bx1 = std::clamp(std::ceil(d.x1) + 2, 0.0, double(W));
  if (bx1 <= 0 || by1 <= 0 || bx0 >= W || by0 >= H) return {};
  const int x0 = static_cast<int>(bx0) / kTile * kTile, y0 = static_cast<int>(by0) / kTile * kTile;
  const int y1 = std::min(H, (static_cast<int>(by1) + kTile - 1) / kTile * kTile);
  return {x0, y0, W, y1};
}

long long area(const cs::PixelRect& r) { return r.empty() ? 0 : (long long)(r.x1 - r.x0) * (r.y1 - r.y0); }

// The local per-pixel stages (incremental.h); false: not exact here, run the whole photo.
bool local_update(Result& res, const photo::Photo& input, const cs::Headroom& room, const cs::SideMap& sides,
                  const Stages& st, const std::vector<Color3>* weights, const Options& o, LocalState& L,
                  const cs::SurfaceMesh& mesh, const cs::PixelRect& changed, PipelineUpdate* update,
                  cs::StageClock& laps) {
  cs::Result& r = res.r;
  const int W = input.width, H = input.height;
  long long positive = 0, negative = 0;
  if (!orientations(mesh, &positive, &negative) || positive == negative || L.positive == L.negative ||
      (positive > negative) != (L.positive > L.negative))
    return false;
  // (the finish reads each pixel's surface's pairs: paired surfaces have the same)
  const FaceDiff d = diff_faces(L.mesh, L.surfaces, mesh, r.surfaces, L.curve_map);
  if (!d.ok) return false;
  // which sides of the kept curves have surfaces (new curves' pixels are where the side map changed)
  const std::vector<std::uint8_t> ma = meshed_sides(L.surfaces), mb = meshed_sides(r.surfaces);
  for (std::size_t c = 0; c < L.curve_map.size(); ++c) {
    const int n = L.curve_map[c];
    if (n < 0) continue;
    for (std::size_t side = 0; side < 2; ++side) {
      const std::size_t a = c * 2 + side, b = std::size_t(n) * 2 + side;
      if ((a < ma.size() && ma[a]) != (b < mb.size() && mb[b])) return false;
    }
  }
  const cs::PixelRect R = render_window(d, W, H);
  cs::render_depth_rect(mesh, W, H, R, L.raw, o.cornsweet.threads);
  // kept faces' surfaces renumbered outside the window
  if (d.renumbered) {
    auto remap = [&](std::vector<int>& owner) {
      for_each_index(o.cornsweet.threads, H, 16, [&](int y) {
        if (y >= R.y0 && y < R.y1 && R.x0 == 0) return;
        for (int x = 0; x < W; ++x) {
          if (y >= R.y0 && y < R.y1 && x >= R.x0 && x < R.x1) continue;
          int& s = owner[std::size_t(y) * W + x];
          if (s >= 0 && s < static_cast<int>(d.surface_map.size())) s = d.surface_map[static_cast<std::size_t>(s)];
        }
      });
    };
    remap(L.raw.owner);
    remap(r.depth.owner);
  }
  for (int y = R.y0; y < R.y1; ++y)
    std::copy(L.raw.coverage.v.begin() + std::size_t(y) * W + R.x0, L.raw.coverage.v.begin() + std::size_t(y) * W + R.x1,
              r.depth.coverage.v.begin() + std::size_t(y) * W + R.x0);
  r.times.render = laps.lap(9);
  using Clock = std::chrono::steady_clock;
  auto t = Clock::now();
  const cs::PixelRect F = R.joined(changed).grown(cs::finish_reach(st.ao), W, H);
  cs::finish_depth_rect(L.raw, r.depth, sides, r.surfaces, r.edges, room, st.ao, F, &L.flags, o.cornsweet.threads);
  barrier_walls(res, F, W, L.flags);
  count_flags(L.flags, res);
  r.times.finish = laps.lap(10);
  if (update) update->finish_ms = std::chrono::duration<double, std::milli>(Clock::now() - t).count(), t = Clock::now();
  if (!F.empty()) apply_channel_rect(input, r.image, r.depth.D, o.channel, weights, F.x0, F.y0, F.x1, F.y1, r.output);
  r.times.output = laps.lap(11);
  if (update) {
    update->output_ms = std::chrono::duration<double, std::milli>(Clock::now() - t).count();
    update->local = true, update->render_pixels = area(R), update->finish_pixels = area(F);
  }
  return true;
}

}  // namespace

void surface_stage(Result& res, const photo::Photo& input, const cs::Headroom& room, const cs::SideMap& sides,
                   const Stages& st, const StrokeSet* set, const Options& o, PipelineUpdate* update,
                   LocalState* local, const cs::PixelRect& changed) {
  cs::Result& r = res.r;
  const int W = input.width, H = input.height;
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point a) { return std::chrono::duration<double, std::milli>(Clock::now() - a).count(); };
  cs::StageClock laps(&r.times.cpu);
  auto t = Clock::now();
  if (local && local->valid) local->surfaces = std::move(r.surfaces);
  r.surfaces = cs::make_surfaces(r.meshes, r.texture, room, st.so);
  r.times.heights = laps.lap(7);
  cs::SurfaceMesh mesh = cs::tessellate(r.surfaces);
  r.times.tessellate = laps.lap(8);
  if (update) update->surfaces_ms = ms(t), t = Clock::now();
  std::vector<Color3> weights;
  if (o.channel == Channel::Rgb) weights = halo_weights(res, sides, set, W, H);
  const std::vector<Color3>* w = o.channel == Channel::Rgb ? &weights : nullptr;
  if (local && local->valid &&
      local_update(res, input, room, sides, st, w, o, *local, mesh, changed, update, laps)) {
    if (update) update->render_ms = ms(t) - update->finish_ms - update->output_ms;
  } else {
    // the whole photo
    if (local) local->valid = false;
    cs::DepthImage raw = cs::render_depth(mesh, W, H, o.cornsweet.threads);
    r.times.render = laps.lap(9);
    if (update) update->render_ms = ms(t), t = Clock::now();
    r.depth.D = cs::Plane(W, H);
    r.depth.owner.assign(std::size_t(W) * H, -1);
    r.depth.coverage = raw.coverage;
    std::vector<std::uint8_t> flags(std::size_t(W) * H, 0);
    const cs::PixelRect all{0, 0, W, H};
    cs::finish_depth_rect(raw, r.depth, sides, r.surfaces, r.edges, room, st.ao, all, &flags, o.cornsweet.threads);
    barrier_walls(res, all, W, flags);
    count_flags(flags, res);
    r.times.finish = laps.lap(10);
    if (update) update->finish_ms = ms(t), t = Clock::now();
    r.output = apply_channel(input, r.image, r.depth.D, o.channel, w);
    r.times.output = laps.lap(11);
    if (update) update->output_ms = ms(t), update->render_pixels = update->finish_pixels = area(all);
    if (local) {
      local->raw = std::move(raw);
      local->flags = std::move(flags);
      local->valid = orientations(mesh, &local->positive, &local->negative);
    }
  }
  if (local && local->valid) local->mesh = std::move(mesh);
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
  cs::SideMap old_sides;     // the side map before the chains changed (to find where it changed)
  detail::LocalState local;  // the per-pixel stages' state for local updates
  cs::PixelRect changed;     // where the side map, edge image, barriers changed since the last per-pixel run
};

namespace {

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
  if (k.sides.curve.empty()) {
    k.sides = cs::side_map(r.curves.curves, r.network, W, H, o.cornsweet.threads);
    if (k.local.valid) {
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
  }
  update_.sides_ms = ms(t);
  detail::surface_stage(res, input_, room_, k.sides, st, &set, o, &update_, &k.local, k.changed);
  k.changed = {};
  update_.total_ms = ms(t_start);
  return res;
}

}  // namespace surf2d::strokes
