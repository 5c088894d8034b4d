// The stages of the stroke-driven Cornsweet pipeline that Pipeline
// (incremental.cpp) and enhance_detected() (strokes.cpp) share
// (incremental.h, namespace detail): the stage options, the mesh stage, and
// the surface stage with its local update (only the faces that changed are
// rendered again, the per-pixel stages redone only where they reach).
#include "strokes/incremental.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <utility>

#include "core/geometry.h"
#include "core/parallel.h"

#include "cornsweet/fit.h"
#include "strokes/detail/local_state.h"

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
// In parallel pieces of faces.
bool orientations(const cs::SurfaceMesh& m, long long* positive, long long* negative, int threads) {
  // (sums of counts: the same whatever the pieces)
  std::atomic<long long> pos{0}, neg{0};
  std::atomic<bool> usable{true};
  const int nf = static_cast<int>(m.face_offsets.size()) - 1;
  for_range(threads, nf, 8192, [&](int f0, int f1) {
    long long p = 0, q = 0;
    for (int f = f0; f < f1; ++f) {
      const int b = m.face_offsets[f], n = m.face_offsets[f + 1] - b;
      if (n != 3 && n != 4) return usable = false, void();
      for (int k = 0; k < n; ++k) {
        const int v = m.face_vertices[b + k];
        if (!std::isfinite(m.positions[v].x) || !std::isfinite(m.positions[v].y) ||
            !std::isfinite(m.values[2 * std::size_t(v)]) || !std::isfinite(m.values[2 * std::size_t(v) + 1]))
          return usable = false, void();
      }
      for (int t = 0; t + 2 < n; ++t) {
        const Vec2 p0 = m.positions[m.face_vertices[b]], p1 = m.positions[m.face_vertices[b + t + 1]],
                   p2 = m.positions[m.face_vertices[b + t + 2]];
        const double a2 = cross(p1 - p0, p2 - p0);
        p += a2 > 0, q += a2 < 0;
      }
    }
    pos += p, neg += q;
  });
  *positive = pos, *negative = neg;
  if (!usable) *positive = *negative = 0;
  return usable;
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

// A set of face keys (open addressing; a key of 0 is kept aside).
class KeySet {
 public:
  explicit KeySet(const std::vector<std::uint64_t>& keys) {
    int bits = 4;
    while ((std::size_t{1} << bits) < 2 * keys.size()) ++bits;
    shift_ = 64 - bits;
    mask_ = (std::size_t{1} << bits) - 1;
    slots_.assign(mask_ + 1, 0);
    for (const std::uint64_t k : keys) {
      if (k == 0) {
        zero_ = true;
        continue;
      }
      std::size_t i = slot(k);
      while (slots_[i] != 0 && slots_[i] != k) i = (i + 1) & mask_;
      slots_[i] = k;
    }
  }
  bool contains(std::uint64_t k) const {
    if (k == 0) return zero_;
    for (std::size_t i = slot(k);; i = (i + 1) & mask_) {
      if (slots_[i] == k) return true;
      if (slots_[i] == 0) return false;
    }
  }

 private:
  std::size_t slot(std::uint64_t k) const { return static_cast<std::size_t>((k * 0x9e3779b97f4a7c15ULL) >> shift_); }
  std::vector<std::uint64_t> slots_;
  std::size_t mask_ = 0;
  int shift_ = 60;
  bool zero_ = false;
};

// Faces of `now` matched to faces of `before`: surfaces are paired by their
// (curve, side) pairs (when one surface of each has them), kept in the same
// order; within a pair the common first and last faces are kept, and between
// them the faces matched by content in the same order; the others are
// "changed", as are all faces of unpaired surfaces.
// The bounding box of the changed faces (of both meshes) and the old surface
// -> new surface numbers of the pairs. Only render_window() of the box is
// used, so the matching stops once that is the whole photo (FaceDiff::whole):
// the unpaired surfaces' faces are added first, and within a pair the faces
// whose key the other side does not have at all (certainly changed) before
// the matching by content.
struct FaceDiff {
  bool ok = true;
  double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
  std::vector<int> surface_map;  // old surface -> new (-1: not paired)
  bool renumbered = false;
  /// The box's window (render_window()) was the whole photo before every
  /// pair was matched face by face: the matching stopped (nothing could widen it).
  bool whole = false;
  long long matched_faces = 0;  // faces of paired surfaces that went through the matching by content
};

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

bool whole_window(const FaceDiff& d, int W, int H) {
  const cs::PixelRect r = render_window(d, W, H);
  return r == cs::PixelRect{0, 0, W, H};
}

FaceDiff diff_faces(const cs::SurfaceMesh& before, const std::vector<cs::CornsweetSurface>& sb,
                    const cs::SurfaceMesh& now, const std::vector<cs::CornsweetSurface>& sn,
                    const std::vector<int>& curve_map, int W, int H, int threads) {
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
    // faces whose key the other side lacks are changed whatever the matching
    std::vector<std::uint64_t> key_b(static_cast<std::size_t>(b1 - b0)), key_n(static_cast<std::size_t>(n1 - n0));
    for_each_index(threads, b1 - b0, 4096, [&](int k) { key_b[static_cast<std::size_t>(k)] = face_key(before, b0 + k); });
    for_each_index(threads, n1 - n0, 4096, [&](int k) { key_n[static_cast<std::size_t>(k)] = face_key(now, n0 + k); });
    {
      const KeySet in_b(key_b), in_n(key_n);
      for (int f = n0; f < n1; ++f)
        if (!in_b.contains(key_n[static_cast<std::size_t>(f - n0)])) grow(now, f, f + 1);
      for (int f = b0; f < b1; ++f)
        if (!in_n.contains(key_b[static_cast<std::size_t>(f - b0)])) grow(before, f, f + 1);
    }
    if (whole_window(d, W, H)) {
      d.whole = true;
      return;
    }
    d.matched_faces += (b1 - b0) + (n1 - n0);
    std::vector<std::pair<std::uint64_t, int>> keys;
    keys.reserve(static_cast<std::size_t>(b1 - b0));
    for (int f = b0; f < b1; ++f) keys.push_back({key_b[static_cast<std::size_t>(f - b0)], f});
    std::sort(keys.begin(), keys.end());
    std::vector<std::uint8_t> taken(keys.size(), 0);
    // per run of equal keys (at its first entry): its first entry not taken,
    // so that many equal (collapsed) faces are matched in linear time
    std::vector<std::size_t> untaken(keys.size());
    for (std::size_t k = 0; k < keys.size(); ++k) untaken[k] = k;
    std::vector<int> match(static_cast<std::size_t>(n1 - n0), -1);
    for (int f = n0; f < n1; ++f) {
      const std::uint64_t h = key_n[static_cast<std::size_t>(f - n0)];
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
  // the surfaces without a pair: all their faces changed
  std::vector<std::uint8_t> paired_new(sn.size(), 0);
  for (std::size_t o = 0; o < sb.size(); ++o) {
    const int n = d.surface_map[o];
    if (n < 0) grow(before, fb[o], fb[o + 1]);
    else paired_new[static_cast<std::size_t>(n)] = 1;
  }
  for (std::size_t n = 0; n < sn.size(); ++n)
    if (!paired_new[n]) grow(now, fn[n], fn[n + 1]);
  // the pairs, until the window is the whole photo
  for (std::size_t o = 0; o < sb.size(); ++o) {
    if (whole_window(d, W, H)) return d.whole = true, d;
    const int n = d.surface_map[o];
    if (n < 0) continue;
    const int b0 = fb[o], b1 = fb[o + 1];
    const int n0 = fn[static_cast<std::size_t>(n)], n1 = fn[static_cast<std::size_t>(n) + 1];
    const int common = std::min(b1 - b0, n1 - n0);
    int head = 0, tail = 0;
    while (head < common && same_face(before, b0 + head, now, n0 + head)) ++head;
    while (tail < common - head && same_face(before, b1 - 1 - tail, now, n1 - 1 - tail)) ++tail;
    middle(b0 + head, b1 - tail, n0 + head, n1 - tail);
  }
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

long long area(const cs::PixelRect& r) { return r.empty() ? 0 : (long long)(r.x1 - r.x0) * (r.y1 - r.y0); }

// The local per-pixel stages (incremental.h); false: not exact here, run the whole photo.
// `ready()` is called once D is rendered, before `sides`, `changed` and
// `*weights` are read (they may be computed alongside until then).
bool local_update(Result& res, const photo::Photo& input, const cs::Headroom& room, const cs::SideMap& sides,
                  const Stages& st, const std::vector<Color3>* const* weights, const Options& o, LocalState& L,
                  const cs::SurfaceMesh& mesh, const cs::PixelRect& changed, PipelineUpdate* update,
                  cs::StageClock& laps, const std::function<void()>& ready) {
  cs::Result& r = res.r;
  const int W = input.width, H = input.height;
  long long positive = 0, negative = 0;
  if (!orientations(mesh, &positive, &negative, o.cornsweet.threads) || positive == negative || L.positive == L.negative ||
      (positive > negative) != (L.positive > L.negative))
    return false;
  // (the finish reads each pixel's surface's pairs: paired surfaces have the same)
  const FaceDiff d = diff_faces(L.mesh, L.surfaces, mesh, r.surfaces, L.curve_map, W, H, o.cornsweet.threads);
  if (!d.ok) return false;
  if (update) update->faces_matched = d.matched_faces, update->faces_whole_early = d.whole;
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
  ready();
  using Clock = std::chrono::steady_clock;
  auto t = Clock::now();
  const cs::PixelRect F = R.joined(changed).grown(cs::finish_reach(st.ao), W, H);
  cs::finish_depth_rect(L.raw, r.depth, sides, r.surfaces, r.edges, room, st.ao, F, &L.flags, o.cornsweet.threads);
  barrier_walls(res, F, W, L.flags);
  count_flags(L.flags, res);
  r.times.finish = laps.lap(10);
  if (update) update->finish_ms = std::chrono::duration<double, std::milli>(Clock::now() - t).count(), t = Clock::now();
  if (!F.empty()) apply_channel_rect(input, r.image, r.depth.D, o.channel, *weights, F.x0, F.y0, F.x1, F.y1, r.output);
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
                   LocalState* local, const cs::PixelRect& changed, const std::function<void()>& sides_ready) {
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
  // the side map (and `changed`) may still be computed alongside: waited
  // for once D is rendered, before the finish reads it
  std::vector<Color3> weights;
  const std::vector<Color3>* w = nullptr;
  bool is_ready = false;
  double wait_ms = 0;
  const std::function<void()> ready = [&] {
    if (is_ready) return;
    is_ready = true;
    const auto t0 = Clock::now();
    if (sides_ready) sides_ready();
    wait_ms = ms(t0);
    if (o.channel == Channel::Rgb) weights = halo_weights(res, sides, set, W, H), w = &weights;
  };
  if (local && local->valid &&
      local_update(res, input, room, sides, st, &w, o, *local, mesh, changed, update, laps, ready)) {
    if (update) update->render_ms = ms(t) - update->finish_ms - update->output_ms - wait_ms;
  } else {
    // the whole photo
    if (local) local->valid = false;
    cs::DepthImage raw = cs::render_depth(mesh, W, H, o.cornsweet.threads);
    r.times.render = laps.lap(9);
    if (update) update->render_ms = ms(t), t = Clock::now();
    ready();
    if (update) t = Clock::now();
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
      local->valid = orientations(mesh, &local->positive, &local->negative, o.cornsweet.threads);
    }
  }
  if (local && local->valid) local->mesh = std::move(mesh);
  if (update) update->sides_wait_ms = wait_ms;
}

void empty_depth(cs::Result& r, int W, int H) {
  r.depth.D = cs::Plane(W, H);
  r.depth.coverage = cs::Plane(W, H);
  r.depth.owner.assign(std::size_t(W) * H, -1);
  r.surfaces.clear();
  r.stats = {};
}

}  // namespace detail

}  // namespace surf2d::strokes
