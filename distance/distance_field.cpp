#include "distance/distance_field.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "halfedge/errors.h"

namespace surf2d::distance {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kBandRows = 32;    // rows per seeding band

// A segment in pixel coordinates (pixel centres at integers), ready for fast distances.
struct PixelSegment {
  float ax, ay, dx, dy, inv_len2;
};

inline float pixel_distance2(const PixelSegment& s, float x, float y) {
  const float px = x - s.ax, py = y - s.ay;
  float t = (px * s.dx + py * s.dy) * s.inv_len2;
  t = t < 0.f ? 0.f : (t > 1.f ? 1.f : t);
  const float ex = px - t * s.dx, ey = py - t * s.dy;
  return ex * ex + ey * ey;
}

template <class Body>
void for_range(bool parallel, int n, int grain, const Body& body) {
  if (parallel) {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, grain),
                      [&](const tbb::blocked_range<int>& r) { body(r.begin(), r.end()); });
  } else {
    body(0, n);
  }
}

void check_grid(const Grid& grid, const char* fn) {
  if (grid.width <= 0 || grid.height <= 0 || !(grid.pixel > 0) || !std::isfinite(grid.pixel) ||
      !std::isfinite(grid.origin.x) || !std::isfinite(grid.origin.y))
    throw ArgumentError(std::string(fn) + ": grid must have width, height >= 1 and a finite pixel size > 0 (got " +
                        std::to_string(grid.width) + " x " + std::to_string(grid.height) + ", pixel " +
                        std::to_string(grid.pixel) + ")");
  if (double(grid.width) * grid.height > 2.0e9 || grid.width > (1 << 24) || grid.height > (1 << 24))
    throw ArgumentError(std::string(fn) + ": grid of " + std::to_string(grid.width) + " x " +
                        std::to_string(grid.height) + " pixels is too large for a dense field; use SparseDistanceField");
}

// 1-D lower envelope of parabolas (Felzenszwalb & Huttenlocher) over f[0..n)
// (f == inf entries are skipped): out_lab[q] = lab[argmin_p (q - p)^2 + f[p]].
// v, z: scratch of size n and n + 1; half_inv[d] = 1 / (2 d). O(n).
void envelope_1d(const float* f, const std::int32_t* lab, int n, std::int32_t* out_lab, int* v, float* z,
                 const float* half_inv) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const float fq = f[q];
    if (fq == kInf) continue;
    const float fqq = fq + float(q) * float(q);
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    float s;
    for (;;) {  // z[0] = -inf stops the loop at k == 0
      const int vk = v[k];
      s = (fqq - (f[vk] + float(vk) * float(vk))) * half_inv[q - vk];
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(out_lab, out_lab + n, -1);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < float(q)) ++k;
    out_lab[q] = lab[v[k]];
  }
}

}  // namespace

Grid grid_covering(const Box2& box, double pixel) {
  if (box.empty() || !(pixel > 0) || !std::isfinite(pixel))
    throw ArgumentError("grid_covering: need a non-empty box and a finite pixel size > 0");
  Grid g;
  g.origin = {box.x0, box.y0};
  g.pixel = pixel;
  g.width = std::max(1, int(std::ceil((box.x1 - box.x0) / pixel)));
  g.height = std::max(1, int(std::ceil((box.y1 - box.y0) / pixel)));
  return g;
}

DistanceField::DistanceField(Grid grid, std::vector<Segment> segments, std::vector<float> distance,
                             std::vector<std::int32_t> labels)
    : grid_(grid), segments_(std::move(segments)), distance_(std::move(distance)), labels_(std::move(labels)) {
  const std::size_t n = std::size_t(grid_.width) * std::size_t(grid_.height);
  if (distance_.size() != n || labels_.size() != n)
    throw ArgumentError("DistanceField: distance and label arrays must have width * height = " + std::to_string(n) +
                        " entries");
}

double DistanceField::far_distance() const { return std::numeric_limits<double>::infinity(); }

