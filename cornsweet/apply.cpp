#include "cornsweet/apply.h"

#include <algorithm>
#include <cmath>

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

// D, owner and coverage of the pixels of `img` (the window at img.x0, img.y0) into `out`.
void store_depth(const ChannelImage& img, int width, DepthImage& out, int threads) {
  for_each_index(threads, img.height, 16, [&](int r) {
    for (int c = 0; c < img.width; ++c) {
      const std::size_t k = std::size_t(r) * img.width + c;
      const std::size_t i = std::size_t(img.y0 + r) * width + (img.x0 + c);
      const float cov = img.coverage[k];
      out.coverage.v[i] = cov;
      out.D.v[i] = 0;
      out.owner[i] = -1;
      if (cov <= 0) continue;
      out.D.v[i] = img.values[2 * k];
      out.owner[i] = static_cast<int>(std::lround(img.values[2 * k + 1]));
    }
  });
}

}  // namespace

DepthImage render_depth(const SurfaceMesh& mesh, int width, int height, int threads) {
  if (width < 1 || height < 1) throw ArgumentError("cornsweet: render_depth: empty image");
  DepthImage out;
  out.D = Plane(width, height);
  out.coverage = Plane(width, height);
  out.owner.assign(std::size_t(width) * height, -1);
  if (mesh.positions.empty()) return out;
  RasterOptions ro;
  ro.view = {0, 0, double(width), double(height)};
  ro.width = width;
  ro.height = height;
  ro.threads = threads;
  store_depth(rasterize_channels(depth_mesh(mesh), ro), width, out, threads);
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
  store_depth(rasterize_channels(depth_mesh(mesh), ro), width, out, threads);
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
  auto has_pair = [&](int s, int c, int side) {
    return std::binary_search(pairs[s].begin(), pairs[s].end(), std::pair<int, int>{c, side});
  };
  auto has_curve = [&](int s, int c) { return std::binary_search(curves_of[s].begin(), curves_of[s].end(), c); };
  std::vector<std::uint8_t> meshed(std::size_t(max_curve + 1) * 2, 0);  // (curve, side) has a surface
  for (const auto& ps : pairs)
    for (const auto& p : ps) meshed[std::size_t(p.first) * 2 + p.second] = 1;
  auto inside = [](const PixelRect& r, int x, int y) { return x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1; };

  // Each stage reads its predecessor within its reach, so it runs on a
  // rectangle that much larger than the next one's: the fill's on f grown by
  // the anti-aliasing's 1 pixel, the wrong side's on that grown by the fill's
  // reach. Buffers are per rectangle (row-major in it).
  const int R = 2 * o.fill_radius + 2;
  const PixelRect r2 = f.grown(o.antialias ? 1 : 0, W, H);
  const PixelRect r1 = r2.grown(o.fill ? std::max(0, R) : 0, W, H);
  struct Buf {
    PixelRect r;
    int w = 0;
    std::vector<float> D;
    std::vector<int> owner;
    explicit Buf(const PixelRect& rect)
        : r(rect), w(rect.x1 - rect.x0), D(std::size_t(w) * (rect.y1 - rect.y0)), owner(D.size()) {}
    std::size_t at(int x, int y) const { return std::size_t(y - r.y0) * w + (x - r.x0); }
  };
  auto rows = [&](const PixelRect& r, const auto& body) {
    for_each_index(threads, r.y1 - r.y0, 4, [&](int k) { body(r.y0 + k); });
  };
  std::vector<std::uint8_t> fl(std::size_t(f.x1 - f.x0) * (f.y1 - f.y0), 0);  // flags of f
  auto flag = [&](int x, int y) -> std::uint8_t& { return fl[std::size_t(y - f.y0) * (f.x1 - f.x0) + (x - f.x0)]; };

  // 1. wrong side: painted by a surface that does not belong to the pixel's (curve, side)
  Buf b1(r1);
  rows(r1, [&](int y) {
    for (int x = r1.x0; x < r1.x1; ++x) {
      const std::size_t i = std::size_t(y) * W + x, k = b1.at(x, y);
      b1.D[k] = raw.D.v[i];
      b1.owner[k] = raw.owner[i];
      if (!o.zero_wrong_side) continue;
      const int s = raw.owner[i];
      if (s < 0 || s >= static_cast<int>(surface_count)) continue;
      const int c = sides.curve[i], side = sides.side[i];
      if (c < 0 || side < 0) continue;
      if (has_pair(s, c, side)) continue;
      if (has_curve(s, c) || sides.distance.v[i] < 2) {
        b1.D[k] = 0;
        b1.owner[k] = -1;
        if (inside(f, x, y)) flag(x, y) |= 1;
      }
    }
  });
  // 2. fill: unpainted pixels near an edge whose side has a surface, from the
  // nearest painted pixels of that side along the row and the column
  Buf b2(r2);
  rows(r2, [&](int y) {
    for (int x = r2.x0; x < r2.x1; ++x) {
      const std::size_t i = std::size_t(y) * W + x, k1 = b1.at(x, y), k = b2.at(x, y);
      b2.D[k] = b1.D[k1];
      b2.owner[k] = b1.owner[k1];
      if (!o.fill || b1.owner[k1] >= 0) continue;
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
            if (sf >= 0 && has_pair(sf, c, side)) {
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
  // pixel leaves its headroom
  const double e = std::exp(-0.5 / (o.aa_sigma * o.aa_sigma));
  const float w1 = static_cast<float>(e / (1 + 2 * e)), w0 = static_cast<float>(1 / (1 + 2 * e));
  auto rowband = [&](int x, int y) {
    const Mask& edges = *edges_in;
    return edges.at(x, y) || (x > 0 && edges.at(x - 1, y)) || (x + 1 < W && edges.at(x + 1, y));
  };
  rows(f, [&](int y) {
    const int ym = std::max(0, y - 1), yp = std::min(H - 1, y + 1);
    for (int x = f.x0; x < f.x1; ++x) {
      const std::size_t i = std::size_t(y) * W + x;
      float d = b2.D[b2.at(x, y)];
      out.owner[i] = b2.owner[b2.at(x, y)];
      if (o.antialias && (rowband(x, ym) || rowband(x, y) || rowband(x, yp))) {
        const int xm = std::max(0, x - 1), xp = std::min(W - 1, x + 1);
        auto rowsum = [&](int yy) {
          return w1 * b2.D[b2.at(xm, yy)] + w0 * b2.D[b2.at(x, yy)] + w1 * b2.D[b2.at(xp, yy)];
        };
        d = w1 * rowsum(ym) + w0 * rowsum(y) + w1 * rowsum(yp);
      }
      if (o.guard) {
        const float c = std::clamp(d, -room_in->down_pixel.v[i], room_in->up_pixel.v[i]);
        if (c != d) flag(x, y) |= 4;
        d = c;
      }
      out.D.v[i] = d;
    }
  });
  for (int y = f.y0; y < f.y1; ++y)
    for (int x = f.x0; x < f.x1; ++x) {
      const std::uint8_t g = flag(x, y);
      st.wrong_side += g & 1;
      st.filled += (g >> 1) & 1;
      st.guarded += (g >> 2) & 1;
      if (flags) (*flags)[std::size_t(y) * W + x] = g;
    }
  return st;
}

}  // namespace surf2d::cornsweet
