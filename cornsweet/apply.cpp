#include "cornsweet/apply.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "distance/distance_field.h"
#include "gradmesh/rasterize.h"
#include "core/errors.h"
#include "core/parallel.h"

namespace surf2d::cornsweet {
namespace {

// The rasteriser's view of the tessellated surfaces: D, surface index.
RasterMesh depth_mesh(const SurfaceMesh& mesh) {
  RasterMesh rm;
  rm.positions = mesh.positions;
  rm.values = mesh.values.data();
  rm.channels = 2;  // D, surface index
  rm.face_offsets = mesh.face_offsets;
  rm.face_vertices = mesh.face_vertices;
  return rm;
}

// std::lround() of a surface number as the rasteriser interpolates it (an
// integer, or within float rounding of one: |v| < 2^30), inline: half away
// from zero, in double, where v + 0.5 and its truncation are exact.
inline int round_index(float v) {
  const double d = v;
  return d >= 0 ? static_cast<int>(d + 0.5) : -static_cast<int>(0.5 - d);
}

}  // namespace

DepthImage render_depth(const SurfaceMesh& mesh, int width, int height, int threads) {
  if (width < 1 || height < 1) throw ArgumentError("cornsweet: render_depth: empty image");
  DepthImage out;
  out.D = Plane(width, height);
  out.coverage = Plane(width, height);
  out.owner.assign(std::size_t(width) * height, -1);
  if (mesh.positions.empty()) return out;
  render_depth_rect(mesh, width, height, PixelRect{0, 0, width, height}, out, threads);
  return out;
}

void render_depth_rect(const SurfaceMesh& mesh, int width, int height, const PixelRect& rect, DepthImage& out,
                       int threads) {
  if (width < 1 || height < 1) throw ArgumentError("cornsweet: render_depth: empty image");
  const std::size_t n = std::size_t(width) * height;
  if (out.D.width != width || out.D.height != height || out.coverage.v.size() != n || out.owner.size() != n)
    throw ArgumentError("cornsweet: render_depth_rect: image sizes differ");
  const PixelRect r = rect.grown(0, width, height);
  if (r.empty()) return;
  if (mesh.positions.empty()) {
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) {
        const std::size_t i = std::size_t(y) * width + x;
        out.D.v[i] = 0, out.coverage.v[i] = 0, out.owner[i] = -1;
      }
    return;
  }
  RasterOptions ro;
  ro.view = {0, 0, double(width), double(height)};
  ro.width = width;
  ro.height = height;
  ro.threads = threads;
  ro.window = {r.x0, r.y0, r.x1, r.y1};
  // each shaded tile's part inside the window straight into the planes (as
  // store_depth() of rasterize_channels()'s image: the same bits)
  rasterize_channel_tiles(depth_mesh(mesh), ro, [&](const ChannelTile& t) {
    const int c0 = std::max(t.x0, r.x0), c1 = std::min(t.x0 + t.w, r.x1);
    const int r0 = std::max(t.y0, r.y0), r1 = std::min(t.y0 + t.h, r.y1);
    for (int y = r0; y < r1; ++y) {
      const int row = y - t.y0;
      const float* al = t.coverage + std::size_t(row) * t.coverage_stride;
      const std::uint8_t* drawn = t.drawn + std::size_t(row) * t.w;
      const float* val = t.values + std::size_t(row) * t.w * 2;
      const std::size_t i0 = std::size_t(y) * width;
      float* cov = out.coverage.v.data() + i0;
      float* D = out.D.v.data() + i0;
      int* owner = out.owner.data() + i0;
      for (int x = c0; x < c1; ++x) {
        const int c = x - t.x0;
        if (al[c] > 0 && drawn[c] != 0) {
          cov[x] = al[c];
          D[x] = val[2 * c];
          owner[x] = round_index(val[2 * c + 1]);
        } else {
          cov[x] = 0, D[x] = 0, owner[x] = -1;
        }
      }
    }
  });
}