int DistanceField::label(Vec2 p) const {
  const Box2 b = grid_.box();
  if (!(p.x >= b.x0 && p.x <= b.x1 && p.y >= b.y0 && p.y <= b.y1) || segments_.empty()) return -1;
  const double u = (p.x - grid_.origin.x) / grid_.pixel - 0.5, v = (p.y - grid_.origin.y) / grid_.pixel - 0.5;
  const int i0 = std::clamp(int(std::floor(u)), 0, grid_.width - 1), j0 = std::clamp(int(std::floor(v)), 0, grid_.height - 1);
  const int i1 = std::min(i0 + 1, grid_.width - 1), j1 = std::min(j0 + 1, grid_.height - 1);
  const int cand[4] = {label_at(i0, j0), label_at(i1, j0), label_at(i0, j1), label_at(i1, j1)};
  int best = -1;
  double bd = 0;
  for (int l : cand) {
    if (l < 0) continue;
    const Vec2 q = closest_point(segments_[l], p).point;
    const double d = dot(p - q, p - q);
    if (best < 0 || d < bd || (d == bd && l < best)) { best = l; bd = d; }
  }
  return best;
}

double DistanceField::interpolated_distance(Vec2 p) const {
  const double u = std::clamp((p.x - grid_.origin.x) / grid_.pixel - 0.5, 0.0, double(grid_.width - 1));
  const double v = std::clamp((p.y - grid_.origin.y) / grid_.pixel - 0.5, 0.0, double(grid_.height - 1));
  const int i0 = std::min(int(u), grid_.width - 1), j0 = std::min(int(v), grid_.height - 1);
  const int i1 = std::min(i0 + 1, grid_.width - 1), j1 = std::min(j0 + 1, grid_.height - 1);
  const double fu = u - i0, fv = v - j0;
  return (1 - fv) * ((1 - fu) * distance_at(i0, j0) + fu * distance_at(i1, j0)) +
         fv * ((1 - fu) * distance_at(i0, j1) + fu * distance_at(i1, j1));
}

namespace {

// The labelled EDT on exactly `grid` (all segments are assumed to lie inside it).
void transform_on(const Grid& grid, const std::vector<Segment>& segments, const EdtOptions& options,
                  std::vector<float>& dist, std::vector<std::int32_t>& lab) {
  const int W = grid.width, H = grid.height;
  const std::size_t N = std::size_t(W) * std::size_t(H);
  const bool par = options.parallel;
  dist.resize(N);
  lab.resize(N);
  if (segments.empty()) {
    for_range(par, H, 64, [&](int j0, int j1) {
      std::fill(dist.begin() + std::size_t(j0) * W, dist.begin() + std::size_t(j1) * W, kInf);
      std::fill(lab.begin() + std::size_t(j0) * W, lab.begin() + std::size_t(j1) * W, -1);
    });
    return;
  }

  // Segments in pixel coordinates.
  const double inv = 1.0 / grid.pixel;
  std::vector<PixelSegment> ps(segments.size());
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const double ax = (segments[s].a.x - grid.origin.x) * inv - 0.5, ay = (segments[s].a.y - grid.origin.y) * inv - 0.5;
    const double bx = (segments[s].b.x - grid.origin.x) * inv - 0.5, by = (segments[s].b.y - grid.origin.y) * inv - 0.5;
    const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
    ps[s] = {float(ax), float(ay), float(dx), float(dy), l2 > 0 ? float(1.0 / l2) : 0.f};
  }

