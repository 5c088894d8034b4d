#include "cornsweet/apply.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "distance/distance_field.h"
#include "gradmesh/rasterize.h"
#include "core/errors.h"

namespace surf2d::cornsweet {
namespace {

template <class F>
void rows(bool parallel, int n, const F& f) {
  if (parallel)
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 4), [&](const tbb::blocked_range<int>& r) {
      for (int y = r.begin(); y != r.end(); ++y) f(y);
    });
  else
    for (int y = 0; y < n; ++y) f(y);
}

}  // namespace

DepthImage render_depth(const SurfaceMesh& mesh, int width, int height, int threads) {
  if (width < 1 || height < 1) throw ArgumentError("cornsweet: render_depth: empty image");
  DepthImage out;
  out.D = Plane(width, height);
  out.coverage = Plane(width, height);
  out.owner.assign(std::size_t(width) * height, -1);
  if (mesh.positions.empty()) return out;
  RasterMesh rm;
  rm.positions = mesh.positions;
  rm.values = mesh.values.data();
  rm.channels = 2;  // D, surface index
  rm.face_offsets = mesh.face_offsets;
  rm.face_vertices = mesh.face_vertices;
  RasterOptions ro;
  ro.view = {0, 0, double(width), double(height)};
  ro.width = width;
  ro.height = height;
  ro.threads = threads;
  const ChannelImage img = rasterize_channels(rm, ro);
  for (std::size_t i = 0; i < out.owner.size(); ++i) {
    const float cov = img.coverage[i];
    out.coverage.v[i] = cov;
    if (cov <= 0) continue;
    out.D.v[i] = img.values[2 * i];
    out.owner[i] = static_cast<int>(std::lround(img.values[2 * i + 1]));
  }
  return out;
}

SideMap side_map(const std::vector<FittedCurve>& curves, const EdgeNetwork& net, int width, int height,
                 bool parallel) {
  SideMap m;
  m.width = width;
  m.height = height;
  const std::size_t n = std::size_t(width) * height;
  m.curve.assign(n, -1);
  m.side.assign(n, -1);
  m.distance = Plane(width, height, HUGE_VALF);
  std::vector<distance::Segment> segs;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const Chain& ch = net.chains.at(curves[c].chain);
    if (ch.points.size() < 2) continue;
    auto s = distance::polyline_segments(ch.points, ch.closed && ch.points.size() >= 3, static_cast<int>(c), 0);
    segs.insert(segs.end(), s.begin(), s.end());
  }
  if (segs.empty()) return m;
  distance::Grid grid;
  grid.origin = {0, 0};
  grid.pixel = 1;
  grid.width = width;
  grid.height = height;
  distance::EdtOptions eo;
  eo.parallel = parallel;
  const distance::DistanceField f = distance::distance_transform(grid, segs, eo);
  rows(parallel, height, [&](int y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t i = std::size_t(y) * width + x;
      const int label = f.label_at(x, y);
      if (label < 0) continue;
      const distance::Segment& s = f.segments()[label];
      m.curve[i] = s.curve;
      const int side = distance::segment_side(s, grid.centre(x, y));
      m.side[i] = side > 0 ? 0 : side < 0 ? 1 : -1;
      m.distance.v[i] = f.distance_at(x, y);
    }
  });
  return m;
}