namespace {

// The side map of segments whose `curve` is the curve index. `open_last`
// (optional, per curve): the index of an open line's last segment (-1:
// closed); pixels whose nearest point is such a line's end point get side -1.
// `within` (optional): only those pixels are mapped (the EDT of that window).
SideMap side_map_of(const std::vector<distance::Segment>& segs, int width, int height, int threads,
                    const std::vector<int>* open_last = nullptr, const PixelRect* within = nullptr) {
  SideMap m;
  m.width = width;
  m.height = height;
  const std::size_t n = std::size_t(width) * height;
  m.curve.assign(n, -1);
  m.side.assign(n, -1);
  m.distance = Plane(width, height, HUGE_VALF);
  const PixelRect r = within ? within->grown(0, width, height) : PixelRect{0, 0, width, height};
  if (segs.empty() || r.empty()) return m;
  distance::Grid grid;
  grid.origin = {double(r.x0), double(r.y0)};
  grid.pixel = 1;
  grid.width = r.x1 - r.x0;
  grid.height = r.y1 - r.y0;
  distance::EdtOptions eo;
  eo.threads = threads;
  const distance::DistanceField f = distance::distance_transform(grid, segs, eo);
  for_each_index(threads, grid.height, 4, [&](int y) {
    for (int x = 0; x < grid.width; ++x) {
      const std::size_t i = std::size_t(r.y0 + y) * width + (r.x0 + x);
      const int label = f.label_at(x, y);
      if (label < 0) continue;
      const distance::Segment& s = f.segments()[label];
      m.curve[i] = s.curve;
      const int side = distance::segment_side(s, grid.centre(x, y));
      m.side[i] = side > 0 ? 0 : side < 0 ? 1 : -1;
      m.distance.v[i] = f.distance_at(x, y);
      if (open_last && (*open_last)[s.curve] >= 0 && (s.index == 0 || s.index == (*open_last)[s.curve])) {
        const double t = distance::closest_point(s, grid.centre(x, y)).t;
        if ((s.index == 0 && t <= 0) || (s.index == (*open_last)[s.curve] && t >= 1)) m.side[i] = -1;
      }
    }
  });
  return m;
}

void add_line(std::vector<distance::Segment>& segs, const std::vector<Vec2>& points, bool closed, int curve) {
  if (points.size() < 2) return;
  auto s = distance::polyline_segments(points, closed && points.size() >= 3, curve, 0);
  segs.insert(segs.end(), s.begin(), s.end());
}

}  // namespace

SideMap side_map(const std::vector<FittedCurve>& curves, const EdgeNetwork& net, int width, int height,
                 int threads) {
  std::vector<distance::Segment> segs;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const Chain& ch = net.chains.at(curves[c].chain);
    if (ch.points.size() < 2) continue;
    add_line(segs, ch.points, ch.closed, static_cast<int>(c));
    // an edge that leaves the photo goes on beyond its last pixel, as its
    // curve does (make_drawing()): the pixels between that pixel and the
    // border take their side from that line, not from the last pixel step.
    // To the border only: segments beyond it would grow the transform's grid.
    if (!ch.closed)
      for (int end = 0; end < 2; ++end)
        if (const auto t = leaving_tangent(curves[c], end, width, height)) {
          const Vec2 q = end ? ch.points.back() : ch.points.front();
          const Vec2 far = photo_exit(q, *t, width, height);
          if (far == q) continue;
          segs.push_back(end ? distance::Segment{q, far, static_cast<int>(c), 0, -1}
                             : distance::Segment{far, q, static_cast<int>(c), 0, -1});
        }
  }
  return side_map_of(segs, width, height, threads);
}