  // Segments bucketed by band of kBandRows rows.
  const float r = float(options.seed_radius), r2 = r * r;
  const int nbands = (H + kBandRows - 1) / kBandRows;
  std::vector<std::vector<int>> bucket(nbands);
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const PixelSegment& q = ps[s];
    const double y0 = std::min(q.ay, q.ay + q.dy) - r, y1 = std::max(q.ay, q.ay + q.dy) + r;
    const double x0 = std::min(q.ax, q.ax + q.dx) - r, x1 = std::max(q.ax, q.ax + q.dx) + r;
    if (y1 < 0 || y0 > H - 1 || x1 < 0 || x0 > W - 1) continue;
    const int b0 = std::max(0, int(std::floor(y0)) / kBandRows), b1 = std::min(nbands - 1, int(std::ceil(y1)) / kBandRows);
    for (int b = b0; b <= b1; ++b) bucket[b].push_back(int(s));
  }

  // Per band and column: the top-most and bottom-most seed row (-1: none) and label.
  std::vector<std::int32_t> top_row(std::size_t(nbands) * W), top_lab(std::size_t(nbands) * W);
  std::vector<std::int32_t> bot_row(std::size_t(nbands) * W), bot_lab(std::size_t(nbands) * W);

  // 1. Seeding, parallel over bands: seed labels (or -1) into `lab`.
  for_range(par, nbands, 1, [&](int bb0, int bb1) {
    std::vector<float> sd;
    for (int b = bb0; b < bb1; ++b) {
      const int jb0 = b * kBandRows, jb1 = std::min(H, jb0 + kBandRows);
      sd.assign(std::size_t(jb1 - jb0) * W, kInf);
      std::int32_t* sl = lab.data() + std::size_t(jb0) * W;
      std::fill(sl, sl + std::size_t(jb1 - jb0) * W, -1);
      for (int s : bucket[b]) {
        const PixelSegment& q = ps[s];
        const float ylo = std::min(q.ay, q.ay + q.dy) - r, yhi = std::max(q.ay, q.ay + q.dy) + r;
        const int j0 = std::max(jb0, int(std::ceil(ylo))), j1 = std::min(jb1 - 1, int(std::floor(yhi)));
        for (int j = j0; j <= j1; ++j) {
          // Conservative x interval of the capsule on row j.
          float xlo, xhi;
          if (std::fabs(q.dy) < 1e-6f) {
            xlo = std::min(q.ax, q.ax + q.dx);
            xhi = std::max(q.ax, q.ax + q.dx);
          } else {
            float t0 = (float(j) - r - q.ay) / q.dy, t1 = (float(j) + r - q.ay) / q.dy;
            if (t0 > t1) std::swap(t0, t1);
            t0 = std::clamp(t0, 0.f, 1.f);
            t1 = std::clamp(t1, 0.f, 1.f);
            xlo = std::min(q.ax + t0 * q.dx, q.ax + t1 * q.dx);
            xhi = std::max(q.ax + t0 * q.dx, q.ax + t1 * q.dx);
          }
          const int i0 = std::max(0, int(std::ceil(xlo - r))), i1 = std::min(W - 1, int(std::floor(xhi + r)));
          float* drow = sd.data() + std::size_t(j - jb0) * W;
          std::int32_t* lrow = sl + std::size_t(j - jb0) * W;
          for (int i = i0; i <= i1; ++i) {
            const float d2 = pixel_distance2(q, float(i), float(j));
            if (d2 <= r2 && d2 < drow[i]) {  // strict: the smaller index wins ties (buckets are in index order)
              drow[i] = d2;
              lrow[i] = s;
            }
          }
        }
      }
      std::int32_t *tr = top_row.data() + std::size_t(b) * W, *tl = top_lab.data() + std::size_t(b) * W;
      std::int32_t *br = bot_row.data() + std::size_t(b) * W, *bl = bot_lab.data() + std::size_t(b) * W;
      std::fill(tr, tr + W, -1);
      std::fill(br, br + W, -1);
      std::fill(tl, tl + W, -1);
      std::fill(bl, bl + W, -1);
      for (int j = jb1 - 1; j >= jb0; --j) {
        const std::int32_t* lrow = sl + std::size_t(j - jb0) * W;
        for (int i = 0; i < W; ++i)
          if (lrow[i] >= 0) { tr[i] = j; tl[i] = lrow[i]; }
      }
      for (int j = jb0; j < jb1; ++j) {
        const std::int32_t* lrow = sl + std::size_t(j - jb0) * W;
        for (int i = 0; i < W; ++i)
          if (lrow[i] >= 0) { br[i] = j; bl[i] = lrow[i]; }
      }
    }
  });

  // 2. Carries: per band and column, the nearest seed above the band (row, label)
  // and below it. O(nbands * W).
  std::vector<std::int32_t> above_row(std::size_t(nbands) * W), above_lab(std::size_t(nbands) * W);
  std::vector<std::int32_t> below_row(std::size_t(nbands) * W), below_lab(std::size_t(nbands) * W);
  for_range(par, W, 256, [&](int x0, int x1) {
    for (int i = x0; i < x1; ++i) {
      std::int32_t row = -1, l = -1;
      for (int b = 0; b < nbands; ++b) {
        above_row[std::size_t(b) * W + i] = row;
        above_lab[std::size_t(b) * W + i] = l;
        if (bot_row[std::size_t(b) * W + i] >= 0) { row = bot_row[std::size_t(b) * W + i]; l = bot_lab[std::size_t(b) * W + i]; }
      }
      row = -1;
      l = -1;
      for (int b = nbands - 1; b >= 0; --b) {
        below_row[std::size_t(b) * W + i] = row;
        below_lab[std::size_t(b) * W + i] = l;
        if (top_row[std::size_t(b) * W + i] >= 0) { row = top_row[std::size_t(b) * W + i]; l = top_lab[std::size_t(b) * W + i]; }
      }
    }
  });

  // 3. Per band (parallel): vertical nearest seed per column (down and up
  // sweeps, started from the carries), then per row the lower envelope of
  // parabolas along x and the exact distance to the winning label's segment.
  const float pix = float(grid.pixel);
  const PixelSegment* psd = ps.data();
  std::vector<float> half_inv(W + 1, 0.f);
  for (int d = 1; d <= W; ++d) half_inv[d] = 1.f / float(2 * d);
  for_range(par, nbands, 1, [&, psd](int bb0, int bb1) {
    std::vector<float> g(std::size_t(kBandRows) * W);
    std::vector<std::int32_t> gl(std::size_t(kBandRows) * W), out(W);
    std::vector<std::int32_t> last(W), last_l(W);
    std::vector<int> v(W);
    std::vector<float> z(W + 1);
    for (int b = bb0; b < bb1; ++b) {
      const int jb0 = b * kBandRows, jb1 = std::min(H, jb0 + kBandRows);
      const std::int32_t* seeds = lab.data() + std::size_t(jb0) * W;
      // Down sweep.
      std::copy(above_row.begin() + std::size_t(b) * W, above_row.begin() + std::size_t(b + 1) * W, last.begin());
      std::copy(above_lab.begin() + std::size_t(b) * W, above_lab.begin() + std::size_t(b + 1) * W, last_l.begin());
      for (int j = jb0; j < jb1; ++j) {
        const std::int32_t* srow = seeds + std::size_t(j - jb0) * W;
        float* grow = g.data() + std::size_t(j - jb0) * W;
        std::int32_t* lrow = gl.data() + std::size_t(j - jb0) * W;
        for (int i = 0; i < W; ++i) {
          const std::int32_t sv = srow[i];
          last[i] = sv >= 0 ? j : last[i];
          last_l[i] = sv >= 0 ? sv : last_l[i];
          const float d = float(j - last[i]);
          grow[i] = last_l[i] >= 0 ? d * d : kInf;
          lrow[i] = last_l[i];
        }
      }
      // Up sweep.
      std::copy(below_row.begin() + std::size_t(b) * W, below_row.begin() + std::size_t(b + 1) * W, last.begin());
      std::copy(below_lab.begin() + std::size_t(b) * W, below_lab.begin() + std::size_t(b + 1) * W, last_l.begin());
      for (int j = jb1 - 1; j >= jb0; --j) {
        const std::int32_t* srow = seeds + std::size_t(j - jb0) * W;
        float* grow = g.data() + std::size_t(j - jb0) * W;
        std::int32_t* lrow = gl.data() + std::size_t(j - jb0) * W;
        for (int i = 0; i < W; ++i) {
          const std::int32_t sv = srow[i];
          last[i] = sv >= 0 ? j : last[i];
          last_l[i] = sv >= 0 ? sv : last_l[i];
          const float d = float(last[i] - j);
          const bool better = last_l[i] >= 0 && d * d < grow[i];
          grow[i] = better ? d * d : grow[i];
          lrow[i] = better ? last_l[i] : lrow[i];
        }
      }
      // Rows: envelope along x, exact distance.
      for (int j = jb0; j < jb1; ++j) {
        envelope_1d(g.data() + std::size_t(j - jb0) * W, gl.data() + std::size_t(j - jb0) * W, W, out.data(), v.data(),
                    z.data(), half_inv.data());
        float* drow = dist.data() + std::size_t(j) * W;
        std::int32_t* lrow = lab.data() + std::size_t(j) * W;
        const float y = float(j);
        std::int32_t prev = -1;
        PixelSegment q{0, 0, 0, 0, 0};
        for (int i = 0; i < W; ++i) {
          const std::int32_t l = out[i];
          lrow[i] = l;
          if (l < 0) {
            drow[i] = kInf;
            continue;
          }
          if (l != prev) {  // runs of one label are common: keep its segment in registers
            q = psd[l];
            prev = l;
          }
          drow[i] = std::sqrt(pixel_distance2(q, float(i), y)) * pix;
        }
      }
    }
  });
}

}  // namespace