ApplyStats finish_depth(DepthImage& dep, const SideMap& sides, const std::vector<CornsweetSurface>& surfaces,
                        const Mask& edges, const Headroom& room, const ApplyOptions& o) {
  const int W = dep.D.width, H = dep.D.height;
  if (sides.width != W || sides.height != H || edges.width != W || edges.height != H || room.up_pixel.width != W)
    throw ArgumentError("cornsweet: finish_depth: image sizes differ");
  ApplyStats st;
  // (curve, side) pairs of every surface, and which pairs have a surface
  std::vector<std::vector<std::pair<int, int>>> pairs(surfaces.size());
  std::vector<std::vector<int>> curves_of(surfaces.size());
  int max_curve = -1;
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    for (const auto& c : surfaces[s].columns) {
      pairs[s].push_back({c.curve, c.side});
      curves_of[s].push_back(c.curve);
      max_curve = std::max(max_curve, c.curve);
    }
    std::sort(pairs[s].begin(), pairs[s].end());
    pairs[s].erase(std::unique(pairs[s].begin(), pairs[s].end()), pairs[s].end());
    std::sort(curves_of[s].begin(), curves_of[s].end());
    curves_of[s].erase(std::unique(curves_of[s].begin(), curves_of[s].end()), curves_of[s].end());
  }
  auto has_pair = [&](int s, int c, int side) {
    return std::binary_search(pairs[s].begin(), pairs[s].end(), std::pair<int, int>{c, side});
  };
  auto has_curve = [&](int s, int c) { return std::binary_search(curves_of[s].begin(), curves_of[s].end(), c); };
  std::vector<std::uint8_t> meshed(std::size_t(max_curve + 1) * 2, 0);  // (curve, side) has a surface
  for (const auto& ps : pairs)
    for (auto [c, side] : ps) meshed[std::size_t(c) * 2 + side] = 1;

  // 1. wrong side: painted by a surface that does not belong to the pixel's (curve, side)
  if (o.zero_wrong_side) {
    std::vector<long long> per_row(H, 0);
    rows(true, H, [&](int y) {
      for (std::size_t i = std::size_t(y) * W, end = i + W; i < end; ++i) {
        const int s = dep.owner[i];
        if (s < 0 || s >= static_cast<int>(surfaces.size())) continue;
        const int c = sides.curve[i], side = sides.side[i];
        if (c < 0 || side < 0) continue;
        if (has_pair(s, c, side)) continue;
        if (has_curve(s, c) || sides.distance.v[i] < 2) {
          dep.D.v[i] = 0;
          dep.owner[i] = -1;
          ++per_row[y];
        }
      }
    });
    for (long long k : per_row) st.wrong_side += k;
  }
  // 2. fill: unpainted pixels near an edge whose side has a surface, from the
  // nearest painted pixels of that side along the row and the column
  if (o.fill) {
    const Plane D0 = dep.D;
    const std::vector<int> owner0 = dep.owner;
    const int R = 2 * o.fill_radius + 2;
    std::vector<int> new_owner(owner0.size(), -1);
    std::vector<float> new_d(owner0.size(), 0.0f);
    rows(true, H, [&](int y) {
      for (int x = 0; x < W; ++x) {
        const std::size_t i = std::size_t(y) * W + x;
        if (owner0[i] >= 0) continue;
        const int c = sides.curve[i], side = sides.side[i];
        if (c < 0 || side < 0 || sides.distance.v[i] > o.fill_radius) continue;
        if (!meshed[std::size_t(c) * 2 + side]) continue;
        double sum = 0;
        int parts = 0, donor = -1;
        for (int axis = 0; axis < 2; ++axis) {
          double val[2] = {0, 0};
          int dist[2] = {0, 0};
          bool found[2] = {false, false};
          for (int dir = 0; dir < 2; ++dir)
            for (int k = 1; k <= R; ++k) {
              const int qx = axis == 0 ? x + (dir ? k : -k) : x, qy = axis == 1 ? y + (dir ? k : -k) : y;
              if (qx < 0 || qy < 0 || qx >= W || qy >= H) break;
              const std::size_t q = std::size_t(qy) * W + qx;
              const int s = owner0[q];
              if (s >= 0 && has_pair(s, c, side)) {
                val[dir] = D0.v[q];
                dist[dir] = k;
                found[dir] = true;
                donor = s;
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
          new_d[i] = static_cast<float>(sum / parts);
          new_owner[i] = donor;
        }
      }
    });
    for (std::size_t i = 0; i < new_owner.size(); ++i)
      if (new_owner[i] >= 0) {
        dep.D.v[i] = new_d[i];
        dep.owner[i] = new_owner[i];
        ++st.filled;
      }
  }
  // 3. anti-aliasing: inside the 3 x 3 dilation of the edge image, D is
  // replaced by its 3 x 3 Gaussian blur (sigma = 1)
  if (o.antialias) {
    const double e = std::exp(-0.5 / (o.aa_sigma * o.aa_sigma));
    const float w1 = static_cast<float>(e / (1 + 2 * e)), w0 = static_cast<float>(1 / (1 + 2 * e));
    const Plane D0 = dep.D;
    std::vector<std::uint8_t> rowband(std::size_t(W) * H, 0);  // edges dilated along rows
    rows(true, H, [&](int y) {
      for (int x = 0; x < W; ++x)
        rowband[std::size_t(y) * W + x] = edges.at(x, y) || (x > 0 && edges.at(x - 1, y)) || (x + 1 < W && edges.at(x + 1, y));
    });
    rows(true, H, [&](int y) {
      const std::uint8_t* up = rowband.data() + std::size_t(std::max(0, y - 1)) * W;
      const std::uint8_t* mid = rowband.data() + std::size_t(y) * W;
      const std::uint8_t* down = rowband.data() + std::size_t(std::min(H - 1, y + 1)) * W;
      const int ym = std::max(0, y - 1), yp = std::min(H - 1, y + 1);
      for (int x = 0; x < W; ++x) {
        if (!(up[x] || mid[x] || down[x])) continue;
        const int xm = std::max(0, x - 1), xp = std::min(W - 1, x + 1);
        auto rowsum = [&](int yy) { return w1 * D0.at(xm, yy) + w0 * D0.at(x, yy) + w1 * D0.at(xp, yy); };
        dep.D.at(x, y) = w1 * rowsum(ym) + w0 * rowsum(y) + w1 * rowsum(yp);
      }
    });
  }
  // 4. the guard: no pixel leaves its headroom
  if (o.guard) {
    std::vector<long long> per_row(H, 0);
    rows(true, H, [&](int y) {
      for (std::size_t i = std::size_t(y) * W, end = i + W; i < end; ++i) {
        const float d = dep.D.v[i];
        const float c = std::clamp(d, -room.down_pixel.v[i], room.up_pixel.v[i]);
        if (c != d) {
          dep.D.v[i] = c;
          ++per_row[y];
        }
      }
    });
    for (long long k : per_row) st.guarded += k;
  }
  return st;
}

}  // namespace surf2d::cornsweet
