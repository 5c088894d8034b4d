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
constexpr int kColBlock = 16;    // columns per block in the column pass (one cache line of floats)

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
// v, z: scratch of size n and n + 1. O(n).
void envelope_1d(const float* f, const std::int32_t* lab, int n, std::int32_t* out_lab, int* v, float* z) {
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
      s = (fqq - (f[vk] + float(vk) * float(vk))) / float(2 * (q - vk));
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

  // 1. Per band of kBandRows rows (parallel; the band stays in cache): seed the
  // band from the segments overlapping it, then per row the squared distance
  // to the nearest seed in the row (two sweeps) and that seed's label.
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
  for_range(par, nbands, 1, [&](int bb0, int bb1) {
    std::vector<float> sd(std::size_t(kBandRows) * W);
    std::vector<std::int32_t> sl(std::size_t(kBandRows) * W);
    for (int b = bb0; b < bb1; ++b) {
      const int jb0 = b * kBandRows, jb1 = std::min(H, jb0 + kBandRows);
      std::fill(sd.begin(), sd.end(), kInf);
      std::fill(sl.begin(), sl.end(), -1);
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
          std::int32_t* lrow = sl.data() + std::size_t(j - jb0) * W;
          for (int i = i0; i <= i1; ++i) {
            const float d2 = pixel_distance2(q, float(i), float(j));
            if (d2 <= r2 && d2 < drow[i]) {  // strict: the smaller index wins ties (buckets are in index order)
              drow[i] = d2;
              lrow[i] = s;
            }
          }
        }
      }
      for (int j = jb0; j < jb1; ++j) {
        const std::int32_t* seeds = sl.data() + std::size_t(j - jb0) * W;
        float* drow = dist.data() + std::size_t(j) * W;
        std::int32_t* lrow = lab.data() + std::size_t(j) * W;
        int last = -(1 << 28);
        std::int32_t last_label = -1;
        for (int i = 0; i < W; ++i) {
          if (seeds[i] >= 0) { last = i; last_label = seeds[i]; }
          const float d = float(i - last);
          drow[i] = last_label >= 0 ? d * d : kInf;
          lrow[i] = last_label;
        }
        int next = 1 << 29;
        std::int32_t next_label = -1;
        for (int i = W - 1; i >= 0; --i) {
          if (seeds[i] >= 0) { next = i; next_label = seeds[i]; }
          const float d = float(next - i);
          if (next_label >= 0 && d * d < drow[i]) {
            drow[i] = d * d;
            lrow[i] = next_label;
          }
        }
      }
    }
  });

  // 2b. Columns, in blocks of kColBlock: gather, lower envelope, exact distance, scatter.
  const int nblocks = (W + kColBlock - 1) / kColBlock;
  const float pix = float(grid.pixel);
  const PixelSegment* psd = ps.data();
  float* const dd = dist.data();
  std::int32_t* const ld = lab.data();
  for_range(par, nblocks, 1, [&, psd, dd, ld](int b0, int b1) {
    std::vector<float> f(std::size_t(kColBlock) * H);
    std::vector<std::int32_t> fl(std::size_t(kColBlock) * H), gl(std::size_t(kColBlock) * H);
    std::vector<int> v(H);
    std::vector<float> z(H + 1);
    for (int b = b0; b < b1; ++b) {
      const int x0 = b * kColBlock, nc = std::min(kColBlock, W - x0);
      for (int j = 0; j < H; ++j) {
        const float* drow = dd + std::size_t(j) * W + x0;
        const std::int32_t* lrow = ld + std::size_t(j) * W + x0;
        for (int c = 0; c < nc; ++c) {
          f[std::size_t(c) * H + j] = drow[c];
          fl[std::size_t(c) * H + j] = lrow[c];
        }
      }
      for (int c = 0; c < nc; ++c)
        envelope_1d(f.data() + std::size_t(c) * H, fl.data() + std::size_t(c) * H, H,
                    gl.data() + std::size_t(c) * H, v.data(), z.data());
      for (int j = 0; j < H; ++j) {
        float* drow = dd + std::size_t(j) * W + x0;
        std::int32_t* lrow = ld + std::size_t(j) * W + x0;
        const std::int32_t* glj = gl.data() + j;
        for (int c = 0; c < nc; ++c) {
          const std::int32_t l = glj[std::size_t(c) * H];
          lrow[c] = l;
          drow[c] = l < 0 ? kInf : std::sqrt(pixel_distance2(psd[l], float(x0 + c), float(j))) * pix;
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