DistanceField distance_transform(const Grid& grid, std::vector<Segment> segments, const EdtOptions& options) {
  check_grid(grid, "distance_transform");
  validate_segments(segments);
  if (!(options.seed_radius >= 0.7071067811865476) || !std::isfinite(options.seed_radius))
    throw ArgumentError("distance_transform: seed_radius must be >= sqrt(2)/2 pixels (got " +
                        std::to_string(options.seed_radius) + ")");
  // Segments reaching outside the grid: their nearest points may be off-grid, so
  // work on the grid grown to cover them (plus the seed radius), then crop.
  Box2 all = grid.box();
  for (const Segment& s : segments) { all.add(s.a); all.add(s.b); }
  const double m = options.seed_radius * grid.pixel;
  const Box2 gb = grid.box();
  const int gl = all.x0 < gb.x0 ? int(std::ceil((gb.x0 - all.x0 + m) / grid.pixel)) : 0;
  const int gr = all.x1 > gb.x1 ? int(std::ceil((all.x1 - gb.x1 + m) / grid.pixel)) : 0;
  const int gt = all.y0 < gb.y0 ? int(std::ceil((gb.y0 - all.y0 + m) / grid.pixel)) : 0;
  const int gbm = all.y1 > gb.y1 ? int(std::ceil((all.y1 - gb.y1 + m) / grid.pixel)) : 0;
  std::vector<float> dist;
  std::vector<std::int32_t> lab;
  if (gl + gr + gt + gbm == 0) {
    transform_on(grid, segments, options, dist, lab);
    return DistanceField(grid, std::move(segments), std::move(dist), std::move(lab));
  }
  Grid work = grid;
  work.origin = {grid.origin.x - gl * grid.pixel, grid.origin.y - gt * grid.pixel};
  work.width = grid.width + gl + gr;
  work.height = grid.height + gt + gbm;
  if (double(work.width) * work.height > 64.0 * grid.width * grid.height + 1e6)
    throw ArgumentError("distance_transform: the segments reach far outside the " + std::to_string(grid.width) + " x " +
                        std::to_string(grid.height) + " grid (covering them needs " + std::to_string(work.width) +
                        " x " + std::to_string(work.height) + " pixels); enlarge the grid or drop far-away segments");
  check_grid(work, "distance_transform");
  transform_on(work, segments, options, dist, lab);
  std::vector<float> d(std::size_t(grid.width) * grid.height);
  std::vector<std::int32_t> l(d.size());
  for (int j = 0; j < grid.height; ++j) {
    const std::size_t src = std::size_t(j + gt) * work.width + gl, dst = std::size_t(j) * grid.width;
    std::copy(dist.begin() + src, dist.begin() + src + grid.width, d.begin() + dst);
    std::copy(lab.begin() + src, lab.begin() + src + grid.width, l.begin() + dst);
  }
  return DistanceField(grid, std::move(segments), std::move(d), std::move(l));
}

DistanceField distance_transform_brute_force(const Grid& grid, std::vector<Segment> segments) {
  check_grid(grid, "distance_transform_brute_force");
  validate_segments(segments);
  const std::size_t N = std::size_t(grid.width) * std::size_t(grid.height);
  std::vector<float> dist(N, kInf);
  std::vector<std::int32_t> lab(N, -1);
  for (int j = 0; j < grid.height; ++j)
    for (int i = 0; i < grid.width; ++i) {
      const Vec2 p = grid.centre(i, j);
      const int l = nearest_segment_brute_force(segments, p);
      if (l < 0) continue;
      lab[std::size_t(j) * grid.width + i] = l;
      dist[std::size_t(j) * grid.width + i] = float(segment_distance(segments[l], p));
    }
  return DistanceField(grid, std::move(segments), std::move(dist), std::move(lab));
}

}  // namespace surf2d::distance