SideMap side_map(const std::vector<SideLine>& lines, int width, int height, int threads, const PixelRect* within) {
  std::vector<distance::Segment> segs;
  std::vector<int> open_last(lines.size(), -1);
  for (std::size_t c = 0; c < lines.size(); ++c) {
    const std::size_t before = segs.size();
    add_line(segs, lines[c].points, lines[c].closed, static_cast<int>(c));
    if (!(lines[c].closed && lines[c].points.size() >= 3) && segs.size() > before)
      open_last[c] = static_cast<int>(segs.size() - before) - 1;
  }
  return side_map_of(segs, width, height, threads, &open_last, within);
}

ApplyStats finish_depth(DepthImage& dep, const SideMap& sides, const std::vector<CornsweetSurface>& surfaces,
                        const Mask& edges, const Headroom& room, const ApplyOptions& o, int threads) {
  const int W = dep.D.width, H = dep.D.height;
  DepthImage raw;
  raw.D = std::move(dep.D);
  raw.owner = std::move(dep.owner);
  dep.D = Plane(W, H);
  dep.owner.assign(raw.owner.size(), -1);
  return finish_depth_rect(raw, dep, sides, surfaces, edges, room, o, PixelRect{0, 0, W, H}, nullptr, threads);
}

int finish_reach(const ApplyOptions& o) { return (o.fill ? 2 * std::max(0, o.fill_radius) + 2 : 0) + 1; }

SurfaceSides surface_sides(const std::vector<CornsweetSurface>& surfaces) {
  SurfaceSides pairs(surfaces.size());
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    for (const auto& c : surfaces[s].columns) pairs[s].push_back({c.curve, c.side});
    std::sort(pairs[s].begin(), pairs[s].end());
    pairs[s].erase(std::unique(pairs[s].begin(), pairs[s].end()), pairs[s].end());
  }
  return pairs;
}

ApplyStats finish_depth_rect(const DepthImage& raw, DepthImage& out, const SideMap& sides,
                             const std::vector<CornsweetSurface>& surfaces, const Mask& edges, const Headroom& room,
                             const ApplyOptions& o, const PixelRect& rect, std::vector<std::uint8_t>* flags,
                             int threads) {
  return finish_depth_rect(raw, out, sides, surface_sides(surfaces), &edges, &room, o, rect, flags, threads);
}

ApplyStats finish_depth_rect(const DepthImage& raw, DepthImage& out, const SideMap& sides, const SurfaceSides& pairs,
                             const Mask* edges_in, const Headroom* room_in, const ApplyOptions& o,
                             const PixelRect& rect, std::vector<std::uint8_t>* flags, int threads) {
  const int W = raw.D.width, H = raw.D.height;
  const std::size_t n = std::size_t(W) * H;
  if ((o.antialias && !edges_in) || (o.guard && !room_in))
    throw ArgumentError("cornsweet: finish_depth: the anti-aliasing needs the edge image, the guard the headroom");
  if (sides.width != W || sides.height != H || (edges_in && (edges_in->width != W || edges_in->height != H)) ||
      (room_in && (room_in->up_pixel.width != W || room_in->up_pixel.height != H)) || raw.owner.size() != n ||
      out.D.width != W || out.D.height != H || out.owner.size() != n || (flags && flags->size() != n))
    throw ArgumentError("cornsweet: finish_depth: image sizes differ");
  const PixelRect f = rect.grown(0, W, H);
  ApplyStats st;
  if (f.empty()) return st;
  // the curves of every surface, and which (curve, side) pairs have a surface
  const std::size_t surface_count = pairs.size();
  std::vector<std::vector<int>> curves_of(surface_count);
  int max_curve = -1;
  for (std::size_t s = 0; s < surface_count; ++s) {
    if (!std::is_sorted(pairs[s].begin(), pairs[s].end()))
      throw ArgumentError("cornsweet: finish_depth: the sides of surface " + std::to_string(s) + " are not sorted");
    for (const auto& p : pairs[s]) {
      if (p.first < 0 || p.second < 0 || p.second > 1)
        throw ArgumentError("cornsweet: finish_depth: surface " + std::to_string(s) + " has a side other than 0 or 1");
      if (curves_of[s].empty() || curves_of[s].back() != p.first) curves_of[s].push_back(p.first);
      max_curve = std::max(max_curve, p.first);
    }
  }
  // per (surface, curve, side) with curve <= max_curve: bit 1 the pair is
  // the surface's, bit 2 the curve is one of the surface's (the binary
  // searches of the pairs, looked up)
  const std::size_t nc = std::size_t(max_curve + 1);
  std::vector<std::uint8_t> rel(surface_count * nc * 2, 0);
  for (std::size_t s = 0; s < surface_count; ++s)
    for (const auto& p : pairs[s]) {
      std::uint8_t* r = rel.data() + (s * nc + std::size_t(p.first)) * 2;
      r[p.second] |= 1;
      r[0] |= 2, r[1] |= 2;
    }
  // (s, c, side): s in [0, surface_count), c >= 0, side 0 or 1
  auto relation = [&](int s, int c, int side) -> std::uint8_t {
    return c > max_curve ? 0 : rel[(std::size_t(s) * nc + std::size_t(c)) * 2 + std::size_t(side)];
  };
  std::vector<std::uint8_t> meshed(std::size_t(max_curve + 1) * 2, 0);  // (curve, side) has a surface
  for (const auto& ps : pairs)
    for (const auto& p : ps) meshed[std::size_t(p.first) * 2 + p.second] = 1;
  auto inside = [](const PixelRect& r, int x, int y) { return x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1; };

  // Each stage reads its predecessor within its reach, so it runs on a
  // rectangle that much larger than the next one's: the fill's on f grown by
  // the anti-aliasing's 1 pixel, the wrong side's on that grown by the fill's
  // reach. Buffers are per rectangle (row-major in it); every entry is
  // written by its stage before it is read (not zeroed first).
  const int R = 2 * o.fill_radius + 2;
  const PixelRect r2 = f.grown(o.antialias ? 1 : 0, W, H);
  const PixelRect r1 = r2.grown(o.fill ? std::max(0, R) : 0, W, H);
  struct Buf {
    PixelRect r;
    int w = 0;
    std::unique_ptr<float[]> D;
    std::unique_ptr<int[]> owner;
    explicit Buf(const PixelRect& rect) : r(rect), w(rect.x1 - rect.x0) {
      const std::size_t n = std::size_t(w) * (rect.y1 - rect.y0);
      D.reset(new float[n]);
      owner.reset(new int[n]);
    }
    std::size_t at(int x, int y) const { return std::size_t(y - r.y0) * w + (x - r.x0); }
  };
  auto rows = [&](const PixelRect& r, const auto& body) {
    for_each_index(threads, r.y1 - r.y0, 4, [&](int k) { body(r.y0 + k); });
  };
  // the flags of f: into `flags` when given (each pixel of f assigned by
  // stage 1 first), else into a buffer of f
  std::vector<std::uint8_t> own_flags;
  if (!flags) own_flags.resize(std::size_t(f.x1 - f.x0) * (f.y1 - f.y0));
  std::uint8_t* const fbase = flags ? flags->data() : own_flags.data();
  const std::size_t fstride = flags ? std::size_t(W) : std::size_t(f.x1 - f.x0);
  const int fx0 = flags ? 0 : f.x0, fy0 = flags ? 0 : f.y0;
  auto flag = [&](int x, int y) -> std::uint8_t& { return fbase[std::size_t(y - fy0) * fstride + (x - fx0)]; };

  // 1. wrong side: painted by a surface that does not belong to the pixel's (curve, side)
  Buf b1(r1);
  rows(r1, [&](int y) {
    const std::size_t row = std::size_t(y) * W;
    const float* rD = raw.D.v.data() + row;
    const int* rO = raw.owner.data() + row;
    const int* sc = sides.curve.data() + row;
    const std::int8_t* ss = sides.side.data() + row;
    const float* sd = sides.distance.v.data() + row;
    float* bD = b1.D.get() + b1.at(r1.x0, y);  // (indexed by x - r1.x0)
    int* bO = b1.owner.get() + b1.at(r1.x0, y);
    const bool in_f = y >= f.y0 && y < f.y1;
    std::uint8_t* fr = in_f ? &flag(f.x0, y) : nullptr;
    for (int x = r1.x0; x < r1.x1; ++x) {
      float d = rD[x];
      int s = rO[x];
      std::uint8_t g = 0;
      if (o.zero_wrong_side && s >= 0 && s < static_cast<int>(surface_count)) {
        const int c = sc[x], side = ss[x];
        if (c >= 0 && side >= 0) {
          const std::uint8_t r = relation(s, c, side);
          if (!(r & 1) && ((r & 2) || sd[x] < 2)) d = 0, s = -1, g = 1;
        }
      }
      bD[x - r1.x0] = d;
      bO[x - r1.x0] = s;
      if (fr && x >= f.x0 && x < f.x1) fr[x - f.x0] = g;
    }
  });
  // 2. fill: unpainted pixels near an edge whose side has a surface, from the
  // nearest painted pixels of that side along the row and the column
  Buf b2(r2);
  rows(r2, [&](int y) {
    // (rows of b1 and b2 indexed by x - r1.x0 and x - r2.x0)
    const float* aD = b1.D.get() + b1.at(r1.x0, y);
    const int* aO = b1.owner.get() + b1.at(r1.x0, y);
    float* cD = b2.D.get() + b2.at(r2.x0, y);
    int* cO = b2.owner.get() + b2.at(r2.x0, y);
    std::copy(aD + (r2.x0 - r1.x0), aD + (r2.x1 - r1.x0), cD);
    std::copy(aO + (r2.x0 - r1.x0), aO + (r2.x1 - r1.x0), cO);
    if (!o.fill) return;
    for (int x = r2.x0; x < r2.x1; ++x) {
      if (aO[x - r1.x0] >= 0) continue;
      const std::size_t i = std::size_t(y) * W + x, k = b2.at(x, y);
      const int c = sides.curve[i], side = sides.side[i];
      if (c < 0 || side < 0 || sides.distance.v[i] > o.fill_radius) continue;
      if (c > max_curve || !meshed[std::size_t(c) * 2 + side]) continue;
      double sum = 0;
      int parts = 0, donor = -1;
      for (int axis = 0; axis < 2; ++axis) {
        double val[2] = {0, 0};
        int dist[2] = {0, 0};
        bool found[2] = {false, false};
        for (int dir = 0; dir < 2; ++dir)
          for (int s = 1; s <= R; ++s) {
            const int qx = axis == 0 ? x + (dir ? s : -s) : x, qy = axis == 1 ? y + (dir ? s : -s) : y;
            if (qx < 0 || qy < 0 || qx >= W || qy >= H) break;
            const std::size_t q = b1.at(qx, qy);
            const int sf = b1.owner[q];
            if (sf >= 0 && sf < static_cast<int>(surface_count) && (relation(sf, c, side) & 1)) {
              val[dir] = b1.D[q];
              dist[dir] = s;
              found[dir] = true;
              donor = sf;
              break;
            }
          }
        if (found[0] && found[1]) {
          sum += (dist[1] * val[0] + dist[0] * val[1]) / (dist[0] + dist[1]);
          ++parts;
        } else if (found[0] || found[1]) {
          sum += found[0] ? val[0] : val[1];
          ++parts;
        }
      }
      if (parts > 0) {
        b2.D[k] = static_cast<float>(sum / parts);
        b2.owner[k] = donor;
        if (inside(f, x, y)) flag(x, y) |= 2;
      }
    }
  });
  // 3. anti-aliasing: inside the 3 x 3 dilation of the edge image, D is
  // replaced by its 3 x 3 Gaussian blur (sigma = 1); then 4. the guard: no
  // pixel leaves its headroom. The flags of each row are final after it:
  // counted there.
  const double e = std::exp(-0.5 / (o.aa_sigma * o.aa_sigma));
  const float w1 = static_cast<float>(e / (1 + 2 * e)), w0 = static_cast<float>(1 / (1 + 2 * e));
  std::vector<std::array<long long, 3>> counts(std::size_t(f.y1 - f.y0), {0, 0, 0});
  rows(f, [&](int y) {
    const int ym = std::max(0, y - 1), yp = std::min(H - 1, y + 1);
    // the 3 x 3 dilation of the edges on this row: the three rows' OR per
    // column over [f.x0 - 1, f.x1 + 1) (inside the photo), then per pixel
    // that of its column and the two beside it
    const int vx0 = std::max(0, f.x0 - 1), vx1 = std::min(W, f.x1 + 1);
    std::vector<std::uint8_t> band;
    if (o.antialias) {
      const Mask& edges = *edges_in;
      band.resize(std::size_t(vx1 - vx0));
      const std::uint8_t *em = edges.v.data() + std::size_t(ym) * W, *ey = edges.v.data() + std::size_t(y) * W,
                         *ep = edges.v.data() + std::size_t(yp) * W;
      for (int x = vx0; x < vx1; ++x) band[std::size_t(x - vx0)] = (em[x] != 0) | (ey[x] != 0) | (ep[x] != 0);
    }
    std::array<long long, 3>& cnt = counts[std::size_t(y - f.y0)];
    const std::size_t row = std::size_t(y) * W;
    // (rows of b2 indexed by x - r2.x0; ym and yp lie in r2 wherever the blur reads them)
    const float* dm = b2.D.get() + std::size_t(std::max(ym, r2.y0) - r2.y0) * b2.w;
    const float* dy = b2.D.get() + b2.at(r2.x0, y);
    const float* dp = b2.D.get() + std::size_t(std::min(yp, r2.y1 - 1) - r2.y0) * b2.w;
    const int* oy = b2.owner.get() + b2.at(r2.x0, y);
    float* outD = out.D.v.data() + row;
    int* outO = out.owner.data() + row;
    const float* up = room_in ? room_in->up_pixel.v.data() + row : nullptr;
    const float* down = room_in ? room_in->down_pixel.v.data() + row : nullptr;
    std::uint8_t* fr = &flag(f.x0, y);
    for (int x = f.x0; x < f.x1; ++x) {
      float d = dy[x - r2.x0];
      outO[x] = oy[x - r2.x0];
      if (o.antialias && ((x > vx0 && band[std::size_t(x - 1 - vx0)]) || band[std::size_t(x - vx0)] ||
                          (x + 1 < vx1 && band[std::size_t(x + 1 - vx0)]))) {
        const int xm = std::max(0, x - 1) - r2.x0, xc = x - r2.x0, xp = std::min(W - 1, x + 1) - r2.x0;
        auto rowsum = [&](const float* b) { return w1 * b[xm] + w0 * b[xc] + w1 * b[xp]; };
        d = w1 * rowsum(dm) + w0 * rowsum(dy) + w1 * rowsum(dp);
      }
      std::uint8_t& g = fr[x - f.x0];
      if (o.guard) {
        const float c = std::clamp(d, -down[x], up[x]);
        if (c != d) g |= 4;
        d = c;
      }
      outD[x] = d;
      cnt[0] += g & 1, cnt[1] += (g >> 1) & 1, cnt[2] += (g >> 2) & 1;
    }
  });
  for (const auto& c : counts) st.wrong_side += c[0], st.filled += c[1], st.guarded += c[2];
  return st;
}

}  // namespace surf2d::cornsweet
